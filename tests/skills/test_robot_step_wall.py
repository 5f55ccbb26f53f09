"""``RobotSession.step_wall_s``: the wall time of the env's control steps, which
``acfbt bench episode`` sets against the physics floor."""

from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np

from acfbt.skills.robot import RobotSession


class SlowEnv:
    """An env whose control step takes 20 ms of wall time."""

    def __init__(self) -> None:
        self.unwrapped = SimpleNamespace(control_timestep=0.05)
        self.steps = 0

    def step(self, action) -> None:
        time.sleep(0.02)
        self.steps += 1


def test_step_wall_counts_only_the_time_inside_the_envs_steps():
    env = SlowEnv()
    seen: list[int] = []
    robot = RobotSession(env=env, planner=SimpleNamespace())
    robot.step_listeners.append(lambda: seen.append(env.steps))
    assert robot.step_wall_s == 0.0
    for _ in range(3):
        robot.step(np.zeros(8))
        time.sleep(0.05)  # outside the step: not counted
    assert env.steps == 3 and seen == [1, 2, 3]
    assert 0.06 <= robot.step_wall_s < 0.06 + 3 * 0.05
