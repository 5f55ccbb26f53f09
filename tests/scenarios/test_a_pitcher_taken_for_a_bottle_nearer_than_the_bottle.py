"""Scenario "a pitcher taken for a bottle nearer than the bottle".

The network names two objects "bottle": the bottle, and the pitcher beside the robot (its
wide body and closed top read as one). ``select`` takes the nearest, the pitcher, and every
grasp of it is refused: the depth points show it wider than the open hand every way round.
With the rule (``select: {max_width: 0.08}`` in the YCB grasp-bottle tree) a "bottle" seen
wider than the hand across each of its grasps is not chosen, and the bottle is.
"""

from __future__ import annotations

import re
from types import SimpleNamespace

import numpy as np
from py_trees.common import Status

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.robot import ROBOT_BASE
from acfbt.core.vocabulary import Category, PartClass
from acfbt.skills.builtin.perceive import Select
from acfbt.skills.testing import DictPorts
from acfbt.skills.world_model import WorldModel

BOTTLE = (0.05, -0.15)  # the oval bottle, 9.6 x 5.8 cm, farther from the robot
PITCHER = (-0.17, 0.05)  # the pitcher, about 14 cm across, nearer


def _body(centre, a: float, b: float, top: float, n: int = 360) -> np.ndarray:
    """Points on an upright elliptic cylinder's side (half axes ``a`` on x, ``b`` on y)."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rings = [
        np.stack([centre[0] + a * np.cos(t), centre[1] + b * np.sin(t), np.full(n, z)], axis=1)
        for z in np.arange(0.005, top, 0.004)
    ]
    return np.concatenate(rings)


def _bottle(object_id: str, centre, height: float, confidence: float) -> ObjectACFs:
    part = ACF.from_unnormalised(
        PartClass.CONTAINER, np.array([*centre, height]), [0, 0, 1.0], confidence=confidence
    )
    return ObjectACFs(object_id, Category.BOTTLE, {PartClass.CONTAINER: part}, confidence)


def _select(**params) -> tuple[Status, str, str | None]:
    """``select: {category: bottle}`` on the two detections and the cameras' points of the
    two bodies: (status, feedback, the chosen object's id)."""
    world = WorldModel()
    world.update([_bottle("a", BOTTLE, 0.085, 0.93), _bottle("b", PITCHER, 0.13, 0.91)])
    points = [_body(BOTTLE, 0.048, 0.029, 0.19), _body(PITCHER, 0.07, 0.07, 0.24)]
    robot = SimpleNamespace(
        held=None, base_position=np.asarray(ROBOT_BASE), camera_points=points, table_top_z=0.0
    )
    ports = DictPorts()
    skill = Select(
        name="select",
        params={"category": "bottle", "as": "bottle", **params},
        context=SimpleNamespace(world=world, robot=robot),
        ports=ports,
    )
    skill.tick_once()
    chosen = None
    if skill.status == Status.SUCCESS:
        chosen = world.get(ports.read("bottle")).part(PartClass.CONTAINER).keypoint
        chosen = "bottle" if np.allclose(chosen[:2], BOTTLE) else "pitcher"
    return skill.status, skill.feedback_message, chosen


def test_the_pitcher_is_not_chosen_for_the_bottle_where_the_hand_cannot_close_around_it():
    status, _, chosen = _select()  # the rule off: the nearest "bottle"
    assert status == Status.SUCCESS and chosen == "pitcher"
    status, _, chosen = _select(max_width=0.08)
    assert status == Status.SUCCESS and chosen == "bottle"


def test_where_every_bottle_is_wider_than_the_hand_select_says_how_wide_each_was_seen():
    status, feedback, _ = _select(max_width=0.05)
    assert status == Status.FAILURE
    assert "no bottle seen at most 5.0 cm across" in feedback
    widths = sorted(float(w) for w in re.findall(r"bottle_\d (\d+\.\d) cm", feedback))
    assert len(widths) == 2
    assert 5.8 <= widths[0] <= 6.2  # the bottle near its narrow side (grasps 45 deg apart)
    assert widths[1] == 14.0  # the pitcher, every way round
