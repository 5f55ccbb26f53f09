"""Scenario "a bottle put down in a mug handle's way".

A mug stands at the table's far edge with its handle turned sideways, toward a bottle: the
hand takes a handle from its outer side, and every pre-grasp beside this one is out of
reach or has the hand or wrist in the bottle. So the bottle is taken first, and put down
with ``spots: [clear]``, where it stands in no other object's way. Without the rule that
way counted only the corridor from the robot to each object's centre: the bottle went
back where it stood, still beside the handle, and the mug could not be taken. With the
rule (``acfbt.skills.placement.ways_in``: the spot the hand stands at to take a handle is
kept clear too) the bottle goes elsewhere and the mug is taken by its handle.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

import acfbt.skills.builtin.arm as arm
from acfbt.skills.world_model import anchor

from .runs import ended, run_traced

SEED = 0  # a development seed

TREE = """\
name: bottle_out_of_the_handles_way
perception: oracle
include: [acfbt:common.yaml]
task:
  id: BottleOutOfTheHandlesWay-{rule}-v1
  scene:
    objects:
      - {ycb: 025_mug, as: mug, yaw: [-108.1, -108.0], region: [[0.080, -0.006], [0.082, -0.004]]}
      - {ycb: 006_mustard_bottle, as: bottle, yaw: [51.6, 51.7], region: [[-0.050, -0.161], [-0.048, -0.159]]}
      - {ycb: 024_bowl, as: receiver, region: [[-0.142, 0.008], [-0.140, 0.010]]}
    distractors: 0
  goal:
    held: {object: mug, part: handle}
  max_sim_time: 40
tree:
  sequence:
    - detect: {}
    - select: {category: bottle, as: bottle}
    - call: robust_grasp
      with: {object: "{bottle}", order: narrowest}
    - call: robust_lift
    - call: robust_place
      with: {spots: [clear]}
    - call: robust_release
    - home: {}
    - select: {category: mug, as: mug}
    - call: robust_grasp
      with: {object: "{mug}"}
"""


def _run(pool, tmp_path: Path, rule: str):
    """The run, and the feedback of its place and of its grasps."""
    text = TREE.replace("{rule}", rule)
    result, nodes = run_traced(pool, tmp_path / rule / "tree.yaml", text, SEED, 40.0)
    return result, ended(nodes, "place"), ended(nodes, "grasp")


@pytest.mark.slow
def test_the_bottle_is_put_down_out_of_the_handles_way(pool, tmp_path, monkeypatch):
    with monkeypatch.context() as m:  # the situation: only the corridors to the centres
        m.setattr(arm, "ways_in", lambda obj: [anchor(obj)])
        result, placed, grasps = _run(pool, tmp_path, "without")
    assert not result.task_success and "no reachable grasp" in grasps[-1], (grasps, result.reason)

    result, placed, grasps = _run(pool, tmp_path, "with")
    assert result.task_success, (placed, grasps, textwrap.shorten(result.reason, 300))
    assert "clear of the others' way" in placed[-1], placed
