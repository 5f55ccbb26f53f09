"""The robot as skills see it: joint state, TCP pose, the planner, streaming of timed
trajectories one control step at a time, the gripper with a grasp check, the obstacle
cloud from the depth cameras, and the held object.

One ``RobotSession`` lives per env; ``reset()`` starts a new episode.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.core.sizes import size_prior
from acfbt.skills.motion.collision import (
    build_obstacle_cloud,
    remove_box_points,
    remove_held_object_points,
    remove_near,
)
from acfbt.skills.motion.planner import MotionPlanner, PlanResult
from acfbt.skills.motion.seeding import seed_planning
from acfbt.skills.motion.stream import GRIPPER_CLOSED, GRIPPER_OPEN, TrajectoryStream, make_action
from acfbt.skills.motion.timing import time_parameterize
from acfbt.skills.motion.upright import upright_joint_line

GRASP_MIN_FINGER = 0.0025
"""A closed gripper whose fingers stay wider apart than this (m per finger) holds something."""

STUCK_CLEAR_RADII = (0.06, 0.10, 0.14)
"""Growing radii (m) of the spheres around the links touching camera points, and the TCP,
in which those points are cleared when the arm starts a plan in collision with them."""

GRIPPER_CLEAR_RADIUS = 0.06
"""Camera points this close to the TCP at grasp time belong to the grasped part."""

DEBRIS_HEIGHT = 0.02
"""Camera points lower than this (m above the table) under a held object's footprint where
it is put down are spilled particles (9 mm across) or crumbs it will stand on, not obstacles
(scenario "bottle put-down among spilled particles": without this every IK solution puts
the held bottle's box into them)."""

TABLE_FILTER_Z = 0.005
"""Camera points lower than this (m above the table) are the table's own; the obstacle cloud
drops them anyway (``build_obstacle_cloud``)."""

DEBRIS_FOOTPRINT_MARGIN = 0.02
"""Metres around the held box's footprint (the fingers beside it) cleared of debris."""

HELD_FILTER_MARGIN = 0.015
"""Camera points this close to the held object's box are taken as the object itself."""


def camera_points(frame) -> np.ndarray:
    """World points of a depth picture, without the robot's own pixels (self-filter)."""
    valid = frame.depth > 0
    if frame.robot_mask is not None:
        valid &= ~frame.robot_mask
    return frame.points_world()[valid]


@dataclass
class HeldObject:
    """What the gripper holds: its world-model id and its ACFs in the TCP frame, captured at
    grasp time, so its frames can be followed from the gripper pose while it is carried."""

    object_id: str
    acfs_in_tcp: ObjectACFs
    grasp_tcp_world: np.ndarray
    object_at_grasp: ObjectACFs
    size: np.ndarray = None
    """Extents (m) of the box standing in for it while planning."""


@dataclass
class MotionRecord:
    label: str
    method: str
    status: str
    planning_ms: float
    toppra_ms: float
    duration_s: float


@dataclass
class RobotSession:
    """Panda in a ManiSkill ACF env, driven in ``pd_joint_pos``."""

    env: object
    planner: MotionPlanner = None
    gripper: float = GRIPPER_OPEN
    held: HeldObject | None = None
    hold_q: np.ndarray | None = None
    motions: list[MotionRecord] = field(default_factory=list)
    camera_points: list[np.ndarray] = field(default_factory=list)
    _last_exclude: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self.u = self.env.unwrapped
        if self.planner is None:
            self.planner = MotionPlanner(dt=self.u.control_timestep)

    # --- episode ---------------------------------------------------------------------------
    def reset(self, seed: int | None = None) -> None:
        """Forget the last episode (held object, obstacles, motions); with ``seed``, seed the
        planners' random restarts and samplers so the episode plans the same every time."""
        if seed is not None:
            seed_planning(seed)
        self.gripper = GRIPPER_OPEN
        self.held = None
        self.motions = []
        self.camera_points = []
        self.planner.detach()
        self.planner.clear_obstacle_points()
        self.hold_q = self.q()

    # --- state -----------------------------------------------------------------------------
    # --- what skills may read of the planning scene, and the camera points they hand in
    @property
    def control_timestep(self) -> float:
        """Simulated seconds of one control step."""
        return self.u.control_timestep

    @property
    def base_position(self) -> np.ndarray:
        """The robot base's position (world, m)."""
        return self.planner.base_pose[:3, 3]

    @property
    def table_top_z(self) -> float | None:
        """The table top's height (m) in the planning scene, None without a table."""
        return self.planner.table_top_z

    @property
    def speed_scale(self) -> float:
        """The fraction of the joint limits planned motions are timed at."""
        return self.planner.speed_scale

    @property
    def obstacle_points(self) -> np.ndarray:
        """The obstacle cloud the planner avoids (world, N x 3)."""
        return self.planner.obstacle_points

    def point_buffer(self, radius: float):
        """Plan inside the block with ``radius`` (m) around every obstacle point."""
        return self.planner.point_buffer(radius)

    def ik_from_here(self, pose: np.ndarray) -> list[np.ndarray]:
        """IK solutions of ``pose``, nearest the arm's joints first."""
        return self.planner.ik(pose, self.q(), nearest=True)

    def see(self, points: list[np.ndarray]) -> None:
        """Take ``points`` (world, one array per camera) as what the cameras see now."""
        self.camera_points = points

    def qpos(self) -> np.ndarray:
        return self.u.agent.robot.get_qpos()[0].numpy().astype(np.float64)

    def q(self) -> np.ndarray:
        return self.qpos()[:7]

    def finger_width(self) -> float:
        """Mean finger joint value (m per finger)."""
        return float(np.mean(self.qpos()[7:9]))

    def tcp_pose(self) -> np.ndarray:
        return np.asarray(self.u.agent.tcp.pose.sp.to_transformation_matrix(), dtype=np.float64)

    def holds_something(self) -> bool:
        """The gripper is closed but its fingers are kept apart: an object is between them."""
        return self.gripper < 0 and self.finger_width() > GRASP_MIN_FINGER

    # --- stepping ------------------------------------------------------------------------------
    def step(self, action: np.ndarray) -> None:
        self.env.step(action)

    def hold_step(self) -> None:
        """One control step holding the arm at ``hold_q`` with the current gripper command."""
        if self.hold_q is None:
            self.hold_q = self.q()
        self.step(make_action(self.hold_q, self.gripper))

    def hold_here(self) -> None:
        """Hold still where the arm is now (after an interruption)."""
        self.hold_q = self.q()

    def stream(self, result: PlanResult, gripper: float | None = None) -> TrajectoryStream:
        g = self.gripper if gripper is None else gripper
        return TrajectoryStream(result.trajectory, gripper=g, settle_steps=2)

    def stream_path(self, joint_path: np.ndarray, speed_scale: float) -> TrajectoryStream:
        """Time a joint path (its first row replaced by where the arm is now) under the
        planner's limits scaled by ``speed_scale``, and stream it with the current gripper."""
        path = np.vstack([self.q(), np.asarray(joint_path)[1:]])
        p = self.planner
        traj = time_parameterize(path, p.vel_limits, p.acc_limits, p.dt, speed_scale)
        return TrajectoryStream(traj, gripper=self.gripper, settle_steps=2)

    # --- planning ----------------------------------------------------------------------------
    def _record(self, label: str, result: PlanResult) -> PlanResult:
        duration = result.trajectory.duration if result.trajectory is not None else 0.0
        self.motions.append(
            MotionRecord(
                label, result.method, result.status, result.planning_ms, result.toppra_ms, duration
            )
        )
        return result

    def plan_pose(
        self, target: np.ndarray, label: str, *, straight: bool = False, fallback: bool = True
    ) -> PlanResult:
        def plan() -> PlanResult:
            return self.planner.plan_to_pose(
                target, self.qpos(), straight=straight, fallback=fallback, fingers=self._fingers()
            )

        return self._record(label, self._unstuck(plan))

    def plan_qpos(self, q_goal: np.ndarray, label: str) -> PlanResult:
        def plan() -> PlanResult:
            return self.planner.plan_to_qpos(q_goal, self.qpos(), fingers=self._fingers())

        return self._record(label, self._unstuck(plan))

    def upright_path(
        self, q_goal: np.ndarray, axis_in_tcp: np.ndarray, max_lean_deg: float = 15.0
    ) -> tuple[np.ndarray | None, str]:
        """A joint path from here to ``q_goal`` along which the held container's axis
        (``axis_in_tcp``, TCP frame) stays within ``max_lean_deg`` of upright: the joint
        line, else RRTConnect on the manifold where it leans at most 5 deg. (None, why)
        where neither is found."""
        fingers = self._fingers()
        path, why = upright_joint_line(
            self.planner, self.q(), q_goal, axis_in_tcp, max_lean_deg=max_lean_deg, fingers=fingers
        )
        if path is not None:
            return path, "ok"
        planned = self.planner.plan_upright(q_goal, self.q(), axis_in_tcp, fingers=fingers)
        if planned.success:
            return planned.path, "ok"
        return None, f"joint line: {why}; upright RRT: {planned.status}"

    def _fingers(self) -> float:
        return 0.04 if self.gripper > 0 else max(self.finger_width(), 0.0)

    def _unstuck(self, plan) -> PlanResult:
        """Plan; if the arm already touches obstacle points where it stands, those points
        cannot be obstacles to avoid (the arm is there, or they are stale): drop the camera
        points near the touching links and the TCP, in spheres growing through
        ``STUCK_CLEAR_RADII`` until the start is free (a hand is 20 cm wide), and plan once
        more."""
        result = plan()
        if not result.status.startswith("Start state in collision"):
            return result
        cleared = False
        for radius in STUCK_CLEAR_RADII:
            links = self._links_touching_points()
            if not links and (self.held is None or cleared):
                break  # free of the points (or in collision with something else)
            cleared = True
            centres = [
                self.planner.link_pose(self.q(), name)[:3, 3]
                for name in links
                if name in self.planner.link_names
            ]
            centres.append(self.tcp_pose()[:3, 3])
            for centre in centres:
                self.camera_points = [remove_near(p, centre, radius) for p in self.camera_points]
            self.set_obstacles(exclude=self._last_exclude)
        return plan() if cleared else result

    def _links_touching_points(self) -> set[str]:
        """Robot links (not the held object's box) in collision with the obstacle points."""
        links = set()
        for a, b in self.planner.collisions(self.qpos(), self._fingers()):
            if "point_cloud" in b:
                links.add(a)
            elif "point_cloud" in a:
                links.add(b)
        links.discard("attached_tool")
        return links

    def set_obstacles(self, exclude: list[tuple[np.ndarray, float]] = ()) -> int:
        """Rebuild the planner's obstacle cloud from the last camera points (world),
        removing the robot, the held object's box, the table, and ``exclude`` spheres."""
        self._last_exclude = list(exclude)
        if not self.camera_points:
            self.planner.clear_obstacle_points()
            return 0
        held_box = None
        if self.held is not None:
            held_box = self._held_box_in_tcp()
        # the cameras' robot pixels were already removed by the self-filter (robot mask), so
        # no coarse link-capsule filtering here: it would also erase objects near the hand
        cloud = build_obstacle_cloud(
            self.camera_points,
            table_z=(self.planner.table_top_z or 0.0) + TABLE_FILTER_Z,
            link_positions=None,
            tcp_pose=self.tcp_pose() if held_box is not None else None,
            held_box_in_tcp=held_box[0] if held_box is not None else None,
            held_half_extents=held_box[1] + HELD_FILTER_MARGIN if held_box is not None else None,
            exclude=list(exclude),
        )
        self.planner.set_obstacle_points(cloud)
        return len(cloud)

    def _held_box_in_tcp(self) -> tuple[np.ndarray, np.ndarray]:
        """Pose (4x4, TCP frame) and half extents of the box standing in for the held object.

        Containers: centred on the container keypoint, z along the container axis.
        Utensils: x along the stir axis, centred between the stir and scoop keypoints
        (or 4 cm toward the head), z along the world vertical at grasp time."""
        acfs = self.held.acfs_in_tcp
        up = np.linalg.inv(self.held.grasp_tcp_world)[:3, :3] @ np.array([0.0, 0.0, 1.0])
        pose = np.eye(4)
        if acfs.has("container"):
            c = acfs.part("container")
            z = c.axis
            x = np.cross(up, z) if abs(np.dot(up, z)) < 0.9 else np.cross([1.0, 0, 0], z)
            x /= np.linalg.norm(x)
            pose[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
            pose[:3, 3] = c.keypoint
        else:
            stir = next(iter(acfs.parts.values()))
            x = stir.axis
            z = up - np.dot(up, x) * x
            z = z / np.linalg.norm(z) if np.linalg.norm(z) > 1e-6 else np.cross(x, [0, 1.0, 0])
            pose[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
            # the head ends a little beyond the scoop keypoint; the rest of the length is handle
            head = (
                acfs.part("scoop").keypoint + 0.025 * x
                if acfs.has("scoop")
                else stir.keypoint + 0.08 * x
            )
            pose[:3, 3] = head - 0.5 * self.held.size[0] * x
        return pose, self.held.size / 2

    def refresh_cloud(self) -> None:
        """Take new depth pictures for the collision world (not for the ACFs, which come
        from the world model): the scene may have changed since the last ``detect``."""
        frames = self.u.observe()
        self.camera_points = [camera_points(f) for f in frames.values()]
        if self.held is not None:
            pose, half = self._held_box_in_tcp()
            tcp = self.tcp_pose()
            self.camera_points = [
                remove_held_object_points(
                    p, tcp_pose=tcp, box_in_tcp=pose, half_extents=half + HELD_FILTER_MARGIN
                )
                for p in self.camera_points
            ]

    def clear_debris_under(self, tcp_pose: np.ndarray) -> int:
        """Drop the camera points between the table filter (``TABLE_FILTER_Z`` above the
        table) and ``DEBRIS_HEIGHT`` under the held object's footprint with the TCP at
        ``tcp_pose`` (where it is about to be put down), and rebuild the obstacles if any
        went. Returns how many were dropped."""
        table_z = self.planner.table_top_z
        if self.held is None or table_z is None or not self.camera_points:
            return 0
        box_in_tcp, half = self._held_box_in_tcp()
        box = np.asarray(tcp_pose, dtype=np.float64) @ box_in_tcp
        up = np.array([0.0, 0.0, 1.0])
        x = box[:3, 0] - np.dot(box[:3, 0], up) * up
        x = x / np.linalg.norm(x) if np.linalg.norm(x) > 1e-6 else np.array([1.0, 0.0, 0.0])
        low, high = table_z + TABLE_FILTER_Z, table_z + DEBRIS_HEIGHT
        slab = np.eye(4)  # the footprint, upright, between the two heights
        slab[:3, :3] = np.stack([x, np.cross(up, x), up], axis=1)
        slab[:3, 3] = [box[0, 3], box[1, 3], (low + high) / 2]
        margin = DEBRIS_FOOTPRINT_MARGIN
        slab_half = [half[0] + margin, half[1] + margin, (high - low) / 2]
        kept = [remove_box_points(p, slab, slab_half, margin=0.0) for p in self.camera_points]
        dropped = sum(len(p) for p in self.camera_points) - sum(len(p) for p in kept)
        if dropped:
            self.camera_points = kept
            self.set_obstacles(exclude=self._last_exclude)
        return dropped

    def object_exclusion(self, obj: ObjectACFs) -> list[tuple[np.ndarray, float]]:
        """Spheres covering an object (from its ACFs and its category's size prior), to take
        its points out of the collision world while the gripper closes on it."""
        size = np.asarray(size_prior(obj.category.value))
        centre = np.mean([a.keypoint for a in obj.parts.values()], axis=0)
        if obj.has("stir"):  # a long utensil: spheres along its stir axis
            axis = obj.part("stir").axis
            radius = float(max(size[1], size[2])) / 2 + 0.03
            return [(centre + t * axis, radius) for t in np.linspace(-size[0] / 2, size[0] / 2, 7)]
        return [(centre, float(np.linalg.norm(size / 2)) + 0.01)]

    # --- held object ---------------------------------------------------------------------------
    def take_hold(self, object_id: str, acfs_world: ObjectACFs, table_z: float = 0.0) -> None:
        """Remember the grasped object and attach its stand-in box to the planner.

        The box takes the category's size prior; a container standing on the table is as
        tall as twice its keypoint's height (the keypoint is its geometric centre)."""
        tcp = self.tcp_pose()
        size = np.asarray(size_prior(acfs_world.category.value), dtype=np.float64)
        if acfs_world.has("container"):
            half_height = acfs_world.part("container").keypoint[2] - table_z
            if 0.01 < half_height < size[2]:
                size[2] = 2 * half_height - 0.01
        self.held = HeldObject(
            object_id, acfs_world.transformed(np.linalg.inv(tcp), "tcp"), tcp, acfs_world, size
        )
        pose, half = self._held_box_in_tcp()
        self.planner.attach_box(2 * half, pose)
        # the object's points seen where it stood are gone with it (its box, and whatever
        # lay between the fingers: a handle sticking out of the box)
        self.camera_points = [
            remove_near(
                remove_held_object_points(
                    p, tcp_pose=tcp, box_in_tcp=pose, half_extents=half + HELD_FILTER_MARGIN
                ),
                tcp[:3, 3],
                GRIPPER_CLEAR_RADIUS,
            )
            for p in self.camera_points
        ]
        self.set_obstacles()

    def release_hold(self) -> None:
        self.held = None
        self.planner.detach()

    def held_acfs_world(self) -> ObjectACFs | None:
        """The held object's ACFs now, from the gripper pose and the grasp-time transform."""
        if self.held is None:
            return None
        return self.held.acfs_in_tcp.transformed(self.tcp_pose(), "world")


__all__ = ["RobotSession", "HeldObject", "GRIPPER_OPEN", "GRIPPER_CLOSED"]
