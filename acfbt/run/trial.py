"""One trial in a worker: the per-trial function, the episode providers that let a worker
reuse its env, and the records of finished, failed and crashed trials.

A worker process builds one :class:`WorkerContext` and keeps it for all its trials: the
loaded tree specs and the episode provider (the factory's ``EpisodePool`` when it offers
one, so the ManiSkill env is built once per worker, not once per trial). The trial function
is named by a dotted path (``module:function``) so it pickles under "spawn" and tests can
hand in their own.
"""

from __future__ import annotations

import importlib
import io
import json
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from acfbt import provenance
from acfbt.errors import UserError
from acfbt.run.results import TrialRecord
from acfbt.run.suite import Trial

if TYPE_CHECKING:
    from acfbt.trees.episode import Episode
    from acfbt.trees.executor import RunResult
    from acfbt.trees.spec import PerceptionSpec, TaskSpec, TreeSpec

DEFAULT_TRIAL_FN = "acfbt.run.trial:run_trial"
DEFAULT_PROVIDER_FN = "acfbt.run.trial:default_provider"
VIDEO_EVERY = 5

TrialFn = Callable[[Trial, "WorkerContext"], TrialRecord]


@runtime_checkable
class EpisodeProvider(Protocol):
    """Hands a worker a reset episode per trial; may reuse one env across trials.

    Optional methods, used when present: ``release(episode)`` after every trial (the default
    for providers without it: the episode is left open, the provider owns it) and ``close()``
    when the worker ends.
    """

    def get(self, task_spec: TaskSpec, perception_spec: PerceptionSpec, seed: int) -> Episode:
        """An episode of ``task_spec`` reset with ``seed``, perceiving with ``perception_spec``."""


class FactoryProvider:
    """The fallback: one ``make_episode`` call per trial, the episode closed after it."""

    def __init__(self, factory: Callable[[Any, Any, int], Episode]) -> None:
        self.factory = factory

    def get(self, task_spec: TaskSpec, perception_spec: PerceptionSpec, seed: int) -> Episode:
        return self.factory(task_spec, perception_spec, seed)

    def release(self, episode: Episode) -> None:
        episode.close()

    def close(self) -> None:
        pass


def default_provider() -> EpisodeProvider:
    """``acfbt.run.episode_factory.EpisodePool()`` when the factory defines it (env reuse),
    else a :class:`FactoryProvider` around its ``make_episode``."""
    from acfbt.trees.episode import FACTORY_MODULE, default_factory

    factory = default_factory()  # UserError when the factory module is missing
    module = importlib.import_module(FACTORY_MODULE)
    pool = getattr(module, "EpisodePool", None)
    if pool is not None:
        return pool()
    return FactoryProvider(factory)


def resolve(name: str) -> Callable[..., Any]:
    """The callable named ``package.module:function`` (or ``package.module.function``)."""
    module, sep, attr = name.partition(":")
    if not sep:
        module, _, attr = name.rpartition(".")
    if not module or not attr:
        raise UserError(f"not a dotted function name: {name!r} (expected module:function)")
    try:
        fn = getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as exc:
        raise UserError(f"cannot import {name!r}: {exc}") from None
    if not callable(fn):
        raise UserError(f"{name!r} is not callable")
    return fn


class WorkerContext:
    """What a worker keeps across its trials: loaded specs and the episode provider."""

    def __init__(self, provider_fn: str = DEFAULT_PROVIDER_FN) -> None:
        self.provider_fn = provider_fn
        self._provider: EpisodeProvider | None = None
        self._specs: dict[str, TreeSpec] = {}
        self.trials = 0

    @property
    def provider(self) -> EpisodeProvider:
        if self._provider is None:
            self._provider = resolve(self.provider_fn)()
        return self._provider

    def spec(self, tree: str) -> TreeSpec:
        if tree not in self._specs:
            from acfbt.trees.loader import load_tree

            self._specs[tree] = load_tree(tree)
        return self._specs[tree]

    def release(self, episode: Episode) -> None:
        release = getattr(self._provider, "release", None)
        if callable(release):
            release(episode)

    def close(self) -> None:
        close = getattr(self._provider, "close", None)
        if callable(close):
            close()
        self._provider = None


