"""The built-in conditions: what the robot can know, checked in one tick.

Each looks at the world model, the gripper or the blackboard, never at the simulator's
ground truth: ``holding`` believes the fingers (closed but kept apart) and the grasp it
made; ``visible`` the latest detection; ``upright`` and ``near`` the perceived frames (a held
object's followed from the gripper).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import Field, model_validator

from acfbt.core.acf import ObjectACFs
from acfbt.core.angles import lean_deg
from acfbt.core.vocabulary import Category, PartClass
from acfbt.skills.api import KEY_PATTERN, Ref, SkillParams, ref_key
from acfbt.skills.condition import Condition, register_condition
from acfbt.skills.world_model import anchor


def _object_now(condition: Condition, ref: Any) -> ObjectACFs:
    """The referenced object's frames now: a held object's follow the gripper."""
    ctx = condition.context
    obj = ctx.world.get(ref)
    robot = ctx.robot
    if robot is not None and robot.held is not None and robot.held.object_id == obj.object_id:
        return robot.held_acfs_world()
    return obj


def _object_id(ref: Any) -> str:
    """The world-model id a reference names (an ``ObjectRef`` or a plain id)."""
    return ref.object_id if hasattr(ref, "object_id") else str(ref)


def _exactly_one(params: SkillParams, names: tuple[str, ...]) -> SkillParams:
    """``params``, where exactly one of the fields ``names`` is set."""
    if sum(getattr(params, n) is not None for n in names) != 1:
        quoted = [repr(n) for n in names]
        listed = " or ".join(quoted) if len(names) == 2 else ", ".join(quoted)
        raise ValueError(f"give exactly one of {listed}")
    return params


def _axis(obj: ObjectACFs) -> np.ndarray:
    """The axis that says whether an object stands upright: its container's, else its
    first part's."""
    part = obj.part("container") if obj.has("container") else next(iter(obj.parts.values()))
    return np.asarray(part.axis, dtype=np.float64)


class HoldingParams(SkillParams):
    object: Ref | None = Field(default=None, description="the object it must hold (any if unset)")
    part: PartClass | None = Field(default=None, description="the part it must hold it by")


@register_condition("holding")
class Holding(Condition):
    """The gripper holds something (closed, fingers kept apart by an object), and where
    given, the grasped object is ``object`` and it was taken by ``part``."""

    summary = "the gripper holds an object (optionally: this object, by this part)"
    Params = HoldingParams

    def check(self) -> tuple[bool, str]:
        robot = self.context.robot
        if robot is None or not robot.holds_something():
            return False, "the gripper holds nothing"
        held = robot.held
        if self.params.object is not None:
            wanted = _object_id(self.arg("object"))
            if held is None or held.object_id != wanted:
                return (
                    False,
                    f"holds {held.object_id if held else 'an unknown object'}, not {wanted}",
                )
        if self.params.part is not None:
            if held is None or held.part != self.params.part.value:
                by = held.part if held is not None else "unknown"
                return False, f"holds it by its {by}, not its {self.params.part.value}"
        return True, f"holding {held.object_id if held else 'an object'}"


class VisibleParams(SkillParams):
    category: Category | None = Field(default=None, description="a category the cameras saw")
    object: Ref | None = Field(default=None, description="an object the cameras saw")

    @model_validator(mode="after")
    def _one(self) -> VisibleParams:
        return _exactly_one(self, ("category", "object"))


@register_condition("visible")
class Visible(Condition):
    """The latest ``detect`` saw an object of ``category``, or the object ``object``."""

    summary = "the latest detection saw this category or this object"
    Params = VisibleParams

    def check(self) -> tuple[bool, str]:
        world = self.context.world
        if self.params.object is not None:
            oid = _object_id(self.arg("object"))
            seen = oid in world.last_seen
            return seen, f"{oid} {'seen' if seen else 'not seen'} by the latest detection"
        category = self.params.category.value
        seen = [o for o in world.last_seen if world.get(o).category.value == category]
        return bool(seen), f"{len(seen)} {category} seen by the latest detection"


class UprightParams(SkillParams):
    object: Ref = Field(description="the object (from `select`)")
    tol_deg: float = Field(default=15.0, gt=0.0, le=90.0, description="largest lean (deg)")


