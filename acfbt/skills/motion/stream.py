"""Stream a timed trajectory to a ManiSkill Panda in control mode ``pd_joint_pos``.

The action convention (ManiSkill 3.0.1, ``mani_skill/agents/robots/panda/panda.py``):
``pd_joint_pos`` = arm ``PDJointPosControllerConfig(normalize_action=False)`` + gripper
``PDJointPosMimicControllerConfig(lower=-0.01, upper=0.04)`` whose ``normalize_action``
defaults to True. So an action has 8 values:

- ``action[:7]``: absolute arm joint targets in radians (not normalised);
- ``action[7]``: ONE gripper value in [-1, 1] (clipped), mapped linearly to the finger
  joint target -0.01 .. 0.04 m (each finger; the second finger mimics the first):
  ``+1`` = fully open (0.04 m per finger, 8 cm between the pads), ``-1`` = closed
  (target -0.01 m, i.e. squeezing: the "trick to have force when the object is thin").
  ManiSkill's own motion-planning solutions use OPEN = 1, CLOSED = -1.
"""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.timing import Trajectory

GRIPPER_OPEN = 1.0
GRIPPER_CLOSED = -1.0
GRIPPER_FINGER_RANGE = (-0.01, 0.04)
"""Finger joint target (m) at gripper action -1 and +1."""
ARM_DOF = 7


def gripper_action_from_width(width: float) -> float:
    """The normalised gripper action whose finger target gives this opening ``width``
    (m between the pads = 2 x finger joint value), clipped to [-1, 1]."""
    lo, hi = GRIPPER_FINGER_RANGE
    return float(np.clip(2.0 * (width / 2.0 - lo) / (hi - lo) - 1.0, -1.0, 1.0))


def make_action(q, gripper: float) -> np.ndarray:
    """An 8-dim ``pd_joint_pos`` action (float32): 7 joint targets + the gripper value."""
    q = np.asarray(q, dtype=np.float64).reshape(-1)[:ARM_DOF]
    if q.shape[0] != ARM_DOF:
        raise ValueError(f"need {ARM_DOF} arm joint values, got {q.shape[0]}")
    if not -1.0 <= gripper <= 1.0:
        raise ValueError(f"gripper action must be in [-1, 1] (+1 open, -1 closed), got {gripper}")
    return np.concatenate([q, [gripper]]).astype(np.float32)


def hold_action(q_current, gripper: float) -> np.ndarray:
    """The action that holds the arm still at ``q_current`` with the gripper at ``gripper``."""
    return make_action(q_current, gripper)


class TrajectoryStream:
    """Hands out one ``pd_joint_pos`` action per control step along ``trajectory``.

    The gripper value is constant for the whole stream (open/close the gripper with a
    stream of ``hold_action``s, or ``set_gripper``). After the last sample, ``done`` is
    True; ``settle_steps`` extra copies of the final target are sent first so the PD
    controller can catch up with the path's end.
    """

    def __init__(
        self, trajectory: Trajectory, gripper: float = GRIPPER_OPEN, *, settle_steps: int = 0
    ) -> None:
        if len(trajectory) == 0:
            raise ValueError("cannot stream an empty trajectory")
        self.trajectory = trajectory
        self.gripper = float(gripper)
        make_action(trajectory.positions[0], self.gripper)  # validate once
        self.settle_steps = int(settle_steps)
        self.index = 0

    @property
    def total_steps(self) -> int:
        return len(self.trajectory) + self.settle_steps

    @property
    def remaining(self) -> int:
        return max(0, self.total_steps - self.index)

    @property
    def done(self) -> bool:
        return self.index >= self.total_steps

    @property
    def progress(self) -> float:
        return min(1.0, self.index / self.total_steps)

    def set_gripper(self, gripper: float) -> None:
        make_action(self.trajectory.positions[0], gripper)
        self.gripper = float(gripper)

    def next_action(self) -> np.ndarray:
        """The next action; past the end, the final target again (holding)."""
        i = min(self.index, len(self.trajectory) - 1)
        self.index = min(self.index + 1, self.total_steps)
        return make_action(self.trajectory.positions[i], self.gripper)

    def next_chunk(self, max_steps: int) -> list[np.ndarray]:
        """Up to ``max_steps`` next actions (fewer at the end, none when done)."""
        if max_steps < 0:
            raise ValueError(f"max_steps must be >= 0, got {max_steps}")
        return [self.next_action() for _ in range(min(max_steps, self.remaining))]

    def hold_action(self, q_current, gripper: float | None = None) -> np.ndarray:
        return hold_action(q_current, self.gripper if gripper is None else gripper)
