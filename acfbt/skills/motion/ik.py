"""Inverse kinematics of the TCP on the planning scene: mplib's CLIK from the seed, then
random restarts (seeded by ``acfbt.skills.motion.seeding``), within the joint limits and,
by default, collision-free."""

from __future__ import annotations

import numpy as np

from acfbt.skills import background
from acfbt.skills.motion.poses import to_pose7
from acfbt.skills.motion.scene import PlanningScene


def solve_ik(
    scene: PlanningScene,
    target_pose_world,
    q_seed,
    *,
    check_collision: bool = True,
    n_seeds: int = 20,
    threshold: float = 1e-3,
    nearest: bool = False,
    retry: bool = True,
) -> tuple[list[np.ndarray], str]:
    """Joint solutions (7-vectors) reaching ``target_pose_world`` with the TCP, closest to
    ``q_seed`` first, and mplib's status of the last round.

    ``nearest``: when CLIK from ``q_seed`` itself converges, its solution alone (the seed's
    own branch, without the ``n_seeds`` random restarts: one CLIK run instead of twenty);
    the restarts only when it does not. For callers that want one solution near the seed:
    ranking grasps, chaining Cartesian waypoints, lifting.
    ``retry``: when the restarts find nothing, a second round of twice as many (the one
    restart policy that stays inside IK).

    ``scene.ik_restarts`` bounds the restarts of both rounds together: a pose that has no
    collision-free solution costs that many CLIK runs and no more (``n_seeds`` 30 asks for
    90 without it: the cost of a candidate search that fails)."""
    goal = to_pose7(scene.world_to_base(target_pose_world))
    seed = scene.full_qpos(q_seed)
    if check_collision:
        scene.apply_flags()
    else:
        scene.world.set_use_point_cloud(False)
        scene.world.set_use_attach(False)

    # mplib's IK: CLIK from the seed then random restarts, wraps revolute joints,
    # rejects joint-limit violations and collisions (collide_full: self + world).
    def request(restarts: int):
        background.checkpoint()  # a halted skill's search stops here
        scene.ik_solves += 1
        return scene.mp.IK(goal, seed.copy(), n_init_qpos=restarts, threshold=threshold)

    budget = scene.ik_restarts
    first = n_seeds if budget is None else min(n_seeds, budget)
    second = (2 * n_seeds if budget is None else min(2 * n_seeds, budget - first)) if retry else 0
    status, sols = "no IK request", []
    if nearest:
        status, sols = request(1)
    if not sols and first > 0:
        status, sols = request(first)
    if not sols and second > 0:
        status, sols = request(second)
    arm = [np.asarray(s)[scene.arm_indices].copy() for s in sols]
    seed_arm = seed[scene.arm_indices]
    arm.sort(key=lambda q: float(np.linalg.norm(q - seed_arm)))
    return arm, status
