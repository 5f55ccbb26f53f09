"""Scenario "a lift's only goal on another IK branch".

A far bottle is held in a side grasp with the wrist near its limits: the only IK solution
15 cm up turns the wrist 5.8 rad, onto another branch, and an arm swinging between branches
with a full bottle spills it. Without the rule the lift's goal is that solution; with it
(``acfbt.skills.builtin.arm.LIFT_MAX_TRAVEL``) the lift stops lower, as high as it can on
the arm's own branch.
"""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.skills.builtin.arm import LIFT_MAX_TRAVEL, lift_target


class BranchyArm:
    """IK near the start up to 10 cm above it; above that only on another branch."""

    base_position = np.zeros(3)

    def ik(self, pose, q, nearest=False):
        far = pose[2, 3] > 0.5 + 0.10 + 1e-9
        return [np.asarray(q)[:7] + (5.8 if far else 0.2)]


def lift_goal(**rule):
    tcp = np.eye(4)
    tcp[:3, 3] = [0.5, 0.0, 0.5]
    q = np.zeros(9)
    _, rise, _, q_goal = lift_target(BranchyArm(), tcp, q, 0.15, 0.0, min_height=0.08, **rule)
    return rise, float(np.abs(q_goal - q[:7]).max())


def test_the_lift_stays_on_the_arms_own_branch():
    rise, travel = lift_goal(max_travel=np.inf)  # the rule off
    assert rise == pytest.approx(0.15) and travel == pytest.approx(5.8)
    rise, travel = lift_goal()  # the lift's default: LIFT_MAX_TRAVEL
    assert rise == pytest.approx(0.09) and travel <= LIFT_MAX_TRAVEL
