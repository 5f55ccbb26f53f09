"""Scenario "a bottle at the table's far corner".

The YCB drink serve places its pourers anywhere on the table, out to its far corners. The
hand fits the oval mustard bottle only across its narrow side, and at the far corner the
arm cannot hold the hand level 8 cm short of the bottle on any of those headings, nor on
the one from the robot's side, which has the wrist in the mug standing beside it (poured
and put back): no grasp is reachable. With the rule (``pre_distance: [0.08, 0.04]`` on the
YCB drink serve's pourer grasps) the candidates are tried again from 4 cm, one of those is
within reach, and the bottle is taken and lifted.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from .runs import ended, run_traced

SEED = 0  # a development seed

TREE = """\
name: bottle_at_the_far_corner
perception: oracle
include: [acfbt:common.yaml]
task:
  id: BottleAtTheFarCorner-{rule}-v1
  scene:
    objects:
      - {{ycb: 006_mustard_bottle, as: bottle, yaw: [65.9, 66.0], region: [[0.084, 0.148], [0.086, 0.150]]}}
      - {{ycb: 024_bowl, as: receiver, region: [[-0.149, 0.141], [-0.147, 0.143]]}}
      - {{ycb: 025_mug, as: mug, yaw: [-77.2, -77.1], region: [[0.057, -0.074], [0.059, -0.072]]}}
    distractors: 0
  goal:
    lifted: {{object: bottle, height: 0.1, hold_s: 0}}
  max_sim_time: 30
tree:
  sequence:
    - detect: {{}}
    - select: {{category: bottle, as: bottle}}
    - call: robust_grasp
      with: {{object: "{{bottle}}", order: narrowest, pre_distance: {pre_distance}}}
    - call: robust_lift
"""


def _run(pool, tmp_path: Path, rule: str, pre_distance: str):
    """The run, and the feedback of its grasps."""
    text = TREE.format(rule=rule, pre_distance=pre_distance)
    result, nodes = run_traced(pool, tmp_path / rule / "tree.yaml", text, SEED, 30.0)
    return result, ended(nodes, "grasp")


@pytest.mark.slow
def test_the_far_bottle_is_taken_from_a_shorter_pre_grasp(pool, tmp_path):
    result, grasps = _run(pool, tmp_path, "without", "0.08")  # the situation
    assert not result.task_success and "no reachable grasp" in grasps[-1], (grasps, result.reason)

    result, grasps = _run(pool, tmp_path, "with", "[0.08, 0.04]")
    assert result.task_success, (grasps, textwrap.shorten(result.reason, 300))
    assert grasps[-1].startswith("grasped bottle"), grasps
