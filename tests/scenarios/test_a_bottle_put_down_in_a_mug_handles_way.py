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

import json
import textwrap
from pathlib import Path

import pytest

import acfbt.skills.builtin.arm as arm
from acfbt.skills.world_model import anchor
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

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
    """The run, and the feedback of its place and of its mug grasps."""
    path = tmp_path / rule / "tree.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(TREE.replace("{rule}", rule))
    spec = load_tree(path)
    trace = path.with_suffix(".trace.jsonl")
    result = run_tree(
        spec, pool.get(spec.task, spec.perception, SEED), 40.0, seed=SEED, trace=trace
    )
    nodes = [
        n for line in trace.read_text().splitlines() for n in json.loads(line).get("nodes", [])
    ]
    ended = [n for n in nodes if n["status"] in ("SUCCESS", "FAILURE")]
    placed = [n["feedback"] for n in ended if n["path"].rsplit("/", 1)[-1].startswith("place")]
    grasps = [n["feedback"] for n in ended if n["path"].rsplit("/", 1)[-1].startswith("grasp")]
    return result, placed, grasps


@pytest.mark.slow
def test_the_bottle_is_put_down_out_of_the_handles_way(pool, tmp_path, monkeypatch):
    with monkeypatch.context() as m:  # the situation: only the corridors to the centres
        m.setattr(arm, "ways_in", lambda obj: [anchor(obj)])
        result, placed, grasps = _run(pool, tmp_path, "without")
    assert not result.task_success and "no reachable grasp" in grasps[-1], (grasps, result.reason)

    result, placed, grasps = _run(pool, tmp_path, "with")
    assert result.task_success, (placed, grasps, textwrap.shorten(result.reason, 300))
    assert "clear of the others' way" in placed[-1], placed
