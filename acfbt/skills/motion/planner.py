"""mplib wrapper for ManiSkill's Panda: IK, screw (straight) moves, RRTConnect, obstacles.

Everything at this API is in the WORLD frame (poses as 4x4 matrices or ``sapien.Pose``);
the conversion to mplib's robot-base frame happens inside. Joint vectors are the 7 arm
joints (a 9-vector with the two finger joints is accepted where a start state is given;
the finger values then set the gripper's collision geometry while planning).

Every successful plan is a geometric joint path (the planner's waypoints) that is then
timed with :func:`acfbt.skills.motion.timing.time_parameterize` at the env's control period.
Planning never raises for "no path": the ``PlanResult`` says why in ``status``.

Measured facts this module relies on (mplib 0.1.1): the pinocchio model (IK, FK,
Jacobians) works in the robot-base frame; ``Planner.set_base_pose`` moves the robot's
collision model and point clouds are then read in the world frame, BUT an attached tool is
placed at the link's base-frame pose (it ignores the base pose), so a held object would be
checked in the wrong place. We therefore keep mplib's base at the identity and hand it
everything (targets, obstacle points, the table box) already converted to the base frame.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from acfbt.core.robot import ROBOT_BASE
from acfbt.skills.motion.timing import (
    PANDA_ACC_LIMITS,
    PANDA_VEL_LIMITS,
    TimingError,
    Trajectory,
    time_parameterize,
)

TCP_LINK = "panda_hand_tcp"
PANDA_BASE_POSITION = ROBOT_BASE
"""Where ManiSkill's table scenes put the Panda base (identity rotation)."""
ARM_DOF = 7
FINGER_OPEN = 0.04
"""Finger joint value (m, per finger) of the open gripper."""
SUCCESS = "Success"

BASE_CLEAR_RADIUS = 0.15
BASE_CLEAR_HEIGHT = 0.10
"""Obstacle points within this radius (m) of the base's vertical axis and this height above
its foot are dropped (the fixed ``panda_link0`` stands there; no moving link reaches it)."""
SCREW_DAMPING = 0.02
"""Damping of the screw motion's least-squares steps (m-equivalent)."""
STRAIGHT_LINE_TOLERANCE = 0.01
"""How far (m) the TCP may stray from a straight move's segment on the joint-line way."""
STRAIGHT_TURN_TOLERANCE = np.deg2rad(3.0)
"""How far (rad) its orientation may stray from the shortest turn between the two ends."""


class PlanningError(RuntimeError):
    """Bad input to the planner (a malformed pose or joint vector), not a failed search."""


def panda_urdf_path() -> str:
    """ManiSkill's ``Panda.urdf_path`` (panda_v2.urdf), found without importing mani_skill
    (which would pull in torch and SAPIEN: seconds)."""
    import importlib.util
    import os

    spec = importlib.util.find_spec("mani_skill")
    if spec is None or not spec.submodule_search_locations:
        raise PlanningError("mani_skill is not installed: cannot find the Panda URDF")
    path = os.path.join(
        list(spec.submodule_search_locations)[0], "assets", "robots", "panda", "panda_v2.urdf"
    )
    if not os.path.exists(path):
        raise PlanningError(f"Panda URDF not found at {path}")
    return path


