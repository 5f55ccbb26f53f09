"""``evaluate``: plan, resume, run on a backend and record every trial of an evaluation."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

from acfbt.errors import UserError
from acfbt.run.backends import check_backend, make_backend
from acfbt.run.results import ResultsWriter, TrialRecord, keep_latest, read_results
from acfbt.run.suite import Trial
from acfbt.run.trial import DEFAULT_PROVIDER_FN, DEFAULT_TRIAL_FN, resolve, stamp


def evaluate(
    trials: Iterable[Trial],
    *,
    workers: int = 1,
    backend: str = "local",
    ray_address: str | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    trial_fn: str = DEFAULT_TRIAL_FN,
    provider_fn: str = DEFAULT_PROVIDER_FN,
    on_record: Callable[[TrialRecord], None] | None = None,
    on_resumed: Callable[[list[TrialRecord]], None] | None = None,
) -> list[TrialRecord]:
    """Run every trial not already in ``out`` (with ``resume``) and return all records of
    the planned trials, old and new. Each finished trial is appended to ``out`` at once.

    Without ``resume`` an existing non-empty ``out`` is an error; with it the trials keyed
    (tree, perception, seed) already there are skipped, unless their latest record is a
    CRASH (the worker died), which is run again. Every new record carries the commit and
    the machine that ran it (:mod:`acfbt.provenance`). ``on_resumed`` gets those old
    records once before the run, ``on_record`` each new one as it is written.
    """
    plan = list(dict.fromkeys(trials))  # drop duplicates, keep order
    check_backend(backend)
    if workers < 1:
        raise UserError(f"--workers must be >= 1, got {workers}")
    resolve(trial_fn)  # a wrong name fails here, once, not in every worker
    existing: list[TrialRecord] = []
    if out is not None:
        out = Path(out)
        if resume:
            existing = read_results(out)
        elif out.exists() and out.stat().st_size > 0:
            raise UserError(
                f"{out}: results file exists and is not empty; pass --resume to continue it "
                "or --out another file"
            )
    elif resume:
        raise UserError("--resume needs --out FILE (the results file to continue)")
    planned = {t.key for t in plan}
    latest: dict[tuple[str, str, int], TrialRecord] = {}
    for r in existing:
        if r.key in planned:
            keep_latest(latest, r.key, r)
    done = {k: r for k, r in latest.items() if not r.crashed}  # crashes are run again
    todo = [t for t in plan if t.key not in done]
    if on_resumed is not None and done:
        on_resumed(list(done.values()))
    new: dict[tuple[str, str, int], TrialRecord] = {}
    if todo:
        runner = make_backend(
            backend,
            workers=min(workers, len(todo)),
            ray_address=ray_address,
            trial_fn=trial_fn,
            provider_fn=provider_fn,
        )
        writer = ResultsWriter(out) if out is not None else None
        try:
            for record in _iterate(runner.run(todo)):
                stamp(record)  # a crash's record is made here, not in the worker
                if writer is not None:
                    writer.append(record)
                new[record.key] = record
                if on_record is not None:
                    on_record(record)
        finally:
            if writer is not None:
                writer.close()
    return [done.get(t.key) or new[t.key] for t in plan if t.key in done or t.key in new]


def _iterate(records: Iterator[TrialRecord]) -> Iterator[TrialRecord]:
    """Iterate a backend's generator and close it (stopping its workers) however we leave."""
    try:
        yield from records
    finally:
        close = getattr(records, "close", None)
        if close is not None:
            close()
