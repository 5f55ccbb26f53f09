"""numpy's BLAS runs on one thread in acfbt's processes (its second thread only spins)."""

import os
import subprocess
import sys

import pytest

PROBE = """
import ctypes, os, sys
from acfbt import cli
sys.argv = ["acfbt", "--help"]
try:
    cli.main()
except SystemExit:
    pass
import numpy  # loaded by main already; the threads OpenBLAS started with are its own
lib = next(line.split()[-1] for line in open("/proc/self/maps") if "openblas" in line)
blas = ctypes.CDLL(lib)
count = getattr(blas, "openblas_get_num_threads64_", None) or blas.openblas_get_num_threads
print(os.environ.get("OPENBLAS_NUM_THREADS"), count())
"""


def _blas_threads_in_the_cli(user_value: str | None) -> list[str]:
    """The variable and OpenBLAS's own thread count in a process that ran the CLI."""
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if user_value is not None:
        env["OPENBLAS_NUM_THREADS"] = user_value
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip().splitlines()[-1].split()


pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/self/maps")


def test_the_cli_runs_openblas_on_one_thread():
    """Set before numpy loads, or OpenBLAS starts a thread per core anyway."""
    assert _blas_threads_in_the_cli(None) == ["1", "1"]


def test_a_blas_thread_count_the_user_set_is_kept():
    assert _blas_threads_in_the_cli("2") == ["2", "2"]
