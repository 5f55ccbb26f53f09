"""The simulated world: stability, liquid, goals on real states, cameras, determinism, bad input."""

import numpy as np
import pytest
import sapien

from acfbt.errors import UserError
from acfbt.tasks.layout import (
    Footprint,
    PlacementError,
    Workspace,
    footprints_overlap,
    place_footprints,
)
from acfbt.tasks.liquid import particle_shapes
from acfbt.tasks.objects import FAMILIES
from acfbt.tasks.registry import make_env, task_ids


def _hold_still(env, steps):
    u = env.unwrapped
    q = u.agent.robot.get_qpos()[0].numpy()
    action = np.concatenate([q[:7], [1.0]])
    for _ in range(steps):
        env.step(action)


def _tilt_deg(pose4):
    return float(np.degrees(np.arccos(np.clip(pose4[2, 2], -1, 1))))


@pytest.mark.parametrize("split", ["train", "novel"])
def test_every_family_comes_to_rest_upright(env_cache, split):
    env = env_cache("ACF-Scene-v1", categories=list(FAMILIES), clutter="cluttered", split=split)
    for seed in (0, 1):
        env.reset(seed=seed)
        u = env.unwrapped
        start = {o.name: u.object_pose(o.name) for o in u.plan.objects}
        _hold_still(env, 30)  # 1.5 s
        for obj in u.plan.objects:
            now = u.object_pose(obj.name)
            assert _tilt_deg(now) < 3.0, f"{obj.category} tipped over ({_tilt_deg(now):.1f} deg)"
            assert np.linalg.norm(now[:3, 3] - start[obj.name][:3, 3]) < 0.01, (
                f"{obj.category} slid"
            )


def test_acfs_follow_the_object(env_cache):
    env = env_cache("ACF-GraspMug-v1")
    env.reset(seed=4)
    u = env.unwrapped
    mug = u.object("target")
    before = u.object_acfs(mug)
    moved = sapien.Pose(p=[0.05, -0.1, 0.2], q=[np.cos(0.3), 0, 0, np.sin(0.3)])
    mug.actor.set_pose(moved)
    after = u.object_acfs(mug)
    m = moved.to_transformation_matrix()
    local = mug.model.parts["handle"].keypoint
    np.testing.assert_allclose(
        after.part("handle").keypoint, m[:3, :3] @ local + m[:3, 3], atol=1e-5
    )
    assert not np.allclose(after.part("handle").keypoint, before.part("handle").keypoint)
    np.testing.assert_allclose(after.part("container").axis, [0, 0, 1], atol=1e-5)


@pytest.mark.parametrize("task", ["ACF-Pour-v1", "ACF-DrinkServe-v1"])
def test_liquid_stays_in_a_resting_container(env_cache, task):
    env = env_cache(task)
    env.reset(seed=2)
    u = env.unwrapped
    _hold_still(env, 100)  # 5 s of simulated time
    for source in u.fills:
        report = u.liquid_report(source)
        assert report[source] >= 0.98 * report["total"], report


