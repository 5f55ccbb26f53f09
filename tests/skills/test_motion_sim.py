"""End to end in ManiSkill (PickCube-v1, pd_joint_pos): plan, time, stream, grasp, lift."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.slow


def test_pick_cube_with_the_motion_layer():
    import gymnasium as gym
    import mani_skill.envs  # noqa: F401  (registers the envs)

    from acfbt.skills.motion.planner import STRAIGHT_OR_FREE, MotionPlanner, pose_error
    from acfbt.skills.motion.stream import (
        GRIPPER_CLOSED,
        GRIPPER_OPEN,
        TrajectoryStream,
        hold_action,
    )

    env = gym.make("PickCube-v1", obs_mode="state", control_mode="pd_joint_pos", sim_backend="cpu")
    try:
        env.reset(seed=0)
        u = env.unwrapped
        planner = MotionPlanner(base_pose=u.agent.robot.pose.sp, dt=u.control_timestep)

        def qpos():
            return u.agent.robot.get_qpos()[0].numpy()

        def tcp():
            return u.agent.tcp.pose.sp.to_transformation_matrix()

        def run(result, gripper):
            assert result.success, result.status
            stream = TrajectoryStream(result.trajectory, gripper, settle_steps=5)
            while not stream.done:
                for action in stream.next_chunk(5):
                    env.step(action)

        assert pose_error(planner.fk(qpos()), tcp())[0] < 1e-4
        cube = u.cube.pose.sp.p
        above = tcp()
        above[:3, 3] = cube + [0, 0, 0.1]
        run(planner.plan_to_pose(above, qpos()), GRIPPER_OPEN)
        assert pose_error(tcp(), above)[0] < 0.01
        at = above.copy()
        at[2, 3] = cube[2]
        run(planner.plan_to_pose(at, qpos(), planners=STRAIGHT_OR_FREE), GRIPPER_OPEN)
        for _ in range(10):
            env.step(hold_action(qpos()[:7], GRIPPER_CLOSED))
        run(planner.plan_to_pose(above, qpos(), planners=STRAIGHT_OR_FREE), GRIPPER_CLOSED)
        assert bool(u.agent.is_grasping(u.cube)[0])
        assert u.cube.pose.sp.p[2] > cube[2] + 0.08
        np.testing.assert_allclose(qpos()[7:], qpos()[7], atol=1e-3)  # mimic fingers
    finally:
        env.close()
