"""The results file: one JSON object per finished trial (JSON Lines), appended and synced at
once, so a crash loses nothing and ``--resume`` runs only what is missing.

A torn last line (a crash mid-write) is ignored with a warning and its trial redone; any
other malformed line is an error naming ``file:line``.
"""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from acfbt.errors import UserError

CRASH = "CRASH"
"""The status of a trial whose worker process died."""


def in_library(tree: Path) -> bool:
    """Whether ``tree`` is a tree of the package's library (wherever that checkout lay)."""
    return tree.parent.name == "library" and tree.parent.parent.name == "trees"


def shown_tree(tree: Path) -> str:
    """A tree as a command run from the checkout's root names it, wherever the checkout
    lay: a library tree by its place in the package, an example's by its place under
    ``examples/``, any other as recorded."""
    if in_library(tree):
        return f"acfbt/trees/library/{tree.name}"
    if "examples" in tree.parts:
        last = len(tree.parts) - 1 - tree.parts[::-1].index("examples")
        return Path(*tree.parts[last:]).as_posix()
    return str(tree)


def trial_key(tree: str, perception: str, seed: int) -> tuple[str, str, int]:
    """Which trial a record is of: its tree as :func:`shown_tree` names it (a library tree or
    an example is the same trial in any checkout, so ``--resume`` continues a file begun in
    another clone), the perception and the seed."""
    return (shown_tree(Path(tree)), perception, seed)


@dataclass
class TrialRecord:
    """One finished trial.

    ``status``: the tree's SUCCESS / FAILURE / TIMEOUT; ERROR when the trial raised (a
    fault of the code, counted as a failed trial); CRASH when its worker died (a signal, out
    of memory): not a task outcome, so it is kept out of the success rate, shown apart, and
    run again by ``--resume``. ``error`` says what happened. ``reason``: the task
    evaluator's; ``failure_reason``: why the trial counts as failed (None on success), e.g.
    ``"root/grasp: no grasp found"``, ``"evaluator: object dropped"``, ``"timeout: root/pour"``,
    ``"crash: worker died (killed by signal 11 (SIGSEGV))"``. ``commit`` and ``machine``:
    the code and the machine that produced the record (:mod:`acfbt.provenance`). ``video``
    and ``report``: a failed trial's mp4 and HTML run report, where ``--videos-of-failures``
    kept them. ``goal``: each goal predicate's value (``predicate``, ``ok``, ``text``,
    ``value``).
    """

    row: str
    tree: str
    seed: int
    perception: str
    status: str
    task_success: bool
    reason: str
    failure_reason: str | None
    sim_time: float
    wall_time: float
    ticks: int
    error: str | None = None
    video: str | None = None
    report: str | None = None
    commit: str | None = None
    machine: dict[str, Any] | None = None
    goal: list[dict[str, Any]] | None = None

    @property
    def crashed(self) -> bool:
        """The worker died: no task outcome (kept out of rates, rerun by ``--resume``)."""
        return self.status == CRASH

    @property
    def key(self) -> tuple[str, str, int]:
        return trial_key(self.tree, self.perception, self.seed)

    def to_json(self) -> dict[str, Any]:
        out = asdict(self)
        for optional in ("video", "report", "commit", "machine", "goal"):
            if out[optional] is None:
                del out[optional]
        return out

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> TrialRecord:
        names = {f.name for f in fields(cls)}
        missing = {"tree", "seed", "perception", "status", "task_success"} - set(data)
        if missing:
            raise ValueError(f"missing {', '.join(sorted(missing))}")
        kwargs = {k: v for k, v in data.items() if k in names}
        kwargs.setdefault("row", "")
        kwargs.setdefault("reason", "")
        kwargs.setdefault("failure_reason", None)
        for k in ("sim_time", "wall_time"):
            kwargs[k] = float(kwargs.get(k, 0.0))
        kwargs["ticks"] = int(kwargs.get("ticks", 0))
        kwargs["seed"] = int(kwargs["seed"])
        kwargs["task_success"] = bool(kwargs["task_success"])
        return cls(**kwargs)


def keep_latest(latest: dict[Any, TrialRecord], key: Any, record: TrialRecord) -> bool:
    """Put ``record`` into ``latest`` under ``key`` by the records' one rule: a later record
    of a trial replaces an earlier one (a crash that ``--resume`` ran again), except that a
    crash never hides an outcome. True when it replaced an outcome (a second outcome)."""
    before = latest.get(key)
    if before is not None and not before.crashed and record.crashed:
        return False
    latest[key] = record
    return before is not None and not before.crashed


def scan_results(path: str | Path) -> tuple[list[TrialRecord], list[str], list[str]]:
    """The complete records of a results file, with what was wrong: ``(records, errors,
    warnings)``, each message starting ``FILE:LINE:``. A torn last line (a killed run's
    partial write) is a warning; a missing file or any other malformed line an error. The
    records are every line that parsed, so a bad line loses nothing else."""
    path = Path(path)
    if not path.exists():
        return [], [f"{path}: no such results file"], []
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        return [], [f"{path}: cannot read results: {exc}"], []
    lines = text.split("\n")
    # the last element is "" when the file ends in a newline (a complete last record)
    torn_possible = not text.endswith("\n")
    records: list[TrialRecord] = []
    errors: list[str] = []
    torn: list[str] = []
    last = max((i for i, line in enumerate(lines) if line.strip()), default=-1)
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
            if not isinstance(data, dict):
                raise ValueError("not a JSON object")
            records.append(TrialRecord.from_json(data))
        except (ValueError, TypeError) as exc:
            if i == last and torn_possible and isinstance(exc, json.JSONDecodeError):
                torn.append(
                    f"{path}:{i + 1}: ignoring a truncated last line (an interrupted write)"
                )
                continue
            errors.append(f"{path}:{i + 1}: malformed result line: {exc}")
    return records, errors, torn


def read_results(path: str | Path) -> list[TrialRecord]:
    """The records of a results file ([] when it does not exist); a torn last line is
    ignored with a warning (its trial is run again), any other malformed line an error."""
    path = Path(path)
    if not path.exists():
        return []
    records, errors, torn = scan_results(path)
    if errors:
        raise UserError(errors[0])
    for message in torn:
        warnings.warn(f"{message}; its trial will be run again", stacklevel=2)
    return records


class ResultsWriter:
    """Appends records to a JSON Lines file, each flushed and fsynced before returning."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._repair_tail()
        self._f = self.path.open("a", encoding="utf-8")

    def _repair_tail(self) -> None:
        """Drop a torn last line so the next record starts on a line of its own."""
        if not self.path.exists():
            return
        with self.path.open("rb+") as f:
            data = f.read()
            if not data or data.endswith(b"\n"):
                return
            cut = data.rfind(b"\n") + 1
            try:
                json.loads(data[cut:])
            except ValueError:
                f.truncate(cut)  # torn: read_results ignored it, the trial is redone
            else:
                f.write(b"\n")  # a complete record missing its newline

    def append(self, record: TrialRecord) -> None:
        self._f.write(json.dumps(record.to_json()) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        self._f.close()

    def __enter__(self) -> ResultsWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
