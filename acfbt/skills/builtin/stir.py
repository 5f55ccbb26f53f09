"""``stir``: the paper's stirring rule from a spoon's and a container's ACFs.

Align the spoon's stir axis with the receiver's container axis (head down), descend
until the scoop keypoint reaches the container keypoint, then move back and forth along
the scoop axis; lift out.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from acfbt.skills.api import Ref, SkillParams, strategies
from acfbt.skills.motion.cartesian import ik_chain, rotation_about
from acfbt.skills.motion.held import reach_beyond
from acfbt.skills.registry import register_skill
from acfbt.skills.scripted import (
    ScriptedSkill,
    SkillFailure,
    holding_phase,
    summarise_reasons,
)
from acfbt.skills.utensil import container_part, frame_from_axes, held_spoon

UP = np.array([0.0, 0.0, 1.0])


class StirParams(SkillParams):
    in_: Ref = Field(alias="in", description="blackboard reference to the container to stir in")
    strokes: int = Field(
        default=3, ge=1, le=20, description="back-and-forth strokes along the scoop axis"
    )
    amplitude: float = Field(default=0.015, gt=0.0, le=0.05, description="stroke half-length (m)")
    clearance: float = Field(
        default=0.006, ge=0.0, le=0.03, description="stop this far above the container keypoint (m)"
    )
    speed: float = Field(default=0.4, gt=0.0, le=1.0, description="speed scale of the strokes")
    berths: list[Annotated[float, Field(ge=0.0, le=0.1)]] = strategies(
        [0.0],
        "buffers (m) kept around the seen points for the move above the container, tried "
        "in this order (0: the planner's own 1 cm): a wide one first keeps a long "
        "utensil's head off a neighbour's rim while the arm turns it head-down",
    )
    tip_clearance: float | None = Field(
        default=None,
        ge=0.0,
        le=0.05,
        description="keep the utensil's end (its held box's, beyond the scoop keypoint) this "
        "far (m) above the table, over the container's floor, raising the descent where "
        "the paper's rule would go deeper; none: the paper's rule alone",
    )


@register_skill("stir")
class Stir(ScriptedSkill):
    """Stir in a container with the held spoon, by the paper's alignment rule."""

    summary = "stir in `in` with the held spoon: align stir axis with the container axis, descend, strokes along the scoop axis"
    Params = StirParams

    def script(self):
        robot, p = self.robot, self.params
        spoon = held_spoon(robot, "stir")
        receiver, container = container_part(self.context.world, self.arg("in_"), "stir in")
        stir, scoop = spoon.part("stir"), spoon.part("scoop")
        tcp = robot.tcp_pose()
        current = frame_from_axes(stir.axis, scoop.axis)
        # the container's keypoint is at its geometric centre: its top is about as far above
        depth_to_rim = max(0.02, float(np.dot(container.keypoint, UP)))
        self._receiver = receiver.object_id
        # the head goes into the container: its points are no obstacle from the pose above
        # down, but everything else is (an unchecked forearm came to rest on a neighbour)
        exclude = [(container.keypoint, depth_to_rim * 2.5)]
        reasons = []
        for k in range(8):
            heading = rotation_about(UP, k * np.pi / 4) @ np.array([1.0, 0.0, 0.0])
            desired = frame_from_axes(
                -container.axis, heading
            )  # stir axis head-down, scoop axis horizontal
            rotation = desired @ current.T

            def tcp_for(scoop_point, rotation=rotation):
                out = np.eye(4)
                out[:3, :3] = rotation @ tcp[:3, :3]
                out[:3, 3] = scoop_point + rotation @ (tcp[:3, 3] - scoop.keypoint)
                return out

            bottom = container.keypoint + p.clearance * container.axis
            bottom = self._over_the_floor(bottom, container.axis)
            above = bottom + (depth_to_rim + 0.06) * container.axis
            stroke_axis = rotation @ scoop.axis
            strokes = []
            for _ in range(p.strokes):
                strokes += [bottom + p.amplitude * stroke_axis, bottom - p.amplitude * stroke_axis]
            strokes.append(bottom)
            poses = [tcp_for(above), tcp_for(bottom)] + [tcp_for(s) for s in strokes]
            robot.set_obstacles()
            seeds = robot.ik_from_here(poses[0])
            if not seeds:
                reasons.append("pose above the container unreachable")
                continue
            robot.set_obstacles(exclude=exclude)
            descend, why = ik_chain(robot, poses[1:2], seeds[0])
            if descend is None:
                reasons.append(f"descent: {why}")
                continue
            strokes_path, why = ik_chain(robot, poses[2:], descend[-1])
            if strokes_path is None:
                reasons.append(f"strokes: {why}")
                continue
            break
        else:
            raise SkillFailure(f"no reachable stirring pose ({summarise_reasons(reasons)})")
        q_above = seeds[0]

        def to_above():
            robot.set_obstacles()
            result = robot.plan_qpos_with_berths(q_above, "above the container", p.berths)
            if not result.success:
                raise SkillFailure(f"planner found no path above the container: {result.status}")
            return robot.stream(result)

        timed = robot.stream_path

        def descend_checked():
            robot.set_obstacles(exclude=exclude)  # the head goes into the container
            return timed(descend, 0.3)

        # a spoon that slipped from the hand stirs nothing (scenario "a spoon slips from the
        # hand as it is turned head-down")
        phases = [
            ("bring the spoon head-down above the container", to_above),
            ("descend to the container keypoint", descend_checked),
            (f"stir {p.strokes} strokes", lambda: timed(strokes_path, p.speed)),
            ("lift the spoon out", lambda: timed(np.vstack([robot.q(), [q_above]]), 0.3)),
        ]
        return [holding_phase(robot, "the spoon", label, start) for label, start in phases]

    def _over_the_floor(self, bottom: np.ndarray, axis: np.ndarray) -> np.ndarray:
        """``bottom`` raised along the container ``axis`` until the head-down utensil's end
        is ``tip_clearance`` above the table (scenario "scanned spoon's end on the bowl's
        floor": its scoop keypoint sits 3 cm from its end, and the paper's depth drove the
        end into the floor, where the particles jammed and the bowl was thrown)."""
        table_z, held = self.robot.table_top_z, self.robot.held
        if self.params.tip_clearance is None or table_z is None or axis[2] < 0.5:
            return bottom
        lowest = table_z + self.params.tip_clearance + max(0.0, reach_beyond(held, "scoop"))
        return bottom + max(0.0, lowest - float(bottom[2])) / float(axis[2]) * axis

    def done_message(self) -> str:
        return f"stirred in {self._receiver}"
