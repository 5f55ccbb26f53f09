"""The built-in node types of the YAML format: composites, decorators and ``call``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

COMPOSITES = ("sequence", "selector", "fallback", "parallel")
"""Composite node types (``fallback`` is an alias of ``selector``)."""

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

COMPOSITE_OPTIONS: dict[str, tuple[Option, ...]] = {
    "sequence": (Option("memory", bool, default=True, doc="resume at the running child"),),
    "selector": (Option("memory", bool, default=True, doc="resume at the running child"),),
    "parallel": (),
}

DECORATOR_OPTIONS: dict[str, tuple[Option, ...]] = {
    "retry": (Option("times", int, minimum=1, required=True, doc="attempts before failing"),),
    "timeout": (
        Option("seconds", float, minimum=0, exclusive=True, required=True, doc="simulated seconds"),
    ),
    "repeat": (Option("times", int, minimum=1, required=True, doc="successes to repeat for"),),
    "inverter": (),
    "force_success": (),
    "force_failure": (),
}

DECORATORS = tuple(DECORATOR_OPTIONS)

BUILTIN_NODES = (*COMPOSITES, *DECORATORS, "call")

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
