"""Scenario "a false handle on a bottle nearer than the mug".

The network names two objects "mug", both with a handle: the mug, and nearer the robot a
bottle (or a bowl) with a handle it does not have, seen less surely than the mug. ``select``
by the nearest takes the bottle, and the hand closes on nothing where its handle should
be. With the rule (``rule: most_confident`` in the YCB grasp-mug tree, whose task has one
mug) the mug is chosen.
"""

from __future__ import annotations

from acfbt.core.vocabulary import Category

from .objects import container
from .selecting import chosen_at, library_select, without

MUG = (0.05, -0.21)
BOTTLE = (-0.18, -0.19)  # nearer the robot
SEEN = [
    container(Category.MUG, [*MUG, 0.035], 0.926, handle=[0.063, -0.277, 0.049], object_id="a"),
    container(Category.MUG, [*BOTTLE, 0.038], 0.919, handle=[-0.209, -0.22, 0.061], object_id="b"),
]


def test_the_mug_is_the_one_seen_surest_not_the_nearest_with_a_false_handle():
    params = library_select("ycb_grasp_mug.yaml")
    assert params["rule"] == "most_confident"
    assert chosen_at(SEEN, [], params) == MUG
    assert chosen_at(SEEN, [], without(params, "rule")) == BOTTLE  # the rule off
