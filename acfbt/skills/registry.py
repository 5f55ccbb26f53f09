"""The skill registry: ``@register_skill`` for built-ins, the ``acfbt.skills`` entry-point
group for plugins. Loading is lazy: built-ins and plugins are imported on first lookup
(:class:`acfbt.core.registry.Registry`, the one registry type)."""

from __future__ import annotations

from dataclasses import dataclass

from acfbt.core.registry import BUILTIN, Registry, RegistryError
from acfbt.skills.api import Skill

ENTRY_POINT_GROUP = "acfbt.skills"
BUILTIN_MODULES = ("acfbt.skills.builtin",)


class SkillRegistryError(RegistryError):
    """A skill could not be registered or loaded (duplicate name, broken plugin)."""


@dataclass(frozen=True)
class SkillEntry:
    name: str
    cls: type[Skill]
    source: str


def leaf_registry(kind: str, group: str, modules: tuple[str, ...], base: type) -> Registry:
    """A registry of tree leaves (skills, conditions): ``base`` subclasses, each told the
    name it is registered under (``skill_name``)."""

    def check(obj: object) -> str | None:
        ok = isinstance(obj, type) and issubclass(obj, base)
        return None if ok else f"is not a {base.__name__} subclass ({base.__module__})"

    def named(name: str, cls: type[Skill]) -> None:
        cls.skill_name = name

    return Registry(
        kind, group, modules, check=check, make_entry=SkillEntry, on_add=named,
        error=SkillRegistryError,
    )  # fmt: skip


REGISTRY: Registry[type[Skill]] = leaf_registry("skill", ENTRY_POINT_GROUP, BUILTIN_MODULES, Skill)
"""Every skill, built-in and plugin."""


def register_skill(name: str, *, source: str = BUILTIN):
    """Class decorator registering a ``Skill`` subclass under ``name``."""
    return REGISTRY.decorator(name, source=source)


def skills() -> dict[str, SkillEntry]:
    """Every registered skill, built-in and plugin, by name."""
    return REGISTRY.all()


def get_skill(name: str) -> SkillEntry:
    """The skill registered as ``name``; KeyError listing the known names otherwise."""
    return REGISTRY.get(name)


def isolated(load_builtins: bool = False):
    """Swap in an empty registry (for tests): skills registered inside stay inside.

    With ``load_builtins`` the built-ins and plugins are loaded into it on first lookup;
    otherwise it holds only what the caller registers.
    """
    return REGISTRY.isolated(load_builtins)
