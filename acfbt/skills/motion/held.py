"""The held object in the planning scene, and which seen points around objects are
obstacles: the box standing in for what the gripper holds, the spheres taking an object
out of the collision world while the gripper closes on it, and the debris under a held
object where it is put down."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.core.sizes import size_prior
from acfbt.skills.motion.collision import remove_box_points

DEBRIS_HEIGHT = 0.02
"""Camera points lower than this (m above the table) under a held object's footprint where
it is put down are spilled particles (9 mm across) or crumbs it will stand on, not obstacles
(scenario "bottle put-down among spilled particles": without this every IK solution puts
the held bottle's box into them)."""

TABLE_FILTER_Z = 0.005
"""Camera points lower than this (m above the table) are the table's own; the obstacle cloud
drops them anyway (``build_obstacle_cloud``)."""

DEBRIS_FOOTPRINT_MARGIN = 0.02
"""Metres around the held box's footprint (the fingers beside it) cleared of debris."""

HELD_FILTER_MARGIN = 0.015
"""Camera points this close to the held object's box are taken as the object itself."""

SEEN_BOX_MARGIN = 0.015
"""Metres around the held object's box within which the points seen where it stood are
taken as its own, to grow the box over them (``grow_to_seen``; scenario "scanned spoon
outside its prior box": the scan's bowl hangs 4.6 mm out of the box its category's size
prior gives where the cameras see it, and a path found free dragged it over a bowl's
rim)."""

SEEN_LINK = 0.01
"""Metres: a point in the margin around the held object's box is taken as the object's own
only if a chain of seen points, each this close to the next, joins it to the points inside
the box (scenario "spilled particles beside a lying spoon": a particle 2.7 cm off the
scanned spoon's head, inside the margin, stretched the box 1.4 cm past the spoon's end, and
the stir then held the head that much too high above the bowl). Not less: the oval
mustard bottle's far end, seen at a grazing angle, joins its body only across gaps of up
to 7-10 mm (with 5 mm its grown box lost 9 mm of that end). A particle within that of the
spoon's end is still taken for the spoon's."""


@dataclass
class HeldObject:
    """What the gripper holds: its world-model id and its ACFs in the TCP frame, captured at
    grasp time, so its frames can be followed from the gripper pose while it is carried."""

    object_id: str
    acfs_in_tcp: ObjectACFs
    grasp_tcp_world: np.ndarray
    object_at_grasp: ObjectACFs
    size: np.ndarray = None
    """Extents (m) of the box standing in for it while planning."""
    part: str | None = None
    """The part the gripper took it by (``handle``, ``container``, ``stir``), if known."""
    box: tuple[np.ndarray, np.ndarray] | None = None
    """Pose (TCP frame) and half extents of its box once grown over the points seen of it
    (``grow_to_seen``); None: the box from its frames and ``size``."""


def held_size(acfs_world: ObjectACFs, table_z: float) -> np.ndarray:
    """Extents (m) of the held object's box: its category's size prior; a container standing
    on the table is as tall as twice its keypoint's height (the keypoint is its centre)."""
    size = np.asarray(size_prior(acfs_world.category.value), dtype=np.float64)
    if acfs_world.has("container"):
        half_height = acfs_world.part("container").keypoint[2] - table_z
        if 0.01 < half_height < size[2]:
            size[2] = 2 * half_height - 0.01
    return size


def held_box_in_tcp(held: HeldObject) -> tuple[np.ndarray, np.ndarray]:
    """Pose (4x4, TCP frame) and half extents of the box standing in for the held object.

    Containers: centred on the container keypoint, z along the container axis.
    Utensils: x along the stir axis, centred between the stir and scoop keypoints
    (or 4 cm toward the head), z along the world vertical at grasp time."""
    if held.box is not None:
        return held.box
    acfs = held.acfs_in_tcp
    up = np.linalg.inv(held.grasp_tcp_world)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    pose = np.eye(4)
    if acfs.has("container"):
        c = acfs.part("container")
        z = c.axis
        x = np.cross(up, z) if abs(np.dot(up, z)) < 0.9 else np.cross([1.0, 0, 0], z)
        x /= np.linalg.norm(x)
        pose[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
        pose[:3, 3] = c.keypoint
    else:
        stir = next(iter(acfs.parts.values()))
        x = stir.axis
        z = up - np.dot(up, x) * x
        z = z / np.linalg.norm(z) if np.linalg.norm(z) > 1e-6 else np.cross(x, [0, 1.0, 0])
        pose[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
        # the head ends a little beyond the scoop keypoint; the rest of the length is handle
        head = (
            acfs.part("scoop").keypoint + 0.025 * x
            if acfs.has("scoop")
            else stir.keypoint + 0.08 * x
        )
        pose[:3, 3] = head - 0.5 * held.size[0] * x
    return pose, held.size / 2


def reach_beyond(held: HeldObject, part: str) -> float:
    """How far (m) the held object's box reaches beyond ``part``'s keypoint along the box's
    x axis (a utensil's stir axis, toward the head): where a spoon held head-down ends
    below its scoop keypoint."""
    pose, half = held_box_in_tcp(held)
    x = pose[:3, 0]
    end = pose[:3, 3] + half[0] * x
    return float(np.dot(end - held.acfs_in_tcp.part(part).keypoint, x))


def grow_to_seen(
    held: HeldObject,
    at_rest: ObjectACFs,
    points: list[np.ndarray],
    table_z: float,
    margin: float = SEEN_BOX_MARGIN,
) -> int:
    """Grow ``held``'s box to cover the camera points (world) seen within ``margin`` of it
    where the object stood (``at_rest``: its world frames before the fingers closed), so
    the box follows the object's real shape rather than its category's size prior; the
    points are measured in the box's own frame, so an object squared up by the closing
    fingers keeps them. Returns how many points the box was fitted to (0: left as it was)."""
    tcp = held.grasp_tcp_world
    before = HeldObject(
        held.object_id,
        at_rest.transformed(np.linalg.inv(tcp), "tcp"),
        tcp,
        at_rest,
        held.size,
        held.part,
    )
    box_tcp, half = held_box_in_tcp(before)
    box_world = tcp @ box_tcp
    seen = np.concatenate([np.asarray(p, dtype=np.float64).reshape(-1, 3) for p in points])
    seen = seen[seen[:, 2] > table_z + TABLE_FILTER_Z]
    local = (seen - box_world[:3, 3]) @ box_world[:3, :3]
    local = _joined(local[np.all(np.abs(local) <= half + margin, axis=1)], half)
    if not len(local):
        return 0
    low, high = np.minimum(-half, local.min(axis=0)), np.maximum(half, local.max(axis=0))
    pose, _ = held_box_in_tcp(held)
    pose = pose.copy()
    pose[:3, 3] += pose[:3, :3] @ ((low + high) / 2)
    held.size = high - low
    held.box = (pose, held.size / 2)
    return len(local)


def _joined(local: np.ndarray, half: np.ndarray, link: float = SEEN_LINK) -> np.ndarray:
    """The points (box frame) inside the box ``half``, and those around it that a chain of
    points at most ``link`` apart joins to them (``SEEN_LINK``)."""
    from scipy.spatial import cKDTree

    inside = np.all(np.abs(local) <= half, axis=1)
    kept, rest = local[inside], local[~inside]
    while len(kept) and len(rest):
        dist, _ = cKDTree(kept).query(rest, distance_upper_bound=link)
        near = dist <= link
        if not near.any():
            break
        kept, rest = np.concatenate([kept, rest[near]]), rest[~near]
    return kept


def without_debris_under(
    points: list[np.ndarray], held: HeldObject, tcp_pose: np.ndarray, table_z: float
) -> list[np.ndarray]:
    """``points`` without those between the table filter (``TABLE_FILTER_Z`` above the
    table) and ``DEBRIS_HEIGHT`` under the held object's footprint with the TCP at
    ``tcp_pose`` (where it is about to be put down)."""
    box_in_tcp, half = held_box_in_tcp(held)
    box = np.asarray(tcp_pose, dtype=np.float64) @ box_in_tcp
    up = np.array([0.0, 0.0, 1.0])
    x = box[:3, 0] - np.dot(box[:3, 0], up) * up
    x = x / np.linalg.norm(x) if np.linalg.norm(x) > 1e-6 else np.array([1.0, 0.0, 0.0])
    low, high = table_z + TABLE_FILTER_Z, table_z + DEBRIS_HEIGHT
    slab = np.eye(4)  # the footprint, upright, between the two heights
    slab[:3, :3] = np.stack([x, np.cross(up, x), up], axis=1)
    slab[:3, 3] = [box[0, 3], box[1, 3], (low + high) / 2]
    margin = DEBRIS_FOOTPRINT_MARGIN
    slab_half = [half[0] + margin, half[1] + margin, (high - low) / 2]
    return [remove_box_points(p, slab, slab_half, margin=0.0) for p in points]


def object_exclusion(obj: ObjectACFs) -> list[tuple[np.ndarray, float]]:
    """Spheres covering an object (from its ACFs and its category's size prior), to take
    its points out of the collision world while the gripper closes on it."""
    size = np.asarray(size_prior(obj.category.value))
    centre = np.mean([a.keypoint for a in obj.parts.values()], axis=0)
    if obj.has("stir"):  # a long utensil: spheres along its stir axis
        axis = obj.part("stir").axis
        radius = float(max(size[1], size[2])) / 2 + 0.03
        return [(centre + t * axis, radius) for t in np.linspace(-size[0] / 2, size[0] / 2, 7)]
    return [(centre, float(np.linalg.norm(size / 2)) + 0.01)]
