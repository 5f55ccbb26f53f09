"""MotionPlanner with the real mplib model of ManiSkill's Panda (built once, ~1 s)."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.robot import PANDA_REST_QPOS
from acfbt.skills.builtin.arm import lift_target
from acfbt.skills.grasping.candidates import grasp_candidates, rank_candidates
from acfbt.skills.motion import planner as planner_module
from acfbt.skills.motion.cartesian import rotation_about
from acfbt.skills.motion.collision import build_obstacle_cloud
from acfbt.skills.motion.planner import (
    FREE,
    STRAIGHT,
    STRAIGHT_OR_FREE,
    MotionPlanner,
    PlanningError,
    pose_error,
    to_matrix,
)
from acfbt.skills.motion.seeding import seed_planning
from acfbt.skills.motion.stream import TrajectoryStream

DT = 0.05
POS_TOL, ROT_TOL = 0.01, np.deg2rad(2.0)


@pytest.fixture(scope="module")
def planner():
    p = MotionPlanner(dt=DT)
    yield p


@pytest.fixture(autouse=True)
def clean_world(planner):
    planner.clear_obstacle_points()
    planner.detach()
    yield


def down_pose(x, y, z):
    pose = np.eye(4)
    pose[:3, :3] = np.diag([1.0, -1.0, -1.0])  # TCP z pointing down
    pose[:3, 3] = [x, y, z]
    return pose


def reached(planner, result, target):
    assert result.success, result.status
    traj = result.trajectory
    assert traj.dt == DT and traj.positions.shape[1] == 7
    np.testing.assert_allclose(traj.start, result.path[0], atol=1e-9)
    dp, dr = pose_error(planner.fk(traj.end), target)
    assert dp < POS_TOL and dr < ROT_TOL, (dp, np.rad2deg(dr))


def test_world_frame_fk_matches_the_base_offset(planner):
    tcp = planner.fk(PANDA_REST_QPOS)
    # the rest pose puts the TCP ~0.615 m in front of the base: near the world origin
    np.testing.assert_allclose(tcp[:3, 3], [0.0, 0.0, 0.17], atol=0.01)
    assert tcp[2, 2] < -0.99  # pointing down


def test_straight_move_reaches_the_target(planner):
    target = down_pose(0.05, 0.05, 0.10)
    res = planner.plan_to_pose(target, PANDA_REST_QPOS, planners=STRAIGHT_OR_FREE)
    assert res.method == "screw"
    reached(planner, res, target)
    assert res.planning_ms > 0 and res.toppra_ms > 0
    # the TCP stays near the straight line between start and goal
    start = planner.fk(PANDA_REST_QPOS)[:3, 3]
    for q in res.path[:: max(1, len(res.path) // 5)]:
        p = planner.fk(q)[:3, 3]
        d = target[:3, 3] - start
        off = (p - start) - np.dot(p - start, d) / np.dot(d, d) * d
        assert np.linalg.norm(off) < 0.01


def test_a_failed_screw_takes_the_joint_line_only_where_it_keeps_to_the_line(planner, monkeypatch):
    # the screw's steps can drift through the null space onto obstacle points although
    # both ends are clear (the forearm over a mug passing 0.9 cm short of a spoon); the
    # joint line to the nearest IK solution is the second way
    monkeypatch.setattr(
        planner_module, "screw_path", lambda *a, **k: ("screw plan failed: collision (x-y)", None)
    )
    start_q = planner.ik(down_pose(0.1, 0.1, 0.2), PANDA_REST_QPOS)[0]
    target = down_pose(0.1, 0.1, 0.1)
    res = planner.plan_to_pose(target, start_q, planners=STRAIGHT)
    assert res.method == "joint line" and "joint line: Success" in res.attempts
    reached(planner, res, target)
    start = planner.fk(start_q)[:3, 3]
    d = target[:3, 3] - start
    for q in res.path:
        p = planner.fk(q)[:3, 3] - start
        assert np.linalg.norm(p - np.dot(p, d) / np.dot(d, d) * d) <= 0.01
    # across the table the joint line bows away from the straight segment: refused
    start_q = planner.ik(down_pose(0.0, -0.3, 0.1), PANDA_REST_QPOS)[0]
    res = planner.plan_to_pose(down_pose(0.0, 0.3, 0.1), start_q, planners=STRAIGHT)
    assert not res.success and res.status.startswith("screw plan failed")
    assert any("leaves the line" in a for a in res.attempts), res.attempts


def test_free_move_with_rrt_and_qpos_goal(planner):
    target = down_pose(0.15, -0.2, 0.2)
    res = planner.plan_to_pose(target, PANDA_REST_QPOS, planners=FREE)
    assert res.method == "rrt"
    reached(planner, res, target)
    res2 = planner.plan_to_qpos(PANDA_REST_QPOS, res.trajectory.end)
    assert res2.success, res2.status
    np.testing.assert_allclose(res2.trajectory.end, PANDA_REST_QPOS, atol=1e-6)


def test_ik_solutions_are_valid(planner):
    target = down_pose(0.1, 0.1, 0.15)
    sols = planner.ik(target, PANDA_REST_QPOS)
    assert sols
    for q in sols:
        assert planner.within_limits(q) and not planner.collisions(q)
        dp, dr = pose_error(planner.fk(q), target)
        assert dp < 1e-3 and dr < 1e-2
    assert planner.ik(down_pose(2.0, 0, 0.2), PANDA_REST_QPOS) == []  # out of reach


def test_nearest_ik_is_the_seeds_own_branch_and_falls_back_to_the_restarts(planner):
    seed = planner.ik(down_pose(0.1, 0.1, 0.15), PANDA_REST_QPOS)[0]
    near = down_pose(0.12, 0.1, 0.15)  # 2 cm from the seed's pose
    sols = planner.ik(near, seed, nearest=True)
    assert len(sols) == 1
    dp, dr = pose_error(planner.fk(sols[0]), near)
    assert dp < 1e-3 and dr < 1e-2
    assert np.abs(sols[0] - seed).max() < 0.3  # the seed's branch, not a random restart's
    assert len(planner.ik(near, seed)) > 1  # without it: every branch the restarts find
    # a seed whose CLIK does not converge (past the base) still gets the restarts' answer
    far_seed = np.array([2.8, 1.7, 2.8, -0.1, 2.8, 3.7, 2.8])
    assert planner.ik(near, far_seed, nearest=True)
    assert planner.ik(down_pose(2.0, 0, 0.2), seed, nearest=True) == []


def test_ik_restarts_bound_what_a_pose_without_a_solution_costs(planner, monkeypatch):
    """A tree's ``motion: {ik_restarts: N}``: an unreachable pose costs N restarts in all,
    not a round and a retry of twice as many; a reachable one is still found."""
    rounds = []
    real = planner.mp.IK

    def counted(goal, seed, n_init_qpos, threshold):
        rounds.append(n_init_qpos)
        return real(goal, seed, n_init_qpos=n_init_qpos, threshold=threshold)

    monkeypatch.setattr(planner.mp, "IK", counted)
    unreachable = down_pose(2.0, 0, 0.2)

    def restarts(**options):
        rounds.clear()
        assert planner.ik(unreachable, PANDA_REST_QPOS, **options) == []
        return list(rounds)

    assert restarts(n_seeds=30) == [30, 60]  # unbounded: each caller's own rounds
    monkeypatch.setattr(planner, "ik_restarts", 30)
    assert restarts(n_seeds=30) == [30]
    assert restarts(n_seeds=20, nearest=True) == [1, 20, 10]  # the seed's CLIK is no restart
    assert restarts(n_seeds=6) == [6, 12]  # within the bound: unchanged
    assert planner.ik(down_pose(0.1, 0.1, 0.15), PANDA_REST_QPOS, n_seeds=30)


def test_obstacle_points_block_a_straight_move_and_rrt_goes_around(planner):
    start_q = planner.ik(down_pose(0.0, -0.2, 0.15), PANDA_REST_QPOS)[0]
    target = down_pose(0.0, 0.2, 0.15)
    rng = np.random.default_rng(0)
    wall = np.c_[
        rng.uniform(-0.08, 0.08, 1500), rng.uniform(-0.01, 0.01, 1500), rng.uniform(0.0, 0.25, 1500)
    ]
    cloud = build_obstacle_cloud(wall, link_positions=planner.link_positions(start_q))
    planner.set_obstacle_points(cloud)
    res = planner.plan_to_pose(target, start_q, planners=STRAIGHT)
    assert not res.success and "collision" in res.status
    res = planner.plan_to_pose(target, start_q, planners=STRAIGHT_OR_FREE)  # falls back to RRT
    assert res.method == "screw->rrt"
    reached(planner, res, target)
    for q in res.path:
        assert not planner.collisions(q)


def test_the_table_and_a_held_object(planner):
    q = PANDA_REST_QPOS
    assert not planner.plan_to_pose(down_pose(0.05, 0, -0.01), q, planners=STRAIGHT_OR_FREE).success
    # a 12 cm rod held below the TCP cannot go down to 9 cm above the table
    planner.attach_box([0.03, 0.03, 0.12], [0, 0, 0.06, 1, 0, 0, 0])
    assert planner.collisions(q) == []
    res = planner.plan_to_pose(down_pose(0.05, 0, 0.09), q, planners=STRAIGHT)
    assert not res.success and "collision" in res.status
    assert planner.plan_to_pose(down_pose(0.05, 0, 0.14), q, planners=STRAIGHT_OR_FREE).success
    planner.detach()
    assert planner.plan_to_pose(down_pose(0.05, 0, 0.09), q, planners=STRAIGHT_OR_FREE).success


def test_start_in_collision_is_reported(planner):
    tcp = planner.fk(PANDA_REST_QPOS)[:3, 3]
    planner.set_obstacle_points(tcp + np.zeros((1, 3)) + [0, 0, 0.1])
    res = planner.plan_to_pose(down_pose(0.1, 0.1, 0.2), PANDA_REST_QPOS, planners=FREE)
    assert not res.success and "Start state in collision" in res.status


def test_bad_inputs(planner):
    with pytest.raises(PlanningError, match="4x4"):
        planner.plan_to_pose(np.eye(3), PANDA_REST_QPOS)
    with pytest.raises(PlanningError, match="joint vector"):
        planner.plan_to_pose(down_pose(0, 0, 0.2), np.zeros(5))
    assert not planner.plan_to_qpos(np.full(7, 3.5), PANDA_REST_QPOS).success
    np.testing.assert_allclose(to_matrix([0, 0, 0, 1, 0, 0, 0]), np.eye(4))


def test_rank_mug_candidates_and_stream(planner):
    handle = ACF("handle", [0.05, 0.07, 0.08], [0, -1, 0])
    container = ACF("container", [0.05, 0.0, 0.06], [0, 0, 1])
    mug = ObjectACFs("mug", "mug", {"handle": handle, "container": container})
    cands = grasp_candidates(mug, yaw_deg=(0.0, 20.0), tilt_deg=(0.0, 30.0))
    assert len(cands) == 8
    ranked = rank_candidates(cands, planner, PANDA_REST_QPOS)
    assert len(ranked) == 8
    assert ranked[0].feasible
    tiers = [r.tier for r in ranked]
    assert tiers == sorted(tiers)
    best = ranked[0]
    approach = planner.plan_to_pose(
        best.candidate.pose, best.q_pre_grasp, planners=STRAIGHT_OR_FREE
    )
    reached(planner, approach, best.candidate.pose)
    stream = TrajectoryStream(approach.trajectory, gripper=1.0)
    actions = [a for _ in range(1000) if not stream.done for a in stream.next_chunk(5)]
    assert len(actions) == len(approach.trajectory)


def test_seeded_planning_repeats_ik_restarts_and_rrt(planner):
    """The same seed gives the same IK solutions and the same RRTConnect path (a worker that
    ran other episodes before plans like a fresh process); another seed another path."""
    from acfbt.skills.motion.seeding import seed_planning

    qa, qb = PANDA_REST_QPOS.copy(), PANDA_REST_QPOS.copy()
    qa[0], qb[0] = -1.0, 1.0
    centre = planner.fk(PANDA_REST_QPOS)[:3, 3]
    blob = centre + np.mgrid[-0.08:0.08:0.02, -0.08:0.08:0.02, -0.1:0.1:0.02].reshape(3, -1).T
    planner.set_obstacle_points(blob)
    goal = down_pose(0.05, 0.15, 0.25)

    def plan(seed):
        seed_planning(seed)
        sols = planner.ik(goal, np.zeros(7), check_collision=False)
        result = planner.plan_to_qpos(qb, qa)
        assert result.success and result.method == "rrt"
        return np.round(sols[-1], 6), result.path

    (ik1, path1), (ik2, path2), (_, path3) = plan(5), plan(5), plan(6)
    np.testing.assert_array_equal(ik1, ik2)
    assert path1.shape == path2.shape and np.allclose(path1, path2)
    assert path1.shape != path3.shape or not np.allclose(path1, path3)


def test_upright_joint_transport_keeps_the_pourer_upright(planner):
    from acfbt.skills.builtin.pour import upright_joint_transport

    start = planner.fk(PANDA_REST_QPOS)
    goal = start.copy()
    goal[:3, 3] += [0.12, 0.15, 0.05]
    axis_in_tcp = np.linalg.inv(start)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    path, why = upright_joint_transport(planner, PANDA_REST_QPOS, goal, axis_in_tcp)
    assert path is not None, why
    np.testing.assert_allclose(path[0], PANDA_REST_QPOS)
    assert pose_error(planner.fk(path[-1]), goal)[0] < POS_TOL
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.05 + 1e-9
    for q in path:
        up = planner.fk(q)[:3, :3] @ axis_in_tcp
        assert np.degrees(np.arccos(np.clip(up[2], -1, 1))) <= 15.0
    # a limit nobody can meet between two differently leaning poses
    tilted = goal.copy()
    tilted[:3, :3] = goal[:3, :3] @ np.array([[1, 0, 0], [0, 0.8, -0.6], [0, 0.6, 0.8]])
    path, why = upright_joint_transport(planner, PANDA_REST_QPOS, tilted, axis_in_tcp)
    assert path is None and "leans" in why


def test_plan_upright_keeps_the_axis_within_its_lean_where_the_joint_line_tips(planner):
    start = planner.fk(PANDA_REST_QPOS)
    axis_in_tcp = np.linalg.inv(start)[:3, :3] @ np.array([0.0, 0.0, 1.0])

    def lean(q) -> float:
        up = planner.fk(q)[:3, :3] @ axis_in_tcp
        return float(np.degrees(np.arccos(np.clip(up[2], -1, 1))))

    goal = start.copy()
    goal[:3, :3] = rotation_about(np.array([0.0, 0, 1]), -np.pi / 2) @ start[:3, :3]
    goal[:3, 3] += [-0.1, 0.35, 0.05]
    seed_planning(3)

    def line_lean(q_goal) -> float:
        line = PANDA_REST_QPOS + np.linspace(0, 1, 60)[:, None] * (q_goal - PANDA_REST_QPOS)
        return max(lean(q) for q in line)

    # of the IK branches, the one whose joint line tips the pourer most
    q_goal = max(planner.ik(goal, PANDA_REST_QPOS, n_seeds=40), key=line_lean)
    assert line_lean(q_goal) > 10.0
    result = planner.plan_upright(q_goal, PANDA_REST_QPOS, axis_in_tcp, max_lean_deg=5.0)
    assert result.success, result.status
    np.testing.assert_allclose(result.trajectory.positions[-1], q_goal, atol=1e-6)
    assert max(lean(q) for q in result.trajectory.positions) <= 5.5
    # a goal that itself leans cannot be reached on the manifold
    tipped = planner.ik(
        goal @ np.array([[1, 0, 0, 0], [0, 0.8, -0.6, 0], [0, 0.6, 0.8, 0], [0, 0, 0, 1]]), q_goal
    )
    refused = planner.plan_upright(tipped[0], PANDA_REST_QPOS, axis_in_tcp)
    assert not refused.success and "goal leans" in refused.status


def test_ik_chain_bisects_a_large_but_continuous_step(planner):
    from acfbt.skills.motion.cartesian import ik_chain

    start = planner.fk(PANDA_REST_QPOS)
    turned = start.copy()  # 80 deg about the approach axis: joint 7 turns about 1.4 rad
    turned[:3, :3] = start[:3, :3] @ rotation_about(np.array([0.0, 0, 1]), np.radians(80))
    path, why = ik_chain(planner, [turned], PANDA_REST_QPOS, refine=0)
    assert path is None and "IK jumps" in why and "waypoint 1 of 1" in why
    path, why = ik_chain(planner, [turned], PANDA_REST_QPOS)
    assert path is not None, why
    assert len(path) > 2  # the halfway solutions joined the path
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.5 + 1e-9
    assert pose_error(planner.fk(path[-1]), turned)[0] < POS_TOL
    assert pose_error(planner.fk(path[-1]), turned)[1] < np.radians(1)


def test_lift_draws_an_object_at_the_edge_of_the_workspace_toward_the_robot(planner):
    base = planner.base_pose[:3, 3]
    edge = down_pose(base[0] + 0.80, 0.0, 0.08)  # top-down grasp 0.8 m out
    q = planner.ik(edge, PANDA_REST_QPOS)
    assert q, "the grasp pose itself must be reachable for this test"
    straight_up = edge.copy()
    straight_up[2, 3] += 0.3
    assert not planner.ik(straight_up, q[0])
    pose, rise, drawn, _ = lift_target(planner, edge, q[0], 0.3, 0.3)
    assert rise == 0.3 and drawn > 0 and planner.ik(pose, q[0])
    assert pose[2, 3] == pytest.approx(edge[2, 3] + 0.3)
    assert np.linalg.norm(pose[:2, 3] - base[:2]) == pytest.approx(0.80 - drawn, abs=1e-6)
    # where straight up is reachable nothing is drawn in
    near = down_pose(base[0] + 0.5, 0.0, 0.08)
    pose, rise, drawn, _ = lift_target(
        planner, near, planner.ik(near, PANDA_REST_QPOS)[0], 0.15, 0.3
    )
    assert drawn == 0.0 and pose[2, 3] == pytest.approx(0.08 + 0.15)


def test_lift_goes_as_high_as_the_wrist_allows_when_no_draw_in_reaches_the_height(planner):
    """A side grasp of a far bottle with the hand's x axis down: 0.15 m up no IK exists even
    drawn in (joint limits of the wrist), 0.10 m up one does."""
    q = np.array([0.517, 1.098, -0.866, -1.848, -2.841, 2.174, 1.386])
    grasp = planner.fk(q)
    pose, rise, drawn, _ = lift_target(planner, grasp, q, 0.15, 0.12)
    assert rise == 0.15 and not planner.ik(pose, q)  # no fallback below the height asked
    pose, rise, drawn, q_lift = lift_target(planner, grasp, q, 0.15, 0.12, min_height=0.08)
    assert 0.08 <= rise < 0.15 and q_lift is not None
    assert pose_error(planner.fk(q_lift), pose)[0] < POS_TOL
    assert pose[2, 3] == pytest.approx(grasp[2, 3] + rise)


def test_plans_after_a_constrained_plan_are_unconstrained(planner):
    """mplib 0.1.1's OMPL planner kept the constrained space after a constrained call, so
    the next ordinary plan failed ("Approximate solution"): plan_upright uses its own."""
    tcp = planner.fk(PANDA_REST_QPOS)
    tipped = tcp.copy()
    tipped[:3, :3] = rotation_about(np.array([1.0, 0, 0]), np.radians(60)) @ tcp[:3, :3]
    tipped[:3, 3] += [0.1, 0.1, 0.0]
    q_tipped = planner.ik(tipped, PANDA_REST_QPOS)[0]
    axis_in_tcp = np.linalg.inv(tcp)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    goal = tcp.copy()
    goal[:3, :3] = rotation_about(np.array([0.0, 0, 1]), np.pi / 2) @ tcp[:3, :3]
    goal[:3, 3] += [0.1, 0.3, 0.0]
    upright = planner.plan_upright(
        planner.ik(goal, PANDA_REST_QPOS)[0], PANDA_REST_QPOS, axis_in_tcp
    )
    assert upright.success, upright.status
    after = planner.plan_to_qpos(q_tipped, PANDA_REST_QPOS)
    assert after.success, after.status
