"""A lying utensil's stir and scoop fitted to its blob of depth points (``perception.utensils``)."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import PartClass
from acfbt.perception.refine import refine_utensils, refine_view
from acfbt.perception.utensils import UtensilFit, fit_utensil, seen_width

TAIL = np.array([0.0, 0.1, 0.0])  # where the handle ends (x, y; z the table)
HANDLE, HEAD = 0.12, 0.06  # lengths (m): a table spoon's proportions
HANDLE_MIDDLE_Z = 0.008


def _spoon(rng, heading_deg: float = 25.0, n: int = 3000) -> tuple[np.ndarray, np.ndarray]:
    """A lying spoon's seen surface (a handle strip 1.2 cm wide rising from 4 to 12 mm,
    then an oval head 4 cm wide, 1 cm up) on a table, and its direction tail -> head."""
    h = np.radians(heading_deg)
    along = np.array([np.cos(h), np.sin(h), 0.0])
    across = np.array([-np.sin(h), np.cos(h), 0.0])
    s = rng.uniform(0.0, HANDLE, n)
    w = rng.uniform(-0.006, 0.006, n)
    z = 0.004 + 0.008 * s / HANDLE
    handle = TAIL + s[:, None] * along + w[:, None] * across + z[:, None] * [0, 0, 1]
    t = rng.uniform(-1, 1, (4 * n, 2))
    t = t[np.linalg.norm(t, axis=1) < 1][:n]
    head_centre = TAIL + (HANDLE + HEAD / 2) * along
    head = head_centre + t[:, :1] * HEAD / 2 * along + t[:, 1:] * 0.02 * across
    head[:, 2] = 0.01
    table = np.c_[rng.uniform(-0.3, 0.3, n), rng.uniform(-0.2, 0.4, n), np.zeros(n)]
    return np.concatenate([handle, head, table]), along


def _network_stir(along, off=(0.008, -0.005), turn_deg: float = 20.0) -> ACF:
    """The network's stir: beside the handle's middle, its axis turned ``turn_deg``."""
    kp = TAIL + 0.5 * HANDLE * along + [off[0], off[1], 0.014]
    t = np.radians(turn_deg)
    axis = [
        along[0] * np.cos(t) - along[1] * np.sin(t),
        along[0] * np.sin(t) + along[1] * np.cos(t),
        0,
    ]
    return ACF(PartClass.STIR, kp, axis, confidence=0.6)


def _network_scoop(along) -> ACF:
    return ACF(
        PartClass.SCOOP,
        TAIL + (HANDLE + 0.04) * along + [0, 0.005, 0.015],
        [0.3, 0, 0.9539392],
        0.5,
    )


@pytest.mark.parametrize("heading", [25.0, 200.0])
def test_the_stir_and_scoop_sit_on_the_blob(heading):
    rng = np.random.default_rng(0)
    points, along = _spoon(rng, heading)
    fitted = fit_utensil(points, _network_stir(along), _network_scoop(along))
    assert fitted is not None
    stir, scoop = fitted
    middle = TAIL + 0.5 * HANDLE * along + [0, 0, HANDLE_MIDDLE_Z]
    assert np.linalg.norm(stir.keypoint - middle) < 0.01
    assert stir.axis @ along > np.cos(np.radians(5.0))  # tail -> head, not the network's turn
    assert stir.axis[2] > 0.0  # the handle rises toward the head
    head_centre = TAIL + (HANDLE + HEAD / 2) * along + [0, 0, 0.01]
    assert np.linalg.norm(scoop.keypoint - head_centre) < 0.01
    assert np.allclose(scoop.axis, [0, 0, 1])
    assert (stir.confidence, scoop.confidence) == (0.6, 0.5)


def _on_the_handle(stir, along) -> bool:
    middle = TAIL + 0.5 * HANDLE * along + [0, 0, HANDLE_MIDDLE_Z]
    return bool(np.linalg.norm(stir.keypoint - middle) < 0.01 and stir.axis @ along > 0.99)


def test_a_neighbour_apart_from_the_spoon_is_not_its_blob():
    """A box lying 3 cm beside the handle (within the search radius, not touching): only
    the points joined to the network's keypoints are the spoon's."""
    rng = np.random.default_rng(11)
    points, along = _spoon(rng)
    across = np.array([-along[1], along[0], 0.0])
    box = TAIL + rng.uniform(0.0, 0.1, (3000, 1)) * along
    box = box + rng.uniform(0.036, 0.1, (3000, 1)) * across
    box[:, 2] = 0.02
    fitted = fit_utensil(np.concatenate([points, box]), _network_stir(along))
    assert fitted is not None and _on_the_handle(fitted[0], along)


def test_a_rounded_tail_end_is_not_the_head():
    """A handle ending in a knob twice its width: the head is looked for past the blob's
    first third, so the knob is not the neck."""
    rng = np.random.default_rng(12)
    points, along = _spoon(rng)
    across = np.array([-along[1], along[0], 0.0])
    t = rng.uniform(-1, 1, (3000, 2))
    t = t[np.linalg.norm(t, axis=1) < 1]
    knob = TAIL + 0.012 * t[:, :1] * along + 0.012 * t[:, 1:] * across + [0, 0, 0.004]
    fitted = fit_utensil(np.concatenate([points, knob]), _network_stir(along))
    assert fitted is not None and _on_the_handle(fitted[0], along)


def test_a_blob_shorter_than_a_utensil_keeps_the_networks_frames():
    """A 6 cm piece (a utensil mostly hidden, or a small thing with a wider end)."""
    rng = np.random.default_rng(13)
    points, along = _spoon(rng)
    s = (points - TAIL) @ along
    piece = points[(points[:, 2] == 0) | ((s > HANDLE - 0.01) & (s < HANDLE + 0.05))]
    stir = ACF(PartClass.STIR, TAIL + (HANDLE + 0.01) * along + [0, 0, 0.01], along)
    assert fit_utensil(piece, stir) is None
    assert fit_utensil(piece, stir, fit=UtensilFit(min_length=0.04)) is not None


def test_a_stick_with_no_wider_head_keeps_the_networks_frames():
    rng = np.random.default_rng(2)
    points, along = _spoon(rng)
    stick = points[(points[:, 2] == 0) | (np.abs((points - TAIL) @ along) < HANDLE)]
    assert fit_utensil(stick, _network_stir(along)) is None


def test_a_blob_grown_into_a_neighbour_keeps_the_networks_frames():
    """A box lying against the spoon's handle joins its blob: wider than a utensil."""
    rng = np.random.default_rng(3)
    points, along = _spoon(rng)
    across = np.array([-along[1], along[0], 0.0])
    box = TAIL + rng.uniform(0.02, 0.1, (3000, 1)) * along
    box = box + rng.uniform(0.008, 0.15, (3000, 1)) * across
    box[:, 2] = 0.02
    stir = _network_stir(along)
    assert fit_utensil(np.concatenate([points, box]), stir) is None
    assert fit_utensil(np.concatenate([points, box]), stir, fit=UtensilFit(max_width=0.3))


def test_a_lying_utensil_is_seen_as_wide_as_its_head():
    """``seen_width`` (``select``'s ``max_width``): the widest slice across the long axis,
    the 4 cm head's, not the 1.2 cm handle's; none where the blob grew into a neighbour."""
    rng = np.random.default_rng(7)
    points, along = _spoon(rng)
    width = seen_width(points, _network_stir(along), _network_scoop(along))
    assert width is not None and 0.036 < width <= 0.04
    across = np.array([-along[1], along[0], 0.0])
    box = TAIL + rng.uniform(0.02, 0.1, (3000, 1)) * along
    box = box + rng.uniform(0.008, 0.15, (3000, 1)) * across
    box[:, 2] = 0.01  # lying against the handle, as high
    assert seen_width(np.concatenate([points, box]), _network_stir(along)) is None
    standing = ACF(PartClass.STIR, TAIL + [0, 0, 0.05], [0.1, 0.0, 0.99498744])
    assert seen_width(points, standing) is None


def test_a_utensil_standing_up_keeps_the_networks_frames():
    """A stir seen standing (in a cup: its blob is not on the table) is not refitted,
    even with lifted points around its keypoint."""
    rng = np.random.default_rng(4)
    points, along = _spoon(rng)
    kp = TAIL + 0.5 * HANDLE * along + [0, 0, HANDLE_MIDDLE_Z]
    standing = ACF(PartClass.STIR, kp, [0.1, 0.0, 0.99498744])
    assert fit_utensil(points, standing) is None
    assert fit_utensil(points, standing, fit=UtensilFit(max_tilt_deg=90.0)) is not None


def test_only_utensils_are_refined_and_in_their_own_frame():
    rng = np.random.default_rng(5)
    points, along = _spoon(rng)
    cam2world = np.eye(4)
    cam2world[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    cam2world[:3, 3] = [0.5, 0.0, 0.6]
    to_cam = np.linalg.inv(cam2world)
    spoon = ObjectACFs(
        "det_0", "spoon", {PartClass.STIR: _network_stir(along).transformed(to_cam, "cam")}
    )
    bowl = ObjectACFs(
        "det_1",
        "bowl",
        {PartClass.CONTAINER: ACF(PartClass.CONTAINER, [0, 0, 0.5], [0, 0, -1], frame="cam")},
    )
    fitted, same = refine_utensils([spoon, bowl], points, cam2world)
    assert same is bowl
    stir = fitted.part(PartClass.STIR)
    assert stir.frame == "cam"
    middle = TAIL + 0.5 * HANDLE * along + [0, 0, HANDLE_MIDDLE_Z]
    assert np.linalg.norm(stir.transformed(cam2world, "world").keypoint - middle) < 0.01


def test_a_views_stir_detection_follows_the_fitted_stir():
    """``refine_view`` (what ``perception evaluate`` scores): the spoon's own stir
    detection gives way to the fitted one; another object's stays."""
    from acfbt.core.observation import CameraFrame
    from acfbt.perception.inference import PartDetection

    rng = np.random.default_rng(6)
    points, along = _spoon(rng)
    view = CameraFrame(
        "top",
        np.zeros((2, 2, 3), np.uint8),
        np.zeros((2, 2), np.float32),
        np.zeros((2, 2), np.int32),
        np.zeros((2, 2), np.int32),
        np.eye(3),
        np.eye(4),
    )
    stir = _network_stir(along)
    other = ACF(PartClass.STIR, [0.3, -0.2, 0.01], [1, 0, 0], 0.3)
    parts = [PartDetection(a.part, a.keypoint, a.axis, a.confidence, 20) for a in (stir, other)]
    spoon = ObjectACFs("det_0", "spoon", {PartClass.STIR: stir})
    after, (fitted,) = refine_view(parts, [spoon], view, points, handles="network")
    assert len(after) == 2
    assert any(np.allclose(p.keypoint, other.keypoint) for p in after)
    assert any(np.allclose(p.keypoint, fitted.part(PartClass.STIR).keypoint) for p in after)
    assert not any(np.allclose(p.keypoint, stir.keypoint) for p in after)


def test_an_unknown_utensil_rule_is_refused():
    from acfbt.errors import UserError
    from acfbt.perception.acfnet import ACFNetEstimator

    with pytest.raises(UserError, match="unknown utensils 'blob'"):
        ACFNetEstimator(utensils="blob")
