"""TrajectoryStream: one pd_joint_pos action (7 joints + gripper) per control step."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.skills.motion.stream import (
    GRIPPER_CLOSED,
    GRIPPER_OPEN,
    TrajectoryStream,
    gripper_action_from_width,
    hold_action,
)
from acfbt.skills.motion.timing import time_parameterize


def test_stream_walks_the_trajectory_in_chunks():
    traj = time_parameterize(np.array([np.zeros(7), np.full(7, 0.4)]), dt=0.05)
    stream = TrajectoryStream(traj, GRIPPER_OPEN, settle_steps=2)
    actions = []
    while not stream.done:
        chunk = stream.next_chunk(5)
        assert 1 <= len(chunk) <= 5
        actions += chunk
    assert len(actions) == len(traj) + 2
    assert stream.next_chunk(5) == []
    arr = np.stack(actions)
    assert arr.shape[1] == 8 and arr.dtype == np.float32
    np.testing.assert_allclose(arr[: len(traj), :7], traj.positions, atol=1e-6)
    np.testing.assert_allclose(arr[-1, :7], traj.end, atol=1e-6)
    assert np.all(arr[:, 7] == GRIPPER_OPEN)
    assert stream.progress == 1.0


def test_hold_and_gripper_conventions():
    a = hold_action(np.arange(7) * 0.1, GRIPPER_CLOSED)
    assert a.shape == (8,) and a[7] == -1.0
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        hold_action(np.zeros(7), 1.5)
    assert gripper_action_from_width(0.08) == pytest.approx(1.0)
    assert gripper_action_from_width(-0.02) == pytest.approx(-1.0)
    assert gripper_action_from_width(0.03) == pytest.approx(0.0)
