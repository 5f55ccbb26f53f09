"""``acfbt bench [NAME...] [--json]``: measured figures of each part, ratios side by side.

The benchmarks live here, one module each, beside nothing they measure.

Each benchmark is a function returning a flat dict of figures, measured in this run. Where
several are asked for, each runs in a fresh process of its own (:func:`run_isolated`), so
no benchmark measures in a process another has warmed (caches, compiled shaders, a torch
thread pool) or filled (memory), and a benchmark's figures are those it gives alone.
"""

from __future__ import annotations

import importlib
import json
import platform
import subprocess
import sys
import time

import typer
from rich.console import Console
from rich.table import Table

from acfbt.errors import UserError

BENCHMARKS: dict[str, tuple[str, str]] = {
    "sim": (
        "acfbt.bench.sim:bench_sim",
        "physics steps/s with 0 and 100 particles, render ms, cluttered reset ms",
    ),
    "tree": (
        "acfbt.bench.tree:bench_tree",
        "tree machinery overhead per tick vs a hand-built py_trees tree; drink-serve tick "
        "wall time p50/p99",
    ),
    "validate": (
        "acfbt.bench.validate:bench_validate_library",
        "validation time of the whole tree library",
    ),
    "planning": (
        "acfbt.bench.planning:bench_planning",
        "planning and toppra milliseconds per motion",
    ),
    "perception": (
        "acfbt.bench.perception:bench_perception",
        "ACF network inference milliseconds per frame",
    ),
    "episode": (
        "acfbt.bench.episode:bench_episode",
        "drink serve on fixed development seeds: simulated time per skill, wall time against "
        "the physics floor, its tail, IK solves, tick wall time, start-up, pour ratio",
    ),
    "contact": (
        "acfbt.bench.contact:bench_contact",
        "the episode benchmark's drink serves with the particles' contact offset at "
        "ManiSkill's 0.02 and smaller: outcome and physics wall time side by side",
    ),
    "pour": (
        "acfbt.bench.pour_speed:bench_pour_speed",
        "a pour's spill and ratio against its tilt and return speeds, and the flow-stop "
        "hold (pour task, oracle, development seeds 0-9)",
    ),
    "tasks": (
        "acfbt.bench.tasks:bench_tasks",
        "simulated and wall seconds per episode of each paper task; wall seconds a "
        "real-time video adds per simulated second",
    ),
    "phases": (
        "acfbt.bench.phases:bench_phases",
        "a drink serve's simulated and wall seconds per skill phase (where the time goes)",
    ),
    "report": (
        "acfbt.bench.report:bench_report",
        "a drink serve's run report: load time in headless Chromium, size with its video",
    ),
    "eval": (
        "acfbt.bench.eval:bench_eval_workers",
        "evaluation trials per minute with 1 and 2 workers",
    ),
}

bench_app = typer.Typer(
    help="Run benchmarks and print measured figures.", invoke_without_command=True
)


def run_benchmark(name: str) -> dict:
    if name not in BENCHMARKS:
        raise UserError(f"unknown benchmark {name!r}; known: {', '.join(BENCHMARKS)}")
    target, _ = BENCHMARKS[name]
    module, func = target.split(":")
    try:
        fn = getattr(importlib.import_module(module), func)
    except (ModuleNotFoundError, AttributeError) as exc:
        return {"skipped": f"not available: {exc}"}
    start = time.perf_counter()
    result = fn()
    result["bench_wall_s"] = time.perf_counter() - start
    return result


def run_isolated(name: str) -> dict:
    """``run_benchmark(name)`` in a fresh ``python -m acfbt bench NAME --json`` process."""
    command = [sys.executable, "-m", "acfbt", "bench", name, "--json"]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    try:
        return json.loads(done.stdout)[name]
    except (ValueError, KeyError):
        tail = done.stderr.strip().splitlines()[-1:] or [f"exit {done.returncode}"]
        return {"error": f"the benchmark's process failed: {tail[0]}"}


def bench(
    names: list[str] = typer.Argument(
        None, help=f"benchmarks to run (default all): {', '.join(BENCHMARKS)}"
    ),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object"),
) -> None:
    """Run the named benchmarks (all by default) and print their measured figures."""
    selected = names or list(BENCHMARKS)
    for n in selected:
        if n not in BENCHMARKS:
            raise UserError(f"unknown benchmark {n!r}; known: {', '.join(BENCHMARKS)}")
    from acfbt import provenance

    results = {
        "machine": f"{platform.node()} {platform.processor() or platform.machine()}",
        "date": time.strftime("%Y-%m-%d"),
        "commit": provenance.commit(),
    }
    console = Console(stderr=as_json)
    for n in selected:
        console.print(f"[bold]bench {n}[/bold]: {BENCHMARKS[n][1]}")
        results[n] = run_isolated(n) if len(selected) > 1 else run_benchmark(n)
        if not as_json:
            table = Table("figure", "value")
            for k, v in results[n].items():
                table.add_row(k, f"{v:.3f}" if isinstance(v, float) else str(v))
            console.print(table)
    if as_json:
        print(json.dumps(results, indent=2, default=str))
