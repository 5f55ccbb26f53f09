"""Scenario "scanned spoon outside its prior box".

The scanned YCB spoon (031_spoon) is held by its handle's end and carried head-down over a
bowl. The box that stands in for it while planning comes from the spoon category's size
prior, placed from its frames; the scan's bowl hangs out of that box by up to 4.6 mm
where the cameras see it (9 mm underneath, where they do not), so a path the planner finds free drags the real spoon's bowl over the receiver's rim
and knocks the receiver away. With the rule (``acfbt.skills.motion.held.grow_to_seen``,
the grasp's ``held_box: seen``) the box is grown over the depth points seen of the spoon
where it lay, and every one of them is inside it; a neighbour's points a few centimetres
away are not taken for the spoon's.
"""

from __future__ import annotations

import numpy as np
import trimesh

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.skills.motion.held import (
    SEEN_BOX_MARGIN,
    TABLE_FILTER_Z,
    HeldObject,
    grow_to_seen,
    held_box_in_tcp,
    held_size,
)
from acfbt.tasks.objects.ycb import distractor_model

TABLE_Z = 0.0


def scanned_spoon() -> tuple[np.ndarray, ObjectACFs]:
    """The scan's vertices and its frames, lying on the table at the origin."""
    model = distractor_model("031_spoon")
    vertices = np.concatenate(
        [trimesh.load(path, process=False).vertices for _, path in model.kit.visuals]
    )
    parts = {name: ACF(name, f.keypoint, f.axis) for name, f in model.parts.items()}
    return vertices, ObjectACFs("spoon", "spoon", parts)


def pinched(acfs: ObjectACFs) -> HeldObject:
    """Held as the pinch takes it: the TCP above the handle, approaching straight down."""
    tcp = np.eye(4)
    tcp[:3, :3] = np.diag([1.0, -1.0, -1.0])
    tcp[:3, 3] = acfs.part("stir").keypoint + [0.0, 0.0, 0.01]
    in_tcp = acfs.transformed(np.linalg.inv(tcp), "tcp")
    return HeldObject("spoon", in_tcp, tcp, acfs, held_size(acfs, TABLE_Z), "stir")


def beyond_box(held: HeldObject, points: np.ndarray) -> np.ndarray:
    """How far (m) each point lies outside the held box, at the grasp (<= 0: inside)."""
    pose, half = held_box_in_tcp(held)
    box = held.grasp_tcp_world @ pose
    local = (points - box[:3, 3]) @ box[:3, :3]
    return np.max(np.abs(local) - half, axis=1)


def test_the_held_box_grows_over_the_scanned_spoon_it_stands_for():
    vertices, acfs = scanned_spoon()
    seen = vertices[vertices[:, 2] > TABLE_Z + TABLE_FILTER_Z]  # above the table's own points
    rim = np.array([[0.0, 0.075, 0.03], [0.14, 0.0, 0.03]])  # a bowl's rim beside it

    prior = pinched(acfs)
    outside = beyond_box(prior, seen)
    assert outside.max() > 0.004  # the situation: the scan hangs out of its prior box
    assert np.mean(outside > 0.002) > 0.02

    held = pinched(acfs)
    fitted = grow_to_seen(held, acfs, [seen, rim], TABLE_Z)
    assert fitted == len(seen)  # the spoon's own points, not the rim's
    assert beyond_box(held, seen).max() < 1e-9
    assert np.all(beyond_box(held, rim) > SEEN_BOX_MARGIN)
    assert np.all(held.size >= prior.size - 1e-9)  # grown, never shrunk below the prior


def test_nothing_seen_near_it_leaves_the_prior_box():
    _, acfs = scanned_spoon()
    held = pinched(acfs)
    before = held_box_in_tcp(held)
    assert grow_to_seen(held, acfs, [np.array([[0.5, 0.5, 0.05]])], TABLE_Z) == 0
    assert held.box is None
    after = held_box_in_tcp(held)
    assert np.allclose(before[0], after[0]) and np.allclose(before[1], after[1])
