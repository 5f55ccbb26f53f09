"""The built-in node types of the YAML format (composites, decorators and ``call``), each
declared once in ``NODE_KINDS``."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour

from acfbt.trees.set_entry import SetEntry
from acfbt.trees.sim_timeout import SimTimeout

PARALLEL_POLICIES = ("all", "one")


@dataclass(frozen=True)
class Option:
    """A literal option of a built-in node: its type, lower bound and default."""

    name: str
    kind: type
    minimum: float | None = None
    exclusive: bool = False
    default: Any = None
    required: bool = False
    doc: str = ""

    def check(self, value: Any) -> str | None:
        """None when ``value`` is acceptable, otherwise what is wrong with it."""
        if self.kind is bool:
            ok = isinstance(value, bool)
        elif self.kind is float:
            ok = isinstance(value, int | float) and not isinstance(value, bool)
        elif self.kind is int:
            ok = isinstance(value, int) and not isinstance(value, bool)
        else:
            ok = isinstance(value, self.kind)
        if not ok:
            return f"{self.name!r} must be {_TYPE_WORDS[self.kind]}, got {value!r}"
        if self.minimum is not None:
            if self.exclusive and not value > self.minimum:
                return f"{self.name!r} must be > {self.minimum}, got {value!r}"
            if not self.exclusive and value < self.minimum:
                return f"{self.name!r} must be >= {self.minimum:g}, got {value!r}"
        return None


_TYPE_WORDS = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}

MEMORY = Option("memory", bool, default=True, doc="resume at the running child")


@dataclass(frozen=True)
class NodeKind:
    """One built-in node type, declared once: its YAML name (and aliases), its family
    (``composite``: a list of children; ``decorator``: one ``child``; ``call``: a subtree;
    ``action``: a leaf that is no skill),
    its literal options, how it is built as a py_trees behaviour, and how it is drawn. The
    loader, the builder, the renderer and the JSON Schema all read these declarations."""

    name: str
    family: str
    options: tuple[Option, ...]
    build: Callable[[str, dict[str, Any], list[Behaviour], Any, Any], Behaviour]
    """``build(name, options, children, context, ports)``: the skill context and the
    blackboard ports of the node's scope."""
    doc: str
    shape: str = "box"
    mark: str = ""
    aliases: tuple[str, ...] = ()


def _parallel(name: str, opts: dict[str, Any], children: list[Behaviour], *_: Any) -> Behaviour:
    policy = (
        py_trees.common.ParallelPolicy.SuccessOnOne()
        if opts["policy"] == "one"
        else py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True)
    )
    return py_trees.composites.Parallel(name=name, policy=policy, children=children)


def _timeout(
    name: str, opts: dict[str, Any], children: list[Behaviour], context: Any, _: Any
) -> Behaviour:
    (child,) = children
    return SimTimeout(
        name=name, child=child, seconds=opts["seconds"], clock=lambda: context.sim_time
    )


def _set(name: str, opts: dict[str, Any], _: list[Behaviour], __: Any, ports: Any) -> Behaviour:
    return SetEntry(name, opts["key"], opts["value"], ports)


def _decorator(cls: type, **fixed_from_options: str):
    """A builder for a py_trees decorator class taking ``child`` (and options renamed)."""

    def build(name: str, opts: dict[str, Any], children: list[Behaviour], *_: Any) -> Behaviour:
        (child,) = children
        kwargs = {arg: opts[option] for arg, option in fixed_from_options.items()}
        return cls(name=name, child=child, **kwargs)

    return build


NODE_KINDS: dict[str, NodeKind] = {
    k.name: k
    for k in (
        NodeKind(
            "sequence", "composite", (MEMORY,),
            lambda name, opts, children, *_: py_trees.composites.Sequence(
                name=name, memory=opts["memory"], children=children
            ),
            "children in order until one fails", mark="→",
        ),
        NodeKind(
            "selector", "composite", (MEMORY,),
            lambda name, opts, children, *_: py_trees.composites.Selector(
                name=name, memory=opts["memory"], children=children
            ),
            "children in order until one succeeds", mark="?", aliases=("fallback",),
        ),
        NodeKind(
            "parallel", "composite", (), _parallel,
            "ticks all children; succeeds when all / one succeed (`policy`)", mark="⇉",
        ),
        NodeKind(
            "retry", "decorator",
            (Option("times", int, minimum=1, required=True, doc="attempts before failing"),),
            _decorator(py_trees.decorators.Retry, num_failures="times"),
            "re-runs a failing child up to `times` attempts", shape="hexagon",
        ),
        NodeKind(
            "timeout", "decorator",
            (Option("seconds", float, minimum=0, exclusive=True, required=True,
                    doc="simulated seconds"),),
            _timeout, "fails the child after `seconds` of simulated time", shape="hexagon",
        ),
        NodeKind(
            "repeat", "decorator",
            (Option("times", int, minimum=1, required=True, doc="successes to repeat for"),),
            _decorator(py_trees.decorators.Repeat, num_success="times"),
            "runs a succeeding child `times` times", shape="hexagon",
        ),
        NodeKind(
            "inverter", "decorator", (), _decorator(py_trees.decorators.Inverter),
            "flips the child's success and failure", shape="hexagon",
        ),
        NodeKind(
            "force_success", "decorator", (), _decorator(py_trees.decorators.FailureIsSuccess),
            "the child's failure counts as success", shape="hexagon",
        ),
        NodeKind(
            "force_failure", "decorator", (), _decorator(py_trees.decorators.SuccessIsFailure),
            "the child's success counts as failure", shape="hexagon",
        ),
        NodeKind(
            "call", "call", (), _decorator(py_trees.decorators.PassThrough),
            "runs a subtree with its parameters", shape="component", mark="⤷",
        ),
        NodeKind(
            "set", "action", (), _set,
            "writes `value` (a literal or a '{key}' to copy) under `key`", shape="note", mark="≔",
        ),
    )
}  # fmt: skip
"""Every built-in node type by its YAML name (skills come from the skill registry)."""

ALIASES = {alias: k.name for k in NODE_KINDS.values() for alias in k.aliases}
"""Other YAML names of a node type (``fallback`` is ``selector``)."""

COMPOSITES = tuple(
    name for k in NODE_KINDS.values() if k.family == "composite" for name in (k.name, *k.aliases)
)
"""Composite node types, aliases included."""

COMPOSITE_OPTIONS: dict[str, tuple[Option, ...]] = {
    k.name: k.options for k in NODE_KINDS.values() if k.family == "composite"
}

DECORATOR_OPTIONS: dict[str, tuple[Option, ...]] = {
    k.name: k.options for k in NODE_KINDS.values() if k.family == "decorator"
}

DECORATORS = tuple(DECORATOR_OPTIONS)

BUILTIN_NODES = (
    *COMPOSITES,
    *DECORATORS,
    *(k.name for k in NODE_KINDS.values() if k.family in ("call", "action")),
)

PARAM_TYPES = ("str", "int", "float", "bool", "object", "any")
"""Types of subtree parameters; ``object`` is a world-model object reference."""


def literal_matches(type_name: str, value: Any) -> bool:
    """Whether a literal ``with:`` value fits a subtree parameter type."""
    if type_name == "any":
        return True
    if type_name == "str":
        return isinstance(value, str)
    if type_name == "bool":
        return isinstance(value, bool)
    if type_name == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if type_name == "float":
        return isinstance(value, int | float) and not isinstance(value, bool)
    return False  # object: only a reference can name a world-model object
