"""``pour``: the paper's pouring rule from two container ACFs.

Keep the pourer's container axis upright while transporting; bring its keypoint to
H = 15 cm above and R = 5 cm beside the receiver's container keypoint; rotate the axis in
the vertical plane through both keypoints (about the pourer's keypoint) so its top turns
toward the receiver; hold; return upright.
"""

from __future__ import annotations

from contextlib import nullcontext
from typing import Annotated

import numpy as np
from pydantic import Field

from acfbt.skills.api import Ref, SkillParams
from acfbt.skills.motion.cartesian import ik_chain, rotate_pose_about_point, rotation_about
from acfbt.skills.motion.kinematics import Kinematics
from acfbt.skills.motion.upright import upright_joint_line
from acfbt.skills.registry import register_skill
from acfbt.skills.scripted import (
    HoldStream,
    Phase,
    ScriptedSkill,
    SkillFailure,
    summarise_reasons,
)

UP = np.array([0.0, 0.0, 1.0])

TRANSPORT_CLEARANCE = 0.025
"""Buffer (m) around the seen points tried first for the upright transport and the tilt."""


class PourParams(SkillParams):
    into: Ref = Field(description="blackboard reference to the receiving container")
    height: float = Field(
        default=0.15,
        gt=0.0,
        le=0.4,
        description="H: pourer keypoint height above the receiver keypoint (m)",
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
    hold_s: float = Field(default=3.0, ge=0.0, le=20.0, description="seconds to hold the tilt")
    tilt_speed: float = Field(
        default=0.12, gt=0.0, le=1.0, description="speed scale of the tilting motion"
    )
    return_speed: float = Field(
        default=0.3,
        gt=0.0,
        le=1.0,
        description="speed scale of the return upright (the pourer is empty by then)",
    )
    transport_speed: float = Field(
        default=0.5, gt=0.0, le=1.0, description="speed scale of the upright transport"
    )
    waypoints: int = Field(default=12, ge=3, le=60, description="IK waypoints along the tilt")
    fallback_heights: list[Annotated[float, Field(gt=0.0, le=0.4)]] = Field(
        default=[0.19, 0.22],
        description="higher H tried in turn when no pouring pose at `height` is reachable "
        "(the wrist then clears a neighbour standing between the robot and the receiver)",
    )
    planned_candidates: int = Field(
        default=10,
        ge=0,
        le=40,
        description="pre-pour poses tried with the constrained (upright) RRT when no straight transport reaches any",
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
        axis_in_tcp = robot.held.acfs_in_tcp.part("container").axis  # for the fallbacks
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

        def straight_lines(routes, joint_line: bool):
            """The first route reached along its poses (Cartesian; else, with
            ``joint_line``, a joint line to its end) and its tilt: (carry, tilt) or None,
            with the reasons of the others."""
            for target_kp, beside, transport in routes:
                carry, why = ik_chain(robot, transport, robot.q())
                if carry is None and joint_line:
                    carry, why2 = upright_joint_transport(
                        robot, robot.q(), transport[-1], axis_in_tcp
                    )
                    why = f"{why}; joint line: {why2}"
                if carry is None:
                    reasons.append(f"transport: {why}")
                    continue
                tilt, why = tilt_from(target_kp, beside, transport)(carry[-1])
                if tilt is None:
                    reasons.append(f"tilt: {why}")
                    continue
                return carry, tilt
            return None

        def constrained(routes):
            """The first route's end reached by the constrained (upright) RRT, and its
            tilt: (carry, tilt) or None, with the reasons of the others."""
            for target_kp, beside, transport in routes:
                plan, why = upright_planned_transport(
                    robot,
                    robot.q(),
                    transport[-1],
                    axis_in_tcp,
                    tilt_from(target_kp, beside, transport),
                )
                if plan is not None:
                    return plan
                reasons.append(f"planned transport: {why}")
            return None

        # at H: first the lines to every candidate, then over the top, keeping a wider
        # berth from the seen points (the hand carrying a mug past a bottle's unseen far
        # side knocked it over); then both with the usual one; where all fail, the slower
        # constrained search to the first few candidates; and only then the same lines at
        # each higher H (the wrist then passes above a neighbour standing between the
        # robot and the receiver)
        for height in (p.height, *p.fallback_heights):
            lines, over = routes_at(height)
            for clearance in (TRANSPORT_CLEARANCE, None):
                reasons.clear()
                berth = robot.point_buffer(clearance) if clearance else nullcontext()
                with berth:
                    self._plan = straight_lines(lines, True) or straight_lines(over, False)
                if self._plan is not None:
                    break
            if self._plan is None and height == p.height:
                self._plan = constrained(lines[: p.planned_candidates])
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

        return [
            Phase(
                "transport upright to the pre-pour pose", lambda: timed(carry, p.transport_speed)
            ),
            Phase(f"tilt {p.tilt_deg:.0f} deg to pour", lambda: timed(tilt, p.tilt_speed)),
            Phase(
                f"hold the pour {p.hold_s:.1f} s",
                lambda: HoldStream(
                    robot.hold_q, robot.gripper, int(round(p.hold_s / robot.control_timestep))
                ),
            ),
            Phase(
                "return upright", lambda: timed(np.vstack([robot.q(), tilt[::-1]]), p.return_speed)
            ),
        ]

    def done_message(self) -> str:
        return f"poured into {self._receiver} from H = {self._height:.2f} m"
