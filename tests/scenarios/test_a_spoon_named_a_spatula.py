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

from acfbt.core.vocabulary import Category, PartClass

from .objects import lying_utensil_points, utensil_between
from .selecting import chosen_at, library_select_as, run_select, without

SPOON_TAIL, SPOON_TIP = (0.0, 0.05), (0.0, 0.25)
SPATULA_TAIL, SPATULA_TIP = (-0.15, -0.05), (-0.15, -0.36)


SEEN = [
    utensil_between(SPOON_TAIL, SPOON_TIP, 0.57, Category.SPATULA, "spoon"),
    utensil_between(SPATULA_TAIL, SPATULA_TIP, 0.79, Category.SPOON, "spatula"),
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
