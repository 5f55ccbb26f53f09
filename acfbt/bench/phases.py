"""``acfbt bench phases``: where a drink serve's simulated and wall time go, per skill phase.

Every tick is charged to the node running at its end (the tree's tip) and to that node's
feedback, the phase it reports (``pour: tilt the pourer``; a candidate's label in
parentheses dropped), so the phases that make an episode long can be read off and
shortened. Oracle perception, one development seed, the env reused as in evaluation.
"""

from __future__ import annotations

import re
import time
from collections import defaultdict
from typing import Any

from acfbt.bench.tasks import LIBRARY

TOP = 12
"""Phases listed, longest simulated time first; the rest are summed as ``other``."""


def phase_of(active: str, feedback: str) -> str:
    """``skill: phase`` of a tick: the running node's name (its index dropped) and its
    feedback without parenthesised details or numbers."""
    node = re.sub(r"\[\d+\]$", "", active.rsplit("/", 1)[-1])
    phase = re.sub(r"\s*\([^)]*\)", "", feedback or "")
    phase = re.sub(r"[-+]?\d+(\.\d+)?", "N", phase).strip()
    return f"{node}: {phase}" if phase else node


def bench_phases(tree: str = "drink_serve", seed: int = 0) -> dict[str, Any]:
    """Simulated and wall seconds per skill phase of one episode (seed ``seed``)."""
    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree

    spec = load_tree(LIBRARY / f"{tree}.yaml")
    sim: dict[str, float] = defaultdict(float)
    wall: dict[str, float] = defaultdict(float)
    clock = {"t": 0.0}

    def on_tick(info) -> None:
        key = phase_of(info.active, info.feedback)
        sim[key] += info.sim_time - clock["t"]
        wall[key] += info.wall_ms / 1000
        clock["t"] = info.sim_time

    pool = EpisodePool()
    try:
        episode = pool.get(spec.task, spec.perception, seed)
        start = time.perf_counter()
        result = run_tree(spec, episode, seed=seed, on_tick=on_tick)
        total_wall = time.perf_counter() - start
    finally:
        pool.close()
    ranked = sorted(sim, key=sim.get, reverse=True)
    out: dict[str, Any] = {
        f"{tree}_seed": seed,
        f"{tree}_success": bool(result.task_success),
        f"{tree}_sim_s": round(result.sim_time, 2),
        f"{tree}_wall_s": round(total_wall, 2),
    }
    for key in ranked[:TOP]:
        out[f"{key} sim_s"] = round(sim[key], 2)
        out[f"{key} wall_s"] = round(wall[key], 2)
    rest = ranked[TOP:]
    out["other sim_s"] = round(sum(sim[k] for k in rest), 2)
    out["other wall_s"] = round(sum(wall[k] for k in rest), 2)
    return out
