"""Condition nodes: checks that answer in the tick they are ticked.

A condition is a leaf like a skill (a pydantic ``Params`` model, ``"{key}"`` ports, a
``summary``) that never returns RUNNING and never moves the robot: ``check()`` looks at what
the robot can know (the world model, the gripper, the blackboard; never the simulator's
ground truth) and returns whether it holds and why. Register built-ins and plugins with
``@register_condition("name")``; plugins name theirs under the ``acfbt.conditions``
entry-point group (``name = "package.module:ConditionClass"``).
"""

from __future__ import annotations

import py_trees

from acfbt.core.registry import BUILTIN, Registry
from acfbt.skills.api import Skill
from acfbt.skills.registry import SkillEntry, SkillRegistryError, leaf_registry

ENTRY_POINT_GROUP = "acfbt.conditions"
BUILTIN_MODULES = ("acfbt.skills.conditions",)


class Condition(Skill):
    """Base class of condition nodes: subclasses implement :meth:`check`."""

    def check(self) -> tuple[bool, str]:
        """(whether the condition holds, a short reason naming what was looked at)."""
        raise NotImplementedError

    def update(self) -> py_trees.common.Status:
        try:
            ok, why = self.check()
        except KeyError as exc:  # an object the world model does not (yet) know
            return self.fail(str(exc).strip("'\""))
        return self.succeed(why) if ok else self.fail(why)


REGISTRY: Registry[type[Condition]] = leaf_registry(
    "condition", ENTRY_POINT_GROUP, BUILTIN_MODULES, Condition
)
"""Every condition, built-in and plugin."""


def register_condition(name: str, *, source: str = BUILTIN):
    """Class decorator registering a ``Condition`` subclass under ``name``."""
    return REGISTRY.decorator(name, source=source)


def conditions() -> dict[str, SkillEntry]:
    """Every registered condition, built-in and plugin, by name."""
    return REGISTRY.all()


def leaf_nodes() -> dict[str, SkillEntry]:
    """Every leaf a tree may name: skills and conditions (one name space)."""
    from acfbt.skills.registry import skills

    both = skills()
    for name, entry in conditions().items():
        if name in both:
            raise SkillRegistryError(
                f"{name!r} is both a skill (from {both[name].source}) and a condition "
                f"(from {entry.source}); rename one"
            )
        both[name] = entry
    return both


def broken_leaves() -> dict[str, str]:
    """Skill and condition plugins that failed to load: name -> why."""
    from acfbt.skills.registry import REGISTRY as SKILLS

    SKILLS.load()
    REGISTRY.load()
    return {**SKILLS.broken, **REGISTRY.broken}


def is_condition(cls: type) -> bool:
    """Whether a leaf's class is a condition (answers in one tick)."""
    return isinstance(cls, type) and issubclass(cls, Condition)
