"""The world model keeps object ids stable across re-detections."""

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.skills.world_model import WorldModel


def _mug(x, y, oid="det", confidence=1.0):
    return ObjectACFs(
        oid,
        "mug",
        {
            "container": ACF("container", [x, y, 0.05], [0, 0, 1]),
            "handle": ACF("handle", [x + 0.05, y, 0.05], [-1, 0, 0]),
        },
        confidence=confidence,
    )


def test_redetection_keeps_ids_and_refreshes_frames():
    world = WorldModel()
    first = world.update([_mug(0.0, 0.0), _mug(0.2, 0.1)])
    ref = world.ref(first[0])
    # the same two mugs, listed in the other order and slightly moved
    second = world.update([_mug(0.21, 0.1), _mug(0.01, 0.0)])
    assert second == [first[1], first[0]]
    np.testing.assert_allclose(world.get(ref).part("container").keypoint, [0.01, 0.0, 0.05])


def test_a_new_object_gets_a_new_id_and_far_moves_are_new_objects():
    world = WorldModel()
    (a,) = world.update([_mug(0.0, 0.0)])
    ids = world.update([_mug(0.0, 0.0), _mug(0.3, 0.0)])
    assert ids[0] == a and ids[1] != a
    (b,) = world.update([_mug(0.15, 0.0)])  # 15 cm away from both: a different object
    assert b not in (a, ids[1])


def test_held_object_is_not_overwritten():
    world = WorldModel()
    (a,) = world.update([_mug(0.0, 0.0)])
    world.update([_mug(0.005, 0.0)], keep={a})
    np.testing.assert_allclose(world.get(a).part("container").keypoint, [0.0, 0.0, 0.05])


def test_a_less_confident_redetection_of_an_unmoved_object_keeps_the_surer_frames():
    world = WorldModel()
    (a,) = world.update([_mug(0.0, 0.0, confidence=0.94)])
    unsure = _mug(0.02, 0.0, confidence=0.81)  # 2 cm off: the same, unmoved mug, less sure
    assert world.update([unsure]) == [a]
    np.testing.assert_allclose(world.get(a).part("container").keypoint, [0.0, 0.0, 0.05])
    moved = _mug(0.05, 0.0, confidence=0.5)  # 5 cm away: it moved; the fresh frames win
    assert world.update([moved]) == [a]
    np.testing.assert_allclose(world.get(a).part("container").keypoint, [0.05, 0.0, 0.05])
    world.update([_mug(0.06, 0.0, confidence=0.9)])  # unmoved but surer: it wins
    np.testing.assert_allclose(world.get(a).part("container").keypoint, [0.06, 0.0, 0.05])
