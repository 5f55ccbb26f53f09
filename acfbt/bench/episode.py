"""``acfbt bench episode``: where a drink serve's robot time and wall time go, on fixed
development seeds, against the physics floor measured in the same run.

For each seed the episode runs once (the env reused as in evaluation, the renderer warmed),
charging every tick's simulated seconds to the skill running at its end. The *floor* is a
plain rollout of the same scene (the same seed's reset, particles included) for the same
simulated time with the arm holding still: what the physics alone costs. Beside it,
``physics_wall_s`` is the wall time the episode itself spent inside its control steps (the
moving scene's physics, the controller, the goal's trackers) and ``physics_over_floor`` its
ratio to the floor: how far physics alone puts the episode above the floor, before any
planning, perception or rendering (``non_physics_wall_s``: the rest of its wall, all of
those and the tree's ticks). ``startup_s`` is ``acfbt run``'s own figure (command start to
first tick) from a fresh process, after one run that warms the caches.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections import defaultdict
from typing import Any

import numpy as np

from acfbt.bench.phases import phase_of
from acfbt.bench.tasks import LIBRARY
from acfbt.bench.validate import warm_cache_env

SEEDS = (0, 1, 2, 3, 4)
"""Development seeds the benchmark runs on."""

TREE = "drink_serve"
PERCEPTION = "acfnet"
"""The row the speed targets are set on: drink serve with the learned estimator."""


def _percentile(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values, dtype=float), q)) if values else 0.0


def floor_wall_s(episode, sim_time: float) -> float:
    """Wall seconds of holding the arm still in ``episode`` (just reset) for ``sim_time``
    simulated seconds: the physics floor of that scene."""
    start = time.perf_counter()
    while episode.sim_time() < sim_time:
        episode.idle_step()
    return time.perf_counter() - start


def startup_s(tree: str = TREE, perception: str = PERCEPTION, seed: int = SEEDS[0]) -> float:
    """``acfbt run``'s start-up (its ``startup_s``: command start to first tick) in a fresh
    process, the second of two runs so that on-disk caches (Python's bytecode among them,
    ``warm_cache_env``) are warm; the episode itself is cut short by ``--max-sim-time``."""
    command = [
        sys.executable, "-m", "acfbt", "run", str(LIBRARY / f"{tree}.yaml"),
        "--seed", str(seed), "--perception", perception, "--max-sim-time", "0.2", "--json",
    ]  # fmt: skip
    figure = float("nan")
    for _ in range(2):
        done = subprocess.run(
            command, capture_output=True, text=True, check=False, env=warm_cache_env()
        )
        try:
            figure = float(json.loads(done.stdout.strip().splitlines()[-1])["startup_s"])
        except (IndexError, KeyError, ValueError) as exc:
            raise RuntimeError(f"acfbt run printed no startup_s: {done.stderr[-400:]}") from exc
    return figure


def bench_episode(
    seeds: tuple[int, ...] = SEEDS,
    tree: str = TREE,
    perception: str = PERCEPTION,
    *,
    options: dict[str, Any] | None = None,
    startup: bool = True,
) -> dict[str, Any]:
    """The issue's figures for ``tree`` with ``perception`` on ``seeds`` (see module doc);
    ``options`` are task options added to the tree's (``particle_contact_offset``, ...),
    ``startup=False`` leaves ``startup_s`` out."""
    from dataclasses import replace

    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree
    from acfbt.trees.spec import PerceptionSpec

    spec = load_tree(LIBRARY / f"{tree}.yaml")
    if options:
        spec = replace(spec, task=replace(spec.task, options={**spec.task.options, **options}))
    perceive = PerceptionSpec(name=perception)
    sims, walls, floors, iks, ratios, ticks_ms, physics = [], [], [], [], [], [], []
    per_skill: dict[str, float] = defaultdict(float)
    successes = 0
    pool = EpisodePool()
    try:
        for seed in seeds:
            episode = pool.get(spec.task, perceive, seed)
            planner = episode.robot.planner
            ik_before = planner.ik_solves
            step_wall_before = episode.robot.step_wall_s
            clock = {"t": 0.0}

            def on_tick(info, clock=clock) -> None:
                skill = phase_of(info.active, "")
                per_skill[skill] += info.sim_time - clock["t"]
                clock["t"] = info.sim_time
                ticks_ms.append(info.wall_ms)

            start = time.perf_counter()
            result = run_tree(spec, episode, seed=seed, on_tick=on_tick)
            walls.append(time.perf_counter() - start)
            sims.append(result.sim_time)
            iks.append(planner.ik_solves - ik_before)
            physics.append(episode.robot.step_wall_s - step_wall_before)
            successes += bool(result.task_success)
            ratios += [g["value"]["ratio"] for g in result.goal or [] if g["predicate"] == "poured"]
            floors.append(floor_wall_s(pool.get(spec.task, perceive, seed), result.sim_time))
    finally:
        pool.close()
    n = len(seeds)
    wall_mean, floor_mean, physics_mean = sum(walls) / n, sum(floors) / n, sum(physics) / n
    figures = {
        "tree": tree,
        "perception": perception,
        "seeds": list(seeds),
        "successes": f"{successes}/{n}",
        "sim_time_mean_s": round(sum(sims) / n, 2),
        "sim_time_per_skill_s": {
            k: round(v / n, 2) for k, v in sorted(per_skill.items(), key=lambda kv: -kv[1])
        },
        "wall_time_mean_s": round(wall_mean, 2),
        "floor_wall_s": round(floor_mean, 2),
        "floor_ratio": round(wall_mean / floor_mean, 2) if floor_mean > 0 else None,
        "physics_wall_s": round(physics_mean, 2),
        "physics_over_floor": round(physics_mean / floor_mean, 2) if floor_mean > 0 else None,
        "non_physics_wall_s": round(wall_mean - physics_mean, 2),
        "wall_p95_over_median": round(_percentile(walls, 95) / _percentile(walls, 50), 2),
        "ik_solves_p50": int(_percentile(iks, 50)),
        "ik_solves_p95": int(_percentile(iks, 95)),
        "tick_wall_ms_p99": round(_percentile(ticks_ms, 99), 1),
        "pour_ratio_mean": round(sum(ratios) / len(ratios), 3) if ratios else None,
    }
    if startup:
        figures["startup_s"] = round(startup_s(tree, perception, seeds[0]), 2)
    return figures
