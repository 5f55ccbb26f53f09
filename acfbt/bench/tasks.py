"""``acfbt bench tasks``: simulated and wall seconds per episode of each paper task, and what
a real-time video adds to one."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import acfbt.trees

LIBRARY = Path(acfbt.trees.__file__).parent / "library"
"""The shipped tree library."""


PAPER_TREES = ("grasp_mug", "grasp_bottle", "grasp_spoon", "pour", "stir", "drink_serve")


def bench_episodes(
    seeds: tuple[int, ...] = (0, 1), trees: tuple[str, ...] = PAPER_TREES
) -> dict[str, Any]:
    """Simulated and wall seconds per episode of each paper task (oracle perception, env
    reused across seeds as in batch evaluation; the first picture's pipeline build excluded)."""
    from acfbt.run.episode_factory import EpisodePool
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


def bench_video_cost(tree: str = "grasp_mug", seed: int = 0) -> dict[str, Any]:
    """Wall seconds a real-time video (20 frames per simulated second) adds per simulated
    second: the same episode with and without it, in this run (renderer warmed first)."""
    import tempfile

    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree
    from acfbt.trees.video import VideoRecorder

    spec = load_tree(LIBRARY / f"{tree}.yaml")
    pool = EpisodePool()
    walls, sims = {}, {}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for filmed in (False, True, False):  # plain twice: the first warms the renderer
                episode = pool.get(spec.task, spec.perception, seed)
                writer = VideoRecorder(Path(tmp) / "v.mp4", episode) if filmed else None
                start = time.perf_counter()
                result = run_tree(
                    spec, episode, 150.0, seed=seed, on_tick=writer.on_tick if writer else None
                )
                if writer is not None:
                    writer.close()
                walls[filmed] = time.perf_counter() - start
                sims[filmed] = result.sim_time
    finally:
        pool.close()
    added = (walls[True] - walls[False]) / max(sims[True], 1e-9)
    return {
        f"video_{tree}_plain_wall_s": round(walls[False], 2),
        f"video_{tree}_filmed_wall_s": round(walls[True], 2),
        f"video_{tree}_sim_s": sims[True],
        "video_added_wall_s_per_sim_s": round(added, 3),
        "video_frames_per_sim_s": 20,
    }


def bench_tasks(seeds: tuple[int, ...] = (0, 1)) -> dict[str, Any]:
    """The paper tasks' episodes, and what a real-time video adds to one."""
    return {**bench_episodes(seeds), **bench_video_cost()}
