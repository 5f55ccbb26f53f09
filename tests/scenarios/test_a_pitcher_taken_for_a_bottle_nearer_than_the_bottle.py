"""Scenario "a pitcher taken for a bottle nearer than the bottle".

The network names two objects "bottle": the bottle, and the pitcher beside the robot (its
wide body and closed top read as one). ``select`` takes the nearest, the pitcher, and every
grasp of it is refused: the depth points show it wider than the open hand every way round.
With the rule (``select: {max_width: 0.08}`` in the YCB grasp-bottle tree) a "bottle" seen
wider than the hand across each of its grasps is not chosen, and the bottle is.
"""

from __future__ import annotations

import re

from py_trees.common import Status

from acfbt.core.vocabulary import Category

from .objects import body_points, container
from .selecting import chosen_at, library_select, run_select, without

BOTTLE = (0.05, -0.15)  # the oval bottle, 9.6 x 5.8 cm, farther from the robot
PITCHER = (-0.17, 0.05)  # the pitcher, about 14 cm across, nearer
SEEN = [
    container(Category.BOTTLE, [*BOTTLE, 0.085], 0.93, object_id="a"),
    container(Category.BOTTLE, [*PITCHER, 0.13], 0.91, object_id="b"),
]
POINTS = [body_points(BOTTLE, 0.048, 0.029, 0.19), body_points(PITCHER, 0.07, 0.07, 0.24)]


def test_the_pitcher_is_not_chosen_for_the_bottle_where_the_hand_cannot_close_around_it():
    params = library_select("ycb_grasp_bottle.yaml")
    assert params["max_width"] == 0.08
    assert chosen_at(SEEN, POINTS, params) == BOTTLE
    assert chosen_at(SEEN, POINTS, without(params, "max_width")) == PITCHER  # the rule off


def test_where_every_bottle_is_wider_than_the_hand_select_says_how_wide_each_was_seen():
    params = {**library_select("ycb_grasp_bottle.yaml"), "max_width": 0.05}
    status, feedback, _ = run_select(SEEN, POINTS, params)
    assert status == Status.FAILURE
    assert "no bottle seen at most 5.0 cm across" in feedback
    widths = sorted(float(w) for w in re.findall(r"bottle_\d (\d+\.\d) cm", feedback))
    assert len(widths) == 2
    assert 5.8 <= widths[0] <= 6.2  # the bottle near its narrow side (grasps 45 deg apart)
    assert widths[1] == 14.0  # the pitcher, every way round
