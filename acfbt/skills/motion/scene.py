"""The planning scene: mplib's model of ManiSkill's Panda and the world it plans in (the
table, the obstacle points with their collision buffer, the held object's box), with
forward kinematics, joint limits and collision checks.

Everything at this API is in the WORLD frame (poses as 4x4 matrices or ``sapien.Pose``);
the conversion to mplib's robot-base frame happens inside. Joint vectors are the 7 arm
joints (a 9-vector with the two finger joints is accepted where a start state is given;
the finger values then set the gripper's collision geometry).

Measured facts this module relies on (mplib 0.1.1): the pinocchio model (IK, FK,
Jacobians) works in the robot-base frame; ``Planner.set_base_pose`` moves the robot's
collision model and point clouds are then read in the world frame, BUT an attached tool is
placed at the link's base-frame pose (it ignores the base pose), so a held object would be
checked in the wrong place. We therefore keep mplib's base at the identity and hand it
everything (targets, obstacle points, the table box) already converted to the base frame.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from acfbt.core.robot import ROBOT_BASE
from acfbt.skills.motion.poses import PlanningError, to_matrix, to_pose7
from acfbt.skills.motion.timing import PANDA_ACC_LIMITS, PANDA_VEL_LIMITS

TCP_LINK = "panda_hand_tcp"
ARM_DOF = 7
FINGER_OPEN = 0.04
"""Finger joint value (m, per finger) of the open gripper."""

BASE_CLEAR_RADIUS = 0.15
BASE_CLEAR_HEIGHT = 0.10
"""Obstacle points within this radius (m) of the base's vertical axis and this height above
its foot are dropped (the fixed ``panda_link0`` stands there; no moving link reaches it)."""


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


class PlanningScene:
    """The Panda and its collision world, in the world frame (mplib 0.1.1).

    ``base_pose``: the robot base in the world (4x4, sapien.Pose or 7-vector); default the
    ManiSkill table-scene pose (``acfbt.core.robot.ROBOT_BASE``). ``table_top_z``: when not
    None a box obstacle whose top is at this height covers the table (kept clear of the
    robot's own base). ``point_radius``: the collision buffer (m) around every obstacle
    point. ``vel_limits`` / ``acc_limits``: the joint limits mplib's model is built with.
    """

    def __init__(
        self,
        base_pose=None,
        *,
        vel_limits=PANDA_VEL_LIMITS,
        acc_limits=PANDA_ACC_LIMITS,
        table_top_z: float | None = 0.0,
        point_radius: float = 0.01,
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
        self.vel_limits = np.asarray(vel_limits, dtype=np.float64)
        self.acc_limits = np.asarray(acc_limits, dtype=np.float64)
        self.point_radius = float(point_radius)
        self.ik_solves = 0
        """mplib IK requests made on this scene (each CLIK from the seed plus its restarts);
        read by ``acfbt bench episode``."""
        self.ik_restarts: int | None = None
        """The most random restarts one IK query takes, its first round and its retry
        together (a tree's ``motion: {ik_restarts: N}``); None: each caller's own rounds."""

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
            base[:3, 3] = ROBOT_BASE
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

    @property
    def base_position(self) -> np.ndarray:
        """The robot base's position (world, m)."""
        return self.base_pose[:3, 3]

    @property
    def base_inverse(self) -> np.ndarray:
        """World-to-base transform (4x4)."""
        return self._base_inv

    def world_to_base(self, pose_world) -> np.ndarray:
        return self._base_inv @ to_matrix(pose_world, "target pose")

    def base_to_world(self, pose_base) -> np.ndarray:
        return self.base_pose @ pose_base

    def full_qpos(self, q, fingers: float | None = None) -> np.ndarray:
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
        self.pin.compute_forward_kinematics(self.full_qpos(q))
        pose = self.pin.get_link_pose(self.link_names.index(link))
        return self.base_to_world(to_matrix(np.asarray(pose)))

    def link_positions(self, q) -> dict[str, np.ndarray]:
        """World position of every link origin at ``q`` (for filtering robot points)."""
        self.pin.compute_forward_kinematics(self.full_qpos(q))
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

    def apply_flags(self) -> None:
        self.world.set_use_point_cloud(self.use_point_cloud)
        self.world.set_use_attach(self.use_attach)

    def collisions(self, q, fingers: float | None = None) -> list[tuple[str, str]]:
        """Colliding pairs (link, other) at ``q`` with the current world (empty: free)."""
        self.apply_flags()
        full = self.full_qpos(q, fingers)
        self.mp.robot.set_qpos(full, True)
        return [(c.link_name1, c.link_name2) for c in self.world.collide_full()]

    def within_limits(self, q, tol: float = 1e-3) -> bool:
        q = np.asarray(q, dtype=np.float64).reshape(-1)[:ARM_DOF]
        return bool(
            np.all(q >= self.arm_limits[:, 0] - tol) and np.all(q <= self.arm_limits[:, 1] + tol)
        )

    def start_problem(self, q_full: np.ndarray) -> str | None:
        """Why no planner can start at ``q_full`` (outside the limits, in collision), or None."""
        if not self.within_limits(q_full[self.arm_indices], tol=1e-2):
            return "Start state outside the joint limits"
        pairs = self.collisions(q_full)
        if pairs:
            return "Start state in collision: " + ", ".join(f"{a}-{b}" for a, b in pairs[:4])
        return None

    def first_collision(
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

    def tcp_base(self, q_full: np.ndarray) -> np.ndarray:
        """The TCP pose (4x4) in the robot-base frame at the full joint vector ``q_full``."""
        self.pin.compute_forward_kinematics(q_full)
        return to_matrix(np.asarray(self.pin.get_link_pose(self.tcp_index)))
