"""Behaviour of the affordance skills on the real simulated episodes (ManiSkill, CPU).

Skills are driven directly (``tick_once`` in a loop, the way the executor ticks them) with a
tiny dict-backed ``Ports``; one ``EpisodePool`` (one env per task) serves the whole module.
"""

from __future__ import annotations

import numpy as np
import py_trees
import pytest
from py_trees.common import Status
from pydantic import ValidationError

from acfbt.skills import background
from acfbt.skills.motion.planner import STRAIGHT_OR_FREE
from acfbt.skills.registry import get_skill
from acfbt.trees.spec import TaskSpec

from .drive import BOTTLE, MUG, ORACLE, DictPorts, make, perceive, run, slip, tick


def qvel(episode) -> np.ndarray:
    return episode.u.agent.robot.get_qvel()[0].numpy()[:7].astype(np.float64)


def assert_halts_still(skill, episode, min_speed: float = 0.05, max_ticks: int = 60) -> None:
    """Tick ``skill`` until the arm moves (within ``max_ticks`` ticks that were no pause for
    its thinking: however long the planning takes on a busy machine), halt it like py_trees
    does, and check the arm stops."""
    robot = episode.context.robot
    ticks = 0
    while ticks < max_ticks:
        thinking = background.outstanding()
        assert tick(skill, episode) == Status.RUNNING, skill.feedback_message
        ticks += not (thinking and thinking == background.outstanding())
        if np.linalg.norm(qvel(episode)) > min_speed:
            break
    else:
        raise AssertionError(f"{skill.name}: the arm never moved ({skill.feedback_message})")
    moving = np.linalg.norm(qvel(episode))
    q_halt = robot.q()
    skill.stop(Status.INVALID)  # py_trees' halt: terminate(INVALID)
    assert skill.status == Status.INVALID
    np.testing.assert_allclose(robot.hold_q, q_halt, atol=1e-9)  # holds where it was halted
    positions = []
    for _ in range(20):
        episode.idle_step()
        positions.append(robot.q())
    assert np.abs(qvel(episode)).max() < 0.02, (moving, qvel(episode))
    drift = np.abs(positions[19] - positions[9]).max()
    assert drift < 0.01, f"arm still moving {drift:.4f} rad after the halt (was {moving:.2f})"
    settled = np.abs(positions[-1] - q_halt).max()
    assert settled < 0.05, f"arm settled {settled:.3f} rad away from where it was halted"


# --- parameters ------------------------------------------------------------------------------
def test_mistyped_parameter_is_a_validation_error(tmp_path):
    lift = get_skill("lift").cls
    with pytest.raises(ValidationError) as info:
        lift.Params.model_validate({"heigth": 0.1})
    errors = info.value.errors()
    assert [e["type"] for e in errors] == ["extra_forbidden"]
    assert errors[0]["loc"] == ("heigth",)
    # constructing the skill validates too (no env needed)
    from acfbt.skills.context import SkillContext

    context = SkillContext(env=None)
    with pytest.raises(ValidationError, match="heigth"):
        lift(name="lift", params={"heigth": 0.1}, context=context, ports=DictPorts())
    with pytest.raises(ValidationError, match="height"):
        lift(name="lift", params={"height": 2.0}, context=context, ports=DictPorts())
    with pytest.raises(ValidationError) as info:  # `as` mistyped: unknown `ass`, missing `as`
        get_skill("select").cls.Params.model_validate({"category": "mug", "ass": "x"})
    assert {(e["type"], e["loc"]) for e in info.value.errors()} == {
        ("extra_forbidden", ("ass",)),
        ("missing", ("as",)),
    }
    # in a tree file the error names the valid parameters
    from acfbt.core.located import TreeValidationError
    from acfbt.trees.loader import load_tree

    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\ntree:\n  sequence:\n    - lift: {heigth: 0.1}\n")
    with pytest.raises(TreeValidationError) as tree_info:
        load_tree(path)
    message = str(tree_info.value)
    assert "unknown parameter 'heigth'" in message
    assert "did you mean 'height'?" in message
    assert "(parameters: height, draw_in, min_height, planners)" in message


