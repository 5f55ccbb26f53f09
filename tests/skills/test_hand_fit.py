"""A bottle's grasps as its depth points show it: not across a body wider than the open
hand, and backed off where the body reaches deeper toward the palm than the pads allow
(an oval bottle fits one way; procedural bottles are round and narrow)."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF
from acfbt.core.vocabulary import PartClass
from acfbt.skills.grasping import (
    HAND_OPENING,
    PALM_CLEARANCE,
    bottle_candidates,
    fitting_hand,
    seen_extents,
)

CENTRE = np.array(
    [0.1, 0.0, 0.08]
)  # straight ahead of the robot base: approaches 45 deg apart from x


def _oval(a: float, b: float, n: int = 720) -> np.ndarray:
    """Surface points of an upright elliptic cylinder (half axes ``a`` on x, ``b`` on y)
    about CENTRE, from z 0.05 to 0.11."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rings = [
        np.stack([a * np.cos(t), b * np.sin(t), np.full(n, z)], axis=1)
        for z in np.arange(0.05, 0.11, 0.002)
    ]
    return np.concatenate(rings) + [CENTRE[0], CENTRE[1], 0.0]


def _candidates():
    container = ACF(PartClass.CONTAINER, CENTRE, np.array([0.0, 0.0, 1.0]))
    return bottle_candidates(container, heights=(0.0,))


def _closing(cand) -> np.ndarray:
    return np.abs(cand.pose[:3, 1][:2])


def test_the_width_and_depth_seen_are_the_body_across_the_fingers_and_along_the_approach():
    points = _oval(0.048, 0.027)
    checked = 0
    for cand in _candidates():
        width, depth = seen_extents(cand, points)
        if _closing(cand)[0] > 0.99:  # fingers closing along x: across the long side
            assert width == pytest.approx(0.096, abs=0.002)
            assert depth == pytest.approx(0.027, abs=0.002)
            checked += 1
        elif _closing(cand)[1] > 0.99:
            assert width == pytest.approx(0.054, abs=0.002)
            assert depth == pytest.approx(0.048, abs=0.002)
            checked += 1
    assert checked == 4


def test_only_the_grasps_that_fit_the_hand_are_kept_and_a_deep_body_is_grasped_nearer():
    points = _oval(0.048, 0.027)
    candidates = _candidates()
    fits, wide = fitting_hand(candidates, points)
    assert wide and all(w > HAND_OPENING for _, w in wide)
    assert all(_closing(c)[1] < 0.99 for c, _ in wide)  # none across the narrow side
    assert any(_closing(c)[0] > 0.99 for c, _ in wide)  # the long side across is dropped
    assert len(fits) + len(wide) == len(candidates)
    kept = {c.params["around_deg"]: c for c in candidates}
    for cand in fits:
        width, depth = seen_extents(kept[cand.params["around_deg"]], points)
        assert width <= HAND_OPENING
        back = cand.params.get("backed_off", 0.0)
        assert back == pytest.approx(max(0.0, depth - PALM_CLEARANCE), abs=1e-9)
        assert ("backed off" in cand.label) == (back > 0)
    assert any(c.params.get("backed_off", 0) > 0.005 for c in fits)  # across y: 4.8 cm deep


def test_a_round_narrow_bottle_keeps_every_grasp_as_it_was():
    points = _oval(0.03, 0.03)
    before = _candidates()
    fits, wide = fitting_hand(before, points)
    assert not wide and len(fits) == len(before)
    assert all(np.array_equal(a.pose, b.pose) for a, b in zip(fits, before))


def test_a_neighbour_beyond_a_gap_is_not_the_bottle_and_nothing_seen_keeps_a_grasp():
    body = _oval(0.03, 0.03)
    neighbour = _oval(0.01, 0.01) + [0.0, 0.052, 0.0]  # 1.2 cm off the body along +y
    fits, wide = fitting_hand(_candidates(), np.concatenate([body, neighbour]))
    assert not wide and len(fits) == 8
    fits, wide = fitting_hand(_candidates(), np.zeros((0, 3)))
    assert not wide and len(fits) == 8
