"""Ground-truth ACF geometry of each procedural family, in the object frame."""

import numpy as np
import pytest

from acfbt.tasks.objects import FAMILIES


def _instances(category):
    family = FAMILIES[category]
    rng = np.random.default_rng(3)
    return [
        family.build(family.sample(rng, split)) for split in ("train", "novel") for _ in range(5)
    ]


@pytest.mark.parametrize("category", ["bottle", "bowl", "mug"])
def test_container_axis_points_up_from_the_centre(category):
    for model in _instances(category):
        frame = model.parts["container"]
        np.testing.assert_allclose(frame.axis, [0, 0, 1])
        low, high = model.kit.aabb()
        np.testing.assert_allclose(frame.keypoint[:2], [0, 0], atol=1e-9)
        assert frame.keypoint[2] == pytest.approx((low[2] + high[2]) / 2, abs=0.005)


def test_mug_handle_keypoint_on_handle_and_axis_toward_container():
    for model in _instances("mug"):
        handle = model.parts["handle"]
        assert any(p.contains(handle.keypoint) for p in model.kit.part_primitives("handle"))
        toward = model.parts["container"].keypoint - handle.keypoint
        toward[2] = 0
        assert np.dot(handle.axis, toward / np.linalg.norm(toward)) > 0.99
        # the outer endpoint is on the handle's outer surface
        assert any(p.contains(handle.endpoints[0]) for p in model.kit.part_primitives("handle"))


def test_mug_handle_leaves_room_for_a_finger():
    for model in _instances("mug"):
        assert model.params["handle_gap"] >= 0.024
        assert model.params["handle_span"] >= 0.045


@pytest.mark.parametrize("category", ["spoon", "spatula", "hammer"])
def test_stir_axis_points_from_tail_to_head(category):
    for model in _instances(category):
        stir = model.parts["stir"]
        assert any(p.contains(stir.keypoint) for p in model.kit.part_primitives("stir"))
        low, high = model.kit.aabb()
        # the head is at +x, the tail end at the far -x of the object
        assert stir.endpoints[0][0] == pytest.approx(low[0], abs=1e-6)
        np.testing.assert_allclose(stir.axis, [1, 0, 0], atol=1e-9)
        if "scoop" in model.parts:
            assert np.dot(model.parts["scoop"].keypoint - stir.keypoint, stir.axis) > 0


@pytest.mark.parametrize("category", ["spoon", "spatula"])
def test_scoop_axis_is_the_upward_normal_at_the_concave_centre(category):
    for model in _instances(category):
        scoop = model.parts["scoop"]
        np.testing.assert_allclose(scoop.axis, [0, 0, 1])
        plates = model.kit.part_primitives("scoop")
        top = max(p.center[2] + p.half_size[2] for p in plates[:1])
        assert scoop.keypoint[2] == pytest.approx(top, abs=1e-6)


@pytest.mark.parametrize("category", list(FAMILIES))
def test_novel_range_is_disjoint_from_training(category):
    family = FAMILIES[category]
    rng = np.random.default_rng(0)
    for _ in range(50):
        assert family.space.in_training_box(family.sample(rng, "train"))
        assert not family.space.in_training_box(family.sample(rng, "novel"))


@pytest.mark.parametrize("category", list(FAMILIES))
def test_parts_fit_a_panda_gripper(category):
    """Graspable parts are narrower than the 8 cm opening and thick enough to pinch."""
    for model in _instances(category):
        p = model.params
        if category in ("bottle",):
            assert 2 * (p["radius"] + p["wall"]) < 0.075
        if category == "mug":
            assert 0.008 <= p["bar_width"] <= 0.03
        if category in ("spoon", "spatula", "hammer"):
            assert 0.012 <= p["handle_width"] <= 0.03 and p["handle_thickness"] >= 0.015


def test_same_seed_same_instance():
    family = FAMILIES["mug"]
    a = family.sample(np.random.default_rng(5), "train")
    b = family.sample(np.random.default_rng(5), "train")
    assert a == b
