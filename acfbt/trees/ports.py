"""Skill ports over the py_trees blackboard, with subtree scoping and remapping.

Each scope (the root tree, every subtree call) stores its entries under its own prefix of
py_trees' absolute key names (``/receiver``, ``/pour_into[0]/pourer``); keys remapped with
``with:`` resolve to the caller's entry. Writes are logged so the trace can report what
changed in a tick without scanning the blackboard.
"""

from __future__ import annotations

from typing import Any

from py_trees.blackboard import Blackboard

from acfbt.trees.spec import Scope


class BlackboardKeyError(KeyError):
    """A skill read a blackboard entry that has not been written (yet)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else "blackboard key not written"


class BlackboardPorts:
    """The ``acfbt.skills.api.Ports`` of one scope."""

    __slots__ = ("_prefix", "_remap", "_log")

    def __init__(self, scope: Scope, log: list[str] | None = None) -> None:
        self._prefix = scope.prefix
        self._remap = scope.key_map()
        self._log = log if log is not None else []

    def full_key(self, key: str) -> str:
        """The py_trees absolute key of a local key."""
        full = self._remap.get(key)
        return full if full is not None else self._prefix + key

    def read(self, key: str) -> Any:
        full = self.full_key(key)
        try:
            return Blackboard.storage[full]
        except KeyError:
            raise BlackboardKeyError(
                f"blackboard entry {key!r} ({full}) was read before anything wrote it"
            ) from None

    def write(self, key: str, value: Any) -> None:
        full = self.full_key(key)
        Blackboard.storage[full] = value
        self._log.append(full)
