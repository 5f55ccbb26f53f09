"""A straight move's second way: the joint-space line to the IK solution nearest the start,
kept where the TCP stays on the straight segment and the arm collision-free."""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.ik import solve_ik
from acfbt.skills.motion.plan_result import SUCCESS
from acfbt.skills.motion.poses import joint_line, pose_error
from acfbt.skills.motion.scene import ARM_DOF, PlanningScene

STRAIGHT_LINE_TOLERANCE = 0.01
"""How far (m) the TCP may stray from a straight move's segment on the joint-line way."""
STRAIGHT_TURN_TOLERANCE = np.deg2rad(3.0)
"""How far (rad) its orientation may stray from the shortest turn between the two ends."""


def straight_joint_line(
    scene: PlanningScene,
    target_world: np.ndarray,
    q_full: np.ndarray,
    max_deviation: float = STRAIGHT_LINE_TOLERANCE,
    step_rad: float = 0.02,
) -> tuple[np.ndarray | None, str]:
    """A straight move's second way: the joint-space line to the collision-free IK
    solution nearest the start, kept when the TCP stays within ``max_deviation`` (m) of
    the straight segment and the arm collision-free along it (a row every ``step_rad``).

    The screw's resolved-rate steps drift through the arm's null space, and a far
    reach low over a cluttered table can bring the forearm onto an object's points
    although both ends of the move are clear. (None, why not) otherwise."""
    goals, _ = solve_ik(scene, target_world, q_full, nearest=True, retry=False)
    if not goals:
        return None, "no collision-free IK at the goal"
    q0 = q_full[scene.arm_indices]
    path = joint_line(q0, goals[0], step_rad)
    start = scene.fk(q0)
    a = start[:3, 3]
    seg = target_world[:3, 3] - a
    length = float(np.linalg.norm(seg))
    turn = pose_error(start, target_world)[1]
    fingers = q_full[ARM_DOF] if scene.n_joints > ARM_DOF else None
    for q in path[1:]:
        tcp = scene.fk(q)
        p = tcp[:3, 3] - a
        along = float(np.clip(np.dot(p, seg) / length, 0.0, length)) if length > 1e-9 else 0.0
        off = float(np.linalg.norm(p - along * seg / max(length, 1e-9)))
        if off > max_deviation:
            return None, f"the TCP leaves the line by {off * 100:.1f} cm"
        # on the shortest turn from start to goal the two angles add up to the whole turn
        detour = pose_error(tcp, start)[1] + pose_error(tcp, target_world)[1] - turn
        if detour > 2 * STRAIGHT_TURN_TOLERANCE:
            return None, f"the TCP turns {np.rad2deg(detour / 2):.0f} deg off the way"
    collision = scene.first_collision(path, fingers, step_rad)
    return (None, collision) if collision else (path, SUCCESS)
