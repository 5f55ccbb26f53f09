"""Scenario "lift from a start touching seen points".

A mug is held after a grasp whose hand stands among camera points (stale points of the mug
or a neighbour seen where the fingers now are). The straight lift is blocked; the upright
paths to the found goal refuse to start ("Invalid start": their start is in collision with
the points); the free RRT, whose start clears the points the arm touches, finds the way.
Without the rule (``rrt`` last in the lift's ``planners``, ``acfbt.skills.builtin.arm.LIFT_PLANNERS``)
the lift fails; with it, the free RRT is tried last and the lift moves.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from acfbt.skills.builtin import arm
from acfbt.skills.motion.planner import STRAIGHT
from acfbt.skills.scripted import SkillFailure


class Failed:
    success = False

    def __init__(self, status: str) -> None:
        self.status = status


class HeldMug:
    def has(self, part: str) -> bool:
        return part == "container"

    def part(self, part: str):
        return SimpleNamespace(axis=np.array([0.0, 0.0, 1.0]))


class RobotAmongPoints:
    """The robot's planning surface in that situation; records what was tried."""

    def __init__(self) -> None:
        self.tried: list[str] = []
        self.held = SimpleNamespace(acfs_in_tcp=HeldMug())

    def plan_pose(self, pose, label, *, planners=()):
        assert planners == STRAIGHT  # never a free RRT to a fresh IK goal with a container
        self.tried.append("straight")
        return Failed("screw plan failed: collision")

    def upright_path(self, q_goal, axis_in_tcp, planners=("joint_line", "upright_rrt")):
        self.tried += planners
        return None, "start in collision; RRT Failed. Invalid start"

    def plan_qpos(self, q_goal, label):
        self.tried.append("free rrt")
        return SimpleNamespace(success=True, status="Success")

    def stream(self, result):
        return ("moving", result)


def test_the_free_rrt_is_the_last_resort_for_a_held_container():
    robot = RobotAmongPoints()
    without_rule = ("line", "joint_line", "upright_rrt")
    with pytest.raises(SkillFailure, match="no path to lift: .*upright: .*Invalid start"):
        arm.plan_lift(robot, np.eye(4), np.zeros(7), without_rule)
    assert robot.tried == ["straight", "joint_line", "upright_rrt"]
    robot = RobotAmongPoints()
    motion = arm.plan_lift(robot, np.eye(4), np.zeros(7))
    assert motion[0] == "moving"
    assert robot.tried == ["straight", "joint_line", "upright_rrt", "free rrt"]
    # without a goal of its own no fresh free RRT is planned for a held container
    robot = RobotAmongPoints()
    with pytest.raises(SkillFailure):
        arm.plan_lift(robot, np.eye(4), None)
    assert robot.tried == ["straight"]
