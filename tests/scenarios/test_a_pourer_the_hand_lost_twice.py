"""Scenario "a pourer the hand lost twice".

In the YCB drink serve the mug is poured, then the bottle is grasped, and it slips from the
hand as it is lifted (the test opens the gripper, as a slip would). ``pour_into`` lets go,
picks it up again, and it slips again: the first branch of the pours fails with the bottle
lying on the table, but the world model's hand still holding it (the re-grasp's hold was
never let go). The second branch (the bottle first, where the mug could not be taken) then
asks for a grasp, which refuses with "already holding bottle_N; release it first", and
nothing more is poured. With the rule (a ``release: {back_off: 0}`` opening that branch in
``acfbt/trees/library/ycb_drink_serve.yaml``) the stale hold is let go, the bottle is picked
up a third time, now without a slip, and poured: both pours reach the bowl.
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path

import pytest

from acfbt.run.trial import failure_reason
from acfbt.skills.motion.stream import GRIPPER_OPEN
from acfbt.trees.builder import build_tree
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

from ..skills.drive import slip
from .drink_serve import pours

SEED = 0  # a development seed where both pours go through without a slip
RULE = "            - release: {back_off: 0}\n"
FIRST_BRANCH = "pours/fallback/sequence[0]/"  # the mug first, then the bottle


def _pours(tmp_path: Path, rule_on: bool) -> Path:
    """The library tree's pours, with the rule or without it."""

    def cut(library: str) -> str:
        assert library.count(RULE) == 1, "the rule's line is not in the library tree"
        return library if rule_on else library.replace(RULE, "")

    return pours(tmp_path / ("with" if rule_on else "without"), cut)


def _slip_twice(pool, path: Path):
    """Run the tree, opening the gripper the first two times the first branch lifts the
    bottle. Returns the run's result, the slips' times, whether each pour reached the bowl
    (the task's goal: the mug's, then the bottle's) and why the run failed."""
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, SEED)
    robot = episode.context.robot
    built = build_tree(spec, episode.context)
    lifts = [b for b, p in built.nodes if p.startswith(FIRST_BRANCH) and p.endswith("/lift")]
    assert lifts, "no lift in the first branch"
    slips: list[float] = []

    def on_tick(info) -> None:
        held = robot.held.object_id if robot.held is not None else ""
        running = [b for b in lifts if b.status.name == "RUNNING"]
        if (
            len(slips) < 2
            and running
            and held.startswith("bottle")
            and robot.gripper != GRIPPER_OPEN
        ):
            slip(robot, running[0])
            slips.append(info.sim_time)

    trace = io.StringIO()
    result = run_tree(spec, episode, 200.0, seed=SEED, on_tick=on_tick, built=built, trace=trace)
    flags = [g["ok"] for g in result.goal if g["predicate"] == "poured"]
    why = failure_reason(result, trace.getvalue())
    return result, slips, dict(zip(("mug", "bottle"), flags, strict=True)), why


@pytest.mark.slow
def test_a_stale_hold_is_let_go_before_the_bottle_is_poured_first(pool, tmp_path):
    result, slips, poured, why = _slip_twice(pool, _pours(tmp_path, rule_on=False))
    assert len(slips) == 2, f"slipped {len(slips)} times"
    assert poured == {"mug": True, "bottle": False}
    assert "already holding bottle" in why, why

    result, slips, poured, why = _slip_twice(pool, _pours(tmp_path, rule_on=True))
    assert len(slips) == 2, f"slipped {len(slips)} times"
    assert poured == {"mug": True, "bottle": True}, textwrap.shorten(why, 300)
