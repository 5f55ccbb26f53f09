"""Scenario "constrained RRT through a block of seen points".

A held mug is carried upright past a block of camera points (a bottle standing between the
start and the goal). mplib 0.1.1's constrained RRT ignores the point cloud: without the
rule its path goes straight through the block (the hand sweeping the bottle over); with it
(``MotionPlanner.plan_upright`` checks the path against the points) such a path is refused
with the links it would hit.
"""

from __future__ import annotations

import numpy as np

from acfbt.core.robot import PANDA_REST_QPOS
from acfbt.skills.motion.cartesian import rotation_about
from acfbt.skills.motion.seeding import seed_planning


def carry_past_the_block(planner, monkeypatch, rule_on: bool, seed: int):
    start = planner.fk(PANDA_REST_QPOS)
    axis_in_tcp = np.linalg.inv(start)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    goal = start.copy()
    goal[:3, :3] = rotation_about(np.array([0.0, 0, 1]), -np.pi / 2) @ start[:3, :3]
    goal[:3, 3] += [-0.1, 0.35, 0.05]
    q_goal = planner.ik(goal, PANDA_REST_QPOS, n_seeds=40)[0]
    middle = (start[:3, 3] + goal[:3, 3]) / 2
    axes = (np.linspace(-0.1, 0.1, 11), np.linspace(-0.05, 0.05, 6), np.linspace(-0.1, 0.1, 11))
    grid = np.stack(np.meshgrid(*axes), axis=-1).reshape(-1, 3)
    planner.set_obstacle_points(middle + grid)  # a block of points across the way
    assert not planner.collisions(PANDA_REST_QPOS) and not planner.collisions(q_goal)
    with monkeypatch.context() as m:
        if not rule_on:
            m.setattr(planner, "first_collision", lambda *args, **kwargs: None)
        seed_planning(seed)
        result = planner.plan_upright(q_goal, PANDA_REST_QPOS, axis_in_tcp, max_lean_deg=5.0)
    hits = result.success and any(planner.collisions(q) for q in result.trajectory.positions)
    return result, hits


def test_an_upright_path_through_the_points_is_refused(planner, monkeypatch):
    for seed in range(2):
        result, hits = carry_past_the_block(planner, monkeypatch, rule_on=False, seed=seed)
        assert result.success and hits  # without the rule: through the block
        result, hits = carry_past_the_block(planner, monkeypatch, rule_on=True, seed=seed)
        assert not hits
        assert result.success or "collides" in result.status, result.status
