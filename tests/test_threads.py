"""numpy's BLAS runs on one thread in acfbt's processes (its second thread only spins)."""

import os
import subprocess
import sys

PROBE = """
import os, sys
from acfbt import cli
sys.argv = ["acfbt", "--help"]
try:
    cli.main()
except SystemExit:
    pass
print(os.environ.get("OPENBLAS_NUM_THREADS"))
"""


def _blas_threads_after_the_cli(user_value: str | None) -> str:
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if user_value is not None:
        env["OPENBLAS_NUM_THREADS"] = user_value
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip().splitlines()[-1]


def test_the_cli_asks_for_one_blas_thread():
    assert _blas_threads_after_the_cli(None) == "1"


def test_a_blas_thread_count_the_user_set_is_kept():
    assert _blas_threads_after_the_cli("4") == "4"


def test_numpy_is_not_loaded_before_the_cli_sets_its_threads():
    """OpenBLAS reads the variable when numpy loads: importing the CLI must not load it."""
    code = "import sys, acfbt.cli; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr
