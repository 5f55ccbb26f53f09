"""Grasp frames and candidate sets: property tests over random ACFs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.skills.grasping.candidates import (
    approach_side_cost,
    bottle_candidates,
    fallback_grasp_candidates,
    grasp_candidates,
    mug_candidates,
    spoon_candidates,
    turned_spoon_candidates,
)
from acfbt.skills.grasping.frames import (
    GraspGeometryError,
    is_rigid_frame,
    mug_handle_frame,
    pre_grasp,
)

UP = np.array([0.0, 0.0, 1.0])
floats = st.floats(-1.0, 1.0, allow_nan=False)
points = st.tuples(st.floats(-0.3, 0.5), st.floats(-0.4, 0.4), st.floats(0.0, 0.3)).map(np.array)
directions = (
    st.tuples(floats, floats, floats).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.2)
)
angles = st.floats(0, 2 * np.pi)
tilts = st.floats(-0.5, 0.5)  # rad away from upright


def unit(v):
    return np.asarray(v, float) / np.linalg.norm(v)


def tilted_up(tilt, azimuth):
    return np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)])


def mug(keypoint, container_axis, handle_dir):
    """A mug whose handle axis is ``handle_dir`` made orthogonal to the container axis."""
    h = handle_dir - np.dot(handle_dir, container_axis) * container_axis
    assume(np.linalg.norm(h) > 0.1)
    h = unit(h)
    handle = ACF("handle", keypoint - 0.05 * h, h)
    container = ACF("container", keypoint, container_axis)
    return handle, container


@settings(max_examples=60, deadline=None)
@given(points, tilts, angles, directions)
def test_mug_rule_and_candidates(keypoint, tilt, azimuth, handle_dir):
    handle, container = mug(keypoint, tilted_up(tilt, azimuth), handle_dir)
    base = mug_handle_frame(handle, container)
    assert is_rigid_frame(base)
    np.testing.assert_allclose(base[:3, 2], handle.axis, atol=1e-9)  # z along the handle axis
    assert abs(np.dot(base[:3, 1], container.axis)) < 1e-9  # y ⊥ container axis
    assert abs(np.dot(base[:3, 1], handle.axis)) < 1e-9  # y ⊥ handle axis
    np.testing.assert_allclose(base[:3, 0], -container.axis, atol=1e-9)  # roll fixed
    np.testing.assert_allclose(base[:3, 3], handle.keypoint)

    cands = mug_candidates(handle, container)
    assert len(cands) == 5 * 3 * 2
    np.testing.assert_allclose(cands[0].pose, base, atol=1e-12)
    for c in cands:
        assert is_rigid_frame(c.pose) and is_rigid_frame(c.pre_grasp)
        np.testing.assert_allclose(c.pose[:3, 3], handle.keypoint, atol=1e-9)
        assert abs(np.dot(c.closing, c.approach)) < 1e-9
        # y stays ⊥ the container axis under yaw about it and tilts about y
        assert abs(np.dot(c.closing, container.axis)) < 1e-9
        tilt_deg = c.params["tilt_deg"]
        # tilt measured from the plane ⊥ container axis
        elevation = np.degrees(np.arcsin(np.clip(-np.dot(c.approach, container.axis), -1, 1)))
        assert elevation == pytest.approx(tilt_deg, abs=1e-6)
        if c.params["flipped"]:
            twin = next(
                o
                for o in cands
                if not o.params["flipped"]
                and o.params["yaw_deg"] == c.params["yaw_deg"]
                and o.params["tilt_deg"] == tilt_deg
            )
            np.testing.assert_allclose(c.approach, twin.approach, atol=1e-9)
            np.testing.assert_allclose(c.closing, -twin.closing, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(points, tilts, angles, st.sampled_from([(0.0,), (0.0, 0.03, -0.03)]))
def test_bottle_candidates(keypoint, tilt, azimuth, heights):
    axis = tilted_up(tilt, azimuth)
    container = ACF("container", keypoint, axis)
    cands = bottle_candidates(container, heights=heights)
    assert len(cands) == 8 * len(heights)
    approaches = []
    for c in cands:
        assert is_rigid_frame(c.pose)
        assert abs(np.dot(c.closing, axis)) < 1e-9  # y ⊥ container axis
        assert abs(np.dot(c.approach, axis)) < 1e-9  # z ⊥ container axis
        np.testing.assert_allclose(c.pose[:3, 0], -axis, atol=1e-9)
        np.testing.assert_allclose(c.pose[:3, 3], keypoint + c.params["height"] * axis, atol=1e-9)
        # the approach points at the container axis (toward the keypoint)
        to_axis = keypoint - c.pre_grasp[:3, 3]
        assert np.dot(to_axis, c.approach) > 0
        approaches.append(c.approach)
    a = np.array(approaches[:8])
    angles_between = np.degrees(np.arccos(np.clip(a[1:] @ a[0], -1, 1)))
    assert sorted(np.round(angles_between)) == [45, 45, 90, 90, 135, 135, 180]


def test_upright_bottle_is_grasped_horizontally_from_the_robot_side():
    container = ACF("container", [0.1, 0.0, 0.1], UP)
    first = bottle_candidates(container)[0]
    np.testing.assert_allclose(first.approach, [1, 0, 0], atol=1e-9)
    assert abs(first.closing[2]) < 1e-9
    assert approach_side_cost(first) == pytest.approx(0.0)


@settings(max_examples=60, deadline=None)
@given(points, st.floats(-0.6, 0.6), angles)
def test_spoon_candidates(keypoint, pitch, yaw):
    axis = np.array([np.cos(pitch) * np.cos(yaw), np.cos(pitch) * np.sin(yaw), np.sin(pitch)])
    stir = ACF("stir", keypoint, axis)
    cands = spoon_candidates(stir)
    assert len(cands) == 8 * 3 * 2
    top = cands[0]
    assert top.params == {"rotation_deg": 0.0, "offset": 0.0, "flipped": False}
    twin = cands[1]  # the same pinch with the fingers swapped
    assert twin.params["flipped"] and np.allclose(twin.approach, top.approach)
    np.testing.assert_allclose(twin.closing, -top.closing, atol=1e-9)
    assert top.approach[2] < -0.5  # pointing down
    # z is world-down projected ⊥ the stir axis: the most downward direction ⊥ the axis
    down = np.array([0, 0, -1.0]) - np.dot([0, 0, -1.0], axis) * axis
    np.testing.assert_allclose(top.approach, unit(down), atol=1e-9)
    assert abs(top.closing[2]) < 1e-9  # y horizontal
    for c in cands:
        assert is_rigid_frame(c.pose)
        assert abs(np.dot(c.closing, axis)) < 1e-9  # y ⊥ stir axis
        assert abs(np.dot(c.approach, axis)) < 1e-9
        np.testing.assert_allclose(c.pose[:3, 3], keypoint + c.params["offset"] * axis, atol=1e-9)
        if abs(c.params["rotation_deg"]) < 90:
            assert c.approach[2] < 0
    assert sorted({c.params["offset"] for c in cands}) == [-0.03, 0.0, 0.03]
    assert len({c.params["rotation_deg"] for c in cands}) == 8


@settings(max_examples=40, deadline=None)
@given(points, angles)
def test_turned_spoon_pinches_and_where_the_spoon_squares_up_to(keypoint, yaw):
    axis = np.array([np.cos(yaw), np.sin(yaw), 0.0])  # lying flat
    stir = ACF("stir", keypoint, axis)
    straight = spoon_candidates(stir, rotations=1)  # top-down, offsets 0, +3, -3 cm
    turned = turned_spoon_candidates(stir, turns_deg=(30.0, -30.0))
    assert len(turned) == 3 * 2 * 2
    spoon = ObjectACFs(
        "spoon_0", "spoon", {"stir": stir, "scoop": ACF("scoop", keypoint + 0.08 * axis, UP)}
    )
    for c in turned:
        assert is_rigid_frame(c.pose) and is_rigid_frame(c.settles)
        (twin,) = [
            s
            for s in straight
            if s.params["offset"] == c.params["offset"]
            and s.params["flipped"] == c.params["flipped"]
        ]
        # the same top-down pinch at the same point, turned about its approach
        np.testing.assert_allclose(c.pose[:3, 3], twin.pose[:3, 3], atol=1e-9)
        np.testing.assert_allclose(c.approach, twin.approach, atol=1e-9)
        turn = np.degrees(
            np.arctan2(np.cross(twin.closing, c.closing) @ c.approach, twin.closing @ c.closing)
        )
        assert turn == pytest.approx(c.params["turn_deg"], abs=1e-6)
        # closing on the handle squares it up: the spoon ends where the straight pinch has it
        after = c.object_after_closing(spoon)
        np.testing.assert_allclose(c.settles @ twin.pose, c.pose, atol=1e-9)
        grip = c.pose[:3, 3]
        for part in ("stir", "scoop"):
            before_in_hand = np.linalg.inv(twin.pose) @ np.r_[spoon.part(part).keypoint, 1.0]
            now_in_hand = np.linalg.inv(c.pose) @ np.r_[after.part(part).keypoint, 1.0]
            np.testing.assert_allclose(now_in_hand, before_in_hand, atol=1e-9)
        assert np.linalg.norm(after.part("stir").keypoint - grip) == pytest.approx(
            np.linalg.norm(stir.keypoint - grip), abs=1e-9
        )
    # fallbacks come in sets, the smaller turn first; other parts have none
    sets = fallback_grasp_candidates(spoon)
    assert [sorted({c.params["turn_deg"] for c in s}) for s in sets] == [[-30, 30], [-45, 45]]
    bottle = ObjectACFs("b", "bottle", {"container": ACF("container", keypoint, UP)})
    assert fallback_grasp_candidates(bottle) == []
    assert spoon_candidates(stir)[0].object_after_closing(spoon) is spoon


def test_pre_grasp_backs_off_along_minus_z():
    c = spoon_candidates(ACF("stir", [0.1, 0.0, 0.02], [0, 1, 0]))[0]
    np.testing.assert_allclose(c.pre_grasp[:3, 3], c.pose[:3, 3] + [0, 0, 0.08], atol=1e-9)
    np.testing.assert_allclose(
        pre_grasp(c.pose, 0.05)[:3, 3], c.pose[:3, 3] + [0, 0, 0.05], atol=1e-9
    )


def test_dispatch_and_errors():
    handle = ACF("handle", [0.1, 0.08, 0.08], [0, -1, 0])
    container = ACF("container", [0.1, 0.0, 0.06], UP)
    m = ObjectACFs("mug_0", "mug", {"handle": handle, "container": container})
    assert len(grasp_candidates(m)) == 30
    assert len(grasp_candidates(m, "container")) == 16  # 8 directions x 2 heights
    spoon = ObjectACFs("spoon_0", "spoon", {"stir": ACF("stir", [0.1, 0, 0.02], [1, 0, 0])})
    assert len(grasp_candidates(spoon)) == 48
    with pytest.raises(GraspGeometryError, match="parallel"):
        mug_handle_frame(ACF("handle", [0, 0, 0], UP), container)
    with pytest.raises(GraspGeometryError, match="handle ACF"):
        mug_handle_frame(container, container)
    with pytest.raises(KeyError):
        grasp_candidates(spoon, "handle")


def test_candidates_below_fingertip_clearance_are_raised_straight_up():
    from acfbt.skills.grasping import above_table
    from acfbt.skills.grasping.candidates import FINGERTIP_CLEARANCE

    stir = ACF("stir", [0.0, 0.1, 0.009], [1, 0, 0])  # a handle lying flat on the table
    spoon = ObjectACFs("spoon_0", "spoon", {"stir": stir})
    before = grasp_candidates(spoon)
    after = above_table(before, table_z=0.0)
    assert len(after) == len(before)
    for b, a in zip(before, after, strict=True):
        assert a.pose[2, 3] >= FINGERTIP_CLEARANCE - 1e-12
        np.testing.assert_allclose(a.pose[:3, :3], b.pose[:3, :3])  # same orientation
        np.testing.assert_allclose(a.pose[:2, 3], b.pose[:2, 3])  # straight up only
        np.testing.assert_allclose(a.pre_grasp - a.pose, b.pre_grasp - b.pose, atol=1e-12)
    high = grasp_candidates(
        ObjectACFs("s", "spoon", {"stir": ACF("stir", [0, 0, 0.05], [1, 0, 0])})
    )
    assert all(a is b for a, b in zip(high, above_table(high, 0.0), strict=True))


@pytest.mark.parametrize("name", ["primary", "turned_30", "turned_45"])
def test_a_deeper_grasp_moves_every_pinch_along_its_approach(name):
    """``grasp``'s ``depth``: each candidate the same pinch ``depth`` further along its
    approach axis (a lying handle's middle below its seen top), its back-off with it."""
    from acfbt.skills.grasping import candidate_set

    spoon = ObjectACFs(
        "s", "spoon", {"stir": ACF.from_unnormalised("stir", [0.1, 0.1, 0.02], [1, 0.2, 0.05])}
    )
    at_keypoint = candidate_set(spoon, None, name)
    deeper = candidate_set(spoon, None, name, depth=0.005)
    assert len(deeper) == len(at_keypoint) > 0
    for a, d in zip(at_keypoint, deeper, strict=True):
        np.testing.assert_allclose(d.pose[:3, :3], a.pose[:3, :3], atol=1e-12)
        np.testing.assert_allclose(d.pose[:3, 3], a.pose[:3, 3] + 0.005 * a.pose[:3, 2], atol=1e-12)
        np.testing.assert_allclose(d.pre_grasp - d.pose, a.pre_grasp - a.pose, atol=1e-12)
