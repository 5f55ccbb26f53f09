"""The execution trace: per tick, the nodes whose status changed and the blackboard writes.

One JSON object per line (node paths, no ids, no colours, rounded times)::

    {"tick": 3, "sim_time": 0.3, "nodes": [{"path": "t/grasp", "status": "SUCCESS",
     "feedback": "grasped"}], "blackboard": {"/receiver": "bowl:bowl_0"}, "wall_ms": 12.5}

A tick in which the world model changed (a detection) also carries ``world``: every
object with its category, confidence and part frames.
The first record (``"event": "start"``) names the tree file (``tree``); the last
(``"event": "end"``) holds the tree's status, the goal's verdict and reason and, for a
simulated episode, each goal predicate's value (``goal``: ``{"predicate", "ok", "text",
"value"}`` with a pour's particle counts and ratio, a lift's height).

Every field but ``wall_ms`` (the tick's wall-clock milliseconds: how long the tree took to
answer) is the same for the same seed on the same machine; :func:`without_wall_time`
drops it to compare two traces. Ticks that only polled a skill's background work (how many
depends on how long it thinks) are not counted in ``tick`` and, changing nothing, leave no
record.
"""

from __future__ import annotations

import dataclasses
import json
from typing import Any, TextIO

from py_trees.behaviour import Behaviour
from py_trees.common import Status

TIME_DIGITS = 6


class TraceRecorder:
    """Diff node statuses and blackboard writes once per tick.

    ``nodes`` are the built tree's (behaviour, path) pairs; ``write_log`` the list the ports
    append written keys to (emptied on each ``record``). Records go to ``sink`` as JSON Lines
    and, with ``keep``, into ``records``.
    """

    def __init__(
        self,
        nodes: list[tuple[Behaviour, str]],
        write_log: list[str],
        storage: dict[str, Any],
        sink: TextIO | None = None,
        keep: bool = False,
    ) -> None:
        self._behaviours = [b for b, _ in nodes]
        self._paths = [p for _, p in nodes]
        self._last = [Status.INVALID] * len(nodes)
        self._log = write_log
        self._storage = storage
        self._values: dict[str, Any] = {}
        self.sink = sink
        self.keep = keep
        self.records: list[dict[str, Any]] = []
        self.last_status: dict[str, str] = {}

    def record(
        self,
        tick: int,
        sim_time: float,
        event: str | None = None,
        wall_ms: float | None = None,
        world: list[dict[str, Any]] | None = None,
        tree: str | None = None,
    ) -> dict[str, Any] | None:
        """Record what changed since the last call; None (and nothing written) when nothing
        did. ``wall_ms``: the wall time of the tick, written with the record; ``world``: the
        world model's objects, where they changed in this tick; ``tree``: the tree file
        (the start record names it, for ``acfbt report-run``)."""
        changed = []
        last = self._last
        for i, b in enumerate(self._behaviours):
            status = b.status
            if status is not last[i]:
                last[i] = status
                changed.append(
                    {"path": self._paths[i], "status": status.name, "feedback": b.feedback_message}
                )
                self.last_status[self._paths[i]] = status.name
        board = {}
        if self._log:
            for key in dict.fromkeys(self._log):
                value = self._storage.get(key)
                old = self._values.get(key, _MISSING)
                if old is not _MISSING and _same(old, value):
                    continue
                self._values[key] = value
                board[key] = jsonable(value)
            self._log.clear()
        if not changed and not board and event is None and world is None:
            return None
        rec: dict[str, Any] = {"tick": tick, "sim_time": round(sim_time, TIME_DIGITS)}
        if event is not None:
            rec["event"] = event
        if tree is not None:
            rec["tree"] = tree
        rec["nodes"] = changed
        rec["blackboard"] = board
        if world is not None:
            rec["world"] = world
        if wall_ms is not None:
            rec["wall_ms"] = round(wall_ms, 3)
        self.emit(rec)
        return rec

    def emit(self, rec: dict[str, Any]) -> None:
        if self.keep:
            self.records.append(rec)
        if self.sink is not None:
            self.sink.write(json.dumps(rec) + "\n")


_MISSING = object()


def _same(a: Any, b: Any) -> bool:
    if a is b:
        return True
    try:
        return bool(type(a) is type(b) and a == b)
    except Exception:  # numpy arrays and other ambiguous comparisons count as changed
        return False


def jsonable(value: Any) -> Any:
    """A deterministic JSON form of a blackboard value."""
    if value is None or isinstance(value, bool | int | str):
        return value
    if isinstance(value, float):
        return round(value, TIME_DIGITS)
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return jsonable(tolist())
    if type(value).__str__ is not object.__str__:
        return str(value)
    if dataclasses.is_dataclass(value):
        return {f.name: jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    return f"<{type(value).__name__}>"


def without_wall_time(text: str) -> str:
    """A JSON Lines trace without its ``wall_ms`` fields (what repeats for a seed)."""
    out = []
    for line in text.splitlines():
        rec = json.loads(line)
        rec.pop("wall_ms", None)
        out.append(json.dumps(rec))
    return "\n".join(out) + ("\n" if out else "")


def read_trace(path: str) -> list[dict[str, Any]]:
    """The records of a JSON Lines trace file."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]