# --------------------------------------------------------------------------------------
# pose helpers
# --------------------------------------------------------------------------------------
def quat_wxyz_to_matrix(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat_wxyz(r) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(np.asarray(r, dtype=np.float64)).as_quat()
    q = np.array([w, x, y, z])
    return q if q[0] >= 0 else -q


def to_matrix(pose, name: str = "pose") -> np.ndarray:
    """A 4x4 rigid transform from a 4x4 array, a ``sapien.Pose`` (or anything with ``p``
    and ``q`` wxyz), or a 7-vector [x, y, z, qw, qx, qy, qz]."""
    if hasattr(pose, "p") and hasattr(pose, "q"):
        p = np.asarray(pose.p, dtype=np.float64).reshape(-1)[:3]
        q = np.asarray(pose.q, dtype=np.float64).reshape(-1)[:4]
        pose = np.concatenate([p, q])
    m = np.asarray(pose, dtype=np.float64)
    if m.shape == (7,):
        out = np.eye(4)
        out[:3, :3] = quat_wxyz_to_matrix(m[3:])
        out[:3, 3] = m[:3]
        return out
    if m.shape != (4, 4):
        raise PlanningError(
            f"{name} must be a 4x4 transform, a sapien.Pose or [x,y,z,qw,qx,qy,qz]; got shape {m.shape}"
        )
    r = m[:3, :3]
    if (
        not np.all(np.isfinite(m))
        or not np.allclose(r @ r.T, np.eye(3), atol=1e-4)
        or np.linalg.det(r) < 0
    ):
        raise PlanningError(f"{name}: the rotation block is not a proper rotation")
    return m


def to_pose7(matrix) -> np.ndarray:
    m = np.asarray(matrix, dtype=np.float64)
    return np.concatenate([m[:3, 3], matrix_to_quat_wxyz(m[:3, :3])])


def joint_line(q_start, q_goal, step_rad: float) -> np.ndarray:
    """The joint-space straight line from ``q_start`` to ``q_goal``, both ends included,
    a row every ``step_rad`` at most (at least two steps)."""
    q_start, q_goal = np.asarray(q_start, dtype=np.float64), np.asarray(q_goal, dtype=np.float64)
    n = max(2, int(np.ceil(np.max(np.abs(q_goal - q_start)) / step_rad)))
    return q_start + np.linspace(0.0, 1.0, n + 1)[:, None] * (q_goal - q_start)


def pose_error(a, b) -> tuple[float, float]:
    """(position error m, rotation error rad) between two 4x4 poses."""
    a, b = to_matrix(a), to_matrix(b)
    dp = float(np.linalg.norm(a[:3, 3] - b[:3, 3]))
    c = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return dp, float(np.arccos(np.clip(c, -1.0, 1.0)))


# --------------------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------------------
@dataclass
class PlanResult:
    """One planning call's outcome.

    ``status``: "Success" or the reason (mplib's message or ours); ``method``: what
    produced the path ("screw", "rrt", "screw->rrt", "none" for an already reached goal);
    ``path``: (N, 7) geometric waypoints; ``trajectory``: the path timed at the control
    period; ``planning_ms`` / ``toppra_ms``: wall time of search and of timing.
    """

    status: str
    method: str = ""
    path: np.ndarray | None = None
    trajectory: Trajectory | None = None
    planning_ms: float = 0.0
    toppra_ms: float = 0.0
    goal_qpos: np.ndarray | None = None
    attempts: list[str] = field(default_factory=list)

    @property
    def success(self) -> bool:
        return self.status == SUCCESS and self.trajectory is not None

    def __bool__(self) -> bool:
        return self.success


# --------------------------------------------------------------------------------------
# planner
# --------------------------------------------------------------------------------------
class MotionPlanner:
    """Panda motion planning in the world frame (mplib 0.1.1 + toppra).

    ``base_pose``: the robot base in the world (4x4, sapien.Pose or 7-vector); default the
    ManiSkill table-scene pose (-0.615, 0, 0). ``dt``: the env's control period (s),
    trajectories are sampled at it. ``table_top_z``: when not None a box obstacle whose top
    is at this height covers the table (kept clear of the robot's own base).
    ``point_radius``: the collision buffer (m) around every obstacle point.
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
        import mplib
        from mplib.pymp.collision_detection import fcl

        self._fcl = fcl
        if urdf_path is None:
            urdf_path = panda_urdf_path()
        if srdf_path is None:
            srdf_path = urdf_path.replace(".urdf", ".srdf")
        self.dt = float(dt)
        self.vel_limits = np.asarray(vel_limits, dtype=np.float64)
        self.acc_limits = np.asarray(acc_limits, dtype=np.float64)
        self.speed_scale = float(speed_scale)
        self.point_radius = float(point_radius)
        self.rrt_time = float(rrt_time)
        self.rrt_range = float(rrt_range)
        self.screw_step = float(screw_step)

        self.mp = mplib.Planner(
            urdf=urdf_path,
            srdf=srdf_path,
            move_group=TCP_LINK,
            joint_vel_limits=self.vel_limits,
            joint_acc_limits=self.acc_limits,
        )
        self.world = self.mp.planning_world
        self.pin = self.mp.pinocchio_model
        self.tcp_index = self.mp.move_group_link_id
        self.arm_indices = np.asarray(self.mp.move_group_joint_indices)
        self.n_joints = len(self.mp.user_joint_names)
        self.joint_limits = np.asarray(self.mp.joint_limits)[: self.n_joints]
        self.arm_limits = self.joint_limits[self.arm_indices]
        self.link_names = list(self.mp.user_link_names)

        self.use_point_cloud = False
        self.obstacle_points = np.zeros((0, 3))
        self.use_attach = False
        self.table_top_z = None
        if base_pose is None:
            base = np.eye(4)
            base[:3, 3] = PANDA_BASE_POSITION
        else:
            base = to_matrix(base_pose, "base_pose")
        self.set_base_pose(base)

        if table_top_z is not None:
            self.set_table(table_top_z)

    # --- frames ---------------------------------------------------------------------------
    def set_base_pose(self, base_pose) -> None:
        self.base_pose = to_matrix(base_pose, "base_pose")
        self._base_inv = np.linalg.inv(self.base_pose)
        # mplib works in the base frame (see the module docstring).
        self.mp.set_base_pose(np.array([0.0, 0, 0, 1, 0, 0, 0]))
        if getattr(self, "table_top_z", None) is not None:
            self.set_table(self.table_top_z)
        if getattr(self, "mp", None) is not None and hasattr(self, "obstacle_points"):
            self._refresh_point_cloud()

    def world_to_base(self, pose_world) -> np.ndarray:
        return self._base_inv @ to_matrix(pose_world, "target pose")

    def base_to_world(self, pose_base) -> np.ndarray:
        return self.base_pose @ pose_base

    def _full_qpos(self, q, fingers: float | None = None) -> np.ndarray:
        q = np.asarray(q, dtype=np.float64).reshape(-1)
        if q.shape[0] == self.n_joints:
            return q.copy()
        if q.shape[0] != ARM_DOF:
            raise PlanningError(
                f"joint vector must have {ARM_DOF} or {self.n_joints} values, got {q.shape[0]}"
            )
        full = np.full(self.n_joints, FINGER_OPEN if fingers is None else fingers)
        full[self.arm_indices] = q
        return full

    def fk(self, q) -> np.ndarray:
        """World pose (4x4) of the TCP at joint vector ``q``."""
        return self.link_pose(q, TCP_LINK)

    def link_pose(self, q, link: str) -> np.ndarray:
        self.pin.compute_forward_kinematics(self._full_qpos(q))
        pose = self.pin.get_link_pose(self.link_names.index(link))
        return self.base_to_world(to_matrix(np.asarray(pose)))

    def link_positions(self, q) -> dict[str, np.ndarray]:
        """World position of every link origin at ``q`` (for filtering robot points)."""
        self.pin.compute_forward_kinematics(self._full_qpos(q))
        out = {}
        for i, name in enumerate(self.link_names):
            p = np.asarray(self.pin.get_link_pose(i))[:3]
            out[name] = self.base_pose[:3, :3] @ p + self.base_pose[:3, 3]
        return out

    # --- the collision world -----------------------------------------------------------------
    def set_table(
        self,
        top_z: float = 0.0,
        *,
        size=(2.4, 2.4),
        thickness: float = 0.1,
        clearance: float = 0.12,
    ) -> None:
        """A box obstacle for the table with its top at ``top_z``, leaving a square of
        ``clearance`` m around the robot base free (the base stands on the table)."""
        # In the base frame: the table spans x in [clearance, size_x / 2] in front of the base.
        # (Assumes the base stands upright on the table: only its height is converted.)
        top_base = top_z - self.base_pose[2, 3]
        x0, x1 = clearance, size[0] / 2
        box = self._fcl.Box(np.array([x1 - x0, size[1], thickness]))
        centre = np.array([(x0 + x1) / 2, 0.0, top_base - thickness / 2])
        self.world.set_normal_object(
            "table", self._fcl.CollisionObject(box, centre, np.array([1.0, 0, 0, 0]))
        )
        self.table_top_z = float(top_z)

    def remove_table(self) -> None:
        self.world.remove_normal_object("table")
        self.table_top_z = None

    def set_obstacle_points(self, points_world, radius: float | None = None) -> None:
        """Replace the obstacle point cloud (N, 3, world frame). Build it with
        :func:`acfbt.skills.motion.collision.build_obstacle_cloud`. An empty cloud clears it.

        Points low beside the base (within ``BASE_CLEAR_RADIUS`` of its axis and
        ``BASE_CLEAR_HEIGHT`` of its foot) are dropped: the base cannot move out of their
        way, and no moving link reaches there (scenario "particles spilled around the
        robot's base": they put the ready pose in collision with ``panda_link0``)."""
        pts = np.asarray(points_world, dtype=np.float64).reshape(-1, 3)
        base = self.base_pose[:3, 3]
        beside = np.linalg.norm(pts[:, :2] - base[:2], axis=1) < BASE_CLEAR_RADIUS
        pts = pts[~(beside & (pts[:, 2] < base[2] + BASE_CLEAR_HEIGHT))]
        if radius is not None:
            self.point_radius = float(radius)
        self.obstacle_points = pts
        self._refresh_point_cloud()

    @contextmanager
    def point_buffer(self, radius: float):
        """Plan with ``radius`` (m) around every obstacle point inside the block, then the
        buffer the planner had."""
        usual = self.point_radius
        self.set_obstacle_points(self.obstacle_points, radius=radius)
        try:
            yield self
        finally:
            self.set_obstacle_points(self.obstacle_points, radius=usual)

    def _table_points(self, spacing: float = 0.02, depth: float = 0.02) -> np.ndarray:
        """World points on a grid ``depth`` below the table top, in front of the base.

        mplib 0.1.1 checks an attached tool against the point cloud only, not against
        normal objects such as the table box: while an object is held, these points stand
        in for the table (``depth`` below the top, so an object resting on it is free)."""
        if self.table_top_z is None:
            return np.zeros((0, 3))
        xs = np.arange(0.15, 1.2, spacing)
        ys = np.arange(-0.8, 0.8 + 1e-9, spacing)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        local = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
        world = local + np.array([self.base_pose[0, 3], self.base_pose[1, 3], 0.0])
        world[:, 2] = self.table_top_z - depth
        return world

    def _refresh_point_cloud(self) -> None:
        pts = self.obstacle_points
        if self.use_attach:
            pts = np.concatenate([pts, self._table_points()])
        if len(pts) == 0:
            self.use_point_cloud = False
            return
        pts_base = pts @ self._base_inv[:3, :3].T + self._base_inv[:3, 3]
        self.mp.update_point_cloud(pts_base, self.point_radius)
        self.use_point_cloud = True

    def clear_obstacle_points(self) -> None:
        self.set_obstacle_points(np.zeros((0, 3)))

    def attach_box(self, size, pose_in_tcp=None) -> None:
        """Attach a held object as a box of ``size`` (full extents, m) at ``pose_in_tcp``
        (4x4 / sapien.Pose / 7-vector, relative to the TCP; default: centred on the TCP)."""
        size = np.asarray(size, dtype=np.float64).reshape(3)
        if np.any(size <= 0):
            raise PlanningError(f"attached box size must be positive, got {size.tolist()}")
        pose = np.eye(4) if pose_in_tcp is None else to_matrix(pose_in_tcp, "pose_in_tcp")
        self.mp.update_attached_box(size, to_pose7(pose))
        self.use_attach = True
        self._refresh_point_cloud()

    def attach_object(
        self, points_in_tcp=None, *, size=None, pose_in_tcp=None, margin: float = 0.005
    ) -> None:
        """Attach a held object given either its points in the TCP frame (their axis-aligned
        bounding box, grown by ``margin``, is attached) or a box ``size`` + ``pose_in_tcp``."""
        if points_in_tcp is None:
            if size is None:
                raise PlanningError("attach_object needs points_in_tcp or size")
            self.attach_box(size, pose_in_tcp)
            return
        pts = np.asarray(points_in_tcp, dtype=np.float64).reshape(-1, 3)
        if len(pts) == 0:
            raise PlanningError("attach_object got no points")
        lo, hi = pts.min(0) - margin, pts.max(0) + margin
        pose = np.eye(4)
        pose[:3, 3] = (lo + hi) / 2
        self.attach_box(np.maximum(hi - lo, 1e-3), pose)

    def detach(self) -> None:
        self.world.remove_attach()
        self.use_attach = False
        self._refresh_point_cloud()

    def _apply_flags(self) -> None:
        self.world.set_use_point_cloud(self.use_point_cloud)
        self.world.set_use_attach(self.use_attach)

    def collisions(self, q, fingers: float | None = None) -> list[tuple[str, str]]:
        """Colliding pairs (link, other) at ``q`` with the current world (empty: free)."""
        self._apply_flags()
        full = self._full_qpos(q, fingers)
        self.mp.robot.set_qpos(full, True)
        return [(c.link_name1, c.link_name2) for c in self.world.collide_full()]

    def within_limits(self, q, tol: float = 1e-3) -> bool:
        q = np.asarray(q, dtype=np.float64).reshape(-1)[:ARM_DOF]
        return bool(
            np.all(q >= self.arm_limits[:, 0] - tol) and np.all(q <= self.arm_limits[:, 1] + tol)
        )

    # --- IK ---------------------------------------------------------------------------
    def ik(
        self,
        target_pose_world,
        q_seed,
        *,
        check_collision: bool = True,
        n_seeds: int = 20,
        threshold: float = 1e-3,
        nearest: bool = False,
        retry: bool = True,
    ) -> list[np.ndarray]:
        """Joint solutions (7-vectors) reaching ``target_pose_world`` with the TCP, within
        the joint limits and (by default) collision-free, closest to ``q_seed`` first.

        ``nearest``: when CLIK from ``q_seed`` itself converges, its solution alone (the
        seed's own branch, without the ``n_seeds`` random restarts: one CLIK run instead of
        twenty); the restarts only when it does not. For callers that want one solution
        near the seed: ranking grasps, chaining Cartesian waypoints, lifting.
        ``retry``: when the restarts find nothing, a second round of twice as many."""
        goal = to_pose7(self.world_to_base(target_pose_world))
        seed = self._full_qpos(q_seed)
        if check_collision:
            self._apply_flags()
        else:
            self.world.set_use_point_cloud(False)
            self.world.set_use_attach(False)
        # mplib's IK: CLIK from the seed then random restarts, wraps revolute joints,
        # rejects joint-limit violations and collisions (collide_full: self + world).
        sols = []
        if nearest:
            status, sols = self.mp.IK(goal, seed.copy(), n_init_qpos=1, threshold=threshold)
        if not sols:
            status, sols = self.mp.IK(goal, seed.copy(), n_init_qpos=n_seeds, threshold=threshold)
        if not sols and retry:  # random restarts: one more, larger round before giving up
            status, sols = self.mp.IK(
                goal, seed.copy(), n_init_qpos=2 * n_seeds, threshold=threshold
            )
        self._last_ik_status = status
        arm = [np.asarray(s)[self.arm_indices].copy() for s in sols]
        seed_arm = seed[self.arm_indices]
        arm.sort(key=lambda q: float(np.linalg.norm(q - seed_arm)))
        return arm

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

    def _start_problem(self, q_full: np.ndarray) -> str | None:
        if not self.within_limits(q_full[self.arm_indices], tol=1e-2):
            return "Start state outside the joint limits"
        pairs = self.collisions(q_full)
        if pairs:
            return "Start state in collision: " + ", ".join(f"{a}-{b}" for a, b in pairs[:4])
        return None

    def plan_to_pose(
        self,
        target,
        q_start,
        *,
        straight: bool = False,
        fallback: bool = True,
        fingers: float | None = None,
    ) -> PlanResult:
        """Plan the TCP to ``target`` (world). ``straight``: a screw motion (the TCP moves on
        a straight line while turning uniformly; for approach / lift / retreat), falling back
        to RRTConnect when it fails and ``fallback``; otherwise RRTConnect to IK goals."""
        target_world = to_matrix(target, "target")
        q_full = self._full_qpos(q_start, fingers)
        attempts: list[str] = []
        t0 = time.perf_counter()
        if straight:
            status, path = self._screw_path(target_world, q_full)
            attempts.append(f"screw: {status}")
            method = "screw"
            if status.startswith("screw plan failed"):
                line, why = self._straight_joint_line(target_world, q_full)
                attempts.append(f"joint line: {why}")
                if line is not None:
                    status, path, method = SUCCESS, line, "joint line"
            if status == SUCCESS:
                res = PlanResult(
                    status,
                    method,
                    attempts=attempts,
                    goal_qpos=path[-1],
                    planning_ms=(time.perf_counter() - t0) * 1000,
                )
                return self._timed(res, path)
            if not fallback:
                return PlanResult(
                    status,
                    "screw",
                    attempts=attempts,
                    planning_ms=(time.perf_counter() - t0) * 1000,
                )
        goals = self.ik(target_world, q_full)
        if not goals:
            status = f"IK failed: {getattr(self, '_last_ik_status', 'no solution')}"
            attempts.append(f"rrt: {status}")
            return PlanResult(
                status, "rrt", attempts=attempts, planning_ms=(time.perf_counter() - t0) * 1000
            )
        res = self._rrt(q_full, goals, attempts)
        res.method = "screw->rrt" if straight else "rrt"
        res.planning_ms = (time.perf_counter() - t0) * 1000
        return self._timed(res, res.path) if res.status == SUCCESS else res

    def _straight_joint_line(
        self,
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
        goals = self.ik(target_world, q_full, nearest=True, retry=False)
        if not goals:
            return None, "no collision-free IK at the goal"
        q0 = q_full[self.arm_indices]
        path = joint_line(q0, goals[0], step_rad)
        start = self.fk(q0)
        a = start[:3, 3]
        seg = target_world[:3, 3] - a
        length = float(np.linalg.norm(seg))
        turn = pose_error(start, target_world)[1]
        fingers = q_full[ARM_DOF] if self.n_joints > ARM_DOF else None
        for q in path[1:]:
            tcp = self.fk(q)
            p = tcp[:3, 3] - a
            along = float(np.clip(np.dot(p, seg) / length, 0.0, length)) if length > 1e-9 else 0.0
            off = float(np.linalg.norm(p - along * seg / max(length, 1e-9)))
            if off > max_deviation:
                return None, f"the TCP leaves the line by {off * 100:.1f} cm"
            # on the shortest turn from start to goal the two angles add up to the whole turn
            detour = pose_error(tcp, start)[1] + pose_error(tcp, target_world)[1] - turn
            if detour > 2 * STRAIGHT_TURN_TOLERANCE:
                return None, f"the TCP turns {np.rad2deg(detour / 2):.0f} deg off the way"
        collision = self._first_collision(path, fingers, step_rad)
        return (None, collision) if collision else (path, SUCCESS)

    def plan_to_qpos(self, q_goal, q_start, *, fingers: float | None = None) -> PlanResult:
        """Plan from ``q_start`` to the joint vector ``q_goal`` with RRTConnect."""
        q_full = self._full_qpos(q_start, fingers)
        goal = np.asarray(q_goal, dtype=np.float64).reshape(-1)[:ARM_DOF]
        attempts: list[str] = []
        t0 = time.perf_counter()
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
        res = self._rrt(q_full, [goal], attempts)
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
        """RRTConnect from ``q_start`` to ``q_goal`` on OMPL's constraint manifold where the
        TCP-frame direction ``axis_in_tcp`` leans at most ``max_lean_deg`` from world up
        (a held container carried without spilling). The constraint is the length of the
        axis' horizontal part, sin(lean); its gradient comes from the TCP Jacobian's
        rotational rows (d axis / d q_i = omega_i x axis), as in mplib's constrained demo."""
        axis = np.asarray(axis_in_tcp, dtype=np.float64).reshape(3)
        axis = axis / np.linalg.norm(axis)
        up = self._base_inv[:3, :3] @ np.array([0.0, 0.0, 1.0])  # world up, base frame
        q_full = self._full_qpos(q_start, fingers)
        finger = q_full[ARM_DOF] if self.n_joints > ARM_DOF else None
        goal = np.asarray(q_goal, dtype=np.float64).reshape(-1)[:ARM_DOF]
        tolerance = float(np.sin(np.radians(max_lean_deg)))

        def horizontal(x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            """(full joint vector, the axis in the base frame, its horizontal part) at x."""
            full = self._full_qpos(x, finger)
            v = self._tcp_base(full)[:3, :3] @ axis
            return full, v, v - np.dot(v, up) * up

        def f(x, out) -> None:
            out[0] = np.linalg.norm(horizontal(x)[2])

        def jac(x, out) -> None:
            full, v, h = horizontal(x)
            self.pin.compute_full_jacobian(full)
            omega = np.asarray(self.pin.get_link_jacobian(self.tcp_index, local=False))[3:]
            dv = np.cross(omega[:, self.arm_indices].T, v)  # (7, 3)
            dh = dv - np.outer(dv @ up, up)
            out[:] = dh @ h / max(np.linalg.norm(h), 1e-6)

        attempts: list[str] = []
        t0 = time.perf_counter()
        for q, name in ((q_full, "start"), (goal, "goal")):
            lean = np.degrees(np.arccos(np.clip(np.dot(horizontal(q)[1], up), -1.0, 1.0)))
            if lean > max_lean_deg:
                return PlanResult(f"{name} leans {lean:.0f} deg", "constrained rrt")
        problem = self._start_problem(q_full)
        if problem:
            return PlanResult(problem, "constrained rrt")
        if self.collisions(goal, finger):
            return PlanResult("Goal in collision", "constrained rrt")
        self._apply_flags()
        self.mp.robot.set_qpos(q_full, True)
        # a planner of its own: mplib 0.1.1's OMPL planner keeps the constrained state
        # space after a constrained call, and every later unconstrained plan then ends in
        # "Approximate solution" (measured; tests/skills/test_motion_planner.py)
        from mplib.pymp.planning import ompl

        status, path = ompl.OMPLPlanner(world=self.world).plan(
            q_full[self.arm_indices],
            [goal],
            planner_name="RRTConnect",
            time=planning_time,
            range=self.rrt_range,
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
        hit = self._first_collision(path, finger)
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
        return self._timed(res, res.path)

    def _first_collision(
        self, path: np.ndarray, fingers: float | None, step_rad: float = 0.05
    ) -> str | None:
        """Where a joint path (rows of arm joints) first collides, checked at its waypoints
        and every ``step_rad`` between them, or None where it is free."""
        for i, (a, b) in enumerate(zip(path[:-1], path[1:])):
            n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step_rad)))
            for t in np.linspace(0.0, 1.0, n + 1)[1:]:
                pairs = self.collisions(a + t * (b - a), fingers)
                if pairs:
                    where = ", ".join(f"{x}-{y}" for x, y in pairs[:2])
                    return f"path collides between waypoints {i} and {i + 1} ({where})"
        return None

    def _rrt(self, q_full: np.ndarray, goals: list[np.ndarray], attempts: list[str]) -> PlanResult:
        start_arm = q_full[self.arm_indices]
        if all(np.max(np.abs(g - start_arm)) < 1e-4 for g in goals[:1]):
            attempts.append("rrt: already at the goal")
            return PlanResult(
                SUCCESS,
                "none",
                path=np.stack([start_arm, goals[0]]),
                goal_qpos=goals[0],
                attempts=attempts,
            )
        problem = self._start_problem(q_full)
        if problem:
            attempts.append(f"rrt: {problem}")
            return PlanResult(problem, "rrt", attempts=attempts)
        self._apply_flags()
        self.mp.robot.set_qpos(q_full, True)
        status, path = self.mp.planner.plan(
            start_arm,
            [np.asarray(g, dtype=np.float64) for g in goals],
            planner_name="RRTConnect",
            time=self.rrt_time,
            range=self.rrt_range,
        )
        if status != "Exact solution":
            attempts.append(f"rrt: {status}")
            return PlanResult(f"RRT Failed. {status}", "rrt", attempts=attempts)
        path = np.asarray(path, dtype=np.float64)
        attempts.append(f"rrt: {SUCCESS} ({len(path)} waypoints)")
        return PlanResult(SUCCESS, "rrt", path=path, goal_qpos=path[-1], attempts=attempts)

    def _screw_path(
        self,
        target_world: np.ndarray,
        q_full: np.ndarray,
        pos_tol: float = 1e-3,
        rot_tol: float = np.deg2rad(0.5),
        max_steps: int = 400,
    ) -> tuple[str, np.ndarray | None]:
        """mplib's screw motion (resolved-rate along the twist from the current TCP pose to
        the target), re-implemented to return the geometric path and check the world flags."""
        problem = self._start_problem(q_full)
        if problem:
            return problem, None
        self._apply_flags()
        qpos = q_full.copy()
        idx = self.arm_indices
        dp, dr = pose_error(self.base_to_world(self._tcp_base(qpos)), target_world)
        if dp < pos_tol and dr < rot_tol:
            return SUCCESS, np.stack([qpos[idx], qpos[idx]])
        target_b = self.world_to_base(target_world)
        if _exp_coordinates(target_b @ np.linalg.inv(self._tcp_base(qpos))) is None:
            return "screw plan failed: 180 degree rotation", None
        path = [qpos[idx].copy()]
        best_err, best_step = np.inf, 0
        # Closed loop: at every step the remaining twist is recomputed from the reached
        # pose, so linearisation errors do not accumulate (mplib's open-loop version can
        # end centimetres off on longer moves).
        for _ in range(max_steps):
            current_b = self._tcp_base(qpos)
            dp = float(np.linalg.norm(target_b[:3, 3] - current_b[:3, 3]))
            dr = pose_error(current_b, target_b)[1]
            if dp < pos_tol and dr < rot_tol:
                break
            remaining = _exp_coordinates(target_b @ np.linalg.inv(current_b))
            if remaining is None:
                return "screw plan failed: diverged", None
            self.pin.compute_full_jacobian(qpos)
            jac = np.asarray(self.pin.get_link_jacobian(self.tcp_index, local=False))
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
            if norm > self.screw_step:
                dq *= self.screw_step / norm
            qpos += dq  # the finger columns of the TCP Jacobian are zero
            if not self.within_limits(qpos[idx]):
                return "screw plan failed: joint limit", None
            self.world.set_qpos_all(qpos[idx])
            if self.world.collide():
                pairs = sorted(
                    {f"{c.link_name1}-{c.link_name2}" for c in self.world.collide_full()}
                )
                left = float(np.linalg.norm(target_b[:3, 3] - self._tcp_base(qpos)[:3, 3]))
                return (
                    f"screw plan failed: collision ({', '.join(pairs)}; "
                    f"{left * 100:.1f} cm short of the goal)",
                    None,
                )
            path.append(qpos[idx].copy())
        else:
            return f"screw plan failed: not converged in {max_steps} steps", None
        reached = self.base_to_world(self._tcp_base(qpos))
        dp, dr = pose_error(reached, target_world)
        if dp > 0.01 or dr > np.deg2rad(2.0):
            return (
                f"screw plan failed: ended {dp * 100:.1f} cm / {np.rad2deg(dr):.1f} deg off",
                None,
            )
        return SUCCESS, np.asarray(path)

    def _tcp_base(self, q_full: np.ndarray) -> np.ndarray:
        self.pin.compute_forward_kinematics(q_full)
        return to_matrix(np.asarray(self.pin.get_link_pose(self.tcp_index)))


def _exp_coordinates(relative: np.ndarray) -> np.ndarray | None:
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
