"""Scenario "a spoon pinched near its tail twists out as it is turned head-down".

In the YCB drink serve both pours are done and the scanned spoon is taken for the stir.
Pinched top-down near its tail first (``hold: end``: 3 cm from the handle's middle toward
its tail, the head 10 cm out from the pads), the scan's tapered, rounded handle touches each
flat pad at one corner only. As ``stir`` turns it head-down above the bowl the spoon turns
in the pads, twists out of them and falls on the table. With the rule (the YCB trees take
the spoon by any of its pinches, ``hold`` left at ``any``: here nearer its middle and its
heavy head) it stays in the hand and the bowl is stirred.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from .runs import ended, run_library_rule

SEED = 73  # a development seed where it happens
RULE = 'with: {object: "{spoon}", part: stir, held_box: seen}'
CUT = 'with: {object: "{spoon}", part: stir, hold: end, held_box: seen}'


def _serve(pool, tmp_path: Path, rule_on: bool):
    """The library tree, with the rule or without it: the result and what the stir said."""
    run = run_library_rule(pool, tmp_path, "ycb_drink_serve.yaml", RULE, CUT, rule_on, SEED, 120.0)
    return run[0], ended(run[1], "stir")


@pytest.mark.slow
def test_the_spoon_taken_nearer_its_middle_stays_in_the_hand(pool, tmp_path):
    result, stirs = _serve(pool, tmp_path, rule_on=False)
    slipped = "the spoon slipped from the hand during 'bring the spoon head-down"
    assert stirs and slipped in stirs[-1], stirs
    assert not result.task_success

    result, stirs = _serve(pool, tmp_path, rule_on=True)
    assert stirs and stirs[-1].startswith("stirred in"), stirs
    stirred = next(g for g in result.goal if g["predicate"] == "stirred")
    assert stirred["ok"], textwrap.shorten(result.reason, 300)
