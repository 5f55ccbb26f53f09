"""The skill registry: ``@register_skill`` for built-ins, the ``acfbt.skills`` entry-point
group for plugins. Loading is lazy: built-ins and plugins are imported on first lookup."""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from importlib.metadata import entry_points

from acfbt.skills.api import Skill

ENTRY_POINT_GROUP = "acfbt.skills"
BUILTIN = "built-in"
BUILTIN_MODULES = ("acfbt.skills.builtin",)


class SkillRegistryError(RuntimeError):
    """A skill could not be registered or loaded (duplicate name, broken plugin)."""


@dataclass(frozen=True)
class SkillEntry:
    name: str
    cls: type[Skill]
    source: str


_REGISTRY: dict[str, SkillEntry] = {}
_loaded = False


def register_skill(name: str, *, source: str = BUILTIN):
    """Class decorator registering a ``Skill`` subclass under ``name``."""

    def decorate(cls: type[Skill]) -> type[Skill]:
        if not (isinstance(cls, type) and issubclass(cls, Skill)):
            raise SkillRegistryError(f"@register_skill({name!r}) must decorate a Skill subclass")
        _add(SkillEntry(name=name, cls=cls, source=source))
        cls.skill_name = name
        return cls

    return decorate


def _add(entry: SkillEntry) -> None:
    existing = _REGISTRY.get(entry.name)
    if existing is not None and existing.cls is not entry.cls:
        raise SkillRegistryError(
            f"skill name {entry.name!r} is registered twice: by {existing.source} "
            f"({existing.cls.__module__}.{existing.cls.__qualname__}) and by {entry.source} "
            f"({entry.cls.__module__}.{entry.cls.__qualname__})"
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
            cls = ep.load()
        except Exception as exc:  # a broken plugin must say which one
            raise SkillRegistryError(
                f"plugin skill {ep.name!r} from {source} failed to load: {exc}"
            ) from exc
        if not (isinstance(cls, type) and issubclass(cls, Skill)):
            raise SkillRegistryError(
                f"plugin skill {ep.name!r} from {source} is not a Skill subclass"
            )
        cls.skill_name = ep.name
        _add(SkillEntry(name=ep.name, cls=cls, source=source))


def skills() -> dict[str, SkillEntry]:
    """Every registered skill, built-in and plugin, by name."""
    _load()
    return dict(sorted(_REGISTRY.items()))


def get_skill(name: str) -> SkillEntry:
    """The skill registered as ``name``; KeyError listing the known names otherwise."""
    _load()
    if name not in _REGISTRY:
        raise KeyError(f"unknown skill {name!r}; known skills: {', '.join(sorted(_REGISTRY))}")
    return _REGISTRY[name]


@contextmanager
def isolated(load_builtins: bool = False) -> Iterator[dict[str, SkillEntry]]:
    """Swap in an empty registry (for tests): skills registered inside stay inside.

    With ``load_builtins`` the built-ins and plugins are loaded into it on first lookup;
    otherwise it holds only what the caller registers.
    """
    global _REGISTRY, _loaded
    saved = (_REGISTRY, _loaded)
    _REGISTRY, _loaded = {}, not load_builtins
    try:
        yield _REGISTRY
    finally:
        _REGISTRY, _loaded = saved
