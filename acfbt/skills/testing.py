"""Fakes for testing skills, conditions and trees without the simulator.

The project's own tests use these; plugin authors may too (``acfbt new skill`` writes a
test that does). They stand in for the parts a skill touches, with a simulated clock:

- :class:`FakeEnv`: the env as skills see it (``sim_time``, ``control_timestep``);
- :class:`FakeEpisode`: what ``acfbt.trees.executor.run_tree`` needs (a context, a clock,
  an evaluator with a fixed verdict);
- :class:`DictPorts`: blackboard ports over a dict;
- :class:`FakeRobot`: a robot session that records the motions asked of it and reaches
  every planned pose (``unreachable`` makes chosen labels fail as a planner would);
- :func:`tick_until_done`: tick one behaviour until it stops running.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np
import py_trees

from acfbt.core.robot import PANDA_REST_QPOS, ROBOT_BASE
from acfbt.skills import background
from acfbt.skills.context import SkillContext
from acfbt.skills.motion.plan_result import SUCCESS, PlanResult
from acfbt.skills.motion.stream import GRIPPER_OPEN
from acfbt.skills.motion.timing import ACCELERATION_SCALING, VELOCITY_SCALING, Trajectory
from acfbt.skills.scripted import HoldStream

DT = 0.1
"""Simulated seconds per control step of the fakes."""


class FakeEnv:
    """A simulated clock."""

    def __init__(self, control_timestep: float = DT) -> None:
        self.sim_time = 0.0
        self.control_timestep = control_timestep

    def advance(self, steps: int = 1) -> None:
        self.sim_time = round(self.sim_time + steps * self.control_timestep, 9)


class FakeEpisode:
    """An episode for ``run_tree`` whose goal returns a fixed verdict (with ``goal``: those
    predicate values, ``{"predicate", "ok", "text", "value"}``, too)."""

    def __init__(
        self,
        success: bool = True,
        reason: str = "fake verdict",
        camera: bool = False,
        robot: FakeRobot | None = None,
        goal: list[dict] | None = None,
    ) -> None:
        env = FakeEnv()
        if robot is not None:
            robot.env = env
        self.context = SkillContext(env=env, robot=robot)
        self.success = success
        self.reason = reason
        self.goal = goal
        self.camera = camera
        self.idle_steps = 0
        self.closed = False

    def sim_time(self) -> float:
        return self.context.env.sim_time

    def evaluate(self) -> tuple[bool, str] | tuple[bool, str, list[dict]]:
        if self.goal is not None:
            return self.success, self.reason, self.goal
        return self.success, self.reason

    def idle_step(self) -> None:
        self.idle_steps += 1
        self.context.env.advance()

    def frame(self):
        return np.zeros((64, 96, 3), dtype=np.uint8) if self.camera else None

    def close(self) -> None:
        self.closed = True


class DictPorts:
    """Blackboard ports (``acfbt.skills.api.Ports``) over a dict."""

    def __init__(self, **values: Any) -> None:
        self.values = dict(values)

    def read(self, key: str) -> Any:
        try:
            return self.values[key]
        except KeyError:
            raise KeyError(f"blackboard entry {key!r} was read before anything wrote it") from None

    def write(self, key: str, value: Any) -> None:
        self.values[key] = value


class FakeRobot:
    """A robot session that reaches every pose it is asked to plan to (its TCP moves there
    when the motion is streamed) and records each request as ``(label, target)`` in
    ``plans``. Labels in ``unreachable`` fail with "IK failed" as a planner would."""

    def __init__(self, env: FakeEnv | None = None, unreachable: Sequence[str] = ()) -> None:
        self.env = env or FakeEnv()
        self.unreachable = set(unreachable)
        self.plans: list[tuple[str, np.ndarray]] = []
        self.actions: list[np.ndarray] = []
        self.gripper = GRIPPER_OPEN
        self.held = None
        self.hold_q: np.ndarray | None = None
        self.camera_points: list[np.ndarray] = []
        self.table_top_z: float | None = 0.0
        self.motion_scaling = (VELOCITY_SCALING, ACCELERATION_SCALING)
        self.ik_restarts: int | None = None
        self.obstacle_points = np.zeros((0, 3))
        self.base_position = np.asarray(ROBOT_BASE, dtype=np.float64)
        self._q = np.array(PANDA_REST_QPOS, dtype=np.float64)
        self._tcp = np.eye(4)
        self._tcp[:3, :3] = np.diag([1.0, -1.0, -1.0])  # pointing down, as at rest
        self._tcp[:3, 3] = [0.0, 0.0, 0.17]
        self._fingers_apart = False

    @property
    def control_timestep(self) -> float:
        return self.env.control_timestep

    # state
    def q(self) -> np.ndarray:
        return self._q.copy()

    def qpos(self) -> np.ndarray:
        return np.concatenate([self._q, [0.04, 0.04]])

    def tcp_pose(self) -> np.ndarray:
        return self._tcp.copy()

    def holds_something(self) -> bool:
        """Closed with an object between the fingers (:meth:`close_on_object` puts one there)."""
        return self.gripper < 0 and self._fingers_apart

    def close_on_object(self, holds: bool = True) -> None:
        self._fingers_apart = holds

    # stepping and motions
    def step(self, action: np.ndarray) -> None:
        self.actions.append(np.asarray(action))
        self.env.advance()

    def hold_here(self) -> None:
        self.hold_q = self.q()

    def plan_pose(self, target: np.ndarray, label: str, *, planners: Sequence[str] = ()):
        self.plans.append((label, np.asarray(target, dtype=np.float64)))
        if label in self.unreachable:
            return PlanResult("IK failed: unreachable (fake)", "rrt")
        result = PlanResult(SUCCESS, "fake", goal_qpos=self.q(), trajectory=self._still())
        result.target = np.asarray(target, dtype=np.float64)  # reached when streamed
        return result

    def plan_qpos(self, q_goal: np.ndarray, label: str):
        self.plans.append((label, np.asarray(q_goal, dtype=np.float64)))
        if label in self.unreachable:
            return PlanResult("Goal in collision (fake)", "rrt")
        return PlanResult(SUCCESS, "fake", goal_qpos=np.asarray(q_goal), trajectory=self._still())

    def _still(self, steps: int = 5) -> Trajectory:
        """A trajectory of ``steps`` control steps at the current joints (the fake's motions
        take simulated time; where they end is set when they are streamed)."""
        q = np.tile(self.q(), (steps, 1))
        dt = self.control_timestep
        times = np.arange(steps) * dt
        return Trajectory(q, np.zeros_like(q), np.zeros_like(q), times, float(times[-1]), dt)

    def stream(self, result: PlanResult, gripper: float | None = None, steps: int = 5):
        """Five control steps, after which the TCP is at the planned target."""
        target = getattr(result, "target", None)
        if target is not None:
            self._tcp = target.copy()
        return HoldStream(self.q(), self.gripper if gripper is None else gripper, steps)

    def stream_path(self, joint_path: np.ndarray, speed_scale: float | None = None):
        return HoldStream(np.asarray(joint_path)[-1], self.gripper, max(1, len(joint_path)))

    def set_motion_scaling(self, velocity_scaling: float, acceleration_scaling: float) -> None:
        """Recorded in ``motion_scaling``: the fake times nothing."""
        self.motion_scaling = (velocity_scaling, acceleration_scaling)

    def set_ik_restarts(self, restarts: int | None) -> None:
        """Recorded in ``ik_restarts``: the fake solves no IK."""
        self.ik_restarts = restarts

    def take_hold(self, object_id: str, acfs_world=None, table_z: float = 0.0, part=None):
        """Hold ``object_id`` (no frames: the fakes plan nothing from them)."""
        self.held = SimpleNamespace(object_id=object_id, part=part)

    def release_hold(self) -> None:
        self.held = None

    # what the cameras saw
    def see(self, points: list[np.ndarray]) -> None:
        self.camera_points = points

    def set_obstacles(self, exclude=()) -> int:
        return 0

    def refresh_cloud(self) -> None:
        pass


def tick_until_done(behaviour: py_trees.behaviour.Behaviour, max_ticks: int = 10_000):
    """Tick ``behaviour`` until it is no longer RUNNING; its final status. Between ticks it
    waits for the skills' background work as the executor does (those ticks not counted)."""
    ticks = 0
    while ticks < max_ticks:
        thinking = background.outstanding()
        behaviour.tick_once()
        if behaviour.status != py_trees.common.Status.RUNNING:
            return behaviour.status
        if background.outstanding():
            background.wait(0.02)
        if not (thinking and thinking == background.outstanding()):
            ticks += 1
    raise AssertionError(f"{behaviour.name} still RUNNING after {max_ticks} ticks")
