"""The robot as skills see it: joint state, TCP pose, the planner, streaming of timed
trajectories one control step at a time, the gripper with a grasp check, and what the
depth cameras saw, turned into the planning scene's obstacle cloud (with the held object's
box, ``acfbt.skills.motion.held``).

One ``RobotSession`` lives per env; ``reset()`` starts a new episode.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from contextlib import nullcontext
from dataclasses import dataclass, field

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.skills.cameras import take_pictures
from acfbt.skills.motion.collision import (
    build_obstacle_cloud,
    remove_held_object_points,
    remove_near,
)
from acfbt.skills.motion.held import (
    HELD_FILTER_MARGIN,
    TABLE_FILTER_Z,
    HeldObject,
    grow_to_seen,
    held_box_in_tcp,
    held_size,
    object_exclusion,
    without_debris_under,
)
from acfbt.skills.motion.planner import FREE, MotionPlanner, PlanResult
from acfbt.skills.motion.seeding import seed_planning
from acfbt.skills.motion.stream import GRIPPER_CLOSED, GRIPPER_OPEN, TrajectoryStream, make_action
from acfbt.skills.motion.timing import PANDA_MAX_ACC, PANDA_MAX_VEL, time_parameterize
from acfbt.skills.motion.upright import upright_joint_line

GRASP_MIN_FINGER = 0.0025
"""A closed gripper whose fingers stay wider apart than this (m per finger) holds something."""

STUCK_CLEAR_RADII = (0.06, 0.10, 0.14)
"""Growing radii (m) of the spheres around the links touching camera points, and the TCP,
in which those points are cleared when the arm starts a plan in collision with them."""

GRIPPER_CLEAR_RADIUS = 0.06
"""Camera points this close to the TCP at grasp time belong to the grasped part."""


def camera_points(frame) -> np.ndarray:
    """World points of a depth picture, without the robot's own pixels (self-filter)."""
    return frame.seen_points()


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
    step_listeners: list = field(default_factory=list)
    """Called after every control step (a video recorder's frames); they must not act."""
    step_wall_s: float = 0.0
    """Wall seconds spent inside the env's control steps (physics, controller, the goal's
    trackers) since the session was made: what ``acfbt bench episode`` sets against the
    physics floor."""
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
        return self.planner.base_position

    @property
    def table_top_z(self) -> float | None:
        """The table top's height (m) in the planning scene, None without a table."""
        return self.planner.table_top_z

    @property
    def obstacle_points(self) -> np.ndarray:
        """The obstacle cloud the planner avoids (world, N x 3)."""
        return self.planner.obstacle_points

    def point_buffer(self, radius: float):
        """Plan inside the block with ``radius`` (m) around every obstacle point; 0 keeps
        the planner's own buffer (a skill's ``berths`` list it as the last resort)."""
        return self.planner.point_buffer(radius) if radius > 0 else nullcontext()

    def ik_from_here(self, pose: np.ndarray) -> list[np.ndarray]:
        """IK solutions of ``pose``, nearest the arm's joints first."""
        return self.planner.ik(pose, self.q(), nearest=True)

    # --- kinematics (``acfbt.skills.motion.kinematics.Kinematics``) for the motion helpers
    def fk(self, q: np.ndarray) -> np.ndarray:
        """World pose (4x4) of the TCP at joints ``q``."""
        return self.planner.fk(q)

    def ik(self, pose: np.ndarray, q_seed: np.ndarray, **options) -> list[np.ndarray]:
        """IK solutions of ``pose`` nearest ``q_seed`` first (``solve_ik``'s options)."""
        return self.planner.ik(pose, q_seed, **options)

    def collisions(self, q: np.ndarray, fingers: float | None = None) -> list[tuple[str, str]]:
        """Colliding (link, other) pairs at ``q`` in the planning scene."""
        return self.planner.collisions(q, fingers)

    def plan_upright(
        self, q_goal: np.ndarray, q_start: np.ndarray, axis_in_tcp: np.ndarray, **options
    ) -> PlanResult:
        """The upright (constrained) RRT from ``q_start`` to ``q_goal``, timed."""
        return self.planner.plan_upright(q_goal, q_start, axis_in_tcp, **options)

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
        start = time.perf_counter()
        self.env.step(action)
        self.step_wall_s += time.perf_counter() - start
        for listener in self.step_listeners:  # a video's frames, taken as the sim steps
            listener()

    def liquid_in_hand(self) -> int | None:
        """How much liquid (particles) the held container still holds, as a wrist load cell
        would tell; None where the env has no such sensor or the hand holds no container."""
        sense = getattr(self.u, "liquid_in_hand", None)
        return sense() if sense is not None else None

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

    def stream_path(
        self, joint_path: np.ndarray, speed_scale: float | None = None
    ) -> TrajectoryStream:
        """Time a joint path (its first row replaced by where the arm is now) under the
        planner's limits (the tree's ``motion:``) scaled by ``speed_scale`` (a skill's own
        speed, such as a pour's tilt; the planner's for a planned motion when left out), and
        stream it with the current gripper."""
        path = np.vstack([self.q(), np.asarray(joint_path)[1:]])
        p = self.planner
        scale = p.speed_scale if speed_scale is None else speed_scale
        traj = time_parameterize(path, p.vel_limits, p.acc_limits, p.dt, scale)
        return TrajectoryStream(traj, gripper=self.gripper, settle_steps=2)

    def set_motion_scaling(self, velocity_scaling: float, acceleration_scaling: float) -> None:
        """Time every motion from now on within these fractions of the Panda's datasheet
        joint velocity and acceleration limits (a tree's ``motion:``)."""
        self.planner.vel_limits = PANDA_MAX_VEL * float(velocity_scaling)
        self.planner.acc_limits = PANDA_MAX_ACC * float(acceleration_scaling)

    def set_ik_restarts(self, restarts: int | None) -> None:
        """Bound every IK query from now on to ``restarts`` random restarts (a tree's
        ``motion: {ik_restarts: N}``); None: each caller's own rounds."""
        self.planner.ik_restarts = None if restarts is None else int(restarts)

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
        self, target: np.ndarray, label: str, *, planners: Sequence[str] = FREE
    ) -> PlanResult:
        """Plan the TCP to ``target`` with ``planners`` (names of ``PLANNERS``, in order)."""

        def plan() -> PlanResult:
            return self.planner.plan_to_pose(
                target, self.qpos(), planners=planners, fingers=self._fingers()
            )

        return self._record(label, self._unstuck(plan))

    def plan_qpos_with_berths(
        self, q_goal: np.ndarray, label: str, berths: Sequence[float]
    ) -> PlanResult:
        """``plan_qpos`` with each of ``berths`` (m) around the seen points in turn until one
        finds a path (a berth that blocks the start or goal fails, and the next is tried);
        the last attempt's result."""
        for berth in berths:
            with self.point_buffer(berth):
                result = self.plan_qpos(q_goal, label)
            if result.success:
                break
        return result

    def plan_qpos(self, q_goal: np.ndarray, label: str) -> PlanResult:
        def plan() -> PlanResult:
            return self.planner.plan_to_qpos(q_goal, self.qpos(), fingers=self._fingers())

        return self._record(label, self._unstuck(plan))

    def upright_path(
        self,
        q_goal: np.ndarray,
        axis_in_tcp: np.ndarray,
        max_lean_deg: float = 15.0,
        planners: Sequence[str] = ("joint_line", "upright_rrt"),
    ) -> tuple[np.ndarray | None, str]:
        """A joint path from here to ``q_goal`` along which the held container's axis
        (``axis_in_tcp``, TCP frame) stays upright, by the first of ``planners`` that finds
        one: ``joint_line`` (the joint line, leaning at most ``max_lean_deg``) and
        ``upright_rrt`` (RRTConnect on the manifold where it leans at most 5 deg). (None,
        why) where none does."""
        fingers = self._fingers()
        why = []
        for planner in planners:
            if planner == "joint_line":
                path, why_line = upright_joint_line(
                    self.planner,
                    self.q(),
                    q_goal,
                    axis_in_tcp,
                    max_lean_deg=max_lean_deg,
                    fingers=fingers,
                )
                if path is not None:
                    return path, "ok"
                why.append(f"joint line: {why_line}")
            elif planner == "upright_rrt":
                planned = self.planner.plan_upright(q_goal, self.q(), axis_in_tcp, fingers=fingers)
                if planned.success:
                    return planned.path, "ok"
                why.append(f"upright RRT: {planned.status}")
            else:
                raise ValueError(f"unknown upright planner {planner!r}")
        return None, "; ".join(why)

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
            held_box = held_box_in_tcp(self.held)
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

    def refresh_cloud(self) -> None:
        """Take new depth pictures for the collision world (not for the ACFs, which come
        from the world model): the scene may have changed since the last ``detect``."""
        from acfbt.tasks.cameras import RGBD_CAMERAS  # imports ManiSkill: not at validation

        frames = take_pictures(self.u, RGBD_CAMERAS)
        self.camera_points = [camera_points(f) for f in frames.values()]
        if self.held is not None:
            pose, half = held_box_in_tcp(self.held)
            tcp = self.tcp_pose()
            self.camera_points = [
                remove_held_object_points(
                    p, tcp_pose=tcp, box_in_tcp=pose, half_extents=half + HELD_FILTER_MARGIN
                )
                for p in self.camera_points
            ]

    def clear_debris_under(self, tcp_pose: np.ndarray) -> int:
        """Drop the seen debris under the held object's footprint with the TCP at
        ``tcp_pose`` (where it is about to be put down: ``held.without_debris_under``) and
        rebuild the obstacles if any went. Returns how many were dropped."""
        table_z = self.planner.table_top_z
        if self.held is None or table_z is None or not self.camera_points:
            return 0
        kept = without_debris_under(self.camera_points, self.held, tcp_pose, table_z)
        dropped = sum(len(p) for p in self.camera_points) - sum(len(p) for p in kept)
        if dropped:
            self.camera_points = kept
            self.set_obstacles(exclude=self._last_exclude)
        return dropped

    def object_exclusion(self, obj: ObjectACFs) -> list[tuple[np.ndarray, float]]:
        """Spheres taking ``obj``'s points out of the collision world while the gripper
        closes on it (``held.object_exclusion``)."""
        return object_exclusion(obj)

    # --- held object ---------------------------------------------------------------------------
    def take_hold(
        self,
        object_id: str,
        acfs_world: ObjectACFs,
        table_z: float = 0.0,
        part: str | None = None,
        seen_at_rest: ObjectACFs | None = None,
    ) -> None:
        """Remember the grasped object and attach its stand-in box (``held.held_size``) to
        the planner; with ``seen_at_rest`` (its frames where it stood) the box is grown over
        the camera points seen of it there (``held.grow_to_seen``)."""
        tcp = self.tcp_pose()
        size = held_size(acfs_world, table_z)
        self.held = HeldObject(
            object_id,
            acfs_world.transformed(np.linalg.inv(tcp), "tcp"),
            tcp,
            acfs_world,
            size,
            part,
        )
        if seen_at_rest is not None and self.camera_points:
            table = self.planner.table_top_z
            grow_to_seen(self.held, seen_at_rest, self.camera_points, table or table_z)
        pose, half = held_box_in_tcp(self.held)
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
