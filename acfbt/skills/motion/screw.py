"""The screw motion: the TCP on a straight line to the target while turning uniformly
(closed-loop resolved rate with damped least squares), as a geometric joint path."""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.plan_result import SUCCESS
from acfbt.skills.motion.poses import pose_error
from acfbt.skills.motion.scene import PlanningScene

SCREW_DAMPING = 0.02
"""Damping of the screw motion's least-squares steps (m-equivalent)."""


def screw_path(
    scene: PlanningScene,
    target_world: np.ndarray,
    q_full: np.ndarray,
    pos_tol: float = 1e-3,
    rot_tol: float = np.deg2rad(0.5),
    max_steps: int = 400,
    step: float = 0.05,
) -> tuple[str, np.ndarray | None]:
    """mplib's screw motion (resolved-rate along the twist from the current TCP pose to
    the target), re-implemented to return the geometric path and check the world flags."""
    problem = scene.start_problem(q_full)
    if problem:
        return problem, None
    scene.apply_flags()
    qpos = q_full.copy()
    idx = scene.arm_indices
    dp, dr = pose_error(scene.base_to_world(scene.tcp_base(qpos)), target_world)
    if dp < pos_tol and dr < rot_tol:
        return SUCCESS, np.stack([qpos[idx], qpos[idx]])
    target_b = scene.world_to_base(target_world)
    if exp_coordinates(target_b @ np.linalg.inv(scene.tcp_base(qpos))) is None:
        return "screw plan failed: 180 degree rotation", None
    path = [qpos[idx].copy()]
    best_err, best_step = np.inf, 0
    # Closed loop: at every step the remaining twist is recomputed from the reached
    # pose, so linearisation errors do not accumulate (mplib's open-loop version can
    # end centimetres off on longer moves).
    for _ in range(max_steps):
        current_b = scene.tcp_base(qpos)
        dp = float(np.linalg.norm(target_b[:3, 3] - current_b[:3, 3]))
        dr = pose_error(current_b, target_b)[1]
        if dp < pos_tol and dr < rot_tol:
            break
        remaining = exp_coordinates(target_b @ np.linalg.inv(current_b))
        if remaining is None:
            return "screw plan failed: diverged", None
        scene.pin.compute_full_jacobian(qpos)
        jac = np.asarray(scene.pin.get_link_jacobian(scene.tcp_index, local=False))
        # damped least squares: well-behaved near singularities
        dq = jac.T @ np.linalg.solve(jac @ jac.T + SCREW_DAMPING**2 * np.eye(6), remaining)
        norm = float(np.linalg.norm(dq))
        err = dp + 0.1 * dr
        if err < best_err - 1e-5:
            best_err, best_step = err, len(path)
        elif len(path) - best_step > 30:
            return "screw plan failed: stalled (near a singularity)", None
        if norm < 1e-9:
            return "screw plan failed: singular", None
        if norm > step:
            dq *= step / norm
        qpos += dq  # the finger columns of the TCP Jacobian are zero
        if not scene.within_limits(qpos[idx]):
            return "screw plan failed: joint limit", None
        scene.world.set_qpos_all(qpos[idx])
        if scene.world.collide():
            pairs = sorted({f"{c.link_name1}-{c.link_name2}" for c in scene.world.collide_full()})
            left = float(np.linalg.norm(target_b[:3, 3] - scene.tcp_base(qpos)[:3, 3]))
            return (
                f"screw plan failed: collision ({', '.join(pairs)}; "
                f"{left * 100:.1f} cm short of the goal)",
                None,
            )
        path.append(qpos[idx].copy())
    else:
        return f"screw plan failed: not converged in {max_steps} steps", None
    reached = scene.base_to_world(scene.tcp_base(qpos))
    dp, dr = pose_error(reached, target_world)
    if dp > 0.01 or dr > np.deg2rad(2.0):
        return (
            f"screw plan failed: ended {dp * 100:.1f} cm / {np.rad2deg(dr):.1f} deg off",
            None,
        )
    return SUCCESS, np.asarray(path)


def exp_coordinates(relative: np.ndarray) -> np.ndarray | None:
    """The twist [v, omega] * theta whose exponential (spatial frame) is ``relative``."""
    r, p = relative[:3, :3], relative[:3, 3]
    cos = np.clip((np.trace(r) - 1) / 2, -1.0, 1.0)
    theta = float(np.arccos(cos))
    if theta < 1e-6:
        return np.concatenate([p, np.zeros(3)])
    if np.pi - theta < 1e-3:
        return None
    omega = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / (
        2 * np.sin(theta)
    )
    ss = np.array([[0, -omega[2], omega[1]], [omega[2], 0, -omega[0]], [-omega[1], omega[0], 0]])
    inv_left = np.eye(3) / theta - 0.5 * ss + (1.0 / theta - 0.5 / np.tan(theta / 2)) * ss @ ss
    v = inv_left @ p
    return np.concatenate([v, omega]) * theta
