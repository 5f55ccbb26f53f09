"""The one object through which skills reach the env, robot, planner, estimator and world.

Handed in at tree construction; skills never use globals.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

from acfbt.skills.motion.kinematics import Kinematics
from acfbt.skills.world_model import WorldModel

if TYPE_CHECKING:
    import numpy as np

    from acfbt.core.acf import ObjectACFs
    from acfbt.perception.estimators import Estimator
    from acfbt.skills.motion.held import HeldObject
    from acfbt.skills.motion.plan_result import PlanResult
    from acfbt.skills.motion.stream import TrajectoryStream


class Robot(Kinematics, Protocol):
    """The robot session as skills see it (``acfbt.skills.robot.RobotSession``): its state,
    its kinematics and planning requests, what the cameras see and what it holds; skills
    never reach the planner behind it. Fakes in tests provide the part a skill uses."""

    held: HeldObject | None
    gripper: float
    hold_q: np.ndarray | None
    camera_points: list[np.ndarray]
    """What the cameras saw last (world points, one array per camera): read it; hand new
    points in with ``see``."""
    control_timestep: float
    table_top_z: float | None
    obstacle_points: np.ndarray

    def q(self) -> np.ndarray: ...
    def qpos(self) -> np.ndarray: ...
    def tcp_pose(self) -> np.ndarray: ...
    def holds_something(self) -> bool: ...
    def step(self, action: np.ndarray) -> None: ...
    def hold_here(self) -> None: ...
    def stream(self, result: PlanResult, gripper: float | None = None) -> TrajectoryStream: ...
    def stream_path(
        self, joint_path: np.ndarray, speed_scale: float | None = None
    ) -> TrajectoryStream: ...
    def set_motion_scaling(self, velocity_scaling: float, acceleration_scaling: float) -> None: ...
    def set_ik_restarts(self, restarts: int | None) -> None: ...
    def plan_pose(
        self, target: np.ndarray, label: str, *, planners: Sequence[str] = ...
    ) -> PlanResult: ...
    def plan_qpos(self, q_goal: np.ndarray, label: str) -> PlanResult: ...
    def upright_path(
        self,
        q_goal: np.ndarray,
        axis_in_tcp: np.ndarray,
        max_lean_deg: float = 15.0,
        planners: Sequence[str] = ...,
    ) -> tuple[np.ndarray | None, str]: ...
    def ik_from_here(self, pose: np.ndarray) -> list[np.ndarray]: ...
    def point_buffer(self, radius: float) -> AbstractContextManager[None]: ...
    def see(self, points: list[np.ndarray]) -> None: ...
    def refresh_cloud(self) -> None: ...
    def set_obstacles(self, exclude: list[tuple[np.ndarray, float]] = ()) -> int: ...
    def clear_debris_under(self, tcp_pose: np.ndarray) -> int: ...
    def object_exclusion(self, obj: ObjectACFs) -> list[tuple[np.ndarray, float]]: ...
    def take_hold(
        self, object_id: str, acfs_world: ObjectACFs, table_z: float = 0.0, part: str | None = None
    ) -> None: ...
    def release_hold(self) -> None: ...
    def held_acfs_world(self) -> ObjectACFs | None: ...


@dataclass
class SkillContext:
    """Everything a skill may touch during an episode.

    ``env``: the ManiSkill task env (``acfbt.tasks`` ACF env, unwrapped);
    ``robot``: the robot session (:class:`Robot`: state, planning, streaming, what it sees
    and holds);
    ``estimator``: the configured ACF estimator (``acfbt.perception.estimators``);
    ``world``: detected objects and their ACFs;
    ``steps_per_tick``: the most control steps a skill sends per ``update()`` (one: a
    tick is one 50 ms control step of a moving arm, the physics of a filled scene included).
    """

    env: Any
    robot: Robot | None = None
    estimator: Estimator | None = None
    world: WorldModel = field(default_factory=WorldModel)
    steps_per_tick: int = 1
    seed: int = 0

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the episode's reset."""
        return float(self.env.sim_time) if self.env is not None else 0.0
