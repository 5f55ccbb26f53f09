"""The sampling planners: RRTConnect in the free joint space, and RRTConnect on the
manifold where a held container stays upright (OMPL's constrained planning in mplib).
Both return geometric paths; the caller times them."""

from __future__ import annotations

import time

import numpy as np

from acfbt.skills.motion.plan_result import SUCCESS, PlanResult
from acfbt.skills.motion.scene import ARM_DOF, PlanningScene


def rrt(
    scene: PlanningScene,
    q_full: np.ndarray,
    goals: list[np.ndarray],
    attempts: list[str],
    *,
    planning_time: float = 1.0,
    step: float = 0.1,
) -> PlanResult:
    """RRTConnect (OMPL in mplib) from ``q_full`` to the nearest reachable of ``goals``."""
    start_arm = q_full[scene.arm_indices]
    if all(np.max(np.abs(g - start_arm)) < 1e-4 for g in goals[:1]):
        attempts.append("rrt: already at the goal")
        return PlanResult(
            SUCCESS,
            "none",
            path=np.stack([start_arm, goals[0]]),
            goal_qpos=goals[0],
            attempts=attempts,
        )
    problem = scene.start_problem(q_full)
    if problem:
        attempts.append(f"rrt: {problem}")
        return PlanResult(problem, "rrt", attempts=attempts)
    scene.apply_flags()
    scene.mp.robot.set_qpos(q_full, True)
    status, path = scene.mp.planner.plan(
        start_arm,
        [np.asarray(g, dtype=np.float64) for g in goals],
        planner_name="RRTConnect",
        time=planning_time,
        range=step,
    )
    if status != "Exact solution":
        attempts.append(f"rrt: {status}")
        return PlanResult(f"RRT Failed. {status}", "rrt", attempts=attempts)
    path = np.asarray(path, dtype=np.float64)
    attempts.append(f"rrt: {SUCCESS} ({len(path)} waypoints)")
    return PlanResult(SUCCESS, "rrt", path=path, goal_qpos=path[-1], attempts=attempts)


def upright_rrt(
    scene: PlanningScene,
    q_goal,
    q_start,
    axis_in_tcp,
    *,
    max_lean_deg: float = 5.0,
    fingers: float | None = None,
    planning_time: float = 2.0,
    step: float = 0.1,
) -> PlanResult:
    """RRTConnect from ``q_start`` to ``q_goal`` on OMPL's constraint manifold where the
    TCP-frame direction ``axis_in_tcp`` leans at most ``max_lean_deg`` from world up
    (a held container carried without spilling). The constraint is the length of the
    axis' horizontal part, sin(lean); its gradient comes from the TCP Jacobian's
    rotational rows (d axis / d q_i = omega_i x axis), as in mplib's constrained demo."""
    axis = np.asarray(axis_in_tcp, dtype=np.float64).reshape(3)
    axis = axis / np.linalg.norm(axis)
    up = scene.base_inverse[:3, :3] @ np.array([0.0, 0.0, 1.0])  # world up, base frame
    q_full = scene.full_qpos(q_start, fingers)
    finger = q_full[ARM_DOF] if scene.n_joints > ARM_DOF else None
    goal = np.asarray(q_goal, dtype=np.float64).reshape(-1)[:ARM_DOF]
    tolerance = float(np.sin(np.radians(max_lean_deg)))

    def horizontal(x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(full joint vector, the axis in the base frame, its horizontal part) at x."""
        full = scene.full_qpos(x, finger)
        v = scene.tcp_base(full)[:3, :3] @ axis
        return full, v, v - np.dot(v, up) * up

    def f(x, out) -> None:
        out[0] = np.linalg.norm(horizontal(x)[2])

    def jac(x, out) -> None:
        full, v, h = horizontal(x)
        scene.pin.compute_full_jacobian(full)
        omega = np.asarray(scene.pin.get_link_jacobian(scene.tcp_index, local=False))[3:]
        dv = np.cross(omega[:, scene.arm_indices].T, v)  # (7, 3)
        dh = dv - np.outer(dv @ up, up)
        out[:] = dh @ h / max(np.linalg.norm(h), 1e-6)

    attempts: list[str] = []
    t0 = time.perf_counter()
    for q, name in ((q_full, "start"), (goal, "goal")):
        lean = np.degrees(np.arccos(np.clip(np.dot(horizontal(q)[1], up), -1.0, 1.0)))
        if lean > max_lean_deg:
            return PlanResult(f"{name} leans {lean:.0f} deg", "constrained rrt")
    problem = scene.start_problem(q_full)
    if problem:
        return PlanResult(problem, "constrained rrt")
    if scene.collisions(goal, finger):
        return PlanResult("Goal in collision", "constrained rrt")
    scene.apply_flags()
    scene.mp.robot.set_qpos(q_full, True)
    # a planner of its own: mplib 0.1.1's OMPL planner keeps the constrained state
    # space after a constrained call, and every later unconstrained plan then ends in
    # "Approximate solution" (measured; tests/skills/test_motion_planner.py)
    from mplib.pymp.planning import ompl

    status, path = ompl.OMPLPlanner(world=scene.world).plan(
        q_full[scene.arm_indices],
        [goal],
        planner_name="RRTConnect",
        time=planning_time,
        range=step,
        constraint_function=f,
        constraint_jacobian=jac,
        constraint_tolerance=tolerance,
    )
    if status != "Exact solution":
        attempts.append(f"constrained rrt: {status}")
        return PlanResult(f"RRT Failed. {status}", "constrained rrt", attempts=attempts)
    # mplib 0.1.1's constrained planner returns paths through the point cloud (scenario
    # "constrained RRT through a block of seen points"), so its path is checked here
    path = np.asarray(path, dtype=np.float64)
    hit = scene.first_collision(path, finger)
    if hit is not None:
        attempts.append(f"constrained rrt: {hit}")
        return PlanResult(hit, "constrained rrt", attempts=attempts)
    res = PlanResult(
        SUCCESS,
        "constrained rrt",
        path=path,
        goal_qpos=goal,
        attempts=attempts,
        planning_ms=(time.perf_counter() - t0) * 1000,
    )
    return res