@register_condition("upright")
class Upright(Condition):
    """The object's axis (its container's, else its first part's) leans at most
    ``tol_deg`` from world up."""

    summary = "an object's axis leans at most `tol_deg` from vertical"
    Params = UprightParams

    def check(self) -> tuple[bool, str]:
        obj = _object_now(self, self.arg("object"))
        axis = _axis(obj)
        lean = lean_deg(axis)
        ok = lean <= self.params.tol_deg
        return (
            ok,
            f"{obj.object_id} leans {lean:.0f} deg ({'<=' if ok else '>'} {self.params.tol_deg:g})",
        )


class NearParams(SkillParams):
    object: Ref = Field(description="the object (from `select`)")
    to: Any = Field(description='another object ("{key}") or a point [x, y] / [x, y, z] (world, m)')
    distance: float = Field(default=0.05, gt=0.0, description="largest distance (m)")

    @model_validator(mode="after")
    def _to(self) -> NearParams:
        if isinstance(self.to, str) and ref_key(self.to) is None:
            raise ValueError("'to' must be an object reference such as \"{bowl}\" or a point")
        if isinstance(self.to, list) and (
            len(self.to) not in (2, 3)
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in self.to)
        ):
            raise ValueError("'to' as a point is 2 or 3 numbers")
        return self


@register_condition("near")
class Near(Condition):
    """The object's anchor (mean part keypoint) is within ``distance`` of ``to``'s anchor,
    or of the point ``to`` (horizontally, for a 2-D point)."""

    summary = "an object is within `distance` of another object or a point"
    Params = NearParams

    def check(self) -> tuple[bool, str]:
        here = anchor(_object_now(self, self.arg("object")))
        if isinstance(self.params.to, list):
            there = np.asarray(self.params.to, dtype=np.float64)
            here = here[: len(there)]
            what = f"[{', '.join(f'{v:g}' for v in self.params.to)}]"
        else:
            other = _object_now(self, self.params.to)
            there, what = anchor(other), other.object_id
        d = float(np.linalg.norm(here - there))
        ok = d <= self.params.distance
        return (
            ok,
            f"{d * 100:.1f} cm from {what} ({'<=' if ok else '>'} {self.params.distance * 100:g})",
        )


@register_condition("gripper_open")
class GripperOpen(Condition):
    """The gripper is commanded open."""

    summary = "the gripper is open"
    Params = SkillParams

    def check(self) -> tuple[bool, str]:
        robot = self.context.robot
        is_open = robot is not None and robot.gripper > 0
        return is_open, "gripper open" if is_open else "gripper closed"


class CheckParams(SkillParams):
    key: str = Field(pattern=KEY_PATTERN.pattern, description="the blackboard entry (a plain name)")
    equals: Any = Field(default=None, description="it equals this value")
    less: float | None = Field(default=None, description="it is a number below this")
    greater: float | None = Field(default=None, description="it is a number above this")
    exists: bool | None = Field(default=None, description="it was written (true) or not (false)")

    @model_validator(mode="after")
    def _one(self) -> CheckParams:
        return _exactly_one(self, ("equals", "less", "greater", "exists"))


@register_condition("check")
class Check(Condition):
    """A blackboard entry equals a value, is less or greater than a number, or exists."""

    summary = "a blackboard entry equals / is less or greater than a value / exists"
    Params = CheckParams

    @classmethod
    def input_keys(cls, params: SkillParams) -> list[str]:
        # 'exists' asks whether anything wrote it: reading it before a write is the point
        keys = super().input_keys(params)
        return keys if params.exists is not None else [*keys, params.key]

    def check(self) -> tuple[bool, str]:
        p = self.params
        try:
            value = self.ports.read(p.key)
        except KeyError:
            if p.exists is not None:
                return not p.exists, f"{p.key} not written"
            return False, f"{p.key} not written"
        if p.exists is not None:
            return p.exists, f"{p.key} = {value!r}"
        if p.equals is not None:
            ok = value == p.equals
            return ok, f"{p.key} = {value!r} ({'==' if ok else '!='} {p.equals!r})"
        if not isinstance(value, int | float) or isinstance(value, bool):
            return False, f"{p.key} = {value!r} is not a number"
        if p.less is not None:
            ok = value < p.less
            return ok, f"{p.key} = {value:g} ({'<' if ok else '>='} {p.less:g})"
        ok = value > p.greater
        return ok, f"{p.key} = {value:g} ({'>' if ok else '<='} {p.greater:g})"
