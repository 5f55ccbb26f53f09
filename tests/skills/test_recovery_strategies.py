"""Recovery is the tree's: a skill tries each of its strategies once, in the order its
parameters give, and fails with its reason; ``common.yaml``'s subtrees chain the calls
(on the fakes: no simulator)."""

from __future__ import annotations

import numpy as np
import pytest
from py_trees.common import Status

from acfbt.core.located import TreeValidationError
from acfbt.skills.builtin.grasp import GraspParams
from acfbt.skills.motion.stream import GRIPPER_CLOSED, GRIPPER_OPEN
from acfbt.skills.registry import get_skill
from acfbt.skills.testing import DictPorts, FakeEpisode, FakeRobot, tick_until_done
from acfbt.trees.executor import run_tree
from acfbt.trees.loader import load_tree

NO_BACK_OFF = ("back off", "back off upward")


def _holding(robot: FakeRobot) -> FakeRobot:
    robot.take_hold("mug_0")
    robot.gripper = GRIPPER_CLOSED
    return robot


def _release(episode: FakeEpisode, **params):
    return get_skill("release").cls(
        name="release", params=params, context=episode.context, ports=DictPorts()
    )


def test_a_release_that_cannot_back_off_fails_with_the_object_let_go():
    robot = _holding(FakeRobot(unreachable=NO_BACK_OFF))
    episode = FakeEpisode(robot=robot)
    release = _release(episode)
    assert tick_until_done(release) == Status.FAILURE
    assert release.feedback_message.startswith("let go of mug_0, but no free back-off")
    assert "approach: IK failed" in release.feedback_message
    assert "up: IK failed" in release.feedback_message
    assert robot.held is None and robot.gripper == GRIPPER_OPEN  # the hand did let go
    assert [label for label, _ in robot.plans] == list(NO_BACK_OFF)


def test_release_tries_its_directions_in_the_order_given():
    robot = _holding(FakeRobot())
    episode = FakeEpisode(robot=robot)
    release = _release(episode, directions=["up", "approach"])
    assert tick_until_done(release) == Status.SUCCESS
    assert [label for label, _ in robot.plans] == ["back off upward"]


def test_robust_release_looks_again_from_where_the_hand_let_go(tmp_path):
    """The tree's recovery for a hand that cannot back off: the second ``release`` (no
    back-off) only looks again, so the next motion plans with the object seen."""
    tree = tmp_path / "t.yaml"
    tree.write_text("include: [acfbt:common.yaml]\ntree:\n  call: robust_release\n")
    robot = _holding(FakeRobot(unreachable=NO_BACK_OFF))
    looked = []
    robot.refresh_cloud = lambda: looked.append(robot.held)
    result = run_tree(load_tree(tree), FakeEpisode(robot=robot), max_sim_time=5.0)
    assert result.status == "SUCCESS"
    assert looked == [None]  # once, with the object let go
    assert [label for label, _ in robot.plans] == list(NO_BACK_OFF)


def test_an_open_empty_hand_without_back_off_only_looks_again():
    robot = FakeRobot()
    looked = []
    robot.refresh_cloud = lambda: looked.append(True)
    episode = FakeEpisode(robot=robot)
    assert tick_until_done(_release(episode, back_off=0.0)) == Status.SUCCESS
    assert looked == [True] and episode.sim_time() == 0.0 and not robot.plans


@pytest.mark.parametrize(
    "params, error",
    [
        ("{at: [0.0, 0.1], spots: [beside]}", "give `at` or `spots`/`keep_clear`, not both"),
        ("{keep_clear: true, spots: [clear]}", "give `spots: [clear]` or `keep_clear: true`"),
        ("{spots: [anywhere]}", "'grasp_spot', 'beside' or 'clear'"),
        ("{clouds: []}", "at least 1 item"),
    ],
)
def test_place_strategies_are_checked_at_validation(tmp_path, params, error):
    tree = tmp_path / "t.yaml"
    tree.write_text(f"tree:\n  place: {params}\n")
    with pytest.raises(TreeValidationError, match="t.yaml:2:") as info:
        load_tree(tree)
    assert error in str(info.value)


