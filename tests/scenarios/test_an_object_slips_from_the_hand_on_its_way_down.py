"""Scenario "an object slips from the hand on its way down".

``place`` fails once the object it carries has slipped from the hand (it was not put down;
it used to report it put down where it was grasped). The YCB drink serve puts each poured
pourer down with its ``put_down`` subtree: where the pourer slipped on the way, there is
nothing left to put down, so the subtree lets go and the tree goes on. Here the mug is taken
and lifted, and the hand opens (the test opens it, as a slip would) while ``place`` carries
it: with ``robust_place`` alone the tree fails there; with ``put_down`` the tree goes on to
take the bottle.
"""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from acfbt.trees.builder import build_tree
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

from ..skills.drive import slip
from .drink_serve import LIBRARY
from .runs import last_records, trace_nodes

SEED = 0  # a development seed

PUT_DOWN_ALONE = """\
  put_down:
    params: {spots: any}
    tree:
      sequence:
        - call: robust_place
          with: {spots: "{spots}"}
        - call: robust_release
"""


def _tree(tmp_path: Path, rule_on: bool) -> Path:
    library = (LIBRARY / "ycb_drink_serve.yaml").read_text()
    put_down = library[library.index("  put_down:") :]
    if not rule_on:
        put_down = PUT_DOWN_ALONE
    path = tmp_path / ("with" if rule_on else "without") / "slip.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        "name: slip\ntask: ACF-YCB-DrinkServe-v1\nperception: oracle\n"
        "include: [acfbt:common.yaml]\n"
        "tree:\n"
        "  sequence:\n"
        "    - detect: {}\n"
        "    - select: {category: mug, as: mug}\n"
        "    - call: robust_grasp\n"
        '      with: {object: "{mug}"}\n'
        "    - call: robust_lift\n"
        "    - call: put_down\n"
        "      with: {spots: [clear]}\n"
        "    - select: {category: bottle, as: bottle}\n"
        "    - call: robust_grasp\n"
        '      with: {object: "{bottle}", order: narrowest, pre_distance: [0.08, 0.04]}\n'
        "subtrees:\n" + put_down
    )
    return path


def _slip_while_placing(pool, path: Path):
    """Run the tree; open the gripper once ``place`` carries the mug. The result, whether it
    slipped, and the last record of each node path (``runs.last_records``)."""
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, SEED)
    robot = episode.context.robot
    built = build_tree(spec, episode.context)
    places = [b for b, p in built.nodes if p.rsplit("/", 1)[-1].startswith("place")]
    slipped = []

    def on_tick(info) -> None:
        carrying = [
            b for b in places if b.status.name == "RUNNING" and "carry" in b.feedback_message
        ]
        if not slipped and carrying and robot.held is not None:
            slip(robot, carrying[0])
            slipped.append(info.sim_time)

    trace = io.StringIO()
    result = run_tree(spec, episode, 60.0, seed=SEED, on_tick=on_tick, built=built, trace=trace)
    return result, slipped, last_records(trace_nodes(trace.getvalue()))


@pytest.mark.slow
def test_a_pourer_that_slips_on_its_way_down_is_let_go_and_the_tree_goes_on(pool, tmp_path):
    result, slipped, ended = _slip_while_placing(pool, _tree(tmp_path, rule_on=False))
    assert slipped, "the gripper was never opened"
    place = [n for p, n in ended.items() if p.rsplit("/", 1)[-1].startswith("place")]
    assert place and place[-1]["status"] == "FAILURE", place
    assert "slipped from the hand" in place[-1]["feedback"], place
    assert result.status == "FAILURE"
    assert not [p for p in ended if p.startswith("slip/robust_grasp[1]")]  # no bottle grasp

    result, slipped, ended = _slip_while_placing(pool, _tree(tmp_path, rule_on=True))
    assert slipped, "the gripper was never opened"
    assert result.status == "SUCCESS", result.reason  # let go, and the bottle was taken
    assert ended["slip/robust_grasp[1]/retry/sequence/grasp"]["status"] == "SUCCESS", ended
