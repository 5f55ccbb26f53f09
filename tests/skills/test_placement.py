"""Choosing a place that keeps the other objects' way from the robot free."""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass
from acfbt.skills.placement import blocks, clear_spots, ways_in

BASE = (-0.615, 0.0)


def test_a_spot_in_nobodys_way_is_kept():
    origin = (-0.1, 0.2)
    spot = clear_spots(origin, [(0.05, -0.2), (-0.05, 0.0)], BASE)[0]
    np.testing.assert_allclose(spot, origin)


def test_a_mug_in_front_of_the_bottle_moves_out_of_its_corridor():
    # a drink-serve table where the mug stands between the robot and the bottle
    mug, bottle, bowl, spoon = (-0.092, -0.222), (0.095, -0.229), (-0.013, -0.015), (-0.013, 0.185)
    others = [bottle, bowl, spoon]
    assert blocks(mug, bottle, BASE)
    spots = clear_spots(mug, others, BASE)
    assert spots
    spot = spots[0]
    assert not any(blocks(spot, o, BASE) for o in others)
    assert min(np.linalg.norm(spot - np.asarray(o)) for o in others) >= 0.13
    assert 0.0 < np.linalg.norm(spot - np.asarray(mug)) <= 0.22
    assert 0.35 <= np.linalg.norm(spot - np.asarray(BASE)) <= 0.72


def test_an_object_behind_another_does_not_block_it():
    # the corridor ends at the object: a spot beyond it (seen from the base) is free
    assert not blocks((0.2, 0.0), (0.0, 0.0), BASE)
    assert blocks((-0.2, 0.0), (0.0, 0.0), BASE)


def test_no_spot_when_everything_near_is_taken():
    grid = [(x, y) for x in np.arange(-0.4, 0.3, 0.1) for y in np.arange(-0.4, 0.45, 0.1)]
    assert clear_spots((0.0, 0.0), grid, BASE) == []


def _mug(centre, handle_direction) -> ObjectACFs:
    """A mug standing at ``centre`` (x, y) with its handle 6 cm out toward ``handle_direction``."""
    out = np.array([*handle_direction, 0.0]) / np.linalg.norm(handle_direction)
    body = np.array([*centre, 0.04])
    parts = {
        PartClass.CONTAINER: ACF(PartClass.CONTAINER, body, np.array([0.0, 0.0, 1.0])),
        PartClass.HANDLE: ACF(PartClass.HANDLE, body + 0.06 * out, -out),
    }
    return ObjectACFs("mug_0", Category.MUG, parts)


def test_the_hand_s_spot_beside_a_mug_handle_is_a_way_in():
    mug = _mug((0.08, 0.0), (0.0, -1.0))  # the handle turned sideways
    centre, beside = ways_in(mug, pre_distance=0.08)
    np.testing.assert_allclose(beside, [0.08, -0.14, 0.04])
    np.testing.assert_allclose(centre[:2], [0.08, -0.03])  # the mean of the keypoints
    body = ACF(PartClass.CONTAINER, np.array([-0.05, -0.16, 0.08]), np.array([0.0, 0.0, 1.0]))
    bottle = ObjectACFs("bottle_0", Category.BOTTLE, {PartClass.CONTAINER: body})
    assert len(ways_in(bottle)) == 1


def test_a_bottle_beside_a_mug_handle_is_put_out_of_the_hand_s_way():
    mug = _mug((0.08, 0.0), (0.0, -1.0))
    bottle = (-0.03, -0.15)  # 16 cm from the mug's centre, 11 cm from where the hand stands
    centres_only = clear_spots(bottle, [ways_in(mug)[0]], BASE)
    np.testing.assert_allclose(centres_only[0], bottle)  # without the handle's way: stays
    spot = clear_spots(bottle, ways_in(mug), BASE)[0]
    assert np.linalg.norm(spot - ways_in(mug)[1][:2]) >= 0.13


def test_a_mug_ringed_by_three_corridors_finds_a_spot_past_them():
    # scenario "a mug put back in the bottle's way": the mug in the middle of the table, in
    # the bottle's corridor, with the bowl's and the spoon's corridors fanning out beside it
    mug, bottle, bowl, spoon = (-0.091, -0.012), (0.097, 0.041), (-0.028, 0.221), (0.032, -0.173)
    others = [bottle, bowl, spoon]
    assert blocks(mug, bottle, BASE)
    assert clear_spots(mug, others, BASE, radii=(0.0, 0.06, 0.09, 0.12, 0.15, 0.18, 0.22)) == []
    spot = clear_spots(mug, others, BASE)[0]
    assert not any(blocks(spot, o, BASE) for o in others)
    assert min(np.linalg.norm(spot - np.asarray(o)) for o in others) >= 0.13
    assert 0.22 < np.linalg.norm(spot - np.asarray(mug)) <= 0.34
