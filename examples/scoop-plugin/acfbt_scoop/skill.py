"""``scoop``: the paper's scoop action (parts: stir, scoop) from a spoon's and a container's ACFs.

With the spoon held by its stir part: tilt the stir axis ``tilt_deg`` from the vertical,
head down, so the scoop axis (the upward normal of the concave surface) faces up and
forward; dip until the scoop keypoint is ``depth`` below the container keypoint; sweep
forward along the container's horizontal heading; turn the scoop axis straight up while
rising to the rim, so what lies on the head stays there; lift straight up by ``lift``.

The skill is registered by this package's entry point (``acfbt.skills``: ``scoop``), not by
``@register_skill``: acfbt loads it lazily, with ``source`` the distribution name.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from acfbt.skills.api import Ref, SkillParams
from acfbt.skills.motion.cartesian import ik_chain, rotate_pose_about_point, rotation_about
from acfbt.skills.scripted import Phase, ScriptedSkill, SkillFailure
from acfbt.skills.utensil import container_part, frame_from_axes, held_spoon

UP = np.array([0.0, 0.0, 1.0])


ABOVE_RIM = 0.06
"""The scoop starts and ends its dip this far above the container's rim (m)."""


class ScoopParams(SkillParams):
    from_: Ref = Field(
        alias="from", description="blackboard reference to the container to scoop from"
    )
    tilt_deg: float = Field(
        default=45.0,
        ge=10.0,
        le=80.0,
        description="stir axis angle from the vertical (head down) while dipping and sweeping",
    )
    depth: float = Field(
        default=0.012,
        ge=-0.02,
        le=0.03,
        description="scoop keypoint this far below the container keypoint (m; the keypoint is "
        "at mid-height, the liquid lies lower)",
    )
    sweep: float = Field(
        default=0.04, ge=0.0, le=0.08, description="length of the sweep through the liquid (m)"
    )
    lift: float = Field(
        default=0.12, gt=0.0, le=0.3, description="straight lift after turning the scoop up (m)"
    )
    speed: float = Field(
        default=0.2, gt=0.0, le=1.0, description="speed scale of the sweep, turn and lift"
    )


def _spoon_frame(tilt: float, heading: np.ndarray) -> np.ndarray:
    """Desired (stir axis, scoop axis) frame: the stir axis ``tilt`` rad from straight down
    toward ``heading``, the scoop axis perpendicular to it in the same vertical plane, up."""
    stir = -np.cos(tilt) * UP + np.sin(tilt) * heading
    scoop = np.sin(tilt) * UP + np.cos(tilt) * heading
    return frame_from_axes(stir, scoop)


def _line(a: np.ndarray, b: np.ndarray, n: int) -> list[np.ndarray]:
    """``n`` points from a (exclusive) to b (inclusive)."""
    return [a + (b - a) * (i / n) for i in range(1, n + 1)]


class Scoop(ScriptedSkill):
    """Scoop from a container with the held spoon (paper action: scoop; parts stir, scoop)."""

    summary = (
        "scoop from `from` with the held spoon: dip the scoop tilted, sweep, turn the scoop "
        "axis up, lift"
    )
    Params = ScoopParams

    def script(self):
        robot, p = self.robot, self.params
        spoon = held_spoon(robot, "scoop")
        receiver, container = container_part(self.context.world, self.arg("from_"), "scoop from")
        self._receiver = receiver.object_id
        stir, scoop = spoon.part("stir"), spoon.part("scoop")
        tcp = robot.tcp_pose()
        current = frame_from_axes(stir.axis, scoop.axis)
        # the container keypoint is at its geometric centre: the rim is about as far above it
        # as the keypoint is above the table
        half_height = max(0.02, float(np.dot(container.keypoint, UP)))
        tilt = np.deg2rad(p.tilt_deg)
        bottom = container.keypoint - p.depth * UP
        rim = container.keypoint + half_height * UP

        reasons: list[str] = []
        for k in (0, 1, -1, 2, -2, 3, -3, 4):  # headings, starting away from the robot (+x)
            heading = rotation_about(UP, k * np.pi / 4) @ np.array([1.0, 0.0, 0.0])
            dip = _spoon_frame(tilt, heading) @ current.T

            def tcp_for(point, rotation):
                pose = rotate_pose_about_point(tcp, rotation, scoop.keypoint)
                pose[:3, 3] += point - scoop.keypoint
                return pose

            start = bottom - 0.5 * p.sweep * heading
            end = bottom + 0.5 * p.sweep * heading
            above = start + (rim[2] - start[2] + ABOVE_RIM) * UP
            descend = [tcp_for(x, dip) for x in _line(above, start, 4)]
            sweep = [tcp_for(x, dip) for x in _line(start, end, max(1, int(p.sweep / 0.01)))]
            # turn about the scoop keypoint while rising to the rim: the handle clears the rim
            top = np.array([end[0], end[1], rim[2] + 0.01])
            turn = []
            for i in range(1, 7):
                s = i / 6
                a = tilt + s * (np.pi / 2 - tilt)
                turn.append(tcp_for(end + s * (top - end), _spoon_frame(a, heading) @ current.T))
            upright = _spoon_frame(np.pi / 2, heading) @ current.T
            lift = [tcp_for(x, upright) for x in _line(top, top + p.lift * UP, 3)]
            seeds = robot.ik(tcp_for(above, dip), robot.q())
            if not seeds:
                reasons.append("pose above the container unreachable")
                continue
            path, why = ik_chain(
                robot, descend + sweep + turn + lift, seeds[0], check_collision=False
            )
            if path is None:
                reasons.append(why)
                continue
            break
        else:
            raise SkillFailure(
                f"no reachable scooping pose ({reasons[-1] if reasons else 'no candidates'})"
            )
        q_above = seeds[0]
        n_d, n_s, n_t = len(descend), len(sweep), len(turn)
        paths = {
            "descend": path[: n_d + 1],
            "sweep": path[n_d : n_d + n_s + 1],
            "turn": path[n_d + n_s : n_d + n_s + n_t + 1],
            "lift": path[n_d + n_s + n_t :],
        }
        exclude = [(container.keypoint, half_height * 2.5)]

        def to_above():
            result = robot.plan_qpos(q_above, "above the container, scoop tilted")
            if not result.success:
                raise SkillFailure(f"planner found no path above the container: {result.status}")
            return robot.stream(result)

        def timed(name: str, speed: float):
            def start():
                return robot.stream_path(paths[name], speed)

            return start

        def dip_start():
            robot.set_obstacles(exclude=exclude)  # the head goes into the container
            return timed("descend", 0.3)()

        def still_holding():
            if not robot.holds_something():
                robot.release_hold()
                return "the spoon slipped while scooping"
            return None

        return [
            Phase("bring the spoon above the container, scoop tilted", to_above),
            Phase("dip the scoop into the container", dip_start),
            Phase(f"sweep {p.sweep:.2f} m through the container", timed("sweep", p.speed)),
            Phase("turn the scoop axis up", timed("turn", p.speed), check=still_holding),
            Phase(f"lift the scoop {p.lift:.2f} m", timed("lift", p.speed), check=still_holding),
        ]

    def done_message(self) -> str:
        return f"scooped from {self._receiver}"
