"""Scenario "a scanned spoon stirring a bowl of two pours".

In the YCB drink serve the bowl holds both pours (80 particles, two layers) when the
scanned spoon stirs it. With PhysX's persistent contact manifolds (ManiSkill's default)
the spoon's slender convex parts, moving through that pile, fling particles at metres per
second and the bowl with them: a third of the liquid, or all of it, lands on the table.
With the rule (``physics: {pcm: false}`` in ``acfbt/tasks/library/ycb_drink_serve.yaml``)
the same stir keeps the liquid in the bowl.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

SEED = 0  # a development seed

TREE = """\
name: full_bowl_stir
perception: oracle
include: [acfbt:common.yaml]
task:
  id: {task_id}
  scene:
    objects:
      - {{ycb: 031_spoon, as: spoon, region: [[-0.13, -0.2], [0.05, 0.2]]}}
      - {{ycb: 024_bowl, as: receiver, fill: 80, region: [[-0.16, -0.23], [0.10, 0.23]]}}
    distractors: 0
  goal:
    all:
      - stirred: {{in: receiver, with: spoon}}
      - spilled: {{max: 8}}
  max_sim_time: 40
{physics}
tree:
  sequence:
    - detect: {{}}
    - select: {{category: bowl, as: receiver}}
    - select: {{category: spoon, as: spoon}}
    - call: robust_grasp
      with: {{object: "{{spoon}}", part: stir, hold: end, held_box: seen}}
    - call: robust_lift
    - stir: {{in: "{{receiver}}", strokes: 3, tip_clearance: 0.01, berths: [0.025, 0.0]}}
"""


def _stir(pool, tmp_path: Path, pcm: bool):
    name = "with" if not pcm else "without"
    path = tmp_path / name / "stir.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    physics = "" if pcm else "  physics: {pcm: false}"
    path.write_text(TREE.format(task_id=f"FullBowlStir-{name}-v1", physics=physics))
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, SEED)
    assert episode.u.sim_config.scene_config.enable_pcm is pcm
    result = run_tree(spec, episode, 40.0, seed=SEED)
    spilled = next(g for g in result.goal if g["predicate"] == "spilled")["value"]
    return result, spilled


@pytest.mark.slow
def test_the_full_bowl_keeps_its_liquid_without_contact_manifolds(pool, tmp_path):
    result, spilled = _stir(pool, tmp_path, pcm=True)  # the situation: the liquid flung out
    assert spilled > 8 and not result.task_success, result.reason

    result, spilled = _stir(pool, tmp_path, pcm=False)
    assert result.task_success and spilled <= 8, textwrap.shorten(result.reason, 300)
