"""Scenario "second bowl ghost beside a real one".

One camera sees the bowl confidently; the other sees a second, weaker "bowl" a few
centimetres off, its keypoint under the table top, nearer the robot. The two cannot both be
bowls: their bodies would interpenetrate. Without the rule the ghost is the nearest bowl and
every pour and the stir aim at it; with it the ghost is dropped
(``acfbt.perception.fusion.suppress_interpenetrating``).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.core.robot import ROBOT_BASE
from acfbt.core.vocabulary import Category, PartClass
from acfbt.perception import acfnet
from acfbt.perception.inference import DecodeConfig
from acfbt.skills.world_model import WorldModel, anchor

from .objects import bowl

REAL = [0.03, -0.14, 0.03]
GHOST = [-0.02, -0.12, -0.005]  # 5.4 cm off, under the table top, nearer the robot


class TwoViews:
    """The network's decoded objects per camera (camera frames at the world origin)."""

    views = {"left": [bowl(REAL, 0.94, "left")], "right": [bowl(GHOST, 0.44, "right")]}

    decode = DecodeConfig()  # the network's handles and utensils: no depth fit

    def predict(self, frame, points=None):
        return [], self.views[frame.name]


def seen_by_acfnet() -> list[ObjectACFs]:
    """The shipped estimator's fusion of the two views (its network replaced by them)."""
    estimator = acfnet.ACFNetEstimator.__new__(acfnet.ACFNetEstimator)
    estimator.predictor = TwoViews()
    estimator.merge_radius_m, estimator.min_keypoint_z = 0.03, -0.02
    frames = {n: SimpleNamespace(name=n, cam2world=np.eye(4)) for n in TwoViews.views}
    return estimator.estimate(frames)


def nearest_bowl(seen: list[ObjectACFs]) -> np.ndarray:
    """The keypoint of the bowl ``select: {category: bowl}`` (rule nearest) would pick."""
    world = WorldModel()
    world.update(seen)
    base = np.asarray(ROBOT_BASE)
    bowls = [o for o in world.objects() if o.category == Category.BOWL]
    best = min(bowls, key=lambda o: np.linalg.norm(anchor(o)[:2] - base[:2]))
    return best.part(PartClass.CONTAINER).keypoint


def test_the_ghost_bowl_is_dropped_so_the_real_bowl_is_the_receiver(monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(acfnet, "suppress_interpenetrating", lambda objects: objects)  # the rule off
        assert np.allclose(nearest_bowl(seen_by_acfnet()), GHOST)
    seen = seen_by_acfnet()
    assert len(seen) == 1 and np.allclose(nearest_bowl(seen), REAL)
