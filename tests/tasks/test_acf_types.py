import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs, camera_to_world, check_transform, world_to_camera
from acfbt.core.vocabulary import (
    OBJECT_PARTS,
    PART_ACTIONS,
    Action,
    Category,
    PartClass,
    category_from_parts,
)


def test_tables_follow_the_paper():
    assert OBJECT_PARTS[Category.MUG] == (PartClass.CONTAINER, PartClass.HANDLE)
    assert set(OBJECT_PARTS[Category.SPOON]) == {PartClass.STIR, PartClass.SCOOP}
    assert OBJECT_PARTS[Category.HAMMER] == (PartClass.STIR,)
    assert Action.POUR in PART_ACTIONS[PartClass.CONTAINER]
    assert PART_ACTIONS[PartClass.SCOOP] == (Action.SCOOP,)
    assert set(category_from_parts({PartClass.CONTAINER})) == {Category.BOTTLE, Category.BOWL}


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"part": "lid", "keypoint": [0, 0, 0], "axis": [0, 0, 1]}, "unknown part class 'lid'"),
        ({"part": "handle", "keypoint": [0, np.nan, 0], "axis": [0, 0, 1]}, "must be finite"),
        ({"part": "handle", "keypoint": [0, 0], "axis": [0, 0, 1]}, "must be a 3-vector"),
        ({"part": "handle", "keypoint": [0, 0, 0], "axis": [0, 0, 2]}, "unit vector"),
        (
            {"part": "handle", "keypoint": [0, 0, 0], "axis": [0, 0, 1], "confidence": 1.5},
            "confidence",
        ),
    ],
)
def test_acf_validates_on_construction(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ACF(**kwargs)


def test_object_acfs_rejects_unknown_category_and_mismatched_parts():
    with pytest.raises(ValueError, match="unknown object category 'cup'"):
        ObjectACFs("a", "cup")
    acf = ACF("handle", [0, 0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="holds an ACF of handle"):
        ObjectACFs("a", "mug", {"container": acf})
    obj = ObjectACFs("a", "mug", {"handle": acf})
    with pytest.raises(KeyError, match="has no container part; it has: handle"):
        obj.part("container")


def test_camera_world_round_trip():
    rng = np.random.default_rng(0)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    cam2world = np.eye(4)
    cam2world[:3, :3], cam2world[:3, 3] = q, [0.3, -0.2, 0.5]
    world = [ObjectACFs("m", "mug", {"container": ACF("container", [0.1, 0.0, 0.05], [0, 0, 1])})]
    cam = world_to_camera(world, cam2world, "left")
    assert cam[0].frame == "left"
    back = camera_to_world(cam, cam2world)
    np.testing.assert_allclose(back[0].part("container").keypoint, [0.1, 0.0, 0.05], atol=1e-12)
    np.testing.assert_allclose(back[0].part("container").axis, [0, 0, 1], atol=1e-12)


def test_check_transform_rejects_reflections():
    m = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="reflection"):
        check_transform("T", m)
    with pytest.raises(ValueError, match="4x4"):
        check_transform("T", np.eye(3))
