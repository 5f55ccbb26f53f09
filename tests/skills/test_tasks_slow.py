"""Each library tree, with oracle perception, succeeds on at least 8 of 10 fixed seeds.

Slow (minutes): run with ``pytest tests/skills/test_tasks_slow.py -m slow -s`` to see the
per-seed outcomes and the failure reasons taken from the trace.
"""

from __future__ import annotations

import io
import json
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

LIBRARY = Path(__file__).resolve().parents[2] / "acfbt" / "trees" / "library"


def failure_reasons(trace_text: str) -> list[str]:
    """``path: feedback`` of every skill that ended FAILURE, in order (deepest first per tick)."""
    reasons = []
    for line in trace_text.splitlines():
        rec = json.loads(line)
        for node in rec.get("nodes", ()):
            if node["status"] == "FAILURE" and node.get("feedback"):
                reasons.append(f"t={rec['sim_time']:.1f}s {node['path']}: {node['feedback']}")
    return reasons


def run_seeds(tree: str, seeds, max_sim_time: float) -> tuple[int, list[str]]:
    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree

    spec = load_tree(LIBRARY / f"{tree}.yaml")
    pool = EpisodePool()
    successes, report = 0, []
    try:
        for seed in seeds:
            start = time.perf_counter()
            episode = pool.get(spec.task, spec.perception, seed)
            sink = io.StringIO()
            result = run_tree(spec, episode, max_sim_time, seed=seed, trace=sink)
            wall = time.perf_counter() - start
            successes += bool(result.task_success)
            line = (
                f"{tree} seed {seed}: tree {result.status}, task "
                f"{'success' if result.task_success else 'FAIL'} ({result.reason}); "
                f"sim {result.sim_time:.1f} s, wall {wall:.1f} s"
            )
            if not result.task_success:
                fails = failure_reasons(sink.getvalue())
                line += "".join(f"\n    {r}" for r in fails[-6:]) or "\n    (no node failed)"
                if result.error:
                    line += f"\n    error: {result.error}"
            report.append(line)
            print(line, flush=True)
    finally:
        pool.close()
    print(f"{tree}: {successes}/{len(seeds)} succeeded", flush=True)
    return successes, report


@pytest.mark.parametrize("tree", ["grasp_mug", "grasp_bottle", "grasp_spoon", "pour", "stir"])
def test_library_tree_succeeds_on_8_of_10_seeds(tree):
    successes, report = run_seeds(tree, range(10), max_sim_time=120.0)
    assert successes >= 8, f"{tree}: {successes}/10 succeeded\n" + "\n".join(report)


def test_drink_serve_succeeds_on_2_of_3_seeds():
    successes, report = run_seeds("drink_serve", range(3), max_sim_time=300.0)
    assert successes >= 2, f"drink_serve: {successes}/3 succeeded\n" + "\n".join(report)
