"""One registry type for everything a user can add by name: skills, estimators (and, later,
tasks and conditions).

Built-ins register with a decorator in their own modules; plugins are named under an
entry-point group (``name = "package.module:Object"``). Loading is lazy: the built-in
modules and the plugins are imported on the first lookup. A name registered twice for two
different objects is an error naming both sources. A plugin that fails to load, or is not
the kind of object the registry holds, is kept aside with the reason (``broken``): looking
it up is an error naming the plugin and its package, while everything else still works (a
broken plugin fails only the commands that need it).
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from importlib.metadata import EntryPoint, EntryPoints, entry_points
from typing import Any, Generic, TypeVar

T = TypeVar("T")

BUILTIN = "built-in"
"""The source of an entry registered by acfbt itself."""


@functools.cache
def _installed() -> EntryPoints:
    """Every installed distribution's entry points, read once per process (each
    ``entry_points(group=...)`` call reads every distribution's metadata again: six
    registries cost a fifth of a second at start-up)."""
    return entry_points()


def declared(group: str) -> list[EntryPoint]:
    """The entry points installed packages declare under ``group``."""
    return list(_installed().select(group=group))


class RegistryError(RuntimeError):
    """An entry could not be registered or loaded (duplicate name, broken plugin)."""


@dataclass(frozen=True)
class Entry(Generic[T]):
    """One registered object: its name, the object and where it came from."""

    name: str
    obj: T
    source: str


class Registry(Generic[T]):
    """Named objects of one kind, built-in and from plugins.

    ``kind`` names the objects in messages ("skill"); ``group`` is the entry-point group;
    ``builtin_modules`` are imported on the first lookup (their decorators register);
    ``check(obj)`` says what is wrong with an object (None when it is fine);
    ``make_entry(name, obj, source)`` wraps each registration (:class:`Entry`, or a record
    with friendlier field names such as ``cls``); ``on_add(name, obj)`` runs as each is
    added; ``error`` is the exception raised.
    """

    def __init__(
        self,
        kind: str,
        group: str,
        builtin_modules: tuple[str, ...] = (),
        check: Callable[[Any], str | None] = lambda obj: None,
        make_entry: Callable[[str, Any, str], Any] = Entry,
        on_add: Callable[[str, Any], None] = lambda name, obj: None,
        error: type[RegistryError] = RegistryError,
    ) -> None:
        self.kind, self.group, self.builtin_modules = kind, group, builtin_modules
        self.check, self.make_entry, self.on_add, self.error = check, make_entry, on_add, error
        self.entries: dict[str, Any] = {}
        self.broken: dict[str, str] = {}
        """Plugins that failed to load: name -> why (the error a lookup raises)."""
        self.loaded = False

    @staticmethod
    def _describe(entry: Any, obj: Any) -> str:
        where = f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', repr(obj))}"
        return f"{entry.source} ({where})"

    def add(self, name: str, obj: Any, source: str = BUILTIN) -> None:
        """Register ``obj`` as ``name``; the same object again is a no-op."""
        entry = self.make_entry(name, obj, source)
        existing = self.entries.get(name)
        if existing is not None:
            before = self._object(existing)
            if before is not obj:
                raise self.error(
                    f"{self.kind} name {name!r} is registered twice: by "
                    f"{self._describe(existing, before)} and by {self._describe(entry, obj)}"
                )
        self.on_add(name, obj)
        self.entries[name] = entry

    @staticmethod
    def _object(entry: Any) -> Any:
        for field in ("obj", "cls", "factory"):
            if hasattr(entry, field):
                return getattr(entry, field)
        raise AttributeError(f"registry entry {entry!r} holds no object")

    def decorator(self, name: str, *, source: str = BUILTIN) -> Callable[[T], T]:
        """``@registry.decorator(name)``: register the decorated object as ``name``."""

        def decorate(obj: T) -> T:
            problem = self.check(obj)
            if problem is not None:
                raise self.error(f"@register_{self.kind}({name!r}) {problem}")
            self.add(name, obj, source)
            return obj

        return decorate

    def load(self) -> None:
        """Import the built-ins and the plugins, once."""
        if self.loaded:
            return
        self.loaded = True
        for module in self.builtin_modules:
            importlib.import_module(module)
        for ep in declared(self.group):
            source = ep.dist.name if ep.dist is not None else ep.value
            try:
                obj = ep.load()
            except Exception as exc:  # a broken plugin must say which one
                self.broken[ep.name] = (
                    f"plugin {self.kind} {ep.name!r} from {source} failed to load: "
                    f"{type(exc).__name__}: {exc}"
                )
                continue
            problem = self.check(obj)
            if problem is not None:
                self.broken[ep.name] = f"plugin {self.kind} {ep.name!r} from {source} {problem}"
                continue
            self.add(ep.name, obj, source)

    def all(self) -> dict[str, Any]:
        """Every entry, built-in and plugin, by name (sorted)."""
        self.load()
        return dict(sorted(self.entries.items()))

    def get(self, name: str) -> Any:
        """The entry registered as ``name``; the plugin's error where it is a broken plugin;
        KeyError listing the known names otherwise."""
        self.load()
        if name in self.broken and name not in self.entries:
            raise self.error(self.broken[name])
        if name not in self.entries:
            raise KeyError(
                f"unknown {self.kind} {name!r}; known {self.kind}s: {', '.join(sorted(self.entries))}"
            )
        return self.entries[name]

    def plugin_names(self) -> set[str]:
        """The names plugins declare, without importing any of them."""
        return {ep.name for ep in declared(self.group)}

    @contextmanager
    def isolated(self, load_builtins: bool = False) -> Iterator[dict[str, Any]]:
        """Swap in an empty registry (for tests): what is registered inside stays inside.
        With ``load_builtins`` it starts with the built-ins and plugins (loaded first: a
        module imported once does not register again)."""
        if load_builtins:
            self.load()
        saved = (self.entries, self.loaded, self.broken)
        self.entries, self.loaded = (dict(saved[0]), True) if load_builtins else ({}, True)
        self.broken = dict(saved[2]) if load_builtins else {}
        try:
            yield self.entries
        finally:
            self.entries, self.loaded, self.broken = saved