def test_an_unknown_grasp_strategy_is_a_located_error_naming_the_valid_ones(tmp_path):
    from acfbt.trees.loader import validate_file

    path = tmp_path / "strategy.yaml"
    path.write_text(
        "name: s\ntree:\n  sequence:\n    - detect: {}\n    - select: {category: mug, as: mug}\n"
        '    - grasp: {object: "{mug}", candidates: [primary, turned_60]}\n'
    )
    (error,) = validate_file(path)
    assert (error.line, error.col) == (6, 54), error  # at the unknown name itself
    assert "'primary', 'turned_30' or 'turned_45'" in error.message, error.message


# --- preconditions -----------------------------------------------------------------------------
def test_grasp_without_a_detected_object_says_what_is_missing(pool):
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 0)
    from acfbt.skills.world_model import ObjectRef

    start = episode.sim_time()
    # nothing wrote the reference
    grasp = make("grasp", episode, object="{bottle}")
    assert run(grasp, episode) == Status.FAILURE
    assert "'bottle'" in grasp.feedback_message and "wrote" in grasp.feedback_message
    # a reference to an object that was never detected
    grasp = make(
        "grasp", episode, DictPorts(bottle=ObjectRef("bottle_0", "bottle")), object="{bottle}"
    )
    assert run(grasp, episode) == Status.FAILURE
    assert "bottle_0 is not in the world model" in grasp.feedback_message
    assert episode.sim_time() == start  # failing preconditions move nothing


def test_pour_and_place_with_nothing_held_fail(pool):
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 0)
    ports = perceive(episode, "bottle")
    start = episode.sim_time()
    pour = make("pour", episode, ports, into="{obj}")
    assert run(pour, episode) == Status.FAILURE
    assert "pour needs a held pourer" in pour.feedback_message
    place = make("place", episode, ports)
    assert run(place, episode) == Status.FAILURE
    assert "place needs a held object" in place.feedback_message
    stir = make("stir", episode, ports, **{"in": "{obj}"})
    assert run(stir, episode) == Status.FAILURE
    assert "stir needs a held spoon" in stir.feedback_message
    assert episode.sim_time() == start


# --- halting -------------------------------------------------------------------------------------
def test_halting_grasp_mid_motion_leaves_the_arm_still(pool):
    # seed 1: the bottle stands clear of the gripper's rest pose (seed 0 puts it right
    # under the fingers, so the planner refuses to start: "Start state in collision")
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 1)
    ports = perceive(episode, "bottle")
    grasp = make("grasp", episode, ports, object="{obj}")
    assert_halts_still(grasp, episode)
    assert episode.context.robot.held is None


def test_timeout_around_a_long_skill_fails_after_one_simulated_second(pool, tmp_path):
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree

    path = tmp_path / "timeout.yaml"
    path.write_text(
        f"name: timeout_wait\ntask: {BOTTLE}\nperception: oracle\n"
        "tree:\n  timeout: {seconds: 1, child: {wait: {seconds: 10}}}\n"
    )
    spec = load_tree(path)
    episode = pool.get(spec.task, spec.perception, 0)
    result = run_tree(spec, episode, max_sim_time=20.0)
    assert result.status == "FAILURE"
    assert 1.0 <= result.sim_time <= 1.0 + 3 * episode.u.control_timestep * 5, result.sim_time


# --- grasp + lift with the oracle ------------------------------------------------------------------
def angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(np.dot(a, b), -1.0, 1.0))))


