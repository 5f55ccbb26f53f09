"""Scenario "a handleless cup taken for a mug nearer than the mug".

The network names two objects "mug": the mug with its handle seen, and, nearer the robot,
a cup (or a spatula's head) seen without a handle, and more surely than the mug.
``select`` takes the nearest (or the surest), and the grasp by the handle fails: the
object has no handle part. With the rule (``select: {affordance: handle}`` in the YCB
grasp-mug tree) only a mug seen with a handle is chosen.
"""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from acfbt.core.vocabulary import Category, PartClass

from .objects import body_points, container
from .selecting import library_select, run_select

MUG = (0.05, 0.10)
CUP = (-0.2, 0.2)  # nearer the robot
SEEN = [
    container(Category.MUG, [*MUG, 0.04], 0.89, handle=[0.05, 0.165, 0.045], object_id="a"),
    container(Category.MUG, [*CUP, 0.04], 0.95, object_id="b"),  # seen surer than the mug
]
POINTS = [body_points(MUG, 0.04, 0.04, 0.08), body_points(CUP, 0.04, 0.04, 0.08)]


def _chosen(params: dict) -> str:
    status, feedback, obj = run_select(SEEN, POINTS, params)
    assert status == Status.SUCCESS, feedback
    return "mug" if np.allclose(obj.part(PartClass.CONTAINER).keypoint[:2], MUG) else "cup"


def test_the_mug_taken_by_its_handle_is_one_seen_with_a_handle():
    params = library_select("ycb_grasp_mug.yaml")
    assert params["affordance"] == "handle"
    assert _chosen(params) == "mug"
    assert _chosen({k: v for k, v in params.items() if k != "affordance"}) == "cup"  # rule off
