"""Scenario "a spatula's blade taken for a spoon's bowl".

Beside the spoon lies a spatula, its handle and blade seen from above. The network names
both spoons and is surer of the spatula: ``select`` by the most confident takes it, and
the tree stirs with the spatula while the spoon stays on the table. With the rule
(``max_width`` on the select of the YCB stir and spoon-grasp trees: a spoon's bowl is at
most 6 cm across, the spatula's blade 8 cm) the spoon is chosen.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from acfbt.core.vocabulary import PartClass

from .objects import lying_utensil_points, utensil_between
from .selecting import chosen_at, library_select_as, run_select, without

SPOON_TAIL, SPOON_TIP = (0.0, 0.05), (0.0, 0.25)
SPATULA_TAIL, SPATULA_TIP = (-0.15, -0.05), (-0.15, -0.36)


SEEN = [
    utensil_between(SPOON_TAIL, SPOON_TIP, 0.87, object_id="spoon"),
    utensil_between(SPATULA_TAIL, SPATULA_TIP, 0.9, object_id="spatula"),
]
POINTS = [
    lying_utensil_points(SPOON_TAIL, SPOON_TIP, 0.6, 0.016, 0.042),
    lying_utensil_points(SPATULA_TAIL, SPATULA_TIP, 0.6, 0.025, 0.084),
]


TREES = ["ycb_stir.yaml", "ycb_grasp_spoon.yaml"]


@pytest.mark.parametrize("tree", TREES)
def test_the_tree_takes_the_spoon_not_the_wider_spatula(tree):
    spoon = library_select_as(tree, "spoon")
    assert spoon["as"] == "spoon" and spoon["max_width"] <= 0.06
    spoon_stir = tuple(np.round(SEEN[0].part(PartClass.STIR).keypoint[:2], 3))
    spatula_stir = tuple(np.round(SEEN[1].part(PartClass.STIR).keypoint[:2], 3))
    assert chosen_at(SEEN, POINTS, spoon) == spoon_stir
    assert chosen_at(SEEN, POINTS, without(spoon, "max_width")) == spatula_stir  # rule off


@pytest.mark.parametrize("tree", TREES)
def test_the_spatula_alone_is_no_spoon_and_the_failure_says_how_wide_it_was_seen(tree):
    status, feedback, _ = run_select(SEEN[1:], POINTS[1:], library_select_as(tree, "spoon"))
    assert status.name == "FAILURE"
    assert re.search(r"seen at most 6\.0 cm across \(\w+ 8\.\d cm\)", feedback), feedback
