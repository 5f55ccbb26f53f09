"""``detect`` and ``select``: perception into the world model, and choosing an object."""

from __future__ import annotations

from collections import Counter
from typing import Literal

import numpy as np
import py_trees
from pydantic import Field, model_validator

from acfbt.core.vocabulary import PART_ACTIONS, Action, Category, PartClass
from acfbt.skills import background
from acfbt.skills.api import Skill, SkillParams
from acfbt.skills.cameras import take_pictures
from acfbt.skills.grasping import narrowest_seen_width
from acfbt.skills.registry import register_skill
from acfbt.skills.robot import camera_points
from acfbt.skills.world_model import anchor

AFFORDANCES = sorted({p.value for p in PartClass} | {a.value for a in Action})


class DetectParams(SkillParams):
    cameras: list[Literal["left", "right"]] = Field(
        default=["left", "right"], description="RGB-D cameras to use"
    )


@register_skill("detect")
class Detect(Skill):
    """Run the configured estimator on the RGB-D cameras and update the world model."""

    summary = "perceive ACFs from both RGB-D cameras and update the world model"
    Params = DetectParams

    def initialise(self) -> None:
        ctx, cameras = self.context, list(self.params.cameras)

        def look() -> tuple[list, list]:
            frames = take_pictures(ctx.env, cameras)
            background.checkpoint()
            points = [camera_points(f) for f in frames.values()]
            return ctx.estimator.estimate(frames, env=ctx.env), points

        # the pictures, their points and the estimate, in the worker (the world waits)
        self._job = background.submit(look, "detect: cameras and estimate")
        self.feedback_message = "taking the pictures and estimating the ACFs"

    def update(self) -> py_trees.common.Status:
        ctx = self.context
        if not self._job.done():
            return self.running("estimating the ACFs")
        (detections, points), self._job = self._job.result(), None
        robot = ctx.robot
        keep = set()
        if robot is not None:
            robot.see(points)
            if robot.held is not None:
                keep = {robot.held.object_id}
                ctx.world.set(robot.held_acfs_world())
        # the held object is followed from the gripper, not re-detected
        if keep:
            held_anchor = anchor(ctx.world.get(next(iter(keep))))
            detections = [d for d in detections if np.linalg.norm(anchor(d) - held_anchor) > 0.06]
        ids = ctx.world.update(detections, keep=keep)
        if not ids and not keep:
            return self.fail("no objects detected")
        counts = Counter(ctx.world.get(i).category.value for i in ids)
        summary = ", ".join(f"{n} {c}" for c, n in sorted(counts.items()))
        return self.succeed(f"detected {len(ids)} objects: {summary}")

    def terminate(self, new_status: py_trees.common.Status) -> None:
        job = getattr(self, "_job", None)
        if job is not None and new_status == py_trees.common.Status.INVALID:
            job.cancel()
            self._job = None


class SelectParams(SkillParams):
    category: Category | None = Field(default=None, description="object category to choose")
    affordance: str | None = Field(
        default=None, description=f"part or action the object must afford: {', '.join(AFFORDANCES)}"
    )
    rule: Literal["nearest", "farthest", "leftmost", "rightmost", "most_confident"] = Field(
        default="nearest",
        description="which of the matches: nearest to / farthest from the robot base, by "
        "world y, or the one perception is surest of (most_confident: where the task has "
        "one such object, a false detection of its category is seldom the surest)",
    )
    max_width: float | None = Field(
        default=None,
        gt=0.0,
        le=0.3,
        description="only objects that the depth points show at most this wide (m): a "
        "container across the fingers for at least one of its grasps (a pitcher taken for "
        "a bottle is wider than the open hand every way round), a utensil lying on the "
        "table across its long axis where it is widest (a spatula's blade taken for a "
        "spoon's bowl is twice as wide); objects with neither part, or with nothing seen "
        "of them, are kept",
    )
    as_: str = Field(
        alias="as",
        pattern=r"^[A-Za-z_][A-Za-z0-9_]*$",
        description="blackboard key to write the object reference to",
    )

    @model_validator(mode="after")
    def _needs_a_criterion(self):
        if self.category is None and self.affordance is None:
            raise ValueError("select needs 'category' or 'affordance'")
        if self.affordance is not None and self.affordance not in AFFORDANCES:
            raise ValueError(
                f"unknown affordance {self.affordance!r}; expected one of: {', '.join(AFFORDANCES)}"
            )
        return self


def affords(obj, affordance: str) -> bool:
    parts = set(obj.parts)
    if affordance in {p.value for p in PartClass}:
        return PartClass(affordance) in parts
    return any(Action(affordance) in PART_ACTIONS[p] for p in parts)


@register_skill("select")
class Select(Skill):
    """Choose an object of the world model and write a reference to it on the blackboard."""

    summary = "choose a detected object by category or affordance and write a reference under `as`"
    Params = SelectParams
    output_fields = ("as_",)

    def update(self) -> py_trees.common.Status:
        p = self.params
        world = self.context.world
        matches = [
            o
            for o in world.objects()
            if (p.category is None or o.category == p.category)
            and (p.affordance is None or affords(o, p.affordance))
        ]
        robot = self.context.robot
        if robot is not None and robot.held is not None:
            matches = [o for o in matches if o.object_id != robot.held.object_id] or matches
        want = " ".join(
            [p.category.value if p.category is not None else "object"]
            + ([f"affording {p.affordance}"] if p.affordance is not None else [])
        )
        if not matches:
            return self.fail(f"no {want} in the world model (run detect first?)")
        if p.max_width is not None:
            widths = self._seen_widths(matches)
            wide = {i: w for i, w in widths.items() if w is not None and w > p.max_width}
            matches = [o for o in matches if o.object_id not in wide]
            if not matches:
                seen = ", ".join(f"{i} {w * 100:.1f} cm" for i, w in wide.items())
                return self.fail(
                    f"no {want} seen at most {p.max_width * 100:.1f} cm across ({seen})"
                )
        base = robot.base_position if robot is not None else np.zeros(3)
        key = {
            "nearest": lambda o: np.linalg.norm(anchor(o)[:2] - base[:2]),
            "farthest": lambda o: -np.linalg.norm(anchor(o)[:2] - base[:2]),
            "leftmost": lambda o: -anchor(o)[1],
            "rightmost": lambda o: anchor(o)[1],
            "most_confident": lambda o: -o.confidence,
        }[p.rule]
        chosen = min(matches, key=key)
        self.ports.write(p.as_, world.ref(chosen.object_id))
        return self.succeed(f"selected {chosen.object_id} as {p.as_}")

    def _seen_widths(self, objects) -> dict[str, float | None]:
        """By id, each of ``objects`` with a container part and the narrowest the last
        pictures' depth points show it across the fingers of its container grasps, and
        each utensil (a stir part, no container) and the widest they show it lying on the
        table across its long axis (None: nothing seen of it); empty without pictures. The
        points are joined once."""
        from acfbt.perception.utensils import seen_width  # scipy: not for `acfbt validate`

        robot = self.context.robot
        if robot is None or not robot.camera_points:
            return {}
        points, table_z = np.concatenate(robot.camera_points), robot.table_top_z
        widths = {}
        for o in objects:
            if PartClass.CONTAINER in o.parts:
                container = o.part(PartClass.CONTAINER)
                widths[o.object_id] = narrowest_seen_width(container, points, table_z)
            elif PartClass.STIR in o.parts and table_z is not None:
                scoop = o.parts.get(PartClass.SCOOP)
                widths[o.object_id] = seen_width(points, o.part(PartClass.STIR), scoop, table_z)
        return widths
