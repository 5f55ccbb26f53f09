"""``pour``: the paper's pouring rule from two container ACFs.

Keep the pourer's container axis upright while transporting; bring its keypoint to
H = 15 cm above and R = 5 cm beside the receiver's container keypoint; rotate the axis in
the vertical plane through both keypoints (about the pourer's keypoint) so its top turns
toward the receiver; hold; return upright.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from acfbt.skills.api import Ref, SkillParams
from acfbt.skills.motion.cartesian import ik_chain, rotate_pose_about_point, rotation_about
from acfbt.skills.motion.timing import time_parameterize
from acfbt.skills.motion.stream import TrajectoryStream
from acfbt.skills.registry import register_skill
from acfbt.skills.scripted import HoldStream, Phase, ScriptedSkill, SkillFailure, planned

UP = np.array([0.0, 0.0, 1.0])


class PourParams(SkillParams):
    into: Ref = Field(description="blackboard reference to the receiving container")
    height: float = Field(default=0.15, gt=0.0, le=0.4, description="H: pourer keypoint height above the receiver keypoint (m)")
    radius: float = Field(default=0.05, ge=0.0, le=0.2, description="R: horizontal offset of the pourer keypoint from the receiver keypoint (m)")
    tilt_deg: float = Field(default=125.0, gt=30.0, le=170.0, description="final angle of the pourer's container axis from vertical")
    hold_s: float = Field(default=2.5, ge=0.0, le=20.0, description="seconds to hold the tilt")
    tilt_speed: float = Field(default=0.35, gt=0.0, le=1.0, description="speed scale of the tilting motion")
    waypoints: int = Field(default=12, ge=3, le=60, description="IK waypoints along the tilt")


def _yaw(angle: float) -> np.ndarray:
    return rotation_about(UP, angle)


@register_skill("pour")
class Pour(ScriptedSkill):
    """Pour from the held container into another, by the paper's H/R rule."""

    summary = "pour the held container into `into`: upright transport, keypoint H above / R beside, tilt, hold, return"
    Params = PourParams

    def _tilt_poses(self, tcp_upright: np.ndarray, keypoint: np.ndarray, toward: np.ndarray, angles) -> list[np.ndarray]:
        axis = np.cross(toward, UP)  # tilting about it turns the top toward ``toward``
        axis /= np.linalg.norm(axis)
        return [rotate_pose_about_point(tcp_upright, rotation_about(axis, -a), keypoint) for a in angles]

    def script(self):
        robot, p = self.robot, self.params
        if robot.held is None:
            raise SkillFailure("pour needs a held pourer; grasp one first")
        receiver = self.context.world.get(self.arg("into"))
        if not receiver.has("container"):
            raise SkillFailure(f"{receiver.object_id} has no container part to pour into")
        source = robot.held_acfs_world()
        if not source.has("container"):
            raise SkillFailure(f"the held {source.category.value} has no container part to pour from")
        src = source.part("container")
        dst = receiver.part("container")
        tcp = robot.tcp_pose()
        # straighten the pourer's axis (it may lean a little in the grasp)
        lean = np.cross(src.axis, UP)
        if np.linalg.norm(lean) > 1e-6:
            upright = rotation_about(lean, np.arcsin(min(1.0, np.linalg.norm(lean))))
            tcp = rotate_pose_about_point(tcp, upright, src.keypoint)
        angles = np.radians(np.linspace(0.0, p.tilt_deg, p.waypoints))
        # where beside the receiver: first on the line toward the pourer, then around it
        home_dir = src.keypoint[:2] - dst.keypoint[:2]
        base = np.arctan2(home_dir[1], home_dir[0]) if np.linalg.norm(home_dir) > 1e-6 else np.pi
        self._plan = None
        reasons = []
        for side in (0, 1, -1, 2, -2, 3, -3, 4):
            phi = base + side * np.pi / 4
            beside = np.array([np.cos(phi), np.sin(phi), 0.0])
            target_kp = dst.keypoint + p.height * UP + p.radius * beside
            for yaw in (0.0, np.pi / 4, -np.pi / 4, np.pi / 2, -np.pi / 2):
                r = _yaw(yaw)
                upright_tcp = np.eye(4)
                upright_tcp[:3, :3] = r @ tcp[:3, :3]
                upright_tcp[:3, 3] = target_kp + r @ (tcp[:3, 3] - src.keypoint)
                poses = self._tilt_poses(upright_tcp, target_kp, -beside, angles)
                seeds = robot.planner.ik(poses[0], robot.q())
                if not seeds:
                    reasons.append("pre-pour pose unreachable")
                    continue
                path, why = ik_chain(robot.planner, poses[1:], seeds[0])
                if path is None:
                    reasons.append(why)
                    continue
                self._plan = (upright_tcp, poses, path)
                break
            if self._plan is not None:
                break
        if self._plan is None:
            raise SkillFailure(f"no reachable pouring pose beside the receiver ({reasons[-1] if reasons else 'no candidates'})")
        upright_tcp, poses, _ = self._plan
        self._receiver = receiver.object_id

        def tilt():
            path, why = ik_chain(robot.planner, poses[1:], robot.q())
            if path is None:
                raise SkillFailure(f"tilt became unreachable: {why}")
            self._tilt_path = path
            traj = time_parameterize(path, robot.planner.vel_limits, robot.planner.acc_limits, robot.planner.dt, p.tilt_speed)
            return TrajectoryStream(traj, gripper=robot.gripper, settle_steps=2)

        def back_upright():
            path = self._tilt_path[::-1]
            traj = time_parameterize(path, robot.planner.vel_limits, robot.planner.acc_limits, robot.planner.dt, p.tilt_speed)
            return TrajectoryStream(traj, gripper=robot.gripper, settle_steps=2)

        return [
            Phase("transport upright to the pre-pour pose", planned(robot, upright_tcp, "pre-pour pose", straight=True)),
            Phase(f"tilt {p.tilt_deg:.0f} deg to pour", tilt),
            Phase(f"hold the pour {p.hold_s:.1f} s", lambda: HoldStream(robot.hold_q, robot.gripper, int(round(p.hold_s / robot.u.control_timestep)))),
            Phase("return upright", back_upright),
        ]

    def done_message(self) -> str:
        return f"poured into {self._receiver}"
