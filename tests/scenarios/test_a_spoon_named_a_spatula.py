"""Scenario "a spoon named a spatula".

The spoon and the spatula lie on the table, both seen from above. The network names them
the wrong way round: the spoon a spatula, the spatula a spoon. ``select`` by the category
spoon takes the spatula, and the tree stirs with it while the spoon stays on the table
(or, with the width rule alone, finds no spoon). With the rule (the YCB stir tree's
select by the affordance scoop, whatever the utensil is named, at most 6 cm across; the
spoon-grasp tree's too) the spoon is chosen.
"""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass

from .objects import lying_utensil_points
from .selecting import chosen_at, library_select_as, run_select, without

SPOON_TAIL, SPOON_TIP = (0.0, 0.05), (0.0, 0.25)
SPATULA_TAIL, SPATULA_TIP = (-0.15, -0.05), (-0.15, -0.36)


def _seen(tail, tip, category: Category, confidence: float, object_id: str) -> ObjectACFs:
    """A utensil as the network names it: the stir keypoint mid-handle, the scoop mid-head
    (its head past 60 % of its length), 2 cm above the table."""
    tail, tip = np.asarray(tail), np.asarray(tip)
    parts = {
        PartClass.STIR: ACF.from_unnormalised(
            PartClass.STIR,
            [*(tail + 0.3 * (tip - tail)), 0.02],
            [*(tip - tail), 0.0],
            confidence=confidence,
        ),
        PartClass.SCOOP: ACF(PartClass.SCOOP, [*(tail + 0.8 * (tip - tail)), 0.02], [0, 0, 1.0]),
    }
    return ObjectACFs(object_id, category, parts, confidence=confidence)


SEEN = [
    _seen(SPOON_TAIL, SPOON_TIP, Category.SPATULA, 0.57, "spoon"),
    _seen(SPATULA_TAIL, SPATULA_TIP, Category.SPOON, 0.79, "spatula"),
]
POINTS = [
    lying_utensil_points(SPOON_TAIL, SPOON_TIP, 0.6, 0.016, 0.042),
    lying_utensil_points(SPATULA_TAIL, SPATULA_TIP, 0.6, 0.025, 0.084),
]
SPOON_STIR = tuple(np.round(SEEN[0].part(PartClass.STIR).keypoint[:2], 3))
SPATULA_STIR = tuple(np.round(SEEN[1].part(PartClass.STIR).keypoint[:2], 3))


@pytest.mark.parametrize("tree", ["ycb_stir.yaml", "ycb_grasp_spoon.yaml"])
def test_the_tree_takes_the_narrow_utensil_with_a_scoop_whatever_it_is_named(tree):
    spoon = library_select_as(tree, "spoon")
    assert spoon["affordance"] == "scoop" and "category" not in spoon
    assert chosen_at(SEEN, POINTS, spoon) == SPOON_STIR
    by_name = {**without(spoon, "affordance"), "category": "spoon"}  # rule off
    status, feedback, _ = run_select(SEEN, POINTS, by_name)
    assert status.name == "FAILURE" and "no spoon seen at most 6.0 cm across" in feedback
    assert chosen_at(SEEN, POINTS, without(by_name, "max_width")) == SPATULA_STIR
