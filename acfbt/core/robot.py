"""The Panda's fixed facts in acfbt's world: where its base stands and its named poses.

One place for them: the task envs place the robot here, the planner models it here, and
the skills send it home to the ready pose.
"""

from __future__ import annotations

import numpy as np

ROBOT_BASE = (-0.615, 0.0, 0.0)
"""The Panda's base position (world, m): ManiSkill's table-scene pose."""

PANDA_READY_QPOS = np.array([0.0, -0.2, 0.0, -2.2, 0.0, 2.0, np.pi / 4])
"""Where each episode starts the arm (and where ``home`` returns it): the hand top-down,
its fingertips 0.36 m above the table and 12 cm toward the base from the table's centre.
ManiSkill's ``rest`` pose puts the fingertips 0.17 m above the middle of the task region,
inside a tall bottle placed there (the bottle starts the episode knocked over)."""

PANDA_REST_QPOS = np.array([0.0, np.pi / 8, 0.0, -np.pi * 5 / 8, 0.0, np.pi * 3 / 4, np.pi / 4])
"""ManiSkill's ``rest`` keyframe of the Panda's arm joints."""
