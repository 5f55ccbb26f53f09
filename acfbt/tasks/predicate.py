"""Goal predicates: what counts as done, judged on the simulator's state.

A task's ``goal:`` is a tree of predicates (``lifted``, ``poured``, ``upright``, ...)
combined with ``all`` / ``any`` / ``not``. Each predicate is a class with a pydantic
``Params`` model (its YAML parameters; fields typed :data:`ObjectRef` name scene objects by
their ``as:``), an optional per-control-step :meth:`Predicate.step` (for what must be seen
happening, such as a hold or a stir) and :meth:`Predicate.value`, which says whether it
holds now, the measured value and a line of text (``poured: 0.82 > 0.7 ok``).

Predicates read ground truth through :class:`SceneState`; the tree never does. Register
built-ins and plugins with ``@register_predicate("name")``; packages name theirs under the
``acfbt.predicates`` entry-point group (``name = "package.module:PredicateClass"``).
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Annotated, Any, ClassVar, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict

from acfbt.core.acf import ObjectACFs
from acfbt.core.registry import BUILTIN, Registry, RegistryError

ENTRY_POINT_GROUP = "acfbt.predicates"
BUILTIN_MODULES = ("acfbt.tasks.predicates",)
COMBINATORS = ("all", "any", "not")


class ObjectRefMarker:
    """Marks a parameter that names a scene object (checked against the scene's ``as:``)."""


ObjectRef = Annotated[str, ObjectRefMarker()]
"""A predicate parameter naming a scene object by its ``as:``."""


class SceneState(Protocol):
    """The simulated scene as goal predicates see it (ground truth, world frame, metres)."""

    def time(self) -> float:
        """Simulated seconds since the reset."""

    def pose(self, name: str) -> np.ndarray:
        """4x4 world pose of an object's frame (origin on the table under it, z up)."""

    def rest_pose(self, name: str) -> np.ndarray:
        """4x4 world pose of the object at the reset."""

    def acfs(self, name: str) -> ObjectACFs:
        """The object's ground-truth part frames, in the world frame."""

    def in_cavity(self, container: str, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Per world point: inside the container's cavity (all False without a cavity)."""

    def particles(self, source: str | None = None) -> np.ndarray:
        """(N, 3) positions of the liquid particles that started in ``source`` (all if None)."""

    def particles_at_start(self, source: str) -> int:
        """How many particles started in ``source``."""

    def on_table(self, points: np.ndarray) -> np.ndarray:
        """Per world point: lying on the table inside no container (spilled)."""

    def grasping(self, name: str) -> bool:
        """The gripper holds the object (contact forces on both fingers)."""

    def tcp(self) -> np.ndarray:
        """World position of the gripper's tool centre point."""


@dataclass
class Value:
    """A predicate's answer: whether it holds, what was measured, and the line shown to users."""

    ok: bool
    text: str
    measured: Any = None
    predicate: str = ""
    children: list[Value] = field(default_factory=list)

    def leaves(self) -> list[Value]:
        """The predicate values under a combinator, depth first (itself for a predicate)."""
        if not self.children:
            return [self]
        return [leaf for child in self.children for leaf in child.leaves()]

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"predicate": self.predicate, "ok": self.ok, "text": self.text}
        if self.children:
            out["children"] = [c.to_json() for c in self.children]
        else:
            out["value"] = self.measured
        return out


class Predicate:
    """Base class of goal predicates; subclasses set ``Params`` and implement :meth:`value`.

    ``name`` is set by the registry. ``tracks = True`` asks for :meth:`step` after every
    control step (otherwise only :meth:`value` is asked, at the end of the episode).
    """

    name: ClassVar[str] = ""
    tracks: ClassVar[bool] = False
    phrase: ClassVar[str] = ""
    """The goal in words, formatted with the YAML parameters (``{object} upright``)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid", populate_by_name=True, frozen=True)

    def __init__(self, params: BaseModel) -> None:
        self.p = params

    def reset(self, state: SceneState) -> None:
        """Called once after the scene is reset (before the first control step)."""

    def step(self, state: SceneState) -> None:
        """Called after every control step when ``tracks`` is set."""

    def value(self, state: SceneState) -> Value:
        raise NotImplementedError

    def result(self, ok: bool, text: str, measured: Any = None) -> Value:
        """A :class:`Value` of this predicate; ``text`` follows ``name: ``, ``ok``/``no`` after."""
        return Value(ok, f"{self.name}: {text} {'ok' if ok else 'no'}", measured, self.name)

    @classmethod
    def summary(cls) -> str:
        """The first line of the docstring."""
        return (inspect.getdoc(cls) or "").split("\n")[0].strip()

    @classmethod
    def words(cls, params: dict[str, Any]) -> str:
        """This predicate with ``params`` in words (``acfbt tasks``)."""
        if cls.phrase:
            return cls.phrase.format(**params)
        return f"{cls.name}(" + ", ".join(f"{k}={v}" for k, v in params.items()) + ")"

    @classmethod
    def complete(cls, params: dict[str, Any], scene: Any) -> dict[str, Any]:
        """The YAML parameters with defaults that depend on the scene filled in (a
        ``acfbt.tasks.task.Scene``); validation happens after."""
        return params

    @classmethod
    def object_params(cls) -> list[str]:
        """The YAML names of the parameters that name scene objects."""
        out = []
        for name, info in cls.Params.model_fields.items():
            if any(isinstance(m, ObjectRefMarker) for m in info.metadata):
                out.append(info.alias or name)
        return out


def default_object(
    params: dict[str, Any], key: str, scene: Any, families: set[str]
) -> dict[str, Any]:
    """``params`` with ``key`` naming the scene's one object of ``families`` when the task
    file leaves it out (and the scene has exactly one; else validation asks for it)."""
    if key in params:
        return params
    names = [o.name for o in scene.objects if o.families and set(o.families) <= families]
    return {**params, key: names[0]} if len(names) == 1 else params


class All:
    """``all: [...]``: every child holds."""

    name = "all"

    def __init__(self, children: list) -> None:
        self.children = children

    def value(self, state: SceneState) -> Value:
        values = [c.value(state) for c in self.children]
        ok = all(v.ok for v in values)
        return Value(ok, "; ".join(v.text for v in values), None, self.name, values)


class Any_(All):
    """``any: [...]``: at least one child holds."""

    name = "any"

    def value(self, state: SceneState) -> Value:
        values = [c.value(state) for c in self.children]
        ok = any(v.ok for v in values)
        text = " | ".join(v.text for v in values)
        return Value(ok, f"any of ({text}) {'ok' if ok else 'no'}", None, self.name, values)


class Not(All):
    """``not: {...}``: the child does not hold."""

    name = "not"

    def value(self, state: SceneState) -> Value:
        inner = self.children[0].value(state)
        ok = not inner.ok
        return Value(ok, f"not ({inner.text}) {'ok' if ok else 'no'}", None, self.name, [inner])


def build_goal(node) -> Predicate | All:
    """Fresh predicate instances for one episode's goal tree (a ``acfbt.tasks.task.GoalNode``)."""
    if node.name == "all":
        return All([build_goal(c) for c in node.children])
    if node.name == "any":
        return Any_([build_goal(c) for c in node.children])
    if node.name == "not":
        return Not([build_goal(node.children[0])])
    cls = predicate_classes()[node.name]
    return cls(cls.Params.model_validate(node.params))


def predicates_in(goal) -> list[Predicate]:
    """Every predicate of a goal tree, depth first."""
    if isinstance(goal, Predicate):
        return [goal]
    return [p for child in goal.children for p in predicates_in(child)]


class PredicateRegistryError(RegistryError):
    """A predicate could not be registered or loaded (duplicate name, broken plugin)."""


def _check(obj: Any) -> str | None:
    if not (inspect.isclass(obj) and issubclass(obj, Predicate)):
        return "is not a Predicate subclass (acfbt.tasks.predicate.Predicate)"
    return None


def _named(name: str, obj: Any) -> None:
    obj.name = name


REGISTRY: Registry[type[Predicate]] = Registry(
    "predicate",
    ENTRY_POINT_GROUP,
    BUILTIN_MODULES,
    check=_check,
    on_add=_named,
    error=PredicateRegistryError,
)
"""Every goal predicate, built-in and plugin, by name."""


def register_predicate(name: str, *, source: str = BUILTIN):
    """Class decorator registering a ``Predicate`` subclass under ``name``."""
    if name in COMBINATORS:
        raise PredicateRegistryError(f"{name!r} is a goal combinator, not a predicate name")
    return REGISTRY.decorator(name, source=source)


def predicate_classes() -> dict[str, type[Predicate]]:
    """Every registered predicate class by name."""
    return {name: entry.obj for name, entry in REGISTRY.all().items()}