def test_grasp_and_lift_mug_succeeds_and_held_acfs_follow_the_gripper(pool):
    episode = pool.get(TaskSpec(MUG), ORACLE, 0)
    robot = episode.context.robot
    ports = perceive(episode, "mug")
    grasp = make("grasp", episode, ports, object="{obj}", part="handle")
    assert run(grasp, episode) == Status.SUCCESS, grasp.feedback_message
    assert robot.held is not None and robot.held.object_id == ports.values["obj"].object_id
    lift = make("lift", episode, ports, height=0.15)
    assert run(lift, episode) == Status.SUCCESS, lift.feedback_message
    wait = make("wait", episode, ports, seconds=1.5)
    assert run(wait, episode) == Status.SUCCESS, wait.feedback_message
    success, reason, _ = episode.evaluate()
    assert success, reason

    def assert_held_acfs_match_ground_truth():
        held = robot.held_acfs_world()
        truth = episode.u.object_acfs(episode.u.object("target"))
        assert set(held.parts) == set(truth.parts)
        for part, acf in truth.parts.items():
            error_m = float(np.linalg.norm(held.part(part).keypoint - acf.keypoint))
            error_deg = angle_deg(held.part(part).axis, acf.axis)
            assert error_m < 0.01, f"{part.value} keypoint off by {error_m * 100:.1f} cm"
            assert error_deg < 5.0, f"{part.value} axis off by {error_deg:.1f} deg"

    assert_held_acfs_match_ground_truth()
    # a fresh detect keeps following the held mug from the gripper
    assert run(make("detect", episode, ports), episode) == Status.SUCCESS
    in_world = episode.context.world.get(ports.values["obj"])
    for part, acf in robot.held_acfs_world().parts.items():
        np.testing.assert_allclose(in_world.part(part).keypoint, acf.keypoint, atol=1e-6)
    # halting `home` mid-motion while holding the mug leaves the arm still, mug still held
    assert_halts_still(make("home", episode, ports), episode)
    assert robot.holds_something()
    assert_held_acfs_match_ground_truth()


def test_skills_are_py_trees_behaviours():
    for name in ("detect", "select", "grasp", "lift", "place", "release", "pour", "stir"):
        assert issubclass(get_skill(name).cls, py_trees.behaviour.Behaviour)


def test_grasp_hold_end_takes_the_spoon_toward_its_handle_end(pool):
    episode = pool.get(TaskSpec("ACF-GraspSpoon-v1"), ORACLE, 0)
    robot = episode.context.robot
    ports = perceive(episode, "spoon")
    spoon = episode.context.world.get(ports.values["obj"])
    stir = spoon.part("stir")
    grasp = make("grasp", episode, ports, object="{obj}", part="stir", hold="end")
    assert run(grasp, episode) == Status.SUCCESS, grasp.feedback_message
    assert "offset -3 cm" in grasp.feedback_message
    # the TCP sits on the handle-end side of the stir keypoint (the axis points to the head)
    along = float(np.dot(robot.tcp_pose()[:3, 3] - stir.keypoint, stir.axis))
    assert along < -0.02, along


def test_a_spoon_between_two_containers_is_pinched_turned_and_its_frames_follow(pool):
    # a spoon between two containers: the bowl and the mug stand 12-15 cm to either side of
    # the handle, across it, where the 20 cm wide hand of every straight pinch goes
    # (development seed 1060 of the drink serve lays the table out so)
    episode = pool.get(TaskSpec("ACF-DrinkServe-v1"), ORACLE, 1060)
    ports = perceive(episode, "spoon")
    # without the turned pinches (the primary set only): no grasp
    grasp = make(
        "grasp", episode, ports, object="{obj}", part="stir", hold="end", candidates=["primary"]
    )
    assert run(grasp, episode) == Status.FAILURE
    assert "no reachable grasp" in grasp.feedback_message, grasp.feedback_message
    robot = episode.context.robot
    grasp = make("grasp", episode, ports, object="{obj}", part="stir", hold="end")
    assert run(grasp, episode) == Status.SUCCESS, grasp.feedback_message
    assert (
        "spoon turned +30" in grasp.feedback_message or "spoon turned -30" in grasp.feedback_message
    )
    assert run(make("lift", episode, ports, height=0.15), episode) == Status.SUCCESS
    # the handle squared up between the pads: the held frames say where the spoon is now
    held = robot.held_acfs_world()
    truth = episode.u.object_acfs(episode.u.object("spoon"))
    for part, acf in truth.parts.items():
        error_m = float(np.linalg.norm(held.part(part).keypoint - acf.keypoint))
        assert error_m < 0.01, f"{part.value} keypoint off by {error_m * 100:.1f} cm"
        assert angle_deg(held.part(part).axis, acf.axis) < 5.0
    assert truth.part("scoop").keypoint[2] > 0.1  # lifted off the table


def test_grasp_hold_end_of_a_bottle_says_it_needs_a_utensil(pool):
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 0)
    ports = perceive(episode, "bottle")
    start = episode.sim_time()
    grasp = make("grasp", episode, ports, object="{obj}", hold="end")
    assert run(grasp, episode) == Status.FAILURE
    assert "hold: end needs a utensil's stir part" in grasp.feedback_message
    assert episode.sim_time() == start


