"""Scenario "a spatula taken for a spoon and its head for a bowl".

Beside the spoon and the bowl lies a spatula, nearer the robot. The network names it a
spoon, less surely than the spoon, and its flat head a bowl, less surely than the bowl.
``select`` by the nearest takes both: the tree stirs the spatula's own head with the
spatula, and the spoon never comes near the bowl. With the rule (``rule: most_confident``
on both selects of the YCB stir tree, whose task has one bowl and one spoon) the bowl and
the spoon are chosen.
"""

from __future__ import annotations

from acfbt.core.vocabulary import Category

from .objects import container, utensil
from .selecting import chosen_at, library_selects, without

BOWL, SPOON = (0.05, -0.09), (0.1, 0.17)
SPATULA_HEAD, SPATULA = (-0.07, -0.29), (-0.14, -0.17)  # both nearer the robot


SEEN = [
    container(Category.BOWL, [*BOWL, 0.023], 0.92, object_id="a"),
    container(Category.BOWL, [*SPATULA_HEAD, 0.007], 0.79, object_id="b"),
    utensil(SPOON, (0.1, 0.27), 0.84, object_id="c"),
    utensil(SPATULA, SPATULA_HEAD, 0.74, object_id="d"),
]


def test_the_stir_takes_the_spoon_and_the_bowl_not_the_spatula_and_its_head():
    receiver, spoon = library_selects("ycb_stir.yaml")
    assert receiver["rule"] == spoon["rule"] == "most_confident"
    assert chosen_at(SEEN, [], receiver) == BOWL and chosen_at(SEEN, [], spoon) == SPOON
    nearest = [without(p, "rule") for p in (receiver, spoon)]
    assert [chosen_at(SEEN, [], p) for p in nearest] == [SPATULA_HEAD, SPATULA]  # rule off
