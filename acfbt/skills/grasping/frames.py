"""Grasp frames of the Panda's TCP from ACFs, one function per rule of the paper.

The Panda TCP frame (``panda_hand_tcp``): **z** = approach direction (out of the palm,
between the fingers), **y** = the fingers' closing direction, **x** = y × z. The paper's
green/blue axes belong to its own gripper; each rule below is the paper's sentence
followed by how it reads for this gripper.

Every function returns a 4x4 world pose of the TCP (right-handed, orthonormal).
"""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ACF
from acfbt.core.robot import ROBOT_BASE
from acfbt.core.vocabulary import PartClass

WORLD_UP = np.array([0.0, 0.0, 1.0])
PANDA_BASE_POSITION = np.array(ROBOT_BASE)
PARALLEL_TOLERANCE = 1e-6


class GraspGeometryError(ValueError):
    """The ACFs do not define a grasp frame (parallel axes, wrong part class)."""


def unit(v, name: str = "vector") -> np.ndarray:
    v = np.asarray(v, dtype=np.float64).reshape(3)
    n = float(np.linalg.norm(v))
    if n < PARALLEL_TOLERANCE:
        raise GraspGeometryError(f"{name} has (near) zero length")
    return v / n


def perpendicular_part(v, axis) -> np.ndarray:
    """The component of ``v`` orthogonal to the unit ``axis``."""
    v = np.asarray(v, dtype=np.float64)
    return v - np.dot(v, axis) * axis


def frame_from_yz(origin, y, z) -> np.ndarray:
    """The TCP pose with approach ``z`` and closing ``y`` (y is orthogonalised against z);
    x = y × z."""
    z = unit(z, "approach axis")
    y = unit(perpendicular_part(y, z), "closing axis (after removing its approach part)")
    x = np.cross(y, z)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = (
        x,
        y,
        z,
        np.asarray(origin, dtype=np.float64),
    )
    return pose


def rotation_about(axis, angle: float) -> np.ndarray:
    """Rotation matrix of ``angle`` rad about the unit ``axis`` (Rodrigues)."""
    k = unit(axis, "rotation axis")
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def rotate_pose(pose, axis, angle: float, point=None) -> np.ndarray:
    """``pose`` rotated by ``angle`` about the world-frame line through ``point`` (default:
    the pose's origin) along ``axis``."""
    pose = np.asarray(pose, dtype=np.float64)
    r = rotation_about(axis, angle)
    c = pose[:3, 3] if point is None else np.asarray(point, dtype=np.float64)
    out = np.eye(4)
    out[:3, :3] = r @ pose[:3, :3]
    out[:3, 3] = r @ (pose[:3, 3] - c) + c
    return out


def flip_fingers(pose) -> np.ndarray:
    """The same grasp with the fingers swapped: rotated 180° about the approach axis."""
    return rotate_pose(pose, np.asarray(pose)[:3, 2], np.pi)


def tilt_approach_down(pose, angle: float) -> np.ndarray:
    """Tilt the approach axis by ``angle`` rad toward world-down, about the closing axis
    through the TCP origin (for a horizontal approach: 90° would be top-down).

    Positive when the approach ends lower: the rotation direction is chosen so that
    z·down grows."""
    pose = np.asarray(pose, dtype=np.float64)
    y = pose[:3, 1]
    candidate = rotate_pose(pose, y, angle)
    if angle != 0 and np.dot(candidate[:3, 2], -WORLD_UP) < np.dot(pose[:3, 2], -WORLD_UP):
        candidate = rotate_pose(pose, y, -angle)
    return candidate


def offset_along(pose, direction, distance: float) -> np.ndarray:
    out = np.array(pose, dtype=np.float64)
    out[:3, 3] += distance * unit(direction)
    return out


def pre_grasp(pose, distance: float = 0.08) -> np.ndarray:
    """The pre-grasp pose: ``pose`` backed off ``distance`` m along its -z (approach)."""
    pose = np.asarray(pose, dtype=np.float64)
    return offset_along(pose, -pose[:3, 2], distance)


def _check_part(acf: ACF, part: PartClass, role: str) -> None:
    if acf.part != part:
        raise GraspGeometryError(f"{role} must be a {part.value} ACF, got {acf.part.value}")


