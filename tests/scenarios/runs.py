"""Running a scenario's tree file with its trace: the result and what each skill said."""

from __future__ import annotations

import json
from pathlib import Path

from acfbt.trees.executor import RunResult, run_tree
from acfbt.trees.loader import load_tree

LIBRARY = Path(__file__).resolve().parents[2] / "acfbt" / "trees" / "library"


def run_traced(pool, path: Path, text: str, seed: int, sim_time: float) -> tuple[RunResult, list]:
    """Write ``text`` to ``path``, run that tree on ``seed`` for up to ``sim_time`` simulated
    seconds with a trace, and return the result and the trace's node records, in order."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    spec = load_tree(path)
    trace = path.with_suffix(".trace.jsonl")
    episode = pool.get(spec.task, spec.perception, seed)
    result = run_tree(spec, episode, sim_time, seed=seed, trace=trace)
    return result, trace_nodes(trace.read_text())


def run_library_rule(
    pool,
    tmp_path: Path,
    tree: str,
    rule: str,
    cut: str,
    rule_on: bool,
    seed: int,
    sim_time: float,
    edits: tuple[tuple[str, str], ...] = (),
) -> tuple[RunResult, list]:
    """The library tree ``tree`` (its ``include`` of common.yaml read from the package),
    with its rule (the text ``rule``, which it must hold) or with ``cut`` in its place, and
    the further ``edits`` (old, new): run on ``seed`` as :func:`run_traced` does."""
    text = (LIBRARY / tree).read_text()
    assert rule in text, f"{tree} no longer holds {rule!r}"
    if not rule_on:
        text = text.replace(rule, cut)
    for old, new in (*edits, ("include: [common.yaml]", "include: [acfbt:common.yaml]")):
        text = text.replace(old, new)
    path = tmp_path / ("with" if rule_on else "without") / tree
    return run_traced(pool, path, text, seed, sim_time)


def trace_nodes(text: str) -> list[dict]:
    """The node records of a trace's JSON lines, in order."""
    return [n for line in text.splitlines() for n in json.loads(line).get("nodes", [])]


def last_records(nodes: list) -> dict[str, dict]:
    """Each node path's last record that is not a halt (``INVALID``), by path."""
    return {n["path"]: n for n in nodes if n["status"] != "INVALID"}


def ended(nodes: list, skill: str) -> list[str]:
    """The feedback of every ``skill`` leaf that ended (succeeded or failed), in order."""
    return [
        n["feedback"]
        for n in nodes
        if n["status"] in ("SUCCESS", "FAILURE") and n["path"].rsplit("/", 1)[-1].startswith(skill)
    ]
