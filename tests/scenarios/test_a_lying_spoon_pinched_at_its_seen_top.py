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

from .runs import ended, run_library_rule

SEED = 1  # a development seed where it happens
RULE = "held_box: seen, depth: 0.005}"
CUT = "held_box: seen}"


def _stir(pool, tmp_path: Path, rule_on: bool):
    """The library tree with acfnet-general, with the rule or without it: the result and
    what the stir said."""
    acfnet = (("perception: oracle", "perception: acfnet-general"),)
    run = run_library_rule(pool, tmp_path, "ycb_stir.yaml", RULE, CUT, rule_on, SEED, 60.0, acfnet)
    return run[0], ended(run[1], "stir")


@pytest.mark.slow
def test_the_spoon_pinched_round_its_middle_stays_in_the_hand(pool, tmp_path):
    result, stirs = _stir(pool, tmp_path, rule_on=False)
    assert stirs and "the spoon slipped from the hand during" in stirs[-1], stirs
    assert not result.task_success

    result, stirs = _stir(pool, tmp_path, rule_on=True)
    assert stirs and stirs[-1].startswith("stirred in"), stirs
    stirred = next(g for g in result.goal if g["predicate"] == "stirred")
    assert stirred["ok"], textwrap.shorten(result.reason, 300)
