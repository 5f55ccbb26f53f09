"""What the motion helpers (Cartesian IK chains, lift targets, grasp ranking, upright
lines) ask of the arm. A ``MotionPlanner`` answers it directly, and the robot session
answers it for skills, so skills never reach into the planner."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    import numpy as np

    from acfbt.skills.motion.plan_result import PlanResult


class Kinematics(Protocol):
    """Forward and inverse kinematics of the TCP, collision checks and the constrained
    (upright) planner, in the world frame; joint vectors are the 7 arm joints."""

    @property
    def base_position(self) -> np.ndarray:
        """The robot base's position (world, m)."""
        ...

    def fk(self, q: np.ndarray) -> np.ndarray:
        """World pose (4x4) of the TCP at ``q``."""
        ...

    def ik(self, pose: np.ndarray, q_seed: np.ndarray, **options) -> list[np.ndarray]:
        """Solutions reaching ``pose``, nearest ``q_seed`` first (``solve_ik``'s options)."""
        ...

    def collisions(self, q: np.ndarray, fingers: float | None = None) -> list[tuple[str, str]]:
        """Colliding (link, other) pairs at ``q``; empty where it is free."""
        ...

    def plan_upright(
        self, q_goal: np.ndarray, q_start: np.ndarray, axis_in_tcp: np.ndarray, **options
    ) -> PlanResult:
        """RRTConnect to ``q_goal`` keeping ``axis_in_tcp`` near world up, timed."""
        ...
