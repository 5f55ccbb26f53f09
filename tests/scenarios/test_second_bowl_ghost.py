"""Scenario "second bowl ghost beside a real one".

One camera sees the bowl confidently; the other sees a second, weaker "bowl" a few
centimetres off, its keypoint under the table top, nearer the robot. The two cannot both be
bowls: their bodies would interpenetrate. Without the rule the ghost is the nearest bowl and
every pour and the stir aim at it; with it the ghost is dropped
(``acfbt.perception.fusion.suppress_interpenetrating``).
"""

from __future__ import annotations

import numpy as np

from acfbt.perception.acf import ACF, WORLD, ObjectACFs
from acfbt.perception.fusion import (
    MIN_CONTAINER_SEPARATION_M,
    fuse_objects,
    suppress_interpenetrating,
)
from acfbt.perception.vocabulary import Category, PartClass
from acfbt.skills.world_model import WorldModel, anchor
from acfbt.tasks.envs.base import ROBOT_BASE

REAL = [0.03, -0.14, 0.03]
GHOST = [-0.02, -0.12, -0.005]  # 5.4 cm off, under the table top, nearer the robot


def _bowl(object_id: str, keypoint, confidence: float) -> ObjectACFs:
    part = ACF.from_unnormalised(
        PartClass.CONTAINER,
        np.asarray(keypoint, float),
        [0, 0, 1.0],
        confidence=confidence,
        frame=WORLD,
    )
    return ObjectACFs(object_id, Category.BOWL, {PartClass.CONTAINER: part}, confidence=confidence)


def nearest_bowl(rule_on: bool) -> np.ndarray:
    """The keypoint of the bowl ``select: {category: bowl}`` (rule nearest) would pick."""
    views = [_bowl("view0", REAL, 0.94), _bowl("view1", GHOST, 0.44)]
    fused = fuse_objects(views)
    seen = suppress_interpenetrating(fused, MIN_CONTAINER_SEPARATION_M if rule_on else {})
    world = WorldModel()
    world.update(seen)
    base = np.asarray(ROBOT_BASE)
    bowls = [o for o in world.objects() if o.category == Category.BOWL]
    best = min(bowls, key=lambda o: np.linalg.norm(anchor(o)[:2] - base[:2]))
    return best.part(PartClass.CONTAINER).keypoint


def test_the_ghost_bowl_is_dropped_so_the_real_bowl_is_the_receiver():
    assert np.allclose(nearest_bowl(rule_on=False), GHOST)  # without the rule: the ghost
    assert np.allclose(nearest_bowl(rule_on=True), REAL)
