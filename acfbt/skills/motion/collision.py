"""The planner's obstacle point cloud, built from world-frame camera points.

Two depth cameras give back-projected world points of everything they see: the table, the
objects, and the robot itself (and whatever it holds). Before the planner may avoid them:

- points of the robot are removed (capsules around the segments joining consecutive link
  origins of the arm chain, plus a sphere around the hand);
- points of the held object are removed (a mask, or a box in the TCP frame);
- points at or below the table surface (z < ``table_z``) are removed: the table is a box
  obstacle of its own;
- the object about to be grasped is removed (it must not block its own grasp:
  :func:`remove_near`);
- the rest is voxel-downsampled (~1 cm), which bounds the planner's collision cost.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from acfbt.core.voxels import voxel_means

PANDA_CHAIN = (
    "panda_link0",
    "panda_link1",
    "panda_link2",
    "panda_link3",
    "panda_link4",
    "panda_link5",
    "panda_link6",
    "panda_link7",
    "panda_link8",
    "panda_hand",
    "panda_hand_tcp",
)
"""Link origins whose consecutive segments approximate the Panda's body."""
PANDA_ROBOT_RADIUS = 0.11
"""Capsule radius (m) around the chain segments: the Panda's links are about 0.12-0.18 m
across and their origins sit near one side, so 0.11 m covers the body with a margin."""
PANDA_HAND_RADIUS = 0.13
"""Sphere radius (m) around the hand/TCP (the fingers, open: 0.08 m wide)."""


def _points(points) -> np.ndarray:
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must be an (N, 3) array, got shape {pts.shape}")
    return pts


