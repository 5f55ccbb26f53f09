"""Scenario "a spot the grasp's heading cannot reach".

A mug stands near the table's -y edge with its handle turned toward +y, the edge of the
range a handle grasp allows; the task wants it at (0.0, 0.15), across the table. Carried
there with the heading it was grasped at, the hand would have to reach past the spot from
its far side: no IK, the place fails. With the rule (``place_mug.yaml``'s ``place`` tries
``turns_deg: [0, 30, -30, 60, -60]``: the mug turned about its own axis, the grip kept)
the arm reaches the spot and the mug stands there.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

LIBRARY = Path(__file__).resolve().parents[2] / "acfbt" / "trees" / "library"

SCENE = """\
task:
  id: PlaceMug-FarSpot-v1
  scene:
    objects:
      - {family: mug, as: mug, yaw: [70.6, 70.7], region: [[-0.011, -0.2], [-0.01, -0.199]]}
    distractors: 0
  goal:
    all:
      - at: {object: mug, position: [0.0, 0.15], tolerance: 0.03}
      - upright: {object: mug, tol_deg: 10}
  max_sim_time: 60
"""


def _run(tmp_path: Path, with_rule: bool) -> dict:
    tree = (LIBRARY / "place_mug.yaml").read_text().replace("task: ACF-PlaceMug-v1\n", SCENE)
    if not with_rule:
        tree = tree.replace("turns_deg: [0, 30, -30, 60, -60]", "turns_deg: [0]")
    path = tmp_path / ("with.yaml" if with_rule else "without.yaml")
    path.write_text(tree)
    run = subprocess.run(
        [sys.executable, "-m", "acfbt", "run", str(path), "--seed", "0", "--json"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.stdout.strip(), run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_without_the_rule_the_place_has_no_ik(tmp_path):
    result = _run(tmp_path, with_rule=False)
    assert result["status"] == "FAILURE" and not result["task_success"], result


@pytest.mark.slow
def test_with_the_rule_the_mug_is_turned_and_stands_at_the_spot(tmp_path):
    result = _run(tmp_path, with_rule=True)
    assert result["task_success"], result