def test_pour_ratio_from_moved_particles(env_cache):
    env = env_cache("ACF-Pour-v1")
    env.reset(seed=3)
    u = env.unwrapped
    particles = u.particles["pourer"]
    bowl = u.object_acfs(u.object("receiver")).part("container").keypoint
    for i, actor in enumerate(particles[:20]):  # 20 into the bowl
        actor.set_pose(
            sapien.Pose(p=bowl + [0.01 * (i % 4) - 0.015, 0.01 * (i // 4 % 4) - 0.015, 0.0])
        )
    for i, actor in enumerate(particles[20:25]):  # 5 spilled on the table, far away
        actor.set_pose(sapien.Pose(p=[0.3, 0.3 + 0.02 * i, 0.005]))
    value = u.goal_value()
    metrics = value.leaves()[0].measured
    assert metrics["lost"] == 25 and metrics["received"] == 20
    assert metrics["ratio"] == pytest.approx(0.8)
    assert value.ok, value.text
    assert value.text == "poured: 20 of 25 particles from pourer in receiver (0.80 > 0.7) ok"


def test_teleported_target_that_nobody_holds_is_no_grasp(env_cache):
    env = env_cache("ACF-GraspBottle-v1")
    env.reset(seed=0)
    u = env.unwrapped
    target = u.object("target")
    p = target.actor.pose.sp
    target.actor.set_pose(sapien.Pose(p=p.p + [0, 0, 0.15], q=p.q))
    _hold_still(env, 30)
    value = u.goal_value()
    assert not value.ok and any(
        why in value.text for why in ("dropped", "held only", "not lifted")
    ), value.text


def test_cameras_give_rgbd_with_correct_depth_and_part_masks(env_cache):
    env = env_cache("ACF-GraspMug-v1")
    env.reset(seed=1)
    u = env.unwrapped
    frames = u.observe()
    assert set(frames) == {"left", "right"}
    mug = u.object("target")
    world2obj = np.linalg.inv(u.object_pose("target"))
    r_in, wall = mug.model.params["radius"], mug.model.params["wall"]
    for frame in frames.values():
        assert frame.rgb.shape == (240, 320, 3) and frame.rgb.std() > 5
        assert (frame.depth > 0).mean() > 0.9
        # depth agrees with known geometry: container pixels of the mug's wall lie on its surface
        ids = [
            k
            for k, v in frame.part_labels.items()
            if v.object_id == "target" and v.part == "container"
        ]
        mask = np.isin(frame.part_seg, ids)
        assert mask.sum() > 50
        pts = frame.points_world()[mask]
        local = pts @ world2obj[:3, :3].T + world2obj[:3, 3]
        radial = np.hypot(local[:, 0], local[:, 1])
        on_wall = local[:, 2] < mug.model.params["height"] - 0.004
        outside = radial[on_wall] - (r_in + wall)
        assert np.median(np.abs(outside)) < 0.005
        # table top is at z = 0
        table = (frame.object_seg == 0) & (frame.depth > 0)
        zs = frame.points_world()[table][:, 2]
        near_table = zs[np.abs(zs) < 0.02]
        assert len(near_table) > 1000 and np.median(np.abs(near_table)) < 0.005
        # the visible container keypoint's pixel carries the container's part id
        acf = u.object_acfs(mug).part("handle")
        world2cam = np.linalg.inv(frame.cam2world)
        pc = world2cam[:3, :3] @ acf.keypoint + world2cam[:3, 3]
        uv = (frame.intrinsics @ (pc / pc[2]))[:2].round().astype(int)
        handle_ids = [k for k, v in frame.part_labels.items() if v.part == "handle"]
        if 0 <= uv[0] < 320 and 0 <= uv[1] < 240 and abs(frame.depth[uv[1], uv[0]] - pc[2]) < 0.01:
            window = frame.part_seg[uv[1] - 2 : uv[1] + 3, uv[0] - 2 : uv[0] + 3]
            assert np.isin(window, handle_ids).any()


def test_same_seed_same_scene_and_different_seeds_differ(env_cache):
    env = env_cache("ACF-DrinkServe-v1")

    def snapshot(seed):
        env.reset(seed=seed)
        u = env.unwrapped
        return [
            (
                o.category,
                round(o.yaw, 6),
                tuple(np.round(o.xy, 6)),
                tuple(sorted(o.model.params.items())),
                o.color,
            )
            for o in u.plan.objects
        ]

    assert snapshot(11) == snapshot(11)
    assert snapshot(11) != snapshot(12)


def test_task_listing_and_unknown_task():
    ids = task_ids()
    for t in (
        "ACF-GraspMug-v1",
        "ACF-GraspBottle-v1",
        "ACF-GraspSpoon-v1",
        "ACF-Pour-v1",
        "ACF-Stir-v1",
        "ACF-DrinkServe-v1",
    ):
        assert t in ids
    with pytest.raises(
        UserError, match="did you mean 'ACF-GraspMug-v1'.*known tasks: ACF-DrinkServe-v1"
    ):
        make_env("ACF-GraspMugg-v1")


def test_overfull_table_fails_clearly():
    rng = np.random.default_rng(0)
    box = Footprint((0.0, 0.0), (0.06, 0.06))
    with pytest.raises(PlacementError, match="use fewer objects"):
        place_footprints([box] * 40, [0.0] * 40, rng, "uncluttered")
    long = Footprint((0.0, 0.0), (0.15, 0.02))
    tiny = Workspace(x=(0.0, 0.01), y=(0.0, 0.01))
    with pytest.raises(PlacementError, match="could not place object 2 of 2"):
        place_footprints(
            [box, box], [0.0, 0.0], rng, "cluttered", regions={0: tiny, 1: tiny}, tries=30
        )
    yaws = list(rng.uniform(-3, 3, 8))
    small = Footprint((0.01, 0.0), (0.04, 0.04))
    fps = [long] * 3 + [small] * 5
    centres = place_footprints(fps, yaws, rng, "cluttered")
    for i in range(8):
        for j in range(i):
            assert not footprints_overlap(fps[i], centres[i], yaws[i], fps[j], centres[j], yaws[j])


def test_the_arm_starts_clear_of_a_tall_bottle_at_the_tables_centre(env_cache):
    """Development seed 1005 puts a 0.20 m bottle 4 cm from the table's centre, under where ManiSkill's
    rest pose holds the fingertips (0.17 m up): the episode must not start by knocking it
    over."""
    env = env_cache("ACF-GraspBottle-v1")
    env.reset(seed=1005)
    u = env.unwrapped
    bottle = u.object("target")
    top = bottle.model.params["body_height"] + bottle.model.params["shoulder_height"]
    assert top + bottle.model.params["neck_height"] > 0.19
    assert np.linalg.norm(bottle.xy) < 0.05
    _hold_still(env, 30)
    assert _tilt_deg(u.object_pose("target")) < 3.0


def test_the_ready_pose_holds_the_hand_above_the_tallest_object():
    from acfbt.core.robot import PANDA_READY_QPOS
    from acfbt.skills.motion.planner import MotionPlanner

    tallest = max(
        hi
        for fam in FAMILIES.values()
        for name, (lo, hi) in {**fam.space.train, **fam.space.novel}.items()
        if name == "body_height"
    )
    tcp = MotionPlanner().fk(PANDA_READY_QPOS)
    assert tcp[2, 3] > tallest + 0.026 + 0.028 + 0.1  # neck and shoulder, 10 cm to spare


def test_per_step_success_can_be_left_to_the_end(env_cache):
    """The executor's envs skip ManiSkill's per-step info["success"]; the goal still gives
    the same verdict when asked."""
    every = env_cache("ACF-Pour-v1")
    lazy = env_cache("ACF-Pour-v1", evaluate_every_step=False)
    verdicts = []
    for env in (every, lazy):
        env.reset(seed=3)
        q = env.unwrapped.agent.robot.get_qpos()[0].numpy()
        _, _, _, _, info = env.step(np.concatenate([q[:7], [0.04]]))
        verdicts.append((("success" in info), env.unwrapped.goal_value().text))
    assert verdicts[0][0] and not verdicts[1][0]
    assert verdicts[0][1] == verdicts[1][1]


def _particle_offsets(u) -> set[float]:
    return {
        round(shape.get_contact_offset(), 6)
        for actors in u.particles.values()
        for shape in particle_shapes(actors)
    }


def test_the_particle_contact_offset_option_reaches_every_particle(env_cache):
    default = env_cache("ACF-Pour-v1")
    default.reset(seed=2)
    assert _particle_offsets(default.unwrapped) == {0.02}  # ManiSkill's scene default
    env = env_cache("ACF-Pour-v1", particle_contact_offset=0.005)
    env.reset(seed=2)
    u = env.unwrapped
    assert _particle_offsets(u) == {0.005}
    _hold_still(env, 100)  # the liquid still rests in its container
    report = u.liquid_report("pourer")
    assert report["pourer"] >= 0.98 * report["total"], report
