"""time_parameterize: limits at every sample, exact end points, at rest at both ends."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from acfbt.skills.motion.timing import (
    PANDA_ACC_LIMITS,
    PANDA_VEL_LIMITS,
    TimingError,
    clean_path,
    time_parameterize,
)

TOL = 1e-6
DT = 0.05


def check_trajectory(traj, path, vmax, amax):
    assert np.all(np.abs(traj.velocities) <= vmax * (1 + 1e-3) + TOL)
    assert np.all(np.abs(traj.accelerations) <= amax * (1 + 1e-3) + TOL)
    np.testing.assert_allclose(traj.positions[0], path[0], atol=1e-9)
    np.testing.assert_allclose(traj.positions[-1], path[-1], atol=1e-9)
    np.testing.assert_allclose(traj.velocities[0], 0, atol=1e-9)
    np.testing.assert_allclose(traj.velocities[-1], 0, atol=1e-9)
    assert traj.times[0] == 0.0
    assert np.all(np.diff(traj.times) > 0)
    assert np.all(np.diff(traj.times) <= DT + 1e-12)
    assert traj.duration == pytest.approx(traj.times[-1])
    assert traj.positions.shape == traj.velocities.shape == traj.accelerations.shape


paths = st.integers(2, 8).flatmap(
    lambda n: arrays(np.float64, (n, 7), elements=st.floats(-1.5, 1.5, allow_nan=False))
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(path=paths, speed=st.sampled_from([1.0, 0.5, 0.25]))
def test_limits_and_endpoints_hold_on_random_paths(path, speed):
    if np.max(np.linalg.norm(np.diff(path, axis=0), axis=1)) < 1e-6:
        traj = time_parameterize(path, dt=DT, speed_scale=speed)
        assert len(traj) == 1
        return
    traj = time_parameterize(path, dt=DT, speed_scale=speed)
    check_trajectory(traj, path, PANDA_VEL_LIMITS * speed, PANDA_ACC_LIMITS * speed)


def test_slower_speed_scale_takes_longer():
    path = np.array([np.zeros(7), np.full(7, 0.5), np.full(7, -0.2)])
    fast = time_parameterize(path, dt=DT)
    slow = time_parameterize(path, dt=DT, speed_scale=0.5)
    assert slow.duration > fast.duration * 1.3


def test_single_waypoint_is_a_stationary_trajectory():
    traj = time_parameterize(np.ones((1, 7)), dt=DT)
    assert len(traj) == 1 and traj.duration == 0.0
    np.testing.assert_allclose(traj.velocities, 0)


def test_duplicate_waypoints_are_dropped():
    path = np.array([np.zeros(7), np.zeros(7), np.full(7, 0.3), np.full(7, 0.3)])
    traj = time_parameterize(path, dt=DT)
    check_trajectory(traj, path, PANDA_VEL_LIMITS, PANDA_ACC_LIMITS)
    assert len(clean_path(path)) == 2
    assert len(time_parameterize(np.zeros((5, 7)), dt=DT)) == 1


def test_densify_bounds_segment_length():
    path = np.array([np.zeros(7), np.full(7, 1.0)])
    dense = clean_path(path, max_segment=0.25)
    assert len(dense) == 5
    assert np.max(np.abs(np.diff(dense, axis=0))) <= 0.25 + 1e-12


def test_other_dof_and_custom_limits():
    path = np.array([[0.0, 0.0], [1.0, -1.0]])
    traj = time_parameterize(path, [1.0, 2.0], [1.0, 1.0], dt=0.01)
    check_trajectory(traj, path, np.array([1.0, 2.0]), np.array([1.0, 1.0]))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"path": np.zeros((0, 7))}, "N >= 1"),
        ({"path": np.zeros(7)}, "N, dof"),
        ({"path": np.full((2, 7), np.nan)}, "non-finite"),
        ({"path": np.eye(7)[:2], "dt": 0.0}, "dt"),
        ({"path": np.eye(7)[:2], "speed_scale": -1.0}, "speed_scale"),
        ({"path": np.eye(7)[:2], "vel_limits": np.ones(6)}, "vel_limits"),
        ({"path": np.eye(7)[:2], "acc_limits": np.zeros(7)}, "acc_limits"),
    ],
)
def test_bad_input_raises_timing_error(kwargs, message):
    with pytest.raises(TimingError, match=message):
        time_parameterize(**kwargs)


def test_toppra_failure_is_a_timing_error(monkeypatch):
    import toppra.algorithm as algo

    monkeypatch.setattr(algo.TOPPRA, "compute_trajectory", lambda self, *a, **k: None)
    path = np.array([np.zeros(7), np.full(7, 0.3), np.zeros(7)])
    with pytest.raises(TimingError, match="no feasible"):
        time_parameterize(path, fallback=False)
    # the fallback stops at every waypoint
    traj = time_parameterize(path, dt=DT)
    check_trajectory(traj, path, PANDA_VEL_LIMITS, PANDA_ACC_LIMITS)
    assert np.any(np.all(np.abs(traj.positions - np.full(7, 0.3)) < 1e-9, axis=1))


def test_tiny_paths_are_timed_as_a_straight_move():
    path = np.array([np.zeros(7), np.full(7, 1e-5)])
    traj = time_parameterize(path, dt=DT)
    check_trajectory(traj, path, PANDA_VEL_LIMITS, PANDA_ACC_LIMITS)
    assert len(traj) >= 2


def test_straight_line_trajectory_limits():
    from acfbt.skills.motion.timing import straight_line_trajectory

    for d in (1e-4, 0.05, 2.0):
        q1 = np.linspace(-d, d, 7)
        traj = straight_line_trajectory(np.zeros(7), q1, PANDA_VEL_LIMITS, PANDA_ACC_LIMITS, DT)
        check_trajectory(traj, np.stack([np.zeros(7), q1]), PANDA_VEL_LIMITS, PANDA_ACC_LIMITS)
