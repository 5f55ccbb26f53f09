"""The estimator interface and registry.

An estimator turns one observation (both cameras' ``CameraFrame``s) into world-frame
``ObjectACFs``, each part with a confidence. Built-ins register with
``@register_estimator``; plugins are named under the ``acfbt.perception`` entry-point
group (``name = "package.module:EstimatorClass"``) and are loaded lazily on first lookup.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any, Protocol, runtime_checkable

from acfbt.core.acf import ObjectACFs
from acfbt.core.observation import CameraFrame

ENTRY_POINT_GROUP = "acfbt.perception"
BUILTIN = "built-in"
BUILTIN_MODULES = ("acfbt.perception.oracle", "acfbt.perception.acfnet")


@runtime_checkable
class Estimator(Protocol):
    """Perceives ACFs: ``estimate(observation, env=None) -> list[ObjectACFs]`` in the world frame."""

    def estimate(
        self, observation: dict[str, CameraFrame], env: Any = None
    ) -> list[ObjectACFs]: ...


class EstimatorRegistryError(RuntimeError):
    """An estimator could not be registered or loaded (duplicate name, broken plugin)."""


@dataclass(frozen=True)
class EstimatorEntry:
    name: str
    factory: Any
    source: str


_REGISTRY: dict[str, EstimatorEntry] = {}
_loaded = False


def register_estimator(name: str, *, source: str = BUILTIN):
    """Class (or factory) decorator registering an estimator under ``name``."""

    def decorate(factory):
        _add(EstimatorEntry(name=name, factory=factory, source=source))
        return factory

    return decorate


def _describe(entry: EstimatorEntry) -> str:
    f = entry.factory
    return f"{entry.source} ({getattr(f, '__module__', '?')}.{getattr(f, '__qualname__', repr(f))})"


def _add(entry: EstimatorEntry) -> None:
    existing = _REGISTRY.get(entry.name)
    if existing is not None and existing.factory is not entry.factory:
        raise EstimatorRegistryError(
            f"estimator name {entry.name!r} is registered twice: by {_describe(existing)} and by {_describe(entry)}"
        )
    _REGISTRY[entry.name] = entry


def _load() -> None:
    global _loaded
    if _loaded:
        return
    _loaded = True
    for module in BUILTIN_MODULES:
        importlib.import_module(module)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        source = ep.dist.name if ep.dist is not None else ep.value
        try:
            factory = ep.load()
        except Exception as exc:  # a broken plugin must say which one
            raise EstimatorRegistryError(
                f"plugin estimator {ep.name!r} from {source} failed to load: {exc}"
            ) from exc
        if not callable(factory):
            raise EstimatorRegistryError(
                f"plugin estimator {ep.name!r} from {source} is not callable"
            )
        _add(EstimatorEntry(name=ep.name, factory=factory, source=source))


BUILTIN_NAMES = ("oracle", "acfnet")
"""The names ``BUILTIN_MODULES`` register (so listing names imports neither torch nor a plugin)."""


def estimator_names() -> list[str]:
    """Every estimator name, built-in and plugin, sorted, without loading any of them."""
    names = set(BUILTIN_NAMES) | set(_REGISTRY)
    names |= {ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)}
    return sorted(names)


def make_estimator(name: str, **options) -> Estimator:
    """Build the estimator registered as ``name`` with ``options``; ValueError listing known names."""
    _load()
    if name not in _REGISTRY:
        raise ValueError(
            f"unknown estimator {name!r}; known estimators: {', '.join(sorted(_REGISTRY))}"
        )
    return _REGISTRY[name].factory(**options)
