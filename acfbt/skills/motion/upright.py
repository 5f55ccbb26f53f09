"""Keeping a held container upright in joint space: how far it leans at a configuration,
and a joint-space straight line checked for that lean and for collisions (the fallback
where a Cartesian line meets a joint limit or an IK branch jump: a joint line has none)."""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.kinematics import Kinematics
from acfbt.skills.motion.poses import joint_line


def lean_deg(kinematics: Kinematics, q: np.ndarray, axis_in_tcp: np.ndarray) -> float:
    """Angle (deg) from world up of the held container's axis (``axis_in_tcp``, in the TCP
    frame) with the arm at ``q``."""
    up = (kinematics.fk(q)[:3, :3] @ axis_in_tcp)[2]
    return float(np.degrees(np.arccos(np.clip(up, -1.0, 1.0))))


def upright_joint_line(
    kinematics: Kinematics,
    q_start: np.ndarray,
    q_goal: np.ndarray,
    axis_in_tcp: np.ndarray,
    *,
    max_lean_deg: float = 15.0,
    step_rad: float = 0.05,
    fingers: float | None = None,
) -> tuple[np.ndarray | None, str]:
    """The joint-space straight line from ``q_start`` to ``q_goal`` (a row every
    ``step_rad`` at most) along which the container leans at most ``max_lean_deg`` and the
    arm stays collision-free, or (None, why not)."""
    path = joint_line(q_start, q_goal, step_rad)
    for q in path[1:]:
        lean = lean_deg(kinematics, q, axis_in_tcp)
        if lean > max_lean_deg:
            return None, f"the joint line leans the container {lean:.0f} deg"
        if kinematics.collisions(q, fingers):
            return None, "the joint line collides"
    return path, "ok"
