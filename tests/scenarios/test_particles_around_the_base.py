"""Scenario "particles spilled around the robot's base".

A pour spilled particles on the table close around the Panda's fixed base. The cameras see
them; they lie where ``panda_link0`` stands. Without the rule the ready pose is in
collision with them and ``home`` has no goal; with it (``PlanningScene.set_obstacle_points``
drops points low beside the base: it cannot move out of their way, and no moving link
reaches there) the ready pose is free, while points elsewhere stay obstacles.
"""

from __future__ import annotations

import numpy as np

from acfbt.core.robot import PANDA_READY_QPOS
from acfbt.skills.motion import scene as scene_module


def ready_pose_collides(planner, rule_on: bool, monkeypatch) -> bool:
    base = planner.base_pose[:3, 3]
    ring = [[base[0] + 0.09 * np.cos(a), base[1] + 0.09 * np.sin(a), 0.008] for a in range(6)]
    away = [[base[0] + 0.5, 0.0, 0.01], [base[0], base[1] + 0.5, 0.05]]
    with monkeypatch.context() as m:
        if not rule_on:
            m.setattr(scene_module, "BASE_CLEAR_RADIUS", 0.0)
        planner.set_obstacle_points(np.array(ring + away))
    kept = planner.obstacle_points
    assert any(np.allclose(p, away[0]) for p in kept)  # points away from the base stay
    return bool(planner.collisions(PANDA_READY_QPOS))


def test_the_ready_pose_is_free_among_particles_around_the_base(planner, monkeypatch):
    assert ready_pose_collides(planner, rule_on=False, monkeypatch=monkeypatch)
    assert not ready_pose_collides(planner, rule_on=True, monkeypatch=monkeypatch)
    assert len(planner.obstacle_points) == 2
