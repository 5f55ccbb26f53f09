"""Scenario "a mug the hand cannot take first".

In a drink serve the mug may stand where no grasp candidate of its handle is free at first
(a neighbour beside the handle, the handle turned away): the pours in their fixed order,
mug then bottle, fail at the first grasp and nothing is poured. With the rule (the
``fallback`` in ``acfbt/trees/library/ycb_drink_serve.yaml`` and ``drink_serve.yaml``) the
bottle is poured first and the mug after it, and both pours reach the bowl. The YCB
tree's case; the procedural tree's, where the bottle stands beside the handle.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

from .drink_serve import pours

CASES = {  # the library tree: a development seed where it happens
    "ycb_drink_serve.yaml": 14,
    "drink_serve.yaml": 13,
}

IN_ORDER = """\
    - call: pour_into
      with: {category: mug, receiver: "{receiver}"}
    - call: pour_into
      with: {category: bottle, receiver: "{receiver}"}
"""


def _pours(tmp_path: Path, rule_on: bool, tree: str) -> Path:
    """The library tree's pours, with the rule or in their fixed order."""

    def in_order(library: str) -> str:
        start = library.index("    # the mug, then the bottle")
        return (
            library[:start] + IN_ORDER + library[library.index("    - select: {category: spoon") :]
        )

    folder = tmp_path / ("with" if rule_on else "without")
    return pours(folder, tree=tree) if rule_on else pours(folder, in_order, tree)


def _poured(pool, path: Path, seed: int):
    """Whether the mug's and the bottle's pours (the task's goal, in that order) reached
    the bowl, and the run's result."""
    spec = load_tree(path)
    result = run_tree(spec, pool.get(spec.task, spec.perception, seed), 120.0, seed=seed)
    flags = [g["ok"] for g in result.goal if g["predicate"] == "poured"]
    return dict(zip(("mug", "bottle"), flags, strict=True)), result


@pytest.mark.slow
@pytest.mark.parametrize("tree", CASES)
def test_the_bottle_is_poured_first_where_the_mug_cannot_be_taken(pool, tmp_path, tree):
    seed = CASES[tree]
    poured, result = _poured(pool, _pours(tmp_path, rule_on=False, tree=tree), seed)
    assert poured == {"mug": False, "bottle": False}  # the situation: the first grasp fails
    assert result.status == "FAILURE" and result.sim_time < 5.0  # before any motion

    poured, result = _poured(pool, _pours(tmp_path, rule_on=True, tree=tree), seed)
    assert poured == {"mug": True, "bottle": True}, textwrap.shorten(result.reason, 300)
