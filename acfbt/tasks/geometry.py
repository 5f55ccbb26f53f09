"""Small rigid-transform helpers (quaternions in SAPIEN's wxyz order)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

if TYPE_CHECKING:  # sapien is imported where shapes are built: checking a file needs none
    import sapien


def quat_wxyz_from_matrix(rotation: np.ndarray) -> np.ndarray:
    x, y, z, w = Rotation.from_matrix(rotation).as_quat()
    return np.array([w, x, y, z])


def matrix_from_quat_wxyz(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float)
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def yaw_quat(yaw: float) -> np.ndarray:
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])


def pose(p=(0.0, 0.0, 0.0), rotation: np.ndarray | None = None) -> sapien.Pose:
    """A sapien.Pose from a position and an optional 3x3 rotation."""
    import sapien

    q = quat_wxyz_from_matrix(rotation) if rotation is not None else [1.0, 0.0, 0.0, 0.0]
    return sapien.Pose(p=np.asarray(p, dtype=np.float32), q=np.asarray(q, dtype=np.float32))


def pose_matrix(p: sapien.Pose) -> np.ndarray:
    """4x4 homogeneous matrix of a sapien.Pose."""
    return np.asarray(p.to_transformation_matrix(), dtype=np.float64)


def rot_z(angle: float) -> np.ndarray:
    return Rotation.from_euler("z", angle).as_matrix()


def rot_y(angle: float) -> np.ndarray:
    return Rotation.from_euler("y", angle).as_matrix()


X_TO_Z = rot_y(-np.pi / 2)
"""Rotates SAPIEN's cylinder axis (local x) onto z."""
