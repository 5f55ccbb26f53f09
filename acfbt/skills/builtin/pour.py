"""``pour``: the paper's pouring rule from two container ACFs.

Keep the pourer's container axis upright while transporting; bring its keypoint to
H = 15 cm above and R = 5 cm beside the receiver's container keypoint; rotate the axis in
the vertical plane through both keypoints (about the pourer's keypoint) so its top turns
toward the receiver; hold; return upright.

Where the pouring pose at H is out of reach, what to try instead is the tree's choice:
``heights``, ``berths``, ``routes`` and ``planners`` say which candidates one call tries and
how, each once, in the order given; ``robust_pour`` in ``acfbt/trees/library/common.yaml``
chains calls with ``fallback``.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from acfbt.skills.api import Ref, SkillParams, strategies
from acfbt.skills.motion.cartesian import ik_chain, rotate_pose_about_point, rotation_about
from acfbt.skills.motion.kinematics import Kinematics
from acfbt.skills.motion.upright import upright_joint_line
from acfbt.skills.registry import register_skill
from acfbt.skills.scripted import (
    HoldStream,
    ScriptedSkill,
    SkillFailure,
    holding_phase,
    summarise_reasons,
)

UP = np.array([0.0, 0.0, 1.0])

TRANSPORT_CLEARANCE = 0.025
"""Buffer (m) around the seen points tried first for the upright transport and the tilt."""


PourPlanner = Literal["line", "joint_line", "upright_rrt"]
"""How the upright transport to a candidate pre-pour pose is found: ``line``, the
Cartesian straight line (turning about the vertical only); ``joint_line``, the joint-space
line to an IK solution of the candidate along which the pourer leans at most 15 deg (no IK
branch jumps); ``upright_rrt``, RRTConnect on the manifold where it leans at most 5 deg, to
an IK branch from which the tilt is reachable (slow: seconds per candidate)."""

PourRoute = Literal["direct", "over"]
"""Which candidate transports: ``direct``, straight to each pouring pose beside the
receiver (8 directions x 5 turns about the vertical); ``over``, up, across above the
highest seen point near the way, and down (a bottle standing between the mug and the
bowl), to each of the 8 directions."""


class PourParams(SkillParams):
    into: Ref = Field(description="blackboard reference to the receiving container")
    heights: list[Annotated[float, Field(gt=0.0, le=0.4)]] = strategies(
        [0.15],
        "H: pourer keypoint heights above the receiver keypoint (m), tried in "
        "this order (a higher H puts the wrist above a neighbour standing between the robot "
        "and the receiver)",
    )
    radius: float | None = Field(
        default=None,
        ge=0.0,
        le=0.2,
        description="R: horizontal offset of the pourer keypoint from the receiver keypoint (m); default: so the pourer's mouth ends `mouth_lead` short of the receiver keypoint (5 cm for the paper's mugs)",
    )
    mouth_lead: float = Field(
        default=0.015,
        ge=-0.05,
        le=0.05,
        description="with the default R: how far short of the receiver keypoint the tilted mouth stops (m)",
    )
    tilt_deg: float = Field(
        default=130.0,
        gt=30.0,
        le=170.0,
        description="final angle of the pourer's container axis from vertical",
    )
    hold_s: float = Field(
        default=3.0,
        ge=0.0,
        le=20.0,
        description="seconds to hold the tilt (at most, with `flow_stop_s`)",
    )
    flow_stop_s: float = Field(
        default=0.5,
        ge=0.0,
        le=5.0,
        description="end the hold once the held container has lost no liquid for this many "
        "seconds (as a wrist load cell tells); 0: hold the full `hold_s`",
    )
    tilt_speed: float = Field(
        default=0.45,
        gt=0.0,
        le=1.0,
        description="speed scale of the tilting motion (`acfbt bench pour`: spill against it)",
    )
    return_speed: float = Field(
        default=0.6,
        gt=0.0,
        le=1.0,
        description="speed scale of the return upright (the pourer is empty by then)",
    )
    transport_speed: float = Field(
        default=1.0, gt=0.0, le=1.0, description="speed scale of the upright transport"
    )
    waypoints: int = Field(default=12, ge=3, le=60, description="IK waypoints along the tilt")
    berths: list[Annotated[float, Field(ge=0.0, le=0.1)]] = strategies(
        [TRANSPORT_CLEARANCE, 0.0],
        "buffers (m) kept around the seen points while planning, tried in this "
        "order at each height (0: the planner's own 1 cm); a wide one first: the hand carrying "
        "a mug past a bottle's unseen far side knocked it over",
    )
    routes: list[PourRoute] = strategies(
        ["direct", "over"],
        "candidate transports, in this order: direct (straight to each pouring "
        "pose beside the receiver) and over (up, across above what stands in the way, down)",
    )
    planners: list[PourPlanner] = strategies(
        ["line", "joint_line"],
        "for each candidate in turn, the planners tried in this order until one "
        "carries the pourer there upright (line, joint_line, upright_rrt); the tilt is then "
        "planned from there. joint_line and upright_rrt plan to the candidate's end, which an "
        "over route shares with its direct one, so they are tried on direct routes only",
    )
    planned_candidates: int = Field(
        default=10,
        ge=0,
        le=40,
        description="how many direct candidates (the first in order) the upright_rrt planner tries",
    )


def upright_transport(
    tcp: np.ndarray,
    keypoint: np.ndarray,
    target_keypoint: np.ndarray,
    yaw: float,
    step: float = 0.02,
    turn: float = np.radians(5),
) -> list[np.ndarray]:
    """TCP poses carrying the pourer's keypoint in a straight line to ``target_keypoint``
    while turning it by ``yaw`` about the vertical only: its container axis stays upright."""
    n = max(
        2,
        int(np.ceil(np.linalg.norm(target_keypoint - keypoint) / step)),
        int(np.ceil(abs(yaw) / turn)),
    )
    poses = []
    for t in np.linspace(0.0, 1.0, n + 1)[1:]:
        r = rotation_about(UP, t * yaw)
        kp = keypoint + t * (target_keypoint - keypoint)
        pose = np.eye(4)
        pose[:3, :3] = r @ tcp[:3, :3]
        pose[:3, 3] = kp + r @ (tcp[:3, 3] - keypoint)
        poses.append(pose)
    return poses


def over_transport(
    tcp: np.ndarray,
    keypoint: np.ndarray,
    target_keypoint: np.ndarray,
    yaw: float,
    carry_z: float,
) -> list[np.ndarray]:
    """The upright transport over whatever stands between: straight up until the pourer's
    keypoint is at ``carry_z``, across at that height (turning by ``yaw``), and down to
    ``target_keypoint``."""
    up = np.array([keypoint[0], keypoint[1], carry_z])
    across = np.array([target_keypoint[0], target_keypoint[1], carry_z])
    poses = upright_transport(tcp, keypoint, up, 0.0)
    poses += upright_transport(poses[-1], up, across, yaw)
    poses += upright_transport(poses[-1], across, target_keypoint, 0.0)
    return poses


def carry_height(
    points: np.ndarray,
    keypoint: np.ndarray,
    target_keypoint: np.ndarray,
    below_keypoint: float,
    *,
    corridor: float = 0.12,
    margin: float = 0.04,
) -> float:
    """The keypoint height at which a held container whose bottom is ``below_keypoint``
    under its keypoint passes ``margin`` above every point within ``corridor`` (m,
    horizontally) of the straight way from ``keypoint`` to ``target_keypoint``; never
    lower than either end."""
    a, b = keypoint[:2], target_keypoint[:2]
    ab = b - a
    t = np.clip(((points[:, :2] - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    near = np.linalg.norm(points[:, :2] - (a + t[:, None] * ab), axis=1) < corridor
    top = float(points[near, 2].max()) if near.any() else -np.inf
    return max(float(keypoint[2]), float(target_keypoint[2]), top + below_keypoint + margin)


def upright_joint_transport(
    kinematics: Kinematics,
    q_start: np.ndarray,
    goal_pose: np.ndarray,
    axis_in_tcp: np.ndarray,
    *,
    max_lean_deg: float = 15.0,
    step_rad: float = 0.05,
) -> tuple[np.ndarray | None, str]:
    """A joint-space straight line from ``q_start`` to an IK solution of ``goal_pose``
    along which the pourer's container axis (``axis_in_tcp``, TCP frame) leans at most
    ``max_lean_deg`` from vertical and the arm stays collision-free: the fallback when the
    Cartesian straight line meets an IK branch jump (a joint line has none)."""
    solutions = kinematics.ik(goal_pose, q_start, n_seeds=30)
    if not solutions:
        return None, "no collision-free IK at the pre-pour pose"
    for q_goal in solutions[:4]:
        path, why = upright_joint_line(
            kinematics, q_start, q_goal, axis_in_tcp, max_lean_deg=max_lean_deg, step_rad=step_rad
        )
        if path is not None:
            return path, "ok"
    return None, why


def upright_planned_transport(
    kinematics: Kinematics,
    q_start: np.ndarray,
    goal_pose: np.ndarray,
    axis_in_tcp: np.ndarray,
    then,
    *,
    max_lean_deg: float = 5.0,
    branches: int = 6,
) -> tuple[tuple[np.ndarray, object] | None, str]:
    """The last resort when neither a Cartesian nor a joint line carries the pourer
    upright: RRTConnect on the manifold where its container axis leans at most
    ``max_lean_deg`` (``plan_upright``) to one of ``branches`` IK
    solutions of ``goal_pose`` from which ``then(q_goal)`` (the tilt) is reachable.
    Returns ((path, then's result), "ok") or (None, reason)."""
    solutions = kinematics.ik(goal_pose, q_start, n_seeds=30)
    if not solutions:
        return None, "no collision-free IK at the pre-pour pose"
    why = "no branch from which the tilt is reachable"
    for q_goal in solutions[:branches]:
        after, why_after = then(q_goal)
        if after is None:
            why = why_after
            continue
        planned = kinematics.plan_upright(q_goal, q_start, axis_in_tcp, max_lean_deg=max_lean_deg)
        if planned.success:
            return (planned.path, after), "ok"
        why = f"upright RRT: {planned.status}"
    return None, why


class UntilFlowStops:
    """Hold ``q`` for at most ``max_steps`` control steps, and end early once ``level()``
    (the liquid left in the held container) has not dropped for ``quiet_steps`` steps.

    ``level()`` (the wrist load cell) is read every ``sample_steps`` control steps, on the
    ticking thread, and the hold can end only at a reading: the same steps are held however
    many of them a tick streams. None (no reading) counts as no change."""

    def __init__(
        self, q, gripper: float, max_steps: int, quiet_steps: int, level, sample_steps: int = 2
    ) -> None:
        self.hold = HoldStream(q, gripper, max_steps)
        self.quiet_steps = int(quiet_steps)
        self.sample_steps = max(1, int(sample_steps))
        self.level = level
        self.lowest: int | None = None
        self.still = 0  # steps since the level last dropped, as of the last reading
        self.since = 0  # steps held since the last reading
        self.read = False  # whether the hold has been read once

    @property
    def done(self) -> bool:
        return self.hold.done or self.still >= self.quiet_steps

    def next_chunk(self, max_steps: int) -> list:
        if not self.read or self.since >= self.sample_steps:
            now = self.level()
            if now is not None and (self.lowest is None or now < self.lowest):
                self.lowest, self.still = now, 0
            else:
                self.still += self.since
            self.read, self.since = True, 0
        if self.done:
            return []
        chunk = self.hold.next_chunk(min(max_steps, self.sample_steps - self.since))
        self.since += len(chunk)
        return chunk


@register_skill("pour")
class Pour(ScriptedSkill):
    """Pour from the held container into another, by the paper's H/R rule."""

    summary = "pour the held container into `into`: upright transport, keypoint H above / R beside, tilt, hold, return"
    Params = PourParams

    def _tilt_poses(
        self, tcp_upright: np.ndarray, keypoint: np.ndarray, toward: np.ndarray, angles
    ) -> list[np.ndarray]:
        axis = np.cross(toward, UP)  # tilting about it turns the top toward ``toward``
        axis /= np.linalg.norm(axis)
        return [
            rotate_pose_about_point(tcp_upright, rotation_about(axis, -a), keypoint) for a in angles
        ]

    def script(self):
        robot, p = self.robot, self.params
        if robot.held is None:
            raise SkillFailure("pour needs a held pourer; grasp one first")
        receiver = self.context.world.get(self.arg("into"))
        if not receiver.has("container"):
            raise SkillFailure(f"{receiver.object_id} has no container part to pour into")
        source = robot.held_acfs_world()
        if not source.has("container"):
            raise SkillFailure(
                f"the held {source.category.value} has no container part to pour from"
            )
        src = source.part("container")
        dst = receiver.part("container")
        tcp = robot.tcp_pose()
        # straighten the pourer's axis (it may lean a little in the grasp)
        lean = np.cross(src.axis, UP)
        if np.linalg.norm(lean) > 1e-6:
            upright = rotation_about(lean, np.arcsin(min(1.0, np.linalg.norm(lean))))
            tcp = rotate_pose_about_point(tcp, upright, src.keypoint)
        angles = np.radians(np.linspace(0.0, p.tilt_deg, p.waypoints))
        # the container keypoint is its geometric centre, so its mouth is about as far above
        # it, and its bottom as far below, as it was above the table when grasped
        half_height = max(0.02, float(robot.held.object_at_grasp.part("container").keypoint[2]))
        radius = p.radius
        if radius is None:
            radius = half_height * np.sin(np.radians(p.tilt_deg)) + p.mouth_lead
        # where beside the receiver: first on the line toward the pourer, then around it
        home_dir = src.keypoint[:2] - dst.keypoint[:2]
        base = np.arctan2(home_dir[1], home_dir[0]) if np.linalg.norm(home_dir) > 1e-6 else np.pi
        axis_in_tcp = robot.held.acfs_in_tcp.part("container").axis  # the upright planners'
        self._plan = None
        reasons = []

        def routes_at(height: float):
            """Transports to the pouring poses ``height`` above the receiver keypoint:
            straight lines (target keypoint, direction beside the receiver, poses), and the
            same targets reached over what stands in the way (a bottle between the mug and
            the bowl): up, across above the highest seen point near the way, down."""
            targets = []
            for side in (0, 1, -1, 2, -2, 3, -3, 4):
                phi = base + side * np.pi / 4
                beside = np.array([np.cos(phi), np.sin(phi), 0.0])
                targets.append((dst.keypoint + height * UP + radius * beside, beside))
            lines = [
                (target_kp, beside, upright_transport(tcp, src.keypoint, target_kp, yaw))
                for target_kp, beside in targets
                for yaw in (0.0, np.pi / 4, -np.pi / 4, np.pi / 2, -np.pi / 2)
            ]
            over = []
            for target_kp, beside in targets:
                carry_z = carry_height(robot.obstacle_points, src.keypoint, target_kp, half_height)
                if carry_z > max(src.keypoint[2], target_kp[2]) + 0.01:
                    route = over_transport(tcp, src.keypoint, target_kp, 0.0, carry_z)
                    over.append((target_kp, beside, route))
            return lines, over

        def tilt_from(target_kp, beside, transport):
            poses = self._tilt_poses(transport[-1], target_kp, -beside, angles)[1:]
            return lambda q: ik_chain(robot, poses, q)

        def carried(target_kp, beside, transport, planners):
            """(carry, tilt) for one candidate: the first of ``planners`` that carries the
            pourer to its end upright, then the tilt from there; else None (the reason is
            kept)."""
            tilt_after = tilt_from(target_kp, beside, transport)
            why = []
            for planner in planners:
                if planner == "upright_rrt":
                    plan, why_rrt = upright_planned_transport(
                        robot, robot.q(), transport[-1], axis_in_tcp, tilt_after
                    )
                    if plan is not None:
                        return plan
                    why.append(f"upright RRT: {why_rrt}")
                    continue
                if planner == "line":
                    carry, why_line = ik_chain(robot, transport, robot.q())
                    why.append(why_line)
                else:
                    carry, why_joint = upright_joint_transport(
                        robot, robot.q(), transport[-1], axis_in_tcp
                    )
                    why.append(f"joint line: {why_joint}")
                if carry is None:
                    continue
                tilt, why_tilt = tilt_after(carry[-1])
                if tilt is None:
                    reasons.append(f"tilt: {why_tilt}")
                    return None
                return carry, tilt
            reasons.append(f"transport: {'; '.join(why)}")
            return None

        def search(height: float):
            """The first candidate at ``height`` that some planner reaches, with its tilt."""
            lines, over = routes_at(height)
            for route in p.routes:
                if route == "direct":
                    for i, (target_kp, beside, transport) in enumerate(lines):
                        planners = [
                            q for q in p.planners if q != "upright_rrt" or i < p.planned_candidates
                        ]
                        if planners and (found := carried(target_kp, beside, transport, planners)):
                            return found
                elif "line" in p.planners:  # the others plan to the end a direct route shares
                    for target_kp, beside, transport in over:
                        if found := carried(target_kp, beside, transport, ["line"]):
                            return found
            return None

        # every height in turn; at each, every berth in turn (a wide one first); at each,
        # the routes and for every candidate the planners, in the order given
        for height in p.heights:
            for clearance in p.berths:
                reasons.clear()
                with robot.point_buffer(clearance):
                    self._plan = search(height)
                if self._plan is not None:
                    break
            if self._plan is not None:
                self._height = height
                break
        if self._plan is None:
            raise SkillFailure(
                f"no reachable pouring pose beside the receiver ({summarise_reasons(reasons)})"
            )
        carry, tilt = self._plan
        self._receiver = receiver.object_id

        timed = robot.stream_path

        def hold():
            steps = int(round(p.hold_s / robot.control_timestep))
            if p.flow_stop_s <= 0:
                return HoldStream(robot.hold_q, robot.gripper, steps)
            quiet = max(1, int(round(p.flow_stop_s / robot.control_timestep)))
            return UntilFlowStops(robot.hold_q, robot.gripper, steps, quiet, robot.liquid_in_hand)

        # a pourer that slipped from the hand is no pour: the skill fails saying where
        phases = [
            ("transport upright to the pre-pour pose", lambda: timed(carry, p.transport_speed)),
            (f"tilt {p.tilt_deg:.0f} deg to pour", lambda: timed(tilt, p.tilt_speed)),
            (f"hold the pour {p.hold_s:.1f} s", hold),
            ("return upright", lambda: timed(np.vstack([robot.q(), tilt[::-1]]), p.return_speed)),
        ]
        return [holding_phase(robot, "the pourer", label, start) for label, start in phases]

    def done_message(self) -> str:
        return f"poured into {self._receiver} from H = {self._height:.2f} m"
