"""Scenario "a bottle pinched above its centre of mass turns in the pads as it tilts".

In the YCB drink serve the mug is poured and the mustard bottle taken across its narrow
side, 3 cm above its keypoint, its liquid and heavy floor well below the pads. Where the
hand keeps the turn it had at the grasp on the way to the pouring pose, the tilt's axis
lies close to the fingers' closing direction: the bottle's weight then turns it about the
pads, which only friction on their small contacts resists, and within a second of the
tilt starting it turns in the hand and falls out, spilling what it held. With the rule
(the YCB drink serve's bottle pour, ``tilt_about: pads``) the hand turns on the way so the
tilt's axis lies across the closing direction, the pads' width holds the weight's turn,
and the bottle is poured.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from acfbt.skills.builtin.pour import HAND_TURNS, hand_turns

from .drink_serve import LIBRARY
from .runs import ended, run_traced

SEED = 85  # a development seed where it happens
RULE = 'with: {category: bottle, receiver: "{receiver}", tilt_about: pads}'
CUT = 'with: {category: bottle, receiver: "{receiver}"}'


def test_the_turns_that_tilt_across_the_closing_direction_come_first():
    tcp = np.eye(4)  # fingers closing along world y
    beside = np.array([-1.0, 0.0, 0.0])  # pouring from the receiver's -x side: tilt about y
    assert hand_turns(tcp, beside, "any") == list(HAND_TURNS)
    turns = hand_turns(tcp, beside, "pads")
    assert sorted(turns) == sorted(HAND_TURNS)
    assert abs(turns[0]) == pytest.approx(np.pi / 2)  # closing direction turned across y
    assert turns[-1] == 0.0  # closing along the tilt's axis: last
    beside = np.array([0.0, 1.0, 0.0])  # tilt about x: the hand's own turn is across it
    assert hand_turns(tcp, beside, "pads")[0] == 0.0


def _serve(pool, tmp_path: Path, rule_on: bool):
    """The library tree, with the rule or without it: the result and what the pours said."""
    tree = (LIBRARY / "ycb_drink_serve.yaml").read_text()
    assert RULE in tree
    if not rule_on:
        tree = tree.replace(RULE, CUT)
    tree = tree.replace("include: [common.yaml]", "include: [acfbt:common.yaml]")
    path = tmp_path / ("with" if rule_on else "without") / "serve.yaml"
    result, nodes = run_traced(pool, path, tree, SEED, 120.0)
    return result, ended(nodes, "pour")


def _bottle_poured(result) -> bool:
    poured = [g for g in result.goal if g["predicate"] == "poured" and "bottle" in g["text"]]
    assert poured, result.goal
    return poured[0]["ok"]


@pytest.mark.slow
def test_the_bottle_tilted_across_the_pads_stays_in_the_hand(pool, tmp_path):
    result, pours = _serve(pool, tmp_path, rule_on=False)
    assert any("slipped from the hand during 'tilt" in p for p in pours), pours
    assert not _bottle_poured(result)

    result, pours = _serve(pool, tmp_path, rule_on=True)
    assert _bottle_poured(result), textwrap.shorten(result.reason, 300)
    assert not any("slipped" in p for p in pours), pours