# --------------------------------------------------------------------------------------
# mug
# --------------------------------------------------------------------------------------
def mug_handle_frame(handle: ACF, container: ACF, *, depth: float = 0.0) -> np.ndarray:
    """Paper: "For mugs, the grasp pose is located at handle keypoint, with blue axis
    orthogonal to both the handle and container axes, and green axis parallel to the
    container axis."

    Panda: TCP at the handle keypoint (moved ``depth`` m further along the approach);
    approach z = the handle axis (from the handle's outer side toward the container);
    closing y = container axis × handle axis (orthogonal to both: the fingers close across
    the handle bar); x = y × z, which is -container axis for a handle axis orthogonal to it
    (the container axis fixes the roll)."""
    _check_part(handle, PartClass.HANDLE, "handle")
    _check_part(container, PartClass.CONTAINER, "container")
    z = handle.axis
    y = np.cross(container.axis, z)
    if np.linalg.norm(y) < 1e-3:
        raise GraspGeometryError("mug: handle axis is parallel to the container axis")
    return frame_from_yz(handle.keypoint + depth * z, y, z)


# --------------------------------------------------------------------------------------
# bottle
# --------------------------------------------------------------------------------------
def bottle_frame(
    container: ACF, approach_hint=None, *, depth: float = 0.0, base_position=PANDA_BASE_POSITION
) -> np.ndarray:
    """Paper: "For bottles, the grasp pose is located at container keypoint, with green axis
    parallel to container axis, and blue axis towards the container keypoint."

    Panda: TCP at the container keypoint; approach z ⊥ the container axis, toward the
    keypoint (the paper's blue): ``approach_hint`` projected ⊥ the axis, by default the
    horizontal direction from the robot base to the keypoint; x = -container axis (the
    container axis constrains the orientation), so closing y = container axis × z:
    across the body. For an upright bottle both y and z are horizontal."""
    _check_part(container, PartClass.CONTAINER, "container")
    a = container.axis
    if approach_hint is None:
        approach_hint = container.keypoint - np.asarray(base_position, dtype=np.float64)
        approach_hint = perpendicular_part(approach_hint, WORLD_UP)
    z = perpendicular_part(np.asarray(approach_hint, dtype=np.float64), a)
    if np.linalg.norm(z) < 1e-3:  # hint along the axis: any direction ⊥ the axis
        z = perpendicular_part(np.array([1.0, 0.0, 0.0]), a)
        if np.linalg.norm(z) < 1e-3:
            z = perpendicular_part(np.array([0.0, 1.0, 0.0]), a)
    z = unit(z)
    return frame_from_yz(container.keypoint + depth * z, np.cross(a, z), z)


# --------------------------------------------------------------------------------------
# spoon
# --------------------------------------------------------------------------------------
def spoon_frame(stir: ACF, *, depth: float = 0.0) -> np.ndarray:
    """Paper: "For spoons, the grasp pose is located at handle keypoint, with green axis
    parallel to its stir axis, and blue axis towards the handle keypoint."

    Panda: a top-down grasp at the stir keypoint: approach z = world-down projected ⊥ the
    stir axis; closing y = stir axis × z (⊥ the stir axis, horizontal for a lying spoon:
    the fingers close across the handle); x = y × z = -stir axis."""
    _check_part(stir, PartClass.STIR, "stir")
    s = stir.axis
    z = perpendicular_part(-WORLD_UP, s)
    if np.linalg.norm(z) < 1e-3:  # an upright spoon: approach horizontally instead
        z = perpendicular_part(stir.keypoint - PANDA_BASE_POSITION, s)
        if np.linalg.norm(z) < 1e-3:
            z = perpendicular_part(np.array([1.0, 0.0, 0.0]), s)
    z = unit(z)
    return frame_from_yz(stir.keypoint + depth * z, np.cross(s, z), z)


def is_rigid_frame(pose, atol: float = 1e-6) -> bool:
    """True when ``pose`` is a 4x4 with an orthonormal, right-handed rotation."""
    pose = np.asarray(pose, dtype=np.float64)
    r = pose[:3, :3]
    return (
        pose.shape == (4, 4)
        and np.allclose(r.T @ r, np.eye(3), atol=atol)
        and abs(np.linalg.det(r) - 1.0) < atol
        and np.allclose(pose[3], [0, 0, 0, 1])
    )
