"""Benchmarks of the tree machinery: per-tick overhead over a hand-built py_trees tree, and
validation time of tree files."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

import py_trees
from py_trees.common import Status

from acfbt.skills.api import Skill, SkillParams
from acfbt.skills.context import SkillContext
from acfbt.skills.registry import isolated, register_skill
from acfbt.trees.builder import build_tree
from acfbt.trees.loader import load_tree, validate_file
from acfbt.trees.trace import TraceRecorder

BENCH_TREE = """\
name: bench
tree:
  sequence:
    - noop: {}
    - selector:
        - inverter: {child: {noop: {}}}
        - noop: {}
    - retry:
        times: 3
        child:
          sequence:
            - noop: {}
            - noop: {}
    - force_success: {child: {noop: {}}}
    - sequence:
        memory: false
        children:
          - noop: {}
          - repeat: {times: 1, child: {noop: {}}}
    - parallel:
        policy: all
        children:
          - noop: {}
          - noop: {}
"""


class _NoopParams(SkillParams):
    pass


class _Noop(Skill):
    """Succeeds at once: every tick walks the whole tree."""

    summary = "benchmark no-op"
    Params = _NoopParams

    def update(self) -> Status:
        return Status.SUCCESS


def _handbuilt(context: SkillContext, ports: Any) -> py_trees.behaviour.Behaviour:
    """The tree of ``BENCH_TREE`` built by hand with py_trees."""

    def noop() -> _Noop:
        return _Noop(name="noop", params=_NoopParams(), context=context, ports=ports)

    c, d = py_trees.composites, py_trees.decorators
    return c.Sequence(
        name="bench",
        memory=True,
        children=[
            noop(),
            c.Selector(
                name="selector",
                memory=True,
                children=[d.Inverter(name="inverter", child=noop()), noop()],
            ),
            d.Retry(
                name="retry",
                child=c.Sequence(name="sequence", memory=True, children=[noop(), noop()]),
                num_failures=3,
            ),
            d.FailureIsSuccess(name="force_success", child=noop()),
            c.Sequence(
                name="sequence",
                memory=False,
                children=[noop(), d.Repeat(name="repeat", child=noop(), num_success=1)],
            ),
            c.Parallel(
                name="parallel",
                policy=py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True),
                children=[noop(), noop()],
            ),
        ],
    )


def _time_ticks(tick, ticks: int) -> float:
    start = time.perf_counter()
    for _ in range(ticks):
        tick()
    return (time.perf_counter() - start) / ticks * 1e6


def bench_tree_overhead(ticks: int = 2000, repeats: int = 5) -> dict[str, float]:
    """Per-tick wall time (µs) of the YAML-loaded tree ticked with the executor's per-tick
    bookkeeping (write-log handling, and separately the trace diff) against the equivalent
    hand-built py_trees tree; the best of ``repeats`` rounds each."""
    context = SkillContext(env=None)
    with isolated():
        register_skill("noop", source="bench")(_Noop)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "bench.yaml"
            path.write_text(BENCH_TREE, encoding="utf-8")
            spec = load_tree(path)
        built = build_tree(spec, context)
        hand = _handbuilt(context, None)
        recorder = TraceRecorder(
            built.nodes, built.write_log, py_trees.blackboard.Blackboard.storage
        )
        root, log = built.root, built.write_log

        def yaml_tick() -> None:
            root.tick_once()
            log.clear()

        def traced_tick() -> None:
            root.tick_once()
            recorder.record(0, 0.0)

        yaml_us, hand_us, traced_us = [], [], []
        for _ in range(repeats):
            hand_us.append(_time_ticks(hand.tick_once, ticks))
            yaml_us.append(_time_ticks(yaml_tick, ticks))
            traced_us.append(_time_ticks(traced_tick, ticks))
    y, h, t = min(yaml_us), min(hand_us), min(traced_us)
    return {
        "yaml_us_per_tick": round(y, 3),
        "handbuilt_us_per_tick": round(h, 3),
        "overhead_ratio": round(y / h - 1.0, 4),
        "traced_us_per_tick": round(t, 3),
        "traced_overhead_ratio": round(t / h - 1.0, 4),
    }


LIBRARY = Path(__file__).parent / "library"


HEAVY_MODULES = ("sapien", "mani_skill", "torch", "mplib")
"""What a YAML check must not load: the simulator, the network, the planner."""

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


def run_command_probe(*args: str) -> dict[str, Any]:
    """Run ``acfbt ARGS`` in a fresh Python process; its wall time from interpreter start
    to exit (imports included), peak RSS (MB), exit code and the heavy modules it loaded."""
    import json
    import subprocess
    import sys

    res = subprocess.run(
        [sys.executable, "-c", _COMMAND_PROBE, *args], capture_output=True, text=True,
        timeout=600,
    )  # fmt: skip
    return json.loads(res.stderr.strip().splitlines()[-1])


def bench_validate_library(paths: list[str | Path] | None = None) -> dict[str, Any]:
    """``acfbt validate`` of the whole tree library in a fresh process (wall time with the
    imports, peak memory, which heavy modules it loaded) beside a process that only loads
    numpy, measured in the same run; then each file's validation time in this process."""
    paths = sorted(LIBRARY.glob("*.yaml")) if paths is None else paths
    command = run_command_probe("validate", *map(str, paths))
    reference = run_command_probe("--numpy-only")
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
        "wall_s": round(command["wall_s"], 3),
        "rss_mb": round(command["rss_mb"], 1),
        "heavy_modules_loaded": command["heavy"],
        "numpy_process_wall_s": round(reference["wall_s"], 3),
        "numpy_process_rss_mb": round(reference["rss_mb"], 1),
        "wall_ratio_to_numpy_process": round(command["wall_s"] / reference["wall_s"], 2),
        "rss_ratio_to_numpy_process": round(command["rss_mb"] / reference["rss_mb"], 2),
        "files": len(per_file),
        "invalid": invalid,
        "total_ms": round(total, 3),
        "mean_ms": round(total / len(per_file), 3) if per_file else 0.0,
        "per_file_ms": per_file,
    }


PAPER_TREES = ("grasp_mug", "grasp_bottle", "grasp_spoon", "pour", "stir", "drink_serve")


def bench_episodes(
    seeds: tuple[int, ...] = (0, 1), trees: tuple[str, ...] = PAPER_TREES
) -> dict[str, Any]:
    """Simulated and wall seconds per episode of each paper task (oracle perception, env
    reused across seeds as in batch evaluation; the first render's shader compile excluded)."""
    from acfbt.trees.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree

    pool = EpisodePool()
    out: dict[str, Any] = {}
    try:
        for name in trees:
            spec = load_tree(LIBRARY / f"{name}.yaml")
            sims, walls, wins = [], [], 0
            for seed in seeds:
                episode = pool.get(spec.task, spec.perception, seed)  # renderer warmed
                start = time.perf_counter()
                result = run_tree(spec, episode, max_sim_time=150.0, seed=seed)
                walls.append(time.perf_counter() - start)
                sims.append(result.sim_time)
                wins += bool(result.task_success)
            out[f"{name}_sim_s"] = round(sum(sims) / len(sims), 2)
            out[f"{name}_wall_s"] = round(sum(walls) / len(walls), 2)
            out[f"{name}_real_time_factor"] = round(sum(sims) / sum(walls), 2)
            out[f"{name}_successes"] = f"{wins}/{len(seeds)}"
    finally:
        pool.close()
    return out
