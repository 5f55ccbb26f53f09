"""The skill API: a skill is a py_trees behaviour with a pydantic ``Params`` model.

Lifecycle (py_trees): ``initialise()`` starts the work (planning as a background job,
:mod:`acfbt.skills.background`); ``update()`` returns at once: RUNNING while the job runs,
then a bounded chunk of control steps per tick, then SUCCESS / FAILURE; ``terminate()`` on
interruption cancels the job and leaves the arm holding still. ``feedback_message`` always says what the skill
is doing or why it failed.

Parameters may be blackboard references written ``"{key}"`` (BehaviorTree.CPP style); a
field typed ``Ref`` must be one, other fields may be either a literal or a reference. The
tree layer resolves references through the ``Ports`` object it hands in; a skill never
touches the blackboard directly.
"""

from __future__ import annotations

import re
import typing
from typing import Annotated, Any, ClassVar, Protocol

import py_trees
from pydantic import BaseModel, ConfigDict, Field, StringConstraints, ValidationError

from acfbt.skills.context import SkillContext

KEY_PATTERN = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
"""A blackboard key written plainly (an output's name, ``set``'s ``key``)."""
REF_PATTERN = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*)\}$")

Ref = Annotated[str, StringConstraints(pattern=REF_PATTERN.pattern)]
"""A blackboard reference ``"{key}"``."""


def strategies(default: typing.Sequence[Any], description: str) -> Any:
    """A parameter listing a skill's strategies (candidate sets, planners, heights, spots),
    tried in the order given, each once: at least one, ``default`` when left out. What to
    try after they all fail is the tree's (``docs/plugins.md``)."""
    return Field(default=list(default), min_length=1, description=description)


def ref_key(value: Any) -> str | None:
    """The blackboard key of a ``"{key}"`` reference, or None for a literal."""
    if isinstance(value, str):
        m = REF_PATTERN.match(value)
        if m:
            return m.group(1)
    return None


def port_fields(params: BaseModel) -> dict[str, tuple[str, str]]:
    """Fields of ``params`` holding a ``"{key}"`` that the skill does not take as a reference
    (every field but those typed ``Ref``): ``{field: (alias, key)}``, bound at each run."""
    out = {}
    for name, info in type(params).model_fields.items():
        key = ref_key(getattr(params, name))
        if key is not None and not takes_ref(info):
            out[name] = (info.alias or name, key)
    return out


def takes_ref(info: Any) -> bool:
    """Whether a pydantic field is typed ``Ref`` (or ``Ref | None``): it keeps the reference."""
    metadata = list(info.metadata)
    for arg in typing.get_args(info.annotation):
        metadata += list(getattr(arg, "__metadata__", ()))
    return any(getattr(m, "pattern", None) == REF_PATTERN.pattern for m in metadata)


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
        self.declared = self.params
        """The parameters as written, ``"{key}"`` references included."""
        self.declared_at = ""
        """``FILE:LINE`` of the node in its tree file (set by the tree builder)."""
        self._ports = port_fields(self.params)

    def tick(self):
        """py_trees' tick, with every parameter port bound at the start of a run: a
        ``"{key}"`` written in a field that takes a number (or any non-reference type) is
        read from the blackboard and type-checked then; a missing entry or a value of the
        wrong type fails the skill with a located reason."""
        if self._ports and self.status != py_trees.common.Status.RUNNING:
            problem = self._bind_ports()
            if problem is not None:
                self.feedback_message = problem
                self.stop(py_trees.common.Status.FAILURE)
                self.status = py_trees.common.Status.FAILURE
                yield self
                return
        yield from super().tick()

    def _bind_ports(self) -> str | None:
        values = self.declared.model_dump(by_alias=True, warnings=False)
        where = f"{self.declared_at}: " if self.declared_at else ""
        for name, (alias, key) in self._ports.items():
            try:
                values[alias] = self.ports.read(key)
            except KeyError:
                return f"{where}{name}: blackboard entry {key!r} was read before anything wrote it"
        try:
            self.params = self.Params.model_validate(values)
        except ValidationError as exc:
            err = exc.errors()[0]
            field = str(err["loc"][0]) if err.get("loc") else "?"
            key = next((k for n, (a, k) in self._ports.items() if field in (n, a)), None)
            source = f" (from blackboard entry {key!r})" if key else ""
            got = err.get("input")
            return f"{where}parameter {field!r}{source}: {err.get('msg')} (got {got!r})"
        return None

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