# --- planning from a start in collision ----------------------------------------------------------
def test_a_plan_that_starts_touching_stale_points_clears_them_beyond_the_first_radius(pool):
    """After a failed close the hand stands in stale points of the bottle 8-10 cm from its
    link origins and the TCP, out of the first 6 cm sphere, so every later candidate's plan
    would start in collision: the cleared sphere grows."""
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 1)
    robot = episode.context.robot
    hand = robot.planner.link_pose(robot.q(), "panda_hand")
    stale = hand[:3, 3] + hand[:3, :3] @ np.array([0.0, 0.08, 0.04])  # inside the hand's side
    far = hand[:3, 3] + np.array([0.0, 0.0, 0.5])  # a point nowhere near the arm stays
    robot.camera_points = [np.array([stale, far])]
    robot.set_obstacles()
    assert robot._links_touching_points(), "the stale point must touch the hand for this test"
    up = robot.tcp_pose()
    up[2, 3] += 0.05
    result = robot.plan_pose(up, "up", planners=STRAIGHT_OR_FREE)
    assert result.success, result.status
    left = np.concatenate(robot.camera_points)
    assert len(left) == 1 and np.allclose(left[0], far)


def test_a_released_object_is_back_in_the_collision_world(pool):
    """`home` after a release must not sweep the just-placed object over: its points left
    the collision world at the grasp and come back after the release."""
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 1)
    robot = episode.context.robot
    ports = perceive(episode, "bottle")
    assert run(make("grasp", episode, ports, object="{obj}"), episode) == Status.SUCCESS
    assert run(make("lift", episode, ports, height=0.1), episode) == Status.SUCCESS

    def points_on_the_bottle() -> int:
        where = episode.u.object_pose(episode.u.object("target").name)[:3, 3]
        pts = robot.planner.obstacle_points
        return int((np.linalg.norm(pts[:, :2] - where[:2], axis=1) < 0.05).sum())

    assert points_on_the_bottle() == 0  # held: its points are its box's
    assert run(make("place", episode, ports), episode) == Status.SUCCESS
    release = make("release", episode, ports)
    assert run(release, episode) == Status.SUCCESS, release.feedback_message
    assert points_on_the_bottle() > 20


# --- pouring from higher when a neighbour blocks the pouring poses ------------------------------
def blocked_pour(pool, **params):
    """Pour seed 0 with the pourer grasped and lifted, and a seen ring of points around the
    receiver at the height the pourer would sit at with H = 0.15 (as a bottle standing
    between the robot and the bowl blocks the wrist)."""
    episode = pool.get(TaskSpec("ACF-Pour-v1"), ORACLE, 0)
    robot = episode.context.robot
    ports = perceive(episode, "bowl")
    ports.values["receiver"] = ports.values["obj"]
    select = make("select", episode, ports, category="mug", **{"as": "obj"})
    if run(select, episode) != Status.SUCCESS:
        select = make("select", episode, ports, category="bottle", **{"as": "obj"})
        assert run(select, episode) == Status.SUCCESS
    assert run(make("grasp", episode, ports, object="{obj}"), episode) == Status.SUCCESS
    assert run(make("lift", episode, ports, height=0.15), episode) == Status.SUCCESS
    receiver = episode.context.world.get(ports.values["receiver"]).part("container").keypoint
    # the pourer's bottom is its keypoint's height at the grasp below its keypoint: the
    # ring meets it at H = 0.15 and stands 3 cm under it at H = 0.19
    bottom = float(robot.held.object_at_grasp.part("container").keypoint[2])
    angles = np.linspace(0, 2 * np.pi, 72, endpoint=False)
    radii = np.linspace(0.02, 0.12, 6)
    ring = np.array(
        [
            receiver + [r * np.cos(a), r * np.sin(a), 0.16 - bottom + dz]
            for a in angles
            for r in radii
            for dz in (-0.01, 0.0, 0.01)
        ]
    )
    robot.camera_points.append(ring)
    robot.set_obstacles()
    pour = make("pour", episode, ports, into="{receiver}", **params)
    return episode, robot, receiver, run(pour, episode), pour


