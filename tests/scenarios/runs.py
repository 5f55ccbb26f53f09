"""Running a scenario's tree file with its trace: the result and what each skill said."""

from __future__ import annotations

import json
from pathlib import Path

from acfbt.trees.executor import RunResult, run_tree
from acfbt.trees.loader import load_tree


def run_traced(pool, path: Path, text: str, seed: int, sim_time: float) -> tuple[RunResult, list]:
    """Write ``text`` to ``path``, run that tree on ``seed`` for up to ``sim_time`` simulated
    seconds with a trace, and return the result and the trace's node records, in order."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    spec = load_tree(path)
    trace = path.with_suffix(".trace.jsonl")
    episode = pool.get(spec.task, spec.perception, seed)
    result = run_tree(spec, episode, sim_time, seed=seed, trace=trace)
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    return result, [n for e in events for n in e.get("nodes", [])]


def ended(nodes: list, skill: str) -> list[str]:
    """The feedback of every ``skill`` leaf that ended (succeeded or failed), in order."""
    return [
        n["feedback"]
        for n in nodes
        if n["status"] in ("SUCCESS", "FAILURE") and n["path"].rsplit("/", 1)[-1].startswith(skill)
    ]
