"""The estimator interface and registry.

An estimator turns one observation (both cameras' ``CameraFrame``s) into world-frame
``ObjectACFs``, each part with a confidence. Built-ins register with
``@register_estimator``; plugins are named under the ``acfbt.perception`` entry-point
group (``name = "package.module:EstimatorClass"``) and are loaded lazily on first lookup.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from acfbt.core.acf import ObjectACFs
from acfbt.core.observation import CameraFrame
from acfbt.core.registry import BUILTIN, Registry, RegistryError
from acfbt.errors import UserError

ENTRY_POINT_GROUP = "acfbt.perception"
BUILTIN_MODULES = ("acfbt.perception.oracle", "acfbt.perception.acfnet")


@runtime_checkable
class Estimator(Protocol):
    """Perceives ACFs: ``estimate(observation, env=None) -> list[ObjectACFs]`` in the world frame."""

    def estimate(
        self, observation: dict[str, CameraFrame], env: Any = None
    ) -> list[ObjectACFs]: ...


class EstimatorRegistryError(RegistryError):
    """An estimator could not be registered or loaded (duplicate name, broken plugin)."""


@dataclass(frozen=True)
class EstimatorEntry:
    name: str
    factory: Any
    source: str


REGISTRY: Registry[Any] = Registry(
    "estimator",
    ENTRY_POINT_GROUP,
    BUILTIN_MODULES,
    check=lambda factory: None if callable(factory) else "is not callable",
    make_entry=EstimatorEntry,
    error=EstimatorRegistryError,
)
"""Every estimator (a class or factory called with the tree's options), built-in and plugin."""


def register_estimator(name: str, *, source: str = BUILTIN):
    """Class (or factory) decorator registering an estimator under ``name``."""
    return REGISTRY.decorator(name, source=source)


BUILTIN_NAMES = ("oracle", "acfnet", "acfnet-general")
"""The names ``BUILTIN_MODULES`` register (so listing names imports neither torch nor a plugin)."""

CATEGORY_RULES = ("height", "shape")
"""How ACFNet decodes a container's category (``DecodeConfig.categories``)."""


HANDLE_RULES = ("network", "depth")
"""Where ACFNet's mug handles come from (``DecodeConfig.handles``): the network's handle
part, or the depth points standing out of the mug's body (``perception.handles``)."""

UTENSIL_RULES = ("network", "depth")
"""Where ACFNet's stirs and scoops come from (``DecodeConfig.utensils``): the network's
parts, or the blob of depth points a lying utensil makes (``perception.utensils``)."""


def check_choice(value: str, choices: tuple[str, ...], what: str, source: str = "") -> None:
    """``UserError`` unless ``value`` is one of ``choices``; ``what`` names the option or
    flag it was given as, ``source`` (``"acfnet: "``) what took it."""
    if value not in choices:
        raise UserError(f"{source}unknown {what} {value!r}; expected one of: {', '.join(choices)}")


def check_category_rule(value: str, what: str, source: str = "") -> None:
    """``UserError`` unless ``value`` is one of ``CATEGORY_RULES`` (see ``check_choice``)."""
    check_choice(value, CATEGORY_RULES, what, source)


ACFNET_OPTION_CHOICES: dict[str, tuple[str, ...]] = {
    "categories": CATEGORY_RULES,
    "handles": HANDLE_RULES,
    "utensils": UTENSIL_RULES,
}
"""The options of both ACFNet estimators that take one of a fixed set of values."""

BUILTIN_OPTION_CHOICES: dict[str, dict[str, tuple[str, ...]]] = {
    "acfnet": ACFNET_OPTION_CHOICES,
    "acfnet-general": ACFNET_OPTION_CHOICES,
}
"""Options of built-in estimators with a fixed set of values: a tree file's validation
checks them, before any simulator or network is loaded."""


def estimator_names() -> list[str]:
    """Every estimator name, built-in and plugin, sorted, without loading any of them."""
    return sorted(set(BUILTIN_NAMES) | set(REGISTRY.entries) | REGISTRY.plugin_names())


def make_estimator(name: str, **options) -> Estimator:
    """Build the estimator registered as ``name`` with ``options``; ValueError listing known names."""
    try:
        entry = REGISTRY.get(name)
    except KeyError as exc:
        raise ValueError(exc.args[0]) from None
    return entry.factory(**options)