def distance_to_segments(points, starts, ends) -> np.ndarray:
    """For each point the distance to the nearest of the segments starts[i] -> ends[i]."""
    pts = _points(points)
    a = np.asarray(starts, dtype=np.float64).reshape(-1, 3)
    b = np.asarray(ends, dtype=np.float64).reshape(-1, 3)
    if len(pts) == 0 or len(a) == 0:
        return np.full(len(pts), np.inf)
    ab = b - a  # (S, 3)
    denom = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12)
    ap = pts[:, None, :] - a[None]  # (N, S, 3)
    t = np.clip(np.einsum("nsj,sj->ns", ap, ab) / denom, 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return np.min(np.linalg.norm(pts[:, None, :] - closest, axis=2), axis=1)


def remove_robot_points(
    points,
    link_positions: Mapping[str, np.ndarray] | Sequence,
    *,
    radius: float = PANDA_ROBOT_RADIUS,
    hand_radius: float = PANDA_HAND_RADIUS,
    chain: Sequence[str] = PANDA_CHAIN,
) -> np.ndarray:
    """Drop points within ``radius`` of the robot's chain of link origins.

    ``link_positions``: either a mapping link name -> world position (such as
    ``MotionPlanner.link_positions(q)``; the ``chain`` links are used in order) or an
    (L, 3) sequence of chain positions. The last chain point (the TCP) also gets a sphere
    of ``hand_radius``.
    """
    pts = _points(points)
    if isinstance(link_positions, Mapping):
        chain_pts = np.array(
            [link_positions[n] for n in chain if n in link_positions], dtype=np.float64
        )
    else:
        chain_pts = np.asarray(link_positions, dtype=np.float64).reshape(-1, 3)
    if len(chain_pts) == 0 or len(pts) == 0:
        return pts
    if len(chain_pts) == 1:
        keep = np.linalg.norm(pts - chain_pts[0], axis=1) > max(radius, hand_radius)
        return pts[keep]
    keep = distance_to_segments(pts, chain_pts[:-1], chain_pts[1:]) > radius
    keep &= np.linalg.norm(pts - chain_pts[-1], axis=1) > hand_radius
    return pts[keep]


def remove_box_points(points, box_pose, half_extents, *, margin: float = 0.01) -> np.ndarray:
    """Drop points inside an oriented box (``box_pose``: 4x4 world pose of its centre,
    ``half_extents``: half sizes, grown by ``margin``)."""
    pts = _points(points)
    pose = np.asarray(box_pose, dtype=np.float64)
    local = (pts - pose[:3, 3]) @ pose[:3, :3]
    half = np.asarray(half_extents, dtype=np.float64).reshape(3) + margin
    inside = np.all(np.abs(local) <= half, axis=1)
    return pts[~inside]


def remove_held_object_points(
    points, *, mask=None, tcp_pose=None, box_in_tcp=None, half_extents=None, margin: float = 0.01
) -> np.ndarray:
    """Drop the held object's points: by a boolean ``mask`` (True = object point), or by a
    box of ``half_extents`` at ``box_in_tcp`` (4x4, TCP frame; default the TCP) given the
    TCP's world pose ``tcp_pose``."""
    pts = _points(points)
    if mask is not None:
        mask = np.asarray(mask, dtype=bool).reshape(-1)
        if mask.shape[0] != pts.shape[0]:
            raise ValueError(f"mask has {mask.shape[0]} entries for {pts.shape[0]} points")
        pts = pts[~mask]
    if half_extents is not None:
        if tcp_pose is None:
            raise ValueError("removing a held box needs tcp_pose")
        local = np.eye(4) if box_in_tcp is None else np.asarray(box_in_tcp, dtype=np.float64)
        pts = remove_box_points(
            pts, np.asarray(tcp_pose, dtype=np.float64) @ local, half_extents, margin=margin
        )
    return pts


def remove_below(points, z_min: float = 0.005) -> np.ndarray:
    """Drop points with z < ``z_min`` (the table surface and anything under it)."""
    pts = _points(points)
    return pts[pts[:, 2] >= z_min]


def remove_near(points, centre, radius: float) -> np.ndarray:
    """Drop points within ``radius`` of ``centre`` (the object we are about to grasp)."""
    pts = _points(points)
    c = np.asarray(centre, dtype=np.float64).reshape(3)
    return pts[np.linalg.norm(pts - c, axis=1) > radius]


def crop(points, lower, upper) -> np.ndarray:
    """Keep points inside the axis-aligned box [lower, upper]."""
    pts = _points(points)
    lo, hi = np.asarray(lower, dtype=np.float64), np.asarray(upper, dtype=np.float64)
    return pts[np.all((pts >= lo) & (pts <= hi), axis=1)]


def voxel_downsample(points, voxel: float = 0.01) -> np.ndarray:
    """One point per occupied ``voxel``-sized cube: the mean of its points."""
    pts = _points(points)
    if len(pts) == 0 or voxel <= 0:
        return pts
    return voxel_means(pts, voxel)


def build_obstacle_cloud(
    points_world,
    *,
    link_positions: Mapping[str, np.ndarray] | Sequence | None = None,
    robot_radius: float = PANDA_ROBOT_RADIUS,
    hand_radius: float = PANDA_HAND_RADIUS,
    held_mask=None,
    tcp_pose=None,
    held_box_in_tcp=None,
    held_half_extents=None,
    table_z: float = 0.005,
    exclude: Sequence[tuple[np.ndarray, float]] = (),
    voxel: float = 0.01,
    workspace: tuple[Sequence[float], Sequence[float]] | None = (
        (-1.0, -1.0, -0.1),
        (1.0, 1.0, 1.5),
    ),
) -> np.ndarray:
    """The planner's obstacle cloud (M, 3, world) from camera points (one (N, 3) array or
    a list of them, e.g. two cameras), applying the filters of this module in order:
    held-object mask, workspace crop, table, robot, held-object box, ``exclude``
    (``(centre, radius)`` pairs, e.g. the grasp target), voxel downsampling."""
    if isinstance(points_world, (list, tuple)):
        parts = [_points(p) for p in points_world]
        pts = np.concatenate(parts) if parts else np.zeros((0, 3))
    else:
        pts = _points(points_world)
    if held_mask is not None:
        pts = remove_held_object_points(pts, mask=held_mask)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if workspace is not None:
        pts = crop(pts, *workspace)
    pts = remove_below(pts, table_z)
    if link_positions is not None:
        pts = remove_robot_points(pts, link_positions, radius=robot_radius, hand_radius=hand_radius)
    if held_half_extents is not None:
        pts = remove_held_object_points(
            pts, tcp_pose=tcp_pose, box_in_tcp=held_box_in_tcp, half_extents=held_half_extents
        )
    for centre, radius in exclude:
        pts = remove_near(pts, centre, radius)
    return voxel_downsample(pts, voxel)
