"""Planning benchmark: RRTConnect free moves and short screw moves with the real planner."""

from __future__ import annotations

import time

import numpy as np

from acfbt.core.robot import PANDA_REST_QPOS
from acfbt.skills.motion.planner import FREE, STRAIGHT, MotionPlanner


def _random_reachable_goal(planner: MotionPlanner, rng: np.random.Generator, tries: int = 200):
    """A TCP pose of a random collision-free configuration above the table, in front of
    the base (so it is reachable by construction)."""
    lo, hi = planner.arm_limits[:, 0], planner.arm_limits[:, 1]
    for _ in range(tries):
        q = rng.uniform(lo, hi)
        pose = planner.fk(q)
        x, _, z = pose[:3, 3] - planner.base_pose[:3, 3]
        if z < 0.08 or x < 0.25 or planner.collisions(q):
            continue
        return q, pose
    raise RuntimeError("no reachable random goal found")


def _near_rest(planner: MotionPlanner, rng: np.random.Generator, spread: float = 0.4):
    """A collision-free configuration near the rest pose (where approach / lift / retreat
    moves start) and its TCP pose."""
    for _ in range(200):
        q = np.clip(PANDA_REST_QPOS + rng.uniform(-spread, spread, 7), *planner.arm_limits.T)
        if not planner.collisions(q):
            return q, planner.fk(q)
    raise RuntimeError("no collision-free configuration near rest found")


def _summary(values: list[float]) -> dict:
    if not values:
        return {"mean": float("nan"), "median": float("nan")}
    return {"mean": float(np.mean(values)), "median": float(np.median(values))}


def bench_planning(n: int = 10, seed: int = 0, planner: MotionPlanner | None = None) -> dict:
    """Plan ``n`` random reachable free-space pose goals (RRTConnect, from the rest pose)
    and ``n`` short screw moves (5-10 cm straight TCP moves from near the rest pose);
    report success counts and mean/median planning and toppra milliseconds per motion."""
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    planner = planner or MotionPlanner()
    build_ms = (time.perf_counter() - t0) * 1000
    out: dict = {"n": n, "seed": seed, "planner_build_ms": build_ms}
    for kind in ("rrt", "screw"):
        plan_ms, toppra_ms, durations, ok = [], [], [], 0
        failures: dict[str, int] = {}
        for _ in range(n):
            if kind == "rrt":
                _, goal = _random_reachable_goal(planner, rng)
                res = planner.plan_to_pose(goal, PANDA_REST_QPOS, planners=FREE)
            else:
                q0, start = _near_rest(planner, rng)
                direction = rng.normal(size=3)
                direction /= np.linalg.norm(direction)
                goal = start.copy()
                goal[:3, 3] += direction * rng.uniform(0.05, 0.10)
                res = planner.plan_to_pose(goal, q0, planners=STRAIGHT)
            if res.success:
                ok += 1
                plan_ms.append(res.planning_ms)
                toppra_ms.append(res.toppra_ms)
                durations.append(res.trajectory.duration)
            else:
                failures[res.status] = failures.get(res.status, 0) + 1
        out[kind] = {
            "success": ok,
            "planning_ms": _summary(plan_ms),
            "toppra_ms": _summary(toppra_ms),
            "trajectory_s": _summary(durations),
            "failures": failures,
        }
    return out
