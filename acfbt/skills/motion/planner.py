"""The motion planner: the planning scene with its IK and planners, and every plan timed.

A ``MotionPlanner`` is a :class:`~acfbt.skills.motion.scene.PlanningScene` (the Panda and
its collision world, world frame) that answers planning requests. Which planners a pose
request tries, and in which order, is data the caller passes (``planners=``, names of
:data:`PLANNERS`), not code here:

- ``straight``: the TCP on a straight line while turning uniformly
  (:mod:`~acfbt.skills.motion.screw`); where the screw's resolved-rate steps fail, the same
  straight move's second way, the joint line to the nearest IK solution held to the
  segment (:mod:`~acfbt.skills.motion.straight_line`);
- ``rrt``: RRTConnect to the collision-free IK solutions (:mod:`~acfbt.skills.motion.rrt`).

Every successful plan is a geometric joint path that is then timed with
:func:`acfbt.skills.motion.timing.time_parameterize` at the env's control period. Planning
never raises for "no path": the ``PlanResult`` says why in ``status`` (the reason of the
last planner tried).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np

from acfbt.core.robot import ROBOT_BASE
from acfbt.skills import background
from acfbt.skills.motion.ik import solve_ik
from acfbt.skills.motion.plan_result import SUCCESS, PlanResult
from acfbt.skills.motion.poses import (
    PlanningError,
    joint_line,
    matrix_to_quat_wxyz,
    pose_error,
    quat_wxyz_to_matrix,
    to_matrix,
    to_pose7,
)
from acfbt.skills.motion.rrt import rrt, upright_rrt
from acfbt.skills.motion.scene import (
    ARM_DOF,
    BASE_CLEAR_HEIGHT,
    BASE_CLEAR_RADIUS,
    FINGER_OPEN,
    TCP_LINK,
    PlanningScene,
    panda_urdf_path,
)
from acfbt.skills.motion.screw import screw_path
from acfbt.skills.motion.straight_line import straight_joint_line
from acfbt.skills.motion.timing import (
    PANDA_ACC_LIMITS,
    PANDA_VEL_LIMITS,
    TimingError,
    time_parameterize,
)

PANDA_BASE_POSITION = ROBOT_BASE
"""Where ManiSkill's table scenes put the Panda base (identity rotation)."""

STRAIGHT = ("straight",)
"""A straight move only (approach, back off: a detour would sweep the hand through what it
is about to grasp)."""
STRAIGHT_OR_FREE = ("straight", "rrt")
"""A straight move where one is free, else any collision-free path."""
FREE = ("rrt",)
"""Any collision-free path."""

MovePlanner = Literal["line", "rrt"]
"""A planner a skill's parameters may name for a move to a pose: ``line``, the straight
move (``straight``); ``rrt``, any collision-free path."""


def move_planners(names: Sequence[str]) -> tuple[str, ...]:
    """The :data:`PLANNERS` names of a skill's ``planners`` parameter (:data:`MovePlanner`)."""
    return tuple("straight" if name == "line" else name for name in names)


