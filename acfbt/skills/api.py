"""The skill API: a skill is a py_trees behaviour with a pydantic ``Params`` model.

Lifecycle (py_trees): ``initialise()`` reads frames and plans; ``update()`` sends a bounded
chunk of control steps and returns RUNNING / SUCCESS / FAILURE; ``terminate()`` on
interruption leaves the arm holding still. ``feedback_message`` always says what the skill
is doing or why it failed.

Parameters may be blackboard references written ``"{key}"`` (BehaviorTree.CPP style); a
field typed ``Ref`` must be one, other fields may be either a literal or a reference. The
tree layer resolves references through the ``Ports`` object it hands in; a skill never
touches the blackboard directly.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, ClassVar, Protocol

import py_trees
from pydantic import BaseModel, ConfigDict, StringConstraints

from acfbt.skills.context import SkillContext

REF_PATTERN = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*)\}$")

Ref = Annotated[str, StringConstraints(pattern=REF_PATTERN.pattern)]
"""A blackboard reference ``"{key}"``."""


def ref_key(value: Any) -> str | None:
    """The blackboard key of a ``"{key}"`` reference, or None for a literal."""
    if isinstance(value, str):
        m = REF_PATTERN.match(value)
        if m:
            return m.group(1)
    return None


class SkillParams(BaseModel):
    """Base of every skill's parameter model: unknown parameters are errors."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, frozen=True)


class Ports(Protocol):
    """Blackboard access the tree layer gives a skill (with subtree remapping applied)."""

    def read(self, key: str) -> Any:
        """The value under ``key``; KeyError when nothing was written there."""

    def write(self, key: str, value: Any) -> None:
        """Write ``value`` under ``key``."""


class Skill(py_trees.behaviour.Behaviour):
    """Base class of affordance skills.

    Subclasses set ``Params`` (a ``SkillParams`` model), ``summary`` (one line) and may list
    ``output_fields``: names of ``Params`` fields whose value is the blackboard key the skill
    writes (such as ``select``'s ``as``). Register with ``@register_skill("name")``.
    """

    skill_name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    Params: ClassVar[type[SkillParams]] = SkillParams
    output_fields: ClassVar[tuple[str, ...]] = ()

    def __init__(
        self,
        name: str,
        params: SkillParams | dict[str, Any],
        context: SkillContext,
        ports: Ports,
    ) -> None:
        super().__init__(name=name)
        self.params: SkillParams = (
            params if isinstance(params, self.Params) else self.Params.model_validate(params)
        )
        self.context = context
        self.ports = ports
        self.feedback_message = "waiting"

    # --- ports -------------------------------------------------------------------------
    @classmethod
    def input_keys(cls, params: SkillParams) -> list[str]:
        """Blackboard keys this configured skill reads (every ``"{key}"`` parameter value)."""
        keys = []
        for field in type(params).model_fields:
            key = ref_key(getattr(params, field))
            if key is not None:
                keys.append(key)
        return keys

    @classmethod
    def output_keys(cls, params: SkillParams) -> list[str]:
        """Blackboard keys this configured skill writes."""
        return [getattr(params, f) for f in cls.output_fields if getattr(params, f) is not None]

    def arg(self, field: str) -> Any:
        """A parameter's value with a ``"{key}"`` reference resolved from the blackboard."""
        value = getattr(self.params, field)
        key = ref_key(value)
        return self.ports.read(key) if key is not None else value

    # --- lifecycle helpers ---------------------------------------------------------------
    def fail(self, message: str) -> py_trees.common.Status:
        """Record why the skill failed and return FAILURE."""
        self.feedback_message = message
        return py_trees.common.Status.FAILURE

    def succeed(self, message: str) -> py_trees.common.Status:
        self.feedback_message = message
        return py_trees.common.Status.SUCCESS

    def running(self, message: str) -> py_trees.common.Status:
        self.feedback_message = message
        return py_trees.common.Status.RUNNING
