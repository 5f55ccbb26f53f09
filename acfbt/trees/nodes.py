"""The built-in node types of the YAML format (composites, decorators and ``call``), each
declared once in ``NODE_KINDS``."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour

from acfbt.trees.reactive import Delay, Guard, RetryUntilSuccess, run_once
from acfbt.trees.set_entry import SetEntry
from acfbt.trees.timeout import Timeout, wall_clock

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
    (``composite``: a list of children; ``decorator``: one ``child``; ``guard``: a
    ``condition`` and a ``child``; ``call``: a subtree; ``action``: a leaf that is no skill),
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
    exactly_one: tuple[str, ...] = ()
    """Options of which exactly one must be given (``timeout``: ``seconds`` or
    ``wall_seconds``)."""
    example: str = ""
    """A YAML line using it (the README's node table)."""
    attributes: tuple[tuple[str, str], ...] = ()
    """(option, attribute of the built behaviour) for options that may be ``"{key}"``
    ports: the entry is read, checked and set there each time the node starts."""

    def option(self, name: str) -> Option:
        """The declared option ``name``."""
        return next(o for o in self.options if o.name == name)

    def attribute(self, option: str) -> str | None:
        """The behaviour attribute a ``"{key}"`` port of ``option`` sets, or None where
        ``option`` cannot be a port."""
        return dict(self.attributes).get(option)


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
    if opts.get("wall_seconds") is not None:
        return Timeout(name, child, opts["wall_seconds"], clock=wall_clock, unit="wall")
    return Timeout(name, child, opts["seconds"], clock=lambda: context.sim_time)


def _delay(
    name: str, opts: dict[str, Any], children: list[Behaviour], context: Any, _: Any
) -> Behaviour:
    (child,) = children
    return Delay(name, child, opts["seconds"], clock=lambda: context.sim_time)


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
            example="sequence: [{detect: {}}, {grasp: {object: '{mug}'}}]",
        ),
        NodeKind(
            "selector", "composite", (MEMORY,),
            lambda name, opts, children, *_: py_trees.composites.Selector(
                name=name, memory=opts["memory"], children=children
            ),
            "children in order until one succeeds", mark="?", aliases=("fallback",),
            example="fallback: [{grasp: {...}}, {grasp: {part: body}}]",
        ),
        NodeKind(
            "parallel", "composite", (), _parallel,
            "ticks all children; succeeds when all / one succeed (`policy`)", mark="⇉",
            example="parallel: {policy: one, children: [...]}",
        ),
        NodeKind(
            "reactive_sequence", "composite", (),
            lambda name, opts, children, *_: py_trees.composites.Sequence(
                name=name, memory=False, children=children
            ),
            "every tick from the first child; a running child is halted when an earlier one fails",
            mark="⟳→", example="reactive_sequence: [{holding: {}}, {pour: {into: '{bowl}'}}]",
        ),
        NodeKind(
            "reactive_fallback", "composite", (),
            lambda name, opts, children, *_: py_trees.composites.Selector(
                name=name, memory=False, children=children
            ),
            "every tick from the first child; a running child is halted when an earlier one "
            "succeeds or runs", mark="⟳?",
            example="reactive_fallback: [{gripper_open: {}}, {release: {}}]",
        ),
        NodeKind(
            "guard", "guard", (),
            lambda name, opts, children, *_: Guard(name, children[0], children[1]),
            "ticks `condition` before `child` every tick; halts the child and fails the tick "
            "the condition fails", shape="hexagon", mark="⛨",
            example="guard: {condition: {holding: {object: '{pourer}'}}, child: {pour: {...}}}",
        ),
        NodeKind(
            "retry", "decorator",
            (Option("times", int, minimum=1, required=True, doc="attempts before failing"),),
            _decorator(py_trees.decorators.Retry, num_failures="times"),
            "re-runs a failing child up to `times` attempts", shape="hexagon",
            attributes=(("times", "num_failures"),),
            example="retry: {times: 3, child: {...}}",
        ),
        NodeKind(
            "timeout", "decorator",
            (Option("seconds", float, minimum=0, exclusive=True, doc="simulated seconds"),
             Option("wall_seconds", float, minimum=0, exclusive=True,
                    doc="wall-clock seconds")),
            _timeout, "fails the child after `seconds` of simulated time (or `wall_seconds` "
            "of wall-clock time)", shape="hexagon", exactly_one=("seconds", "wall_seconds"),
            attributes=(("seconds", "seconds"), ("wall_seconds", "seconds")),
            example="timeout: {seconds: 30, child: {...}}",
        ),
        NodeKind(
            "delay", "decorator",
            (Option("seconds", float, minimum=0, required=True, doc="simulated seconds"),),
            _delay, "waits `seconds` of simulated time, then runs the child", shape="hexagon",
            attributes=(("seconds", "seconds"),),
            example="delay: {seconds: 1.0, child: {detect: {}}}",
        ),
        NodeKind(
            "retry_until_success", "decorator", (),
            lambda name, opts, children, *_: RetryUntilSuccess(name, children[0]),
            "re-runs a failing child until it succeeds (bound it with `timeout`)",
            shape="hexagon", example="retry_until_success: {detect: {}}",
        ),
        NodeKind(
            "run_once", "decorator", (),
            lambda name, opts, children, *_: run_once(name, children[0]),
            "runs the child to its end once; later ticks return that end", shape="hexagon",
            example="run_once: {detect: {}}",
        ),
        NodeKind(
            "repeat", "decorator",
            (Option("times", int, minimum=1, required=True, doc="successes to repeat for"),),
            _decorator(py_trees.decorators.Repeat, num_success="times"),
            "runs a succeeding child `times` times", shape="hexagon",
            attributes=(("times", "num_success"),),
            example="repeat: {times: 2, child: {...}}",
        ),
        NodeKind(
            "inverter", "decorator", (), _decorator(py_trees.decorators.Inverter),
            "flips the child's success and failure", shape="hexagon",
            example="inverter: {gripper_open: {}}",
        ),
        NodeKind(
            "force_success", "decorator", (), _decorator(py_trees.decorators.FailureIsSuccess),
            "the child's failure counts as success", shape="hexagon",
            example="force_success: {release: {}}",
        ),
        NodeKind(
            "force_failure", "decorator", (), _decorator(py_trees.decorators.SuccessIsFailure),
            "the child's success counts as failure", shape="hexagon",
            example="force_failure: {wait: {seconds: 1}}",
        ),
        NodeKind(
            "call", "call", (), _decorator(py_trees.decorators.PassThrough),
            "runs a subtree with its parameters", shape="component", mark="⤷",
            example="call: pour_into\n  with: {pourer: mug}",
        ),
        NodeKind(
            "set", "action", (), _set,
            "writes `value` (a literal or a '{key}' to copy) under `key`", shape="note", mark="≔",
            example="set: {key: phase, value: carrying}",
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
    *(k.name for k in NODE_KINDS.values() if k.family in ("guard", "call", "action")),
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
