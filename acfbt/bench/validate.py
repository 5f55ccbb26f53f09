"""``acfbt bench validate``: ``acfbt validate`` of one library tree (``wall_s``, ``rss_mb``: the
speed target's figures, the median of several fresh processes) and of the whole tree
library, each in a fresh process, beside a process that only loads numpy."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from acfbt.bench.tasks import LIBRARY
from acfbt.trees.loader import validate_file

HEAVY_MODULES = ("sapien", "mani_skill", "torch", "mplib")
"""What a YAML check must not load: the simulator, the network, the planner."""

ONE_TREE = "drink_serve.yaml"
"""The library tree whose validation alone is timed too (the speed target: 0.5 s)."""

REPEATS = 5
"""Fresh processes timed for the one tree and for the numpy-only reference: their median is
the figure (one process's wall time on a busy 2-core machine varies by a fifth)."""

_COMMAND_PROBE = """
import json, resource, sys, time
start = time.perf_counter()
sys.argv = ["acfbt", *sys.argv[1:]]
if sys.argv[1:] == ["--numpy-only"]:
    import numpy  # the reference: a Python process that loads numpy and nothing of acfbt
    code = 0
else:
    from acfbt.cli import main
    try:
        main()
    except SystemExit as exc:
        code = exc.code
wall = time.perf_counter() - start
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
heavy = [m for m in HEAVY_MODULES if m in sys.modules]
print(json.dumps({"wall_s": wall, "rss_mb": rss, "exit": code, "heavy": heavy}), file=sys.stderr)
""".replace("HEAVY_MODULES", repr(HEAVY_MODULES))


def warm_cache_env() -> dict[str, str]:
    """This process's environment for a timed child process, with Python's bytecode caches
    written (``PYTHONDONTWRITEBYTECODE`` dropped): with it set, every module changed since
    the caches were last written is compiled again in every process (a tenth of a second
    of ``acfbt validate``), which an installed acfbt never does; the figures are of warm
    caches, each timed command run once unmeasured first."""
    import os

    return {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run_command_probe(*args: str) -> dict[str, Any]:
    """Run ``acfbt ARGS`` in a fresh Python process (bytecode caches written,
    ``warm_cache_env``); its wall time from interpreter start to exit (imports included),
    peak RSS (MB), exit code and the heavy modules it loaded."""
    import json
    import subprocess
    import sys

    res = subprocess.run(
        [sys.executable, "-c", _COMMAND_PROBE, *args], capture_output=True, text=True,
        timeout=600, env=warm_cache_env(),
    )  # fmt: skip
    return json.loads(res.stderr.strip().splitlines()[-1])


def _median_run(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The run with the median wall time (an odd number of runs)."""
    return sorted(runs, key=lambda r: r["wall_s"])[len(runs) // 2]


def bench_validate_library(paths: list[str | Path] | None = None) -> dict[str, Any]:
    """``acfbt validate`` of the whole tree library in a fresh process (wall time with the
    imports, peak memory, which heavy modules it loaded) beside a process that only loads
    numpy, measured in the same run; ``acfbt validate`` of one library tree alone (the median
    of ``REPEATS`` processes, beside the median numpy-only process); then each file's
    validation time in this process."""
    paths = sorted(LIBRARY.glob("*.yaml")) if paths is None else paths
    run_command_probe("validate", *map(str, paths))  # unmeasured: the caches warm
    command = run_command_probe("validate", *map(str, paths))
    ones = [run_command_probe("validate", str(LIBRARY / ONE_TREE)) for _ in range(REPEATS)]
    references = [run_command_probe("--numpy-only") for _ in range(REPEATS)]
    one = _median_run(ones)
    reference = _median_run(references)
    per_file: dict[str, float] = {}
    invalid = 0
    start_all = time.perf_counter()
    for p in paths:
        start = time.perf_counter()
        errors = validate_file(p)
        per_file[str(p)] = round((time.perf_counter() - start) * 1e3, 3)
        invalid += bool(errors)
    total = (time.perf_counter() - start_all) * 1e3
    return {
        "tree": ONE_TREE,
        "wall_s": round(one["wall_s"], 3),
        "wall_s_runs": [round(r["wall_s"], 3) for r in ones],
        "rss_mb": round(one["rss_mb"], 1),
        "library_wall_s": round(command["wall_s"], 3),
        "library_rss_mb": round(command["rss_mb"], 1),
        "heavy_modules_loaded": sorted(set(command["heavy"]).union(*(r["heavy"] for r in ones))),
        "numpy_process_wall_s": round(reference["wall_s"], 3),
        "numpy_process_rss_mb": round(reference["rss_mb"], 1),
        "wall_ratio_to_numpy_process": round(one["wall_s"] / reference["wall_s"], 2),
        "rss_ratio_to_numpy_process": round(one["rss_mb"] / reference["rss_mb"], 2),
        "files": len(per_file),
        "invalid": invalid,
        "total_ms": round(total, 3),
        "mean_ms": round(total / len(per_file), 3) if per_file else 0.0,
        "per_file_ms": per_file,
    }
