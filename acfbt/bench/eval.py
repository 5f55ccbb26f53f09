"""``acfbt bench eval``: evaluation trials per minute with 1 and 2 local workers.

Measured on a real library tree with the real episode factory, worker start-up and env
builds included as in a real run, and also from the trials' own wall times (the rate a long
run approaches once every worker has built its env); skipped with a reason when either is
missing. Side by side, the reference: how much more of a plain CPU-bound Python loop the
same number of processes get through (what the machine's cores give perfectly parallel
work, the ceiling for the evaluation's ratio).
"""

from __future__ import annotations

import importlib.util
import multiprocessing as mp
import tempfile
import time
from pathlib import Path
from typing import Any

from acfbt.errors import UserError
from acfbt.run.runner import evaluate
from acfbt.run.suite import library_dir, plan_trials, tree_rows
from acfbt.run.trial import DEFAULT_PROVIDER_FN, DEFAULT_TRIAL_FN

BENCH_TREE = "grasp_bottle.yaml"


def bench_eval_workers(
    trials: int = 12,
    *,
    tree: str | Path | None = None,
    trial_fn: str = DEFAULT_TRIAL_FN,
    provider_fn: str = DEFAULT_PROVIDER_FN,
    workers: tuple[int, ...] = (1, 2),
    reference_units: int = 8,
) -> dict[str, Any]:
    """Trials per minute of ``trials`` trials with each worker count, and their ratio next
    to the CPU reference's (:func:`cpu_scaling_reference` with ``reference_units``)."""
    path = Path(tree) if tree is not None else library_dir() / BENCH_TREE
    if not path.is_file():
        return {"skipped": f"no tree {path}"}
    if tree is None and importlib.util.find_spec("acfbt.run.episode_factory") is None:
        return {"skipped": "no episode factory (acfbt.run.episode_factory)"}
    try:
        rows = tree_rows([path], trials=trials)
    except UserError as exc:
        return {"skipped": f"{path}: {exc}"}
    plan = plan_trials(rows, seed=0)
    out: dict[str, Any] = {"tree": path.name, "trials": trials}
    with tempfile.TemporaryDirectory(prefix="acfbt-bench-eval-") as tmp:
        for k in workers:
            start = time.perf_counter()
            try:
                records = evaluate(
                    plan,
                    workers=k,
                    out=Path(tmp) / f"w{k}.jsonl",
                    trial_fn=trial_fn,
                    provider_fn=provider_fn,
                )
            except UserError as exc:
                return {"skipped": str(exc)}
            elapsed = time.perf_counter() - start
            errors = [r for r in records if r.status == "ERROR"]
            if len(errors) == len(records):
                return {"skipped": f"every trial failed with an error: {errors[0].error}"}
            out[f"trials_per_min_{k}w"] = 60.0 * len(records) / elapsed
            # the same run without worker start-up: k workers each busy for their trials'
            # wall time (what a long run approaches once every worker has built its env; the
            # env's build takes the renderer's first picture, so no trial carries it)
            busy_s = max(sum(r.wall_time for r in records) / k, 1e-9)
            out[f"trials_per_min_{k}w_after_startup"] = 60.0 * len(records) / busy_s
            out[f"wall_s_{k}w"] = elapsed
            out[f"errors_{k}w"] = len(errors)
            out[f"success_rate_{k}w"] = sum(r.task_success for r in records) / len(records)
    if len(workers) >= 2:
        a, b = workers[0], workers[-1]
        out[f"ratio_{b}w_over_{a}w"] = out[f"trials_per_min_{b}w"] / out[f"trials_per_min_{a}w"]
        out[f"ratio_{b}w_over_{a}w_after_startup"] = (
            out[f"trials_per_min_{b}w_after_startup"] / out[f"trials_per_min_{a}w_after_startup"]
        )
        reference = cpu_scaling_reference((a, b), units=reference_units)
        out[f"reference_cpu_ratio_{b}p_over_{a}p"] = reference[f"ratio_{b}p_over_{a}p"]
        out["eval_ratio_over_reference"] = (
            out[f"ratio_{b}w_over_{a}w"] / reference[f"ratio_{b}p_over_{a}p"]
        )
    return out


def _spin(units: int) -> int:
    """A fixed amount of pure-Python arithmetic (one process' share of the reference)."""
    total = 0
    for i in range(units * 1_000_000):
        total += i * i % 7
    return total


def cpu_scaling_reference(workers: tuple[int, ...] = (1, 2), units: int = 8) -> dict[str, Any]:
    """Units of :func:`_spin` per second with each number of "spawn" processes, each doing
    ``units``, and the ratio of the last count over the first."""
    ctx = mp.get_context("spawn")
    out: dict[str, Any] = {}
    for k in workers:
        with ctx.Pool(k) as pool:
            pool.map(_spin, [0] * k)  # start-up outside the timing
            start = time.perf_counter()
            pool.map(_spin, [units] * k)
            out[f"units_per_s_{k}p"] = k * units / (time.perf_counter() - start)
    a, b = workers[0], workers[-1]
    out[f"ratio_{b}p_over_{a}p"] = out[f"units_per_s_{b}p"] / out[f"units_per_s_{a}p"]
    return out