@pytest.mark.parametrize(
    "skill, params, error",
    [
        ("pour", '{into: "{x}", planners: [line, rrt]}', "'line', 'joint_line' or 'upright_rrt'"),
        ("pour", '{into: "{x}", routes: [around]}', "'direct' or 'over'"),
        ("pour", '{into: "{x}", height: 0.15}', "did you mean 'heights'?"),
        ("lift", "{planners: [screw]}", "'line', 'joint_line', 'upright_rrt' or 'rrt'"),
        ("release", "{directions: [down]}", "'approach' or 'up'"),
        ("grasp", '{object: "{x}", berths: [0.5]}', "less than or equal to 0.1"),
        ("grasp", '{object: "{x}", order: widest}', "'cost' or 'narrowest'"),
        ("grasp", '{object: "{x}", pre_distance: [0.08, 0.5]}', "less than or equal to 0.2"),
        ("grasp", '{object: "{x}", pre_distance: []}', "at least 1 item"),
        ("grasp", '{object: "{x}", depth: 0.05}', "less than or equal to 0.02"),
        ("retreat", "{planners: [screw]}", "'line' or 'rrt'"),
    ],
)
def test_strategy_names_are_checked_at_validation(tmp_path, skill, params, error):
    tree = tmp_path / "t.yaml"
    tree.write_text(f"blackboard: {{x: null}}\ntree:\n  {skill}: {params}\n")
    with pytest.raises(TreeValidationError) as info:
        load_tree(tree)
    assert error in str(info.value)


# --- the flow-stop hold -------------------------------------------------------------------
def _hold(levels, max_steps=20, quiet_steps=4, chunk_steps=2, read_at=None):
    from acfbt.skills.builtin.pour import UntilFlowStops

    readings = iter(levels)
    steps = 0

    def level():
        if read_at is not None:
            read_at.append(steps)
        return next(readings)

    hold = UntilFlowStops(np.zeros(7), GRIPPER_CLOSED, max_steps, quiet_steps, level)
    while not hold.done:
        chunk = hold.next_chunk(chunk_steps)
        steps += len(chunk)
        if not chunk:
            break
    return steps


def test_the_hold_ends_once_the_liquid_left_has_not_dropped_for_the_quiet_time():
    # drops for three chunks (6 steps), then steady: 4 quiet steps more, and it ends
    assert _hold([40, 30, 20, 12, 12, 12, 12, 12, 12]) == 10


def test_the_hold_runs_its_full_length_while_the_liquid_keeps_flowing():
    assert _hold(range(100, 0, -1)) == 20


def test_no_reading_counts_as_no_change():
    assert _hold([40, None, None, None, None]) == 4


@pytest.mark.parametrize(
    "levels", [[40, 30, 20, 12, 12, 12, 12, 12, 12], list(range(100, 0, -1)), [40, None, None]]
)
def test_the_hold_is_the_same_however_many_steps_a_tick_streams(levels):
    # the load cell is read every 2 control steps, so a tree streaming one step a tick
    # holds the same steps, with the same readings, as one streaming two or five
    holds = {}
    for chunk in (1, 2, 5):
        read_at: list[int] = []
        holds[chunk] = (_hold(levels, chunk_steps=chunk, read_at=read_at), read_at)
    assert holds[1] == holds[2] == holds[5]
    assert holds[1][1] == list(range(0, 2 * len(holds[1][1]), 2))


def test_grasp_pre_distance_is_one_back_off_or_several_in_order():
    params = GraspParams

    assert params(object="{x}").pre_distances() == [0.08]
    assert params(object="{x}", pre_distance=0.05).pre_distances() == [0.05]
    assert params(object="{x}", pre_distance=[0.08, 0.04]).pre_distances() == [0.08, 0.04]
