"""Scenario "a lying spoon pinched at its seen top".

The scanned spoon lies on the table, its handle arched over it. The depth points see the
top of the handle, and the stir keypoint fitted to them (``utensils: depth``) sits there,
about 4 mm above the handle's middle, where the scan's own frame has it. Pinched top-down
at that keypoint, the pads close round the handle's upper edge; as ``stir`` turns the
spoon head-down above the bowl it turns in the pads and slips out. With the rule (the YCB
stir tree's grasp at ``depth: 0.005``: the pinch half a handle's thickness lower, round
its middle) it stays in the hand and the bowl is stirred.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from .drink_serve import LIBRARY
from .runs import ended, run_traced

SEED = 1  # a development seed where it happens
RULE = "held_box: seen, depth: 0.005}"
CUT = "held_box: seen}"


def _stir(pool, tmp_path: Path, rule_on: bool):
    """The library tree with acfnet-general, with the rule or without it: the result and
    what the stir said."""
    tree = (LIBRARY / "ycb_stir.yaml").read_text()
    assert RULE in tree
    if not rule_on:
        tree = tree.replace(RULE, CUT)
    tree = tree.replace("perception: oracle", "perception: acfnet-general")
    tree = tree.replace("include: [common.yaml]", "include: [acfbt:common.yaml]")
    path = tmp_path / ("with" if rule_on else "without") / "stir.yaml"
    result, nodes = run_traced(pool, path, tree, SEED, 60.0)
    return result, ended(nodes, "stir")


@pytest.mark.slow
def test_the_spoon_pinched_round_its_middle_stays_in_the_hand(pool, tmp_path):
    result, stirs = _stir(pool, tmp_path, rule_on=False)
    assert stirs and "the spoon slipped from the hand during" in stirs[-1], stirs
    assert not result.task_success

    result, stirs = _stir(pool, tmp_path, rule_on=True)
    assert stirs and stirs[-1].startswith("stirred in"), stirs
    stirred = next(g for g in result.goal if g["predicate"] == "stirred")
    assert stirred["ok"], textwrap.shorten(result.reason, 300)
