#!/usr/bin/env python3
"""Do two checkouts of acfbt give the same episodes? (A refactoring must not change one.)

    python scripts/same-episodes.py run CHECKOUT OUT.json --seeds 3,4 [--trees a,b] [--perceptions oracle]
    python scripts/same-episodes.py compare BEFORE.json AFTER.json [--outcomes | --motions]

``run`` plays the paper's six library trees (or those ``--trees`` names), with oracle and
with acfnet perception (or those ``--perceptions`` names), on the given development seeds in one process of CHECKOUT's code (env reused across seeds, as an
evaluation worker does) and writes each episode's trace, status, verdict, simulated time
and ticks. ``compare`` says which episodes differ (the verdict's wording aside); it exits 1
if any does. ``--outcomes`` compares what a change of tick boundaries leaves alone (how
many control steps a tick streams, where a skill's thinking pauses the tree): each node's
SUCCESS and FAILURE in order with its feedback, the blackboard writes in order, the
simulated time, the tree's status and the verdict with its measured values.
``--motions`` compares what a change of the tree's shape leaves alone (recovery moved from
a skill's Python into the tree: a strategy that fails there is a failing node, a subtree's
parameters are entries of its own): each skill's SUCCESS in order with its feedback (which
names what ``select`` wrote), the simulated time, the tree's status and the verdict with its
measured values.
"""

from __future__ import annotations

import io
import json
import os
import sys
from pathlib import Path

MODES = ("--outcomes", "--motions")
TREES = ("grasp_mug", "grasp_bottle", "grasp_spoon", "pour", "stir", "drink_serve")


def run(
    checkout: Path,
    out: Path,
    seeds: list[int],
    trees: tuple[str, ...] = TREES,
    perceptions: tuple[str, ...] = ("oracle", "acfnet"),
) -> None:
    sys.path.insert(0, str(checkout))
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    try:
        from acfbt.run.episode_factory import EpisodePool
    except ImportError:  # checkouts from before acfbt/run/
        from acfbt.trees.episode_factory import EpisodePool
    import acfbt
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree
    from acfbt.trees.spec import PerceptionSpec

    assert Path(acfbt.__file__).resolve().is_relative_to(checkout.resolve()), acfbt.__file__
    pool = EpisodePool()
    results = {}
    try:
        for name in trees:
            spec = load_tree(checkout / "acfbt" / "trees" / "library" / f"{name}.yaml")
            for perception in perceptions:
                for seed in seeds:
                    episode = pool.get(spec.task, PerceptionSpec(perception), seed)
                    trace = io.StringIO()
                    r = run_tree(spec, episode, 120.0, seed=seed, trace=trace)
                    results[f"{name}/{perception}/{seed}"] = {
                        "status": r.status, "task_success": r.task_success, "reason": r.reason,
                        "sim_time": r.sim_time, "ticks": r.ticks,
                        "trace": _without_wall_time(trace.getvalue()),
                    }  # fmt: skip
                    print(name, perception, seed, r.status, r.task_success, r.sim_time, flush=True)
    finally:
        pool.close()
    out.write_text(json.dumps(results, indent=1))


def _without_wall_time(text: str) -> str:
    """The trace without each tick's ``wall_ms`` (the one field that does not repeat) and
    the world-model snapshots (which older checkouts do not write); the checkouts compared
    may predate ``acfbt.trees.trace.without_wall_time``."""
    out = []
    for line in text.splitlines():
        rec = json.loads(line)
        rec.pop("wall_ms", None)
        rec.pop("world", None)
        rec.pop("tree", None)  # the tree file's path: another checkout's
        rec.pop("metrics", None)  # the evaluator's measures (older checkouts write none)
        rec.pop("goal", None)  # each goal predicate's value (older checkouts write none)
        if rec.get("event") == "end":
            rec.pop("reason", None)  # the verdict's wording, not the episode
        out.append(json.dumps(rec))
    return "\n".join(out) + ("\n" if out else "")


def _episode(result: dict) -> dict:
    """What decides an episode: all but the verdict's wording (``reason``)."""
    trace = _without_wall_time(result.get("trace", ""))
    return {**{k: v for k, v in result.items() if k != "reason"}, "trace": trace}


def compare(before: Path, after: Path, mode: str = "") -> int:
    """Print the episodes that differ and a count; 1 if any does. ``mode``: ``--outcomes``
    compares only what a change of tick boundaries leaves alone, ``--motions`` only what a
    change of the tree's shape does."""
    key = {"--outcomes": _outcomes, "--motions": _motions}.get(mode, _episode)
    a = {k: key(v) for k, v in json.loads(before.read_text()).items()}
    b = {k: key(v) for k, v in json.loads(after.read_text()).items()}
    differ = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
    for k in differ:
        print(f"differs: {k}")
    what = {
        "--outcomes": "with the same outcomes (node results and feedback, blackboard writes, "
        "simulated time, status, verdict and its measures)",
        "--motions": "with the same motions (each skill's success and feedback in order, "
        "simulated time, status, verdict and its measures)",
    }.get(mode, "identical (trace byte for byte, verdict)")
    print(f"{len(a) - len(differ)} of {len(a)} episodes {what}")
    return 1 if differ else 0


def _outcomes(result: dict) -> dict:
    """What an episode did, whatever its tick boundaries (see ``--outcomes``)."""
    ends, writes = [], []
    for line in result.get("trace", "").splitlines():
        rec = json.loads(line)
        for node in rec.get("nodes", []):
            if node["status"] in ("SUCCESS", "FAILURE"):
                ends.append((node["path"], node["status"], node["feedback"]))
        writes += [(k, json.dumps(v)) for k, v in rec.get("blackboard", {}).items()]
    keep = ("status", "task_success", "reason", "sim_time")
    return {**{k: result.get(k) for k in keep}, "ends": ends, "writes": writes}


def _motions(result: dict) -> dict:
    """What an episode's skills did, whatever the tree's shape (see ``--motions``)."""
    ends, paths = [], set()
    for line in result.get("trace", "").splitlines():
        for node in json.loads(line).get("nodes", []):
            paths.add(node["path"])
            if node["status"] == "SUCCESS":
                ends.append((node["path"], node["feedback"]))
    inner = {path.rsplit("/", 1)[0] for path in paths}  # a node with children
    skills: list[tuple[str, str]] = []
    for path, feedback in ends:
        leaf = (path.rsplit("/", 1)[-1].split("[")[0], feedback)
        if path not in inner and (not skills or skills[-1] != leaf):  # a condition once
            skills.append(leaf)
    keep = ("status", "task_success", "reason", "sim_time")
    return {**{k: result.get(k) for k in keep}, "skills": skills}


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "run":
        seeds = [0, 1]
        if "--seeds" in sys.argv:
            seeds = [int(s) for s in sys.argv[sys.argv.index("--seeds") + 1].split(",")]
        trees, perceptions = TREES, ("oracle", "acfnet")
        if "--trees" in sys.argv:
            trees = tuple(sys.argv[sys.argv.index("--trees") + 1].split(","))
        if "--perceptions" in sys.argv:
            perceptions = tuple(sys.argv[sys.argv.index("--perceptions") + 1].split(","))
        run(Path(sys.argv[2]), Path(sys.argv[3]), seeds, trees, perceptions)
    elif len(sys.argv) == 5 and sys.argv[1] == "compare" and sys.argv[4] in MODES:
        sys.exit(compare(Path(sys.argv[2]), Path(sys.argv[3]), sys.argv[4]))
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(Path(sys.argv[2]), Path(sys.argv[3])))
    else:
        sys.exit(__doc__)
