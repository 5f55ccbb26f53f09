"""Pose maths for planning: rigid transforms from the forms callers hold (4x4, sapien.Pose,
7-vectors), quaternions (wxyz), pose errors and joint-space lines."""

from __future__ import annotations

import numpy as np


class PlanningError(RuntimeError):
    """Bad input to the planner (a malformed pose or joint vector), not a failed search."""


def quat_wxyz_to_matrix(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat_wxyz(r) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(np.asarray(r, dtype=np.float64)).as_quat()
    q = np.array([w, x, y, z])
    return q if q[0] >= 0 else -q


def to_matrix(pose, name: str = "pose") -> np.ndarray:
    """A 4x4 rigid transform from a 4x4 array, a ``sapien.Pose`` (or anything with ``p``
    and ``q`` wxyz), or a 7-vector [x, y, z, qw, qx, qy, qz]."""
    if hasattr(pose, "p") and hasattr(pose, "q"):
        p = np.asarray(pose.p, dtype=np.float64).reshape(-1)[:3]
        q = np.asarray(pose.q, dtype=np.float64).reshape(-1)[:4]
        pose = np.concatenate([p, q])
    m = np.asarray(pose, dtype=np.float64)
    if m.shape == (7,):
        out = np.eye(4)
        out[:3, :3] = quat_wxyz_to_matrix(m[3:])
        out[:3, 3] = m[:3]
        return out
    if m.shape != (4, 4):
        raise PlanningError(
            f"{name} must be a 4x4 transform, a sapien.Pose or [x,y,z,qw,qx,qy,qz]; got shape {m.shape}"
        )
    r = m[:3, :3]
    if (
        not np.all(np.isfinite(m))
        or not np.allclose(r @ r.T, np.eye(3), atol=1e-4)
        or np.linalg.det(r) < 0
    ):
        raise PlanningError(f"{name}: the rotation block is not a proper rotation")
    return m


def to_pose7(matrix) -> np.ndarray:
    m = np.asarray(matrix, dtype=np.float64)
    return np.concatenate([m[:3, 3], matrix_to_quat_wxyz(m[:3, :3])])


def joint_line(q_start, q_goal, step_rad: float) -> np.ndarray:
    """The joint-space straight line from ``q_start`` to ``q_goal``, both ends included,
    a row every ``step_rad`` at most (at least two steps)."""
    q_start, q_goal = np.asarray(q_start, dtype=np.float64), np.asarray(q_goal, dtype=np.float64)
    n = max(2, int(np.ceil(np.max(np.abs(q_goal - q_start)) / step_rad)))
    return q_start + np.linspace(0.0, 1.0, n + 1)[:, None] * (q_goal - q_start)


def pose_error(a, b) -> tuple[float, float]:
    """(position error m, rotation error rad) between two 4x4 poses."""
    a, b = to_matrix(a), to_matrix(b)
    dp = float(np.linalg.norm(a[:3, 3] - b[:3, 3]))
    c = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return dp, float(np.arccos(np.clip(c, -1.0, 1.0)))