class MotionPlanner(PlanningScene):
    """Panda motion planning in the world frame (mplib 0.1.1 + toppra).

    ``dt``: the env's control period (s), trajectories are sampled at it; ``speed_scale``:
    the fraction of the joint limits motions are timed at; ``rrt_time`` / ``rrt_range``:
    RRTConnect's time budget (s) and step (rad); ``screw_step``: the screw's largest joint
    step (rad). The rest is the scene's (:class:`PlanningScene`).
    """

    def __init__(
        self,
        base_pose=None,
        *,
        dt: float = 0.05,
        vel_limits=PANDA_VEL_LIMITS,
        acc_limits=PANDA_ACC_LIMITS,
        speed_scale: float = 1.0,
        table_top_z: float | None = 0.0,
        point_radius: float = 0.01,
        rrt_time: float = 1.0,
        rrt_range: float = 0.1,
        screw_step: float = 0.05,
        urdf_path: str | None = None,
        srdf_path: str | None = None,
    ) -> None:
        self.dt = float(dt)
        self.speed_scale = float(speed_scale)
        self.rrt_time = float(rrt_time)
        self.rrt_range = float(rrt_range)
        self.screw_step = float(screw_step)
        self.last_ik_status = ""
        super().__init__(
            base_pose,
            vel_limits=vel_limits,
            acc_limits=acc_limits,
            table_top_z=table_top_z,
            point_radius=point_radius,
            urdf_path=urdf_path,
            srdf_path=srdf_path,
        )

    # --- IK ---------------------------------------------------------------------------
    def ik(self, target_pose_world, q_seed, **options) -> list[np.ndarray]:
        """Joint solutions of the TCP at ``target_pose_world``, nearest ``q_seed`` first
        (options: :func:`acfbt.skills.motion.ik.solve_ik`)."""
        solutions, self.last_ik_status = solve_ik(self, target_pose_world, q_seed, **options)
        return solutions

    # --- planning -----------------------------------------------------------------------
    def _timed(self, result: PlanResult, path: np.ndarray) -> PlanResult:
        t0 = time.perf_counter()
        try:
            traj = time_parameterize(
                path, self.vel_limits, self.acc_limits, self.dt, self.speed_scale
            )
        except TimingError as exc:
            result.status = f"Timing failed: {exc}"
            result.toppra_ms = (time.perf_counter() - t0) * 1000
            return result
        result.toppra_ms = (time.perf_counter() - t0) * 1000
        result.path = np.asarray(path)
        result.trajectory = traj
        result.status = SUCCESS
        return result

    def plan_to_pose(
        self,
        target,
        q_start,
        *,
        planners: Sequence[str] = STRAIGHT_OR_FREE,
        fingers: float | None = None,
    ) -> PlanResult:
        """Plan the TCP to ``target`` (world) with ``planners`` (names of :data:`PLANNERS`)
        in that order; the first path found is timed and returned."""
        unknown = [name for name in planners if name not in PLANNERS]
        if unknown or not planners:
            raise PlanningError(f"unknown planners {unknown}; expected some of {sorted(PLANNERS)}")
        target_world = to_matrix(target, "target")
        q_full = self.full_qpos(q_start, fingers)
        attempts: list[str] = []
        t0 = time.perf_counter()
        tried: list[str] = []
        for name in planners:
            background.checkpoint()  # a halted skill's search stops between planners
            status, method, path = PLANNERS[name](self, target_world, q_full, attempts)
            tried.append(method)
            if status == SUCCESS:
                break
        res = PlanResult(
            status,
            "->".join(tried),
            attempts=attempts,
            goal_qpos=None if path is None else path[-1],
            planning_ms=(time.perf_counter() - t0) * 1000,
        )
        return self._timed(res, path) if status == SUCCESS else res

    def plan_to_qpos(self, q_goal, q_start, *, fingers: float | None = None) -> PlanResult:
        """Plan from ``q_start`` to the joint vector ``q_goal`` with RRTConnect."""
        q_full = self.full_qpos(q_start, fingers)
        goal = np.asarray(q_goal, dtype=np.float64).reshape(-1)[:ARM_DOF]
        attempts: list[str] = []
        t0 = time.perf_counter()
        background.checkpoint()
        if not self.within_limits(goal):
            return PlanResult("Goal outside the joint limits", "rrt", attempts=attempts)
        fingers = q_full[ARM_DOF] if self.n_joints > ARM_DOF else None
        pairs = self.collisions(goal, fingers)
        if pairs:
            return PlanResult(
                "Goal in collision: " + ", ".join(f"{a}-{b}" for a, b in pairs[:4]),
                "rrt",
                attempts=attempts,
            )
        res = rrt(self, q_full, [goal], attempts, planning_time=self.rrt_time, step=self.rrt_range)
        res.planning_ms = (time.perf_counter() - t0) * 1000
        return self._timed(res, res.path) if res.status == SUCCESS else res

    def plan_upright(
        self,
        q_goal,
        q_start,
        axis_in_tcp,
        *,
        max_lean_deg: float = 5.0,
        fingers: float | None = None,
        planning_time: float = 2.0,
    ) -> PlanResult:
        """RRTConnect from ``q_start`` to ``q_goal`` keeping the TCP-frame direction
        ``axis_in_tcp`` within ``max_lean_deg`` of world up (:func:`~acfbt.skills.motion.rrt.upright_rrt`),
        timed."""
        res = upright_rrt(
            self,
            q_goal,
            q_start,
            axis_in_tcp,
            max_lean_deg=max_lean_deg,
            fingers=fingers,
            planning_time=planning_time,
            step=self.rrt_range,
        )
        return self._timed(res, res.path) if res.status == SUCCESS else res


def _straight(
    planner: MotionPlanner, target: np.ndarray, q_full: np.ndarray, attempts: list[str]
) -> tuple[str, str, np.ndarray | None]:
    """The straight move: the screw, and where its steps fail, the joint line."""
    status, path = screw_path(planner, target, q_full, step=planner.screw_step)
    attempts.append(f"screw: {status}")
    if status.startswith("screw plan failed"):
        line, why = straight_joint_line(planner, target, q_full)
        attempts.append(f"joint line: {why}")
        if line is not None:
            return SUCCESS, "joint line", line
    return status, "screw", path


def _free(
    planner: MotionPlanner, target: np.ndarray, q_full: np.ndarray, attempts: list[str]
) -> tuple[str, str, np.ndarray | None]:
    """RRTConnect to the collision-free IK solutions of ``target``."""
    goals = planner.ik(target, q_full)
    if not goals:
        status = f"IK failed: {planner.last_ik_status}"
        attempts.append(f"rrt: {status}")
        return status, "rrt", None
    res = rrt(
        planner, q_full, goals, attempts, planning_time=planner.rrt_time, step=planner.rrt_range
    )
    return res.status, "rrt", res.path


PLANNERS: dict[
    str,
    Callable[
        [MotionPlanner, np.ndarray, np.ndarray, list[str]], tuple[str, str, np.ndarray | None]
    ],
] = {"straight": _straight, "rrt": _free}
"""The planners a pose request may name: (planner, target, start, attempts) -> (status,
method, geometric path or None)."""

__all__ = [
    "ARM_DOF",
    "BASE_CLEAR_HEIGHT",
    "BASE_CLEAR_RADIUS",
    "FINGER_OPEN",
    "FREE",
    "PANDA_BASE_POSITION",
    "PLANNERS",
    "STRAIGHT",
    "STRAIGHT_OR_FREE",
    "SUCCESS",
    "TCP_LINK",
    "MotionPlanner",
    "MovePlanner",
    "PlanResult",
    "PlanningError",
    "joint_line",
    "matrix_to_quat_wxyz",
    "move_planners",
    "panda_urdf_path",
    "pose_error",
    "quat_wxyz_to_matrix",
    "to_matrix",
    "to_pose7",
]
