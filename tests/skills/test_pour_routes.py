"""The pour's transport routes: over what stands between the pourer and the receiver."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.skills.builtin.pour import carry_height, over_transport

UP = np.array([0.0, 0.0, 1.0])


def test_carry_height_clears_the_tallest_point_near_the_way_only():
    start, target = np.array([0.0, 0.2, 0.15]), np.array([0.0, -0.2, 0.2])
    bottle_top = np.array([[0.02, 0.0, 0.21]])  # on the way
    far_post = np.array([[0.4, 0.0, 0.5]])  # 0.4 m to the side: not in the way
    points = np.vstack([bottle_top, far_post])
    # a container whose bottom is 0.05 m under its keypoint, 0.04 m above the bottle's top
    assert carry_height(points, start, target, 0.05) == pytest.approx(0.21 + 0.05 + 0.04)
    # nothing near the way: the higher of the two ends
    assert carry_height(far_post, start, target, 0.05) == pytest.approx(0.2)
    assert carry_height(np.zeros((0, 3)), start, target, 0.05) == pytest.approx(0.2)


def test_over_transport_goes_up_across_and_down_keeping_the_axis_upright():
    tcp = np.eye(4)
    tcp[:3, 3] = [0.0, 0.25, 0.15]  # the TCP 5 cm beside the keypoint (a handle grasp)
    keypoint, target = np.array([0.0, 0.2, 0.15]), np.array([0.1, -0.2, 0.18])
    poses = over_transport(tcp, keypoint, target, np.pi / 2, carry_z=0.32)
    offset = tcp[:3, 3] - keypoint
    kps = []
    for pose in poses:
        # the rotation only turns about the vertical: the container axis stays upright
        np.testing.assert_allclose(pose[:3, :3] @ UP, UP, atol=1e-9)
        kps.append(pose[:3, 3] - pose[:3, :3] @ offset)
    kps = np.array(kps)
    np.testing.assert_allclose(kps[-1], target, atol=1e-9)
    assert kps[:, 2].max() == pytest.approx(0.32)
    rise = np.argmax(kps[:, 2] >= 0.32 - 1e-9)
    np.testing.assert_allclose(kps[: rise + 1, :2], np.tile(keypoint[:2], (rise + 1, 1)))
    # the final turn is the yaw: the TCP offset ends turned by 90 degrees
    np.testing.assert_allclose(poses[-1][:3, :3] @ np.array([1.0, 0, 0]), [0, 1.0, 0], atol=1e-9)
