"""Fixtures of the scenario tests (the ``pool`` of simulated episodes is tests/conftest's)."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def planner():
    """The motion planner with the real mplib model of ManiSkill's Panda."""
    from acfbt.skills.motion.planner import MotionPlanner

    p = MotionPlanner(dt=0.05)
    yield p
    p.clear_obstacle_points()
