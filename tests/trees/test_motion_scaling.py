"""A tree's ``motion:``: the fractions of the Panda's datasheet joint limits its motions
are timed within and the bound on IK restarts, validated with line numbers and set on the
robot at every run."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from acfbt.skills.motion.timing import (
    ACCELERATION_SCALING,
    PANDA_ACC_LIMITS,
    PANDA_MAX_ACC,
    VELOCITY_SCALING,
)
from acfbt.skills.robot import RobotSession
from acfbt.skills.testing import FakeEpisode, FakeRobot
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

from .helpers import errors, write


def test_motion_is_read_and_defaults_to_a_quarter_of_the_datasheet_acceleration(tmp_path):
    plain = load_tree(write(tmp_path, "tree: {detect: {}}\n", "plain.yaml"))
    assert (plain.motion.velocity_scaling, plain.motion.acceleration_scaling) == (1.0, 0.25)
    assert np.allclose(PANDA_ACC_LIMITS, PANDA_MAX_ACC * ACCELERATION_SCALING)
    fast = load_tree(
        write(tmp_path, "motion: {acceleration_scaling: 0.5}\ntree: {detect: {}}\n", "fast.yaml")
    )
    assert fast.motion.acceleration_scaling == 0.5
    assert fast.motion.velocity_scaling == VELOCITY_SCALING
    assert plain.motion.ik_restarts is None and fast.motion.ik_restarts is None
    bounded = load_tree(
        write(tmp_path, "motion: {ik_restarts: 30}\ntree: {detect: {}}\n", "b.yaml")
    )
    assert bounded.motion.ik_restarts == 30


@pytest.mark.parametrize(
    ("motion", "expected"),
    [
        (
            "{acceleration: 0.5}",
            "1:10: unknown 'motion' key 'acceleration'; did you mean 'acceleration_scaling'?",
        ),
        (
            "{acceleration_scaling: 2}",
            "1:32: 'acceleration_scaling' must be a number in (0, 1] (a fraction of the "
            "Panda's datasheet joint limits), got 2",
        ),
        (
            "{velocity_scaling: fast}",
            "1:28: 'velocity_scaling' must be a number in (0, 1] (a fraction of the "
            "Panda's datasheet joint limits), got 'fast'",
        ),
        (
            "{ik_restarts: 0}",
            "1:23: 'ik_restarts' must be a whole number >= 1 (random IK restarts per query), got 0",
        ),
        (
            "{ik_restarts: 2.5}",
            "1:23: 'ik_restarts' must be a whole number >= 1 (random IK restarts per query), "
            "got 2.5",
        ),
        (
            "0.5",
            "1:9: 'motion' must be a mapping with any of velocity_scaling, "
            "acceleration_scaling, ik_restarts",
        ),
    ],
)
def test_a_bad_motion_is_an_error_at_its_line(tmp_path, motion, expected):
    assert errors(tmp_path, f"motion: {motion}\ntree: {{detect: {{}}}}\n") == [expected]


def test_every_run_sets_its_trees_scaling_on_the_robot(tmp_path):
    """A reused env (``acfbt eval``) runs trees one after another: a tree without
    ``motion:`` gets the defaults, not the last tree's scaling."""
    robot = FakeRobot()
    fast = load_tree(
        write(tmp_path, "motion: {acceleration_scaling: 0.5}\ntree: {detect: {}}\n", "f.yaml")
    )
    plain = load_tree(write(tmp_path, "tree: {detect: {}}\n", "p.yaml"))
    run_tree(fast, FakeEpisode(robot=robot), max_sim_time=2.0)
    assert robot.motion_scaling == (1.0, 0.5)
    run_tree(plain, FakeEpisode(robot=robot), max_sim_time=2.0)
    assert robot.motion_scaling == (VELOCITY_SCALING, ACCELERATION_SCALING)
    bounded = load_tree(
        write(tmp_path, "motion: {ik_restarts: 30}\ntree: {detect: {}}\n", "b.yaml")
    )
    run_tree(bounded, FakeEpisode(robot=robot), max_sim_time=2.0)
    assert robot.ik_restarts == 30
    run_tree(plain, FakeEpisode(robot=robot), max_sim_time=2.0)
    assert robot.ik_restarts is None


class StillRobot(RobotSession):
    """A robot session at a fixed joint position, with only the limits of a planner."""

    def qpos(self) -> np.ndarray:
        return np.zeros(9)


def _robot() -> StillRobot:
    env = SimpleNamespace(unwrapped=SimpleNamespace(control_timestep=0.05))
    return StillRobot(env=env, planner=SimpleNamespace(dt=0.05, speed_scale=1.0))


def test_every_motion_is_timed_within_the_trees_limits():
    robot = _robot()
    path = np.array([np.zeros(7), [0.0, 0.9, 0.0, -0.6, 0.0, 0.5, 0.3]])
    durations = {}
    for scaling in (0.25, 0.5):
        robot.set_motion_scaling(1.0, scaling)
        planned = robot.stream_path(path).trajectory
        tilt = robot.stream_path(path, 0.6).trajectory  # a skill's own speed
        durations[scaling] = (planned.duration, tilt.duration)
        for traj, speed in ((planned, 1.0), (tilt, 0.6)):
            assert np.all(np.abs(traj.accelerations) <= PANDA_MAX_ACC * scaling * speed + 1e-6)
    # acceleration-bound moves: twice the acceleration takes about 1/sqrt(2) of the time
    assert durations[0.5][0] < 0.8 * durations[0.25][0]
    assert durations[0.5][1] < 0.8 * durations[0.25][1]
