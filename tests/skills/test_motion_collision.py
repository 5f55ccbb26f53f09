"""Obstacle-cloud filters."""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.collision import (
    build_obstacle_cloud,
    distance_to_segments,
    remove_held_object_points,
    remove_near,
    voxel_downsample,
)


def test_distance_to_segments():
    d = distance_to_segments(np.array([[0.5, 1.0, 0], [2.0, 0, 0]]), [[0, 0, 0]], [[1, 0, 0]])
    np.testing.assert_allclose(d, [1.0, 1.0])


def test_voxel_downsample_one_point_per_voxel():
    rng = np.random.default_rng(0)
    pts = rng.uniform(0, 0.1, (5000, 3))
    down = voxel_downsample(pts, 0.01)
    assert len(down) <= 1000
    assert len(np.unique(np.floor(down / 0.01), axis=0)) == len(down)


def test_build_obstacle_cloud_filters():
    rng = np.random.default_rng(1)
    table = np.c_[rng.uniform(-0.3, 0.3, (500, 2)), np.zeros(500)]
    obstacle = rng.normal([0.1, 0.2, 0.1], 0.01, (300, 3))
    target = rng.normal([0.1, -0.2, 0.08], 0.01, (300, 3))
    arm = np.linspace([-0.615, 0, 0.3], [0.0, 0, 0.3], 200)  # points along the arm
    held = rng.normal([0.0, 0.0, 0.25], 0.005, (100, 3))  # just ahead of the TCP
    links = {"panda_link0": np.array([-0.615, 0, 0.3]), "panda_hand_tcp": np.array([0.0, 0, 0.3])}
    tcp = np.eye(4)
    tcp[:3, 3] = [0.0, 0.0, 0.3]
    tcp[:3, :3] = np.diag([1.0, -1.0, -1.0])  # z down
    box = np.eye(4)
    box[:3, 3] = [0, 0, 0.05]
    cloud = build_obstacle_cloud(
        [np.concatenate([table, obstacle, arm]), np.concatenate([target, held])],
        link_positions=links,
        robot_radius=0.05,
        hand_radius=0.03,
        tcp_pose=tcp,
        held_box_in_tcp=box,
        held_half_extents=[0.03, 0.03, 0.03],
        exclude=[(np.array([0.1, -0.2, 0.08]), 0.06)],
    )
    assert len(cloud) > 0
    assert np.all(cloud[:, 2] >= 0.005)  # table gone
    assert np.all(np.linalg.norm(cloud - [0.1, -0.2, 0.08], axis=1) > 0.05)  # target gone
    assert np.all(np.abs(cloud[:, 1]) > 0.1)  # arm and held object gone
    assert np.all(np.linalg.norm(cloud - [0.1, 0.2, 0.1], axis=1) < 0.06)  # obstacle kept


def test_held_mask_and_remove_near():
    pts = np.eye(3)
    assert len(remove_held_object_points(pts, mask=[True, False, False])) == 2
    assert len(remove_near(pts, [1, 0, 0], 0.1)) == 2
