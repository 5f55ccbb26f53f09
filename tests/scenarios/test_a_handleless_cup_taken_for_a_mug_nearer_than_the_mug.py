"""Scenario "a handleless cup taken for a mug nearer than the mug".

The network names two objects "mug": the mug with its handle seen, and, nearer the robot,
a cup (or a spatula's head) seen without a handle, and more surely than the mug.
``select`` takes the nearest (or the surest), and the grasp by the handle fails: the
object has no handle part. With the rule (``select: {affordance: handle}`` in the YCB
grasp-mug tree) only a mug seen with a handle is chosen.
"""

from __future__ import annotations

from acfbt.core.vocabulary import Category

from .objects import body_points, container
from .selecting import chosen_at, library_select, without

MUG = (0.05, 0.10)
CUP = (-0.2, 0.2)  # nearer the robot
SEEN = [
    container(Category.MUG, [*MUG, 0.04], 0.89, handle=[0.05, 0.165, 0.045], object_id="a"),
    container(Category.MUG, [*CUP, 0.04], 0.95, object_id="b"),  # seen surer than the mug
]
POINTS = [body_points(MUG, 0.04, 0.04, 0.08), body_points(CUP, 0.04, 0.04, 0.08)]


def test_the_mug_taken_by_its_handle_is_one_seen_with_a_handle():
    params = library_select("ycb_grasp_mug.yaml")
    assert params["affordance"] == "handle"
    assert chosen_at(SEEN, POINTS, params) == MUG
    assert chosen_at(SEEN, POINTS, without(params, "affordance")) == CUP  # the rule off
