"""Scenario "an oval bottle taken across its diagonal".

The scanned mustard bottle is oval (9.6 x 5.8 cm). Ranked by joint distance and approach
side, the grasp the hand takes first here is 45 degrees off its narrow side: the pads touch
a curved body at faces that are not opposite, and as the arm swings the bottle toward the
bowl it turns in the hand and falls out, most of its liquid still in it. With the rule
(``order: narrowest`` on the YCB drink serve's pourer grasps) the narrowest reachable grasp
as the depth points show the body comes first: across the narrow side, it holds, and the
bottle is poured. (The pour fails saying the pourer slipped, rather than reporting a pour
it did not make.)
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from .runs import ended, run_traced

SEED = 0  # a development seed

TREE = """\
name: oval_bottle_pour
perception: oracle
include: [acfbt:common.yaml]
task:
  id: OvalBottlePour-{order}-v1
  scene:
    objects:
      - {{ycb: 006_mustard_bottle, as: bottle, fill: 40, yaw: [154.4, 154.5], region: [[-0.108, -0.225], [-0.106, -0.223]]}}
      - {{ycb: 024_bowl, as: receiver, region: [[-0.098, 0.212], [-0.096, 0.214]]}}
    distractors: 0
  goal:
    poured: {{from: bottle, into: receiver}}
  max_sim_time: 40
  physics: {{pcm: false, particle_max_depenetration_velocity: 0.3}}
tree:
  sequence:
    - detect: {{}}
    - select: {{category: bowl, as: receiver}}
    - select: {{category: bottle, as: pourer}}
    - call: robust_grasp
      with: {{object: "{{pourer}}", order: {order}}}
    - call: robust_lift
    - call: robust_pour
      with: {{receiver: "{{receiver}}"}}
"""


def _pour(pool, tmp_path: Path, order: str):
    """The run, the feedback of its grasps that held, and of its pours that slipped."""
    text = TREE.format(order=order)
    result, nodes = run_traced(pool, tmp_path / order / "pour.yaml", text, SEED, 40.0)
    grasped = [f for f in ended(nodes, "grasp") if f.startswith("grasped ")]
    slipped = [
        n["feedback"]
        for n in nodes
        if n["path"].rsplit("/", 1)[-1].startswith("pour")
        and n["status"] == "FAILURE"
        and "slipped" in n["feedback"]
    ]
    return result, grasped, slipped


@pytest.mark.slow
def test_the_oval_bottle_is_held_across_its_narrow_side(pool, tmp_path):
    result, grasped, slipped = _pour(pool, tmp_path, "cost")  # the situation: diagonally
    assert not result.task_success and "around 315" in grasped[0], (grasped, result.reason)
    # the pour says so rather than reporting a pour it did not make
    assert slipped and result.status == "FAILURE", (slipped, result.status)

    result, grasped, slipped = _pour(pool, tmp_path, "narrowest")
    assert result.task_success and not slipped and "around 0 " in grasped[0], (
        grasped,
        textwrap.shorten(result.reason, 300),
    )