def run_trial(trial: Trial, worker: WorkerContext) -> TrialRecord:
    """Run one trial: the tree on a reset episode of its task, traced in memory for the
    failure reason; a video of a failed trial is kept when ``trial.video_dir`` is set."""
    from acfbt.trees.executor import run_tree
    from acfbt.trees.spec import PerceptionSpec

    spec = worker.spec(trial.tree)
    if spec.task is None:
        raise UserError(f"{trial.tree}: the tree has no 'task:' to run on")
    perception = (
        PerceptionSpec(name=trial.perception_override)
        if trial.perception_override is not None
        else spec.perception
    )
    episode = worker.provider.get(spec.task, perception, trial.seed)
    trace = io.StringIO()
    video = writer = None
    try:
        on_tick = None
        if trial.video_dir is not None:
            from acfbt.trees.video import VideoRecorder

            video = Path(trial.video_dir) / f"{_slug(trial.row)}_seed{trial.seed}.mp4"
            writer = VideoRecorder(video, episode, every=VIDEO_EVERY)
            on_tick = writer.on_tick
        try:
            result = run_tree(
                spec,
                episode,
                trial.max_sim_time or spec.task.max_sim_time(),
                seed=trial.seed,
                trace=trace,
                on_tick=on_tick,
            )
        finally:
            if writer is not None:
                writer.close()
    finally:
        worker.release(episode)
    record = record_of(trial, result, trace.getvalue())
    if video is not None:
        from acfbt.trees.video import timing_path

        if record.task_success or not video.exists():
            video.unlink(missing_ok=True)
            timing_path(video).unlink(missing_ok=True)
        else:  # a failure: its video, its trace and its run report are kept
            from acfbt.trees.run_report import write_run_report

            record.video = str(video)
            kept = video.with_suffix(".trace.jsonl")
            kept.write_text(trace.getvalue(), encoding="utf-8")
            record.report = str(write_run_report(spec, kept, video.with_suffix(".html"), video))
    return record


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in text).strip("_") or "row"


def record_of(trial: Trial, result: RunResult, trace_text: str = "") -> TrialRecord:
    """The record of a finished run."""
    return TrialRecord(
        row=trial.row,
        tree=trial.tree,
        seed=trial.seed,
        perception=trial.perception,
        status=result.status,
        task_success=bool(result.task_success),
        reason=result.reason,
        failure_reason=None if result.task_success else failure_reason(result, trace_text),
        sim_time=result.sim_time,
        wall_time=result.wall_time,
        ticks=result.ticks,
        error=result.error,
        goal=result.goal,
    )


def failure_reason(result: RunResult, trace_text: str = "") -> str:
    """Why a run counts as failed.

    Tree FAILURE: ``"<path>: <feedback>"`` of the last leaf (a skill, not a retry or a
    sequence, whose "final failure" says nothing) that failed, from the trace; tree SUCCESS
    with the goal saying no: ``"evaluator: <the failing predicates' lines>"``;
    TIMEOUT: ``"timeout: <deepest running node>"``; an executor error: ``"error: <error>"``.
    """
    if result.error:
        return f"error: {result.error}"
    if result.status == "SUCCESS":
        failing = [g["text"] for g in result.goal or () if not g.get("ok")]
        return f"evaluator: {'; '.join(failing) or result.reason}"
    records = [json.loads(line) for line in trace_text.splitlines() if line.strip()]
    if result.status == "FAILURE":
        paths = {n["path"] for rec in records for n in rec.get("nodes", ())}
        parents = {p.rsplit("/", 1)[0] for p in paths if "/" in p}
        failed = [
            n for rec in records for n in rec.get("nodes", ()) if n.get("status") == "FAILURE"
        ]
        leaves = [n for n in failed if n["path"] not in parents]
        for node in reversed(leaves or failed):
            feedback = node.get("feedback") or ""
            return f"{node['path']}: {feedback}" if feedback else node["path"]
        return f"tree failed: {result.reason}" if result.reason else "tree failed"
    if result.status == "TIMEOUT":
        status: dict[str, str] = {}
        for rec in records:
            if rec.get("event") == "halt":
                break
            for n in rec.get("nodes", ()):
                status[n["path"]] = n["status"]
        running = [p for p, s in status.items() if s == "RUNNING"]
        if running:
            return f"timeout: {max(running, key=lambda p: (p.count('/'), len(p)))}"
        return "timeout"
    return f"{result.status.lower()}: {result.reason}"


def error_record(trial: Trial, error: str, failure: str) -> TrialRecord:
    """The record of a trial that raised or killed its worker."""
    return TrialRecord(
        row=trial.row,
        tree=trial.tree,
        seed=trial.seed,
        perception=trial.perception,
        status="ERROR",
        task_success=False,
        reason="",
        failure_reason=failure,
        sim_time=0.0,
        wall_time=0.0,
        ticks=0,
        error=error,
    )


def stamp(record: TrialRecord) -> TrialRecord:
    """Fill in the commit and the machine of this process where the record has none."""
    if record.commit is None:
        record.commit = provenance.commit()
    if record.machine is None:
        record.machine = dict(provenance.machine())
    return record


def execute(trial_fn: str | TrialFn, trial: Trial, worker: WorkerContext) -> TrialRecord:
    """Run ``trial`` with ``trial_fn`` in this process (a worker: a Ray actor may run on
    another machine, whose commit and CPU the record then carries); an exception becomes
    an ERROR record."""
    try:
        fn = resolve(trial_fn) if isinstance(trial_fn, str) else trial_fn
        return stamp(fn(trial, worker))
    except Exception as exc:  # one bad trial must not stop the run
        tb = traceback.format_exc(limit=8)
        return stamp(
            error_record(
                trial,
                f"{type(exc).__name__}: {exc} (seed {trial.seed})\n{tb}",
                f"error: {type(exc).__name__}: {exc}",
            )
        )
