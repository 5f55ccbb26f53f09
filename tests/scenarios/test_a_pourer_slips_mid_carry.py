"""Scenario "a pourer slips from the hand mid-carry".

The drink serve's ``pour_into`` has grasped the pourer and starts to lift it when the
gripper opens (the test opens it, as a slip would): the pourer drops back onto the table.
Without the rule the lift runs on with an empty hand and the subtree fails there (had the
slip come during the transport, the pour would go through its motions with nothing in the
hand). With the rule (``carry_and_pour`` in ``acfbt/trees/library/drink_serve.yaml``: a
``guard`` re-checks ``holding`` every tick while carrying and pouring, and a fallback lets
go, finds the pourer again and picks it up) the tree recovers and pours.
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path

import pytest

from acfbt.trees.builder import build_tree
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree
from acfbt.trees.spec import PerceptionSpec, TaskSpec

from ..skills.drive import slip
from .drink_serve import LIBRARY
from .runs import last_records, trace_nodes

SEED = 3  # a development seed
CARRY = "carry_and_pour"

WITHOUT_THE_RULE = """\
  pour_into:
    params: {category: str, receiver: object}
    tree:
      sequence:
        - select: {category: "{category}", as: pourer}
        - call: robust_grasp
          with: {object: "{pourer}"}
        - call: robust_lift
        - call: robust_pour
          with: {receiver: "{receiver}"}
        - call: robust_place
          with: {spots: [clear]}
        - call: robust_release
        - home: {}
"""


def _tree(tmp_path: Path, category: str, rule_on: bool) -> Path:
    library = (LIBRARY / "drink_serve.yaml").read_text()
    subtrees = library[library.index("subtrees:") :]
    if not rule_on:
        start = subtrees.index("  pour_into:")
        end = subtrees.index(f"  {CARRY}:")
        subtrees = subtrees[:start] + WITHOUT_THE_RULE + subtrees[end:]
    path = tmp_path / ("with" if rule_on else "without") / "slip.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        textwrap.dedent(
            f"""\
            name: slip
            task: ACF-Pour-v1
            perception: oracle
            include: [acfbt:common.yaml]
            tree:
              sequence:
                - detect: {{}}
                - select: {{category: bowl, as: receiver}}
                - call: pour_into
                  with: {{category: {category}, receiver: "{{receiver}}"}}
            """
        )
        + subtrees
    )
    return path


def _slip_while_lifting(pool, path: Path):
    """Run the tree; open the gripper the first time a lift runs with the pourer held.
    Returns the result, whether it slipped, and the final status of each node path."""
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, SEED)
    robot = episode.context.robot
    built = build_tree(spec, episode.context)
    lifts = [(b, p) for b, p in built.nodes if p.endswith("/lift")]
    slipped = []

    def on_tick(info) -> None:
        running = [b for b, _ in lifts if b.status.name == "RUNNING"]
        if not slipped and running and robot.held is not None:
            slip(robot, running[0])
            slipped.append(info.sim_time)

    trace = io.StringIO()
    result = run_tree(spec, episode, 150.0, seed=SEED, on_tick=on_tick, built=built, trace=trace)
    ended = {path: n["status"] for path, n in last_records(trace_nodes(trace.getvalue())).items()}
    return result, slipped, ended


@pytest.mark.slow
def test_a_pourer_that_slips_mid_carry_is_picked_up_again_and_poured(pool, tmp_path):
    scene = pool.get(TaskSpec("ACF-Pour-v1"), PerceptionSpec("oracle"), SEED)
    category = str(scene.u.object("pourer").category)  # the subtree selects it by category

    result, slipped, _ = _slip_while_lifting(pool, _tree(tmp_path, category, rule_on=False))
    assert slipped and result.status == "FAILURE" and not result.task_success

    result, slipped, ended = _slip_while_lifting(pool, _tree(tmp_path, category, rule_on=True))
    assert slipped, "the gripper was never opened"
    recovery = "slip/pour_into/sequence/fallback/sequence"
    assert ended[f"slip/pour_into/sequence/fallback/{CARRY}"] == "FAILURE"  # halted by its guard
    assert ended[f"{recovery}/robust_grasp/retry/sequence/grasp"] == "SUCCESS"  # picked up again
    pours = f"{recovery}/{CARRY}/guard/sequence/robust_pour/fallback/pour"
    assert "SUCCESS" in [status for path, status in ended.items() if path.startswith(pours)]
    assert result.status == "SUCCESS" and result.task_success, result.reason
