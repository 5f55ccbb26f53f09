"""Scenario "a mug put back in the bottle's way".

The mug stands in the middle of the table, between the robot and the bottle, with the bowl
and the spoon to either side: it is poured first and put down with ``spots: [clear]``. The
corridors from the robot to the bottle, the bowl and the spoon fan out around it, and no
spot within 22 cm of it was clear: the put-down fell back to where the mug was grasped,
back in the bottle's corridor, and with the arm's wrist in the mug no grasp of the bottle
was reachable. With the rule (``acfbt.skills.placement.CLEAR_RADII`` reaching out to 34 cm)
a spot past the corridors is found, and the bottle is taken.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

import acfbt.skills.placement as placement

from .runs import ended, run_traced

SEED = 0  # a development seed

TREE = """\
name: mug_out_of_the_bottles_way
perception: oracle
include: [acfbt:common.yaml]
task:
  id: MugOutOfTheBottlesWay-{rule}-v1
  scene:
    objects:
      - {ycb: 025_mug, as: mug, yaw: [144.8, 144.9], region: [[-0.065, -0.033], [-0.063, -0.031]]}
      - {ycb: 006_mustard_bottle, as: bottle, yaw: [-150.6, -150.5], region: [[0.096, 0.040], [0.098, 0.042]]}
      - {ycb: 024_bowl, as: receiver, region: [[-0.029, 0.220], [-0.027, 0.222]]}
      - {ycb: 031_spoon, as: spoon, yaw: [31.9, 32.0], region: [[0.017, -0.182], [0.019, -0.180]]}
    distractors: 0
  goal:
    held: {object: bottle}
  max_sim_time: 50
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: mug}
    - call: robust_grasp
      with: {object: "{mug}"}
    - call: robust_lift
    - call: robust_place
      with: {spots: [clear]}
    - call: robust_release
    - home: {}
    - select: {category: bottle, as: bottle}
    - call: robust_grasp
      with: {object: "{bottle}", order: narrowest, pre_distance: [0.08, 0.04]}
"""

NEAR_RINGS = (0.0, 0.06, 0.09, 0.12, 0.15, 0.18, 0.22)
"""The rings searched for a clear spot without the rule."""


def _run(pool, tmp_path: Path, rule: str):
    """The run, and the feedback of its place and of its grasps."""
    text = TREE.replace("{rule}", rule)
    result, nodes = run_traced(pool, tmp_path / rule / "tree.yaml", text, SEED, 50.0)
    return result, ended(nodes, "place"), ended(nodes, "grasp")


@pytest.mark.slow
def test_the_mug_is_put_down_past_the_corridors(pool, tmp_path, monkeypatch):
    with monkeypatch.context() as m:  # the situation: the clear spots searched within 22 cm
        m.setattr(placement, "CLEAR_RADII", NEAR_RINGS)
        result, placed, grasps = _run(pool, tmp_path, "without")
    assert "no clear spot on the table" in placed[-1], placed
    assert not result.task_success and "no reachable grasp" in grasps[-1], (grasps, result.reason)

    result, placed, grasps = _run(pool, tmp_path, "with")
    assert result.task_success, (placed, grasps, textwrap.shorten(result.reason, 300))
    assert "clear of the others' way" in placed[-1], placed
