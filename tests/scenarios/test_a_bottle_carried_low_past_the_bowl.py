"""Scenario "a bottle carried low past the bowl".

The YCB drink serve has poured the mug and then the mustard bottle into the bowl; the
bottle, empty, is to be put down with ``spots: [clear]``. Its held box came from the size
prior, a square 7.5 cm across, which leaves the oval bottle's ends out: its own points where
it had stood were left in the collision world, its grasp spot looked taken, and the carry
to another spot was planned through a joint-space detour that took the bottle low past the
bowl's rim. The bottle struck the bowl, pushed it 8 cm across the table and tipped both
pours out of it. With the rule (``held_box: seen`` on the YCB drink serve's pourer grasps:
the box grown over what the cameras saw of the pourer where it stood) the bottle goes back
where it stood and both pours stay in the bowl.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

from .drink_serve import pours

SEED = 25  # a development seed where it happens
SEEN = "pre_distance: [0.08, 0.04], held_box: seen}"


def _pours(pool, tmp_path: Path, rule_on: bool):
    """The library tree's pours, with the rule or with the pourers' prior boxes: the pours'
    outcomes (mug, bottle) and how far the bowl moved (m)."""
    folder = tmp_path / ("with" if rule_on else "without")
    path = (
        pours(folder)
        if rule_on
        else pours(folder, lambda tree: tree.replace(SEEN, "pre_distance: [0.08, 0.04]}"))
    )
    assert rule_on or SEEN not in path.read_text()
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, SEED)
    start = episode.u.object_pose("receiver")[:2, 3].copy()
    result = run_tree(spec, episode, 120.0, seed=SEED)
    moved = float(np.linalg.norm(episode.u.object_pose("receiver")[:2, 3] - start))
    flags = [g["ok"] for g in result.goal if g["predicate"] == "poured"]
    return dict(zip(("mug", "bottle"), flags, strict=True)), moved, result


@pytest.mark.slow
def test_the_empty_bottle_is_put_down_without_striking_the_bowl(pool, tmp_path):
    poured, moved, result = _pours(pool, tmp_path, rule_on=False)
    assert moved > 0.03 and poured == {"mug": False, "bottle": False}, (moved, result.reason)

    poured, moved, result = _pours(pool, tmp_path, rule_on=True)
    assert moved < 0.01, moved
    assert poured == {"mug": True, "bottle": True}, textwrap.shorten(result.reason, 300)
