"""``set: {key, value}``: write a blackboard entry (BehaviorTree.CPP's SetBlackboard).

The value is a literal or a ``"{key}"`` reference to another entry (copied when the node
is ticked). It succeeds in the tick it is ticked, unless the entry it copies from has not
been written.
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Status

from acfbt.skills.api import Ports, ref_key


class SetEntry(py_trees.behaviour.Behaviour):
    """Writes ``value`` (or the entry it names) under ``key`` and succeeds."""

    def __init__(self, name: str, key: str, value: Any, ports: Ports) -> None:
        super().__init__(name=name)
        self.key, self.value, self.ports = key, value, ports

    def update(self) -> Status:
        source = ref_key(self.value)
        try:
            value = self.ports.read(source) if source is not None else self.value
        except KeyError as exc:
            self.feedback_message = str(exc)
            return Status.FAILURE
        self.ports.write(self.key, value)
        self.feedback_message = f"{self.key} = {value!r}"
        return Status.SUCCESS
