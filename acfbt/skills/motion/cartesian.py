"""Cartesian paths as joint paths: IK along a sequence of TCP poses, each solution seeded
from the previous one, rejecting joint jumps (a discontinuous IK branch)."""

from __future__ import annotations

import numpy as np

MAX_JOINT_JUMP = 0.5
"""Largest joint change (rad, any joint) allowed between consecutive poses of a path."""


def ik_chain(
    planner,
    poses: list[np.ndarray],
    q_seed: np.ndarray,
    *,
    check_collision: bool = True,
    max_jump: float = MAX_JOINT_JUMP,
) -> tuple[np.ndarray | None, str]:
    """Joint path (N+1, 7) from ``q_seed`` through ``poses``, or (None, reason)."""
    path = [np.asarray(q_seed, dtype=np.float64)[:7]]
    for i, pose in enumerate(poses):
        q, jump = None, np.inf
        for seeds in (6, 30):  # a wider random restart when the nearest branch jumps
            solutions = planner.ik(pose, path[-1], check_collision=check_collision, n_seeds=seeds)
            if solutions:
                q = min(solutions, key=lambda s: float(np.max(np.abs(s - path[-1]))))
                jump = float(np.max(np.abs(q - path[-1])))
                if jump <= max_jump:
                    break
        if q is None:
            return (
                None,
                f"no {'collision-free ' if check_collision else ''}IK at waypoint {i + 1} of {len(poses)}",
            )
        if jump > max_jump:
            return None, f"IK jumps {jump:.2f} rad at waypoint {i + 1} of {len(poses)}"
        path.append(q)
    return np.asarray(path), "ok"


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
