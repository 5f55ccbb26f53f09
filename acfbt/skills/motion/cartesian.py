"""Cartesian paths as joint paths: IK along a sequence of TCP poses, each solution seeded
from the previous one, rejecting joint jumps (a discontinuous IK branch)."""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.kinematics import Kinematics

MAX_JOINT_JUMP = 0.5
"""Largest joint change (rad, any joint) allowed between consecutive poses of a path."""


def ik_chain(
    kinematics: Kinematics,
    poses: list[np.ndarray],
    q_seed: np.ndarray,
    *,
    check_collision: bool = True,
    max_jump: float = MAX_JOINT_JUMP,
    refine: int = 3,
) -> tuple[np.ndarray | None, str]:
    """Joint path (N+1 or more, 7) from ``q_seed`` through ``poses``, or (None, reason).

    Where consecutive solutions are more than ``max_jump`` apart the step is bisected (the
    pose halfway, up to ``refine`` times): near a wrist singularity the joints move fast but
    continuously and the finer steps stay under the limit (their solutions join the path),
    while a change of IK branch jumps however fine the step."""
    path = [np.asarray(q_seed, dtype=np.float64)[:7]]
    previous = kinematics.fk(path[0])
    for i, pose in enumerate(poses):
        steps, why = _continuous_steps(
            kinematics, path[-1], previous, pose, check_collision, max_jump, refine
        )
        if steps is None:
            return None, f"{why} at waypoint {i + 1} of {len(poses)}"
        path += steps
        previous = pose
    return np.asarray(path), "ok"


def _continuous_steps(
    kinematics, q_from, pose_from, pose, check_collision, max_jump, refine
) -> tuple[list[np.ndarray] | None, str]:
    """Solutions reaching ``pose`` from ``q_from`` (at ``pose_from``) without jumps."""
    q, jump = None, np.inf
    # the seed's own branch first; a wider random restart when it jumps
    for seeds, nearest in ((6, True), (30, False)):
        solutions = kinematics.ik(
            pose, q_from, check_collision=check_collision, n_seeds=seeds, nearest=nearest
        )
        if solutions:
            q = min(solutions, key=lambda s: float(np.max(np.abs(s - q_from))))
            jump = float(np.max(np.abs(q - q_from)))
            if jump <= max_jump:
                return [q], "ok"
    if q is None:
        return None, f"no {'collision-free ' if check_collision else ''}IK"
    if refine > 0:
        halfway = interpolate_pose(pose_from, pose, 0.5)
        first, _ = _continuous_steps(
            kinematics, q_from, pose_from, halfway, check_collision, max_jump, refine - 1
        )
        if first is not None:
            second, _ = _continuous_steps(
                kinematics, first[-1], halfway, pose, check_collision, max_jump, refine - 1
            )
            if second is not None:
                return first + second, "ok"
    return None, f"IK jumps {jump:.2f} rad"


def interpolate_pose(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """The pose a fraction ``t`` of the way from ``a`` to ``b`` (position lerp, rotation slerp)."""
    from scipy.spatial.transform import Rotation, Slerp

    out = np.eye(4)
    rotations = Rotation.from_matrix(np.stack([a[:3, :3], b[:3, :3]]))
    out[:3, :3] = Slerp([0.0, 1.0], rotations)([t]).as_matrix()[0]
    out[:3, 3] = (1 - t) * a[:3, 3] + t * b[:3, 3]
    return out


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues rotation matrix about a unit ``axis``."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def rotate_pose_about_point(
    pose: np.ndarray, rotation: np.ndarray, point: np.ndarray
) -> np.ndarray:
    """``pose`` moved rigidly by ``rotation`` about ``point`` (world frame)."""
    out = np.eye(4)
    out[:3, :3] = rotation @ pose[:3, :3]
    out[:3, 3] = point + rotation @ (pose[:3, 3] - point)
    return out