def test_pour_goes_higher_when_no_pouring_pose_at_h_is_reachable(pool):
    episode, robot, receiver, status, pour = blocked_pour(pool)
    assert status == Status.FAILURE
    assert "no reachable pouring pose" in pour.feedback_message
    episode, robot, receiver, status, pour = blocked_pour(pool, heights=[0.15, 0.19, 0.22])
    assert status == Status.SUCCESS, pour.feedback_message
    assert pour.feedback_message.endswith("from H = 0.19 m"), pour.feedback_message
    held = robot.held_acfs_world().part("container").keypoint
    assert abs(held[2] - receiver[2] - 0.19) < 0.02, held[2] - receiver[2]
    assert run(make("wait", episode, DictPorts(), seconds=1.0), episode) == Status.SUCCESS
    success, reason, _ = episode.evaluate()
    assert success, reason


# --- putting down among spilled particles: tests/scenarios/test_bottle_put_down_among_spilled_particles.py
def test_clearing_debris_keeps_what_is_tall_or_beside_the_footprint(pool):
    episode = pool.get(TaskSpec(BOTTLE), ORACLE, 1)
    robot = episode.context.robot
    ports = perceive(episode, "bottle")
    assert run(make("grasp", episode, ports, object="{obj}"), episode) == Status.SUCCESS
    tcp = robot.tcp_pose()
    under = robot.held_acfs_world().part("container").keypoint.copy()
    z0 = robot.planner.table_top_z
    low_under = [under[0], under[1], z0 + 0.009]
    tall_under = [under[0], under[1], z0 + 0.03]
    low_beside = [under[0] + 0.15, under[1], z0 + 0.009]
    robot.camera_points = [np.array([low_under, tall_under, low_beside])]
    assert robot.clear_debris_under(tcp) == 1
    left = np.concatenate(robot.camera_points)
    np.testing.assert_allclose(left, [tall_under, low_beside])


def slip_during(skill, episode, phase: str) -> None:
    """Tick ``skill`` until its ``phase`` runs, then open the hand as a slip would (the
    gripper and the command of the skill's motion stream)."""
    for _ in range(2000):
        status = tick(skill, episode)
        if status != Status.RUNNING or skill.feedback_message.startswith(phase):
            break
    assert status == Status.RUNNING, skill.feedback_message
    slip(episode.context.robot, skill)


def test_place_fails_when_the_object_slips_from_the_hand_on_the_way(pool):
    # scenario "an object slips from the hand on its way down": the hand opens mid-carry (as
    # a slip would); place must not report the object put down
    episode = pool.get(TaskSpec(MUG), ORACLE, 1)
    ports = perceive(episode, "mug")
    grasp = make("grasp", episode, ports, object="{obj}", part="handle")
    assert run(grasp, episode) == Status.SUCCESS, grasp.feedback_message
    assert run(make("lift", episode, ports, height=0.15), episode) == Status.SUCCESS
    place = make("place", episode, ports)
    slip_during(place, episode, "carry above the place")
    assert run(place, episode) == Status.FAILURE
    assert "slipped from the hand during 'carry above the place'" in place.feedback_message
    assert episode.context.robot.held is None  # the world model lets go of it too


def test_stir_fails_when_the_spoon_slips_from_the_hand_on_the_way(pool):
    # scenario "a spoon slips from the hand as it is turned head-down": the hand opens while
    # the spoon is brought above the container; stir must not report a stir
    episode = pool.get(TaskSpec("ACF-Stir-v1"), ORACLE, 0)
    ports = perceive(episode, "spoon")
    select = make("select", episode, ports, category="bowl", **{"as": "bowl"})
    assert run(select, episode) == Status.SUCCESS, select.feedback_message
    grasp = make("grasp", episode, ports, object="{obj}", part="stir", hold="end")
    assert run(grasp, episode) == Status.SUCCESS, grasp.feedback_message
    assert run(make("lift", episode, ports, height=0.15), episode) == Status.SUCCESS
    stir = make("stir", episode, ports, **{"in": "{bowl}"})
    slip_during(stir, episode, "bring the spoon head-down")
    assert run(stir, episode) == Status.FAILURE
    assert "the spoon slipped from the hand during 'bring the spoon" in stir.feedback_message
    assert episode.context.robot.held is None
