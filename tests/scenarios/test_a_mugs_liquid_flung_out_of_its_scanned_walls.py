"""Scenario "a mug's liquid flung out of its scanned walls".

The scanned YCB mug's walls and the floor stitched into it are thin convex parts, thinner
than a particle. A particle the hand's lift or the tilt presses into one is pushed out
by PhysX at whatever speed clears the overlap in one step (its max depenetration velocity
is unbounded by default): it leaves the mug at metres per second and lands far from the
mug and the bowl, and the pour's ratio falls under its threshold. With the rule
(``physics: {particle_max_depenetration_velocity: 0.3}`` in
``acfbt/tasks/library/ycb_drink_serve.yaml``) the same grasp, lift and pour fling none.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

SEED = 0  # a development seed
FAR = 0.25  # m from both the mug and the bowl: flung, not spilled beside the bowl

TREE = """\
name: scanned_mug_pour
perception: oracle
include: [acfbt:common.yaml]
task:
  id: {task_id}
  scene:
    objects:
      - {{ycb: 025_mug, as: mug, fill: 40, yaw: {{facing_robot: 110}}, region: [[-0.16, -0.23], [0.10, 0.23]]}}
      - {{ycb: 024_bowl, as: receiver, region: [[-0.16, -0.23], [0.10, 0.23]]}}
    distractors: 0
  goal:
    poured: {{from: mug, into: receiver}}
  max_sim_time: 40
  physics: {{pcm: false{cap}}}
tree:
  sequence:
    - detect: {{}}
    - select: {{category: bowl, as: receiver}}
    - select: {{category: mug, as: pourer}}
    - call: robust_grasp
      with: {{object: "{{pourer}}"}}
    - call: robust_lift
    - call: robust_pour
      with: {{receiver: "{{receiver}}"}}
"""


def _pour(pool, tmp_path: Path, cap: float | None):
    name = "with" if cap is not None else "without"
    path = tmp_path / name / "pour.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    extra = "" if cap is None else f", particle_max_depenetration_velocity: {cap}"
    path.write_text(TREE.format(task_id=f"ScannedMugPour-{name}-v1", cap=extra))
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, SEED)
    assert episode.u.particle_max_depenetration_velocity == cap
    result = run_tree(spec, episode, 40.0, seed=SEED)
    state = episode.u.state
    points = state.particles("mug")
    near = [state.pose(n)[:3, 3] for n in ("mug", "receiver")]
    flat = [np.linalg.norm((points - c)[:, :2], axis=1) for c in near]
    flung = int(((flat[0] > FAR) & (flat[1] > FAR)).sum())
    return result, flung


@pytest.mark.slow
def test_the_scanned_mug_flings_no_liquid_with_bounded_depenetration(pool, tmp_path):
    result, flung = _pour(pool, tmp_path, cap=None)  # the situation: liquid flung afar
    assert flung >= 3, (flung, result.reason)

    result, flung = _pour(pool, tmp_path, cap=0.3)
    assert flung == 0 and result.task_success, (flung, textwrap.shorten(result.reason, 300))
