"""``acfbt bench tree``: the tree machinery's per-tick overhead over a hand-built py_trees
tree, traced and untraced."""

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
from acfbt.trees.loader import load_tree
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


def bench_tick_wall_time(tree: str = "drink_serve", seed: int = 0) -> dict[str, Any]:
    """Wall milliseconds of each tick of one library episode (oracle perception, a
    development seed, the renderer warmed), the ticks that only polled a thinking skill
    included: p50 / p99 / max and how many ticks took longer than 100 ms (a tree ticked at
    10 Hz waits for those)."""
    import numpy as np

    from acfbt.bench.tasks import LIBRARY
    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree

    spec = load_tree(LIBRARY / f"{tree}.yaml")
    pool = EpisodePool()
    walls: list[float] = []
    waits = 0
    try:
        episode = pool.get(spec.task, spec.perception, seed)

        def on_tick(t) -> None:
            nonlocal waits
            walls.append(t.wall_ms)
            waits += t.waiting

        result = run_tree(spec, episode, 150.0, seed=seed, on_tick=on_tick)
    finally:
        pool.close()
    ms = np.asarray(walls)
    return {
        f"{tree}_ticks": len(ms),
        f"{tree}_ticks_waiting_for_a_skill": waits,
        f"{tree}_tick_wall_ms_p50": round(float(np.percentile(ms, 50)), 2),
        f"{tree}_tick_wall_ms_p99": round(float(np.percentile(ms, 99)), 2),
        f"{tree}_tick_wall_ms_max": round(float(ms.max()), 2),
        f"{tree}_ticks_over_100ms": int((ms > 100.0).sum()),
        f"{tree}_sim_s": result.sim_time,
        f"{tree}_success": bool(result.task_success),
    }


def bench_tree(ticks: int = 2000, repeats: int = 5) -> dict[str, Any]:
    """The machinery's overhead per tick, and the tick wall times of a drink serve."""
    return {**bench_tree_overhead(ticks, repeats), **bench_tick_wall_time()}
