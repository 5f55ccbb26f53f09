"""Where trials run: ``local`` worker processes or ``ray`` actors.

Both run the same trial function in long-lived workers (each keeps its env across trials
through its :class:`~acfbt.run.trial.WorkerContext`) and yield records as
trials finish. A trial that kills its worker (a simulator segfault, the kernel's
out-of-memory killer) is recorded as a CRASH with its cause and seed, the worker is replaced,
and the run goes on; ``--resume`` runs crashed trials again.

Local: "spawn" processes, one duplex pipe each. The parent hands a worker one trial at a
time, so it always knows which trial a dead worker was running; pipe sends are synchronous,
so a worker that dies right after answering loses nothing.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import sys
from collections import deque
from collections.abc import Iterator
from multiprocessing.connection import Connection, wait
from typing import Any

from acfbt.errors import UserError
from acfbt.run.results import CRASH, TrialRecord
from acfbt.run.suite import Trial
from acfbt.run.trial import (
    DEFAULT_PROVIDER_FN,
    DEFAULT_TRIAL_FN,
    WorkerContext,
    error_record,
    execute,
)
from acfbt.threads import BLAS_THREADS, single_threaded_blas

BACKENDS = ("local", "ray")
STOP_TIMEOUT = 10.0
"""Seconds a worker gets to close its env at the end before it is terminated."""


def check_backend(name: str) -> None:
    if name not in BACKENDS:
        raise UserError(f"unknown backend {name!r}; known: {', '.join(BACKENDS)}")


def make_backend(
    name: str,
    *,
    workers: int = 1,
    ray_address: str | None = None,
    trial_fn: str = DEFAULT_TRIAL_FN,
    provider_fn: str = DEFAULT_PROVIDER_FN,
) -> LocalBackend | RayBackend:
    check_backend(name)
    if name == "ray":
        return RayBackend(workers, trial_fn, provider_fn, address=ray_address)
    return LocalBackend(workers, trial_fn, provider_fn)


def _death(exitcode: int | None) -> str:
    """The cause of a worker's death from its exit code, in words."""
    if exitcode is None:
        return "unknown exit"
    if exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            return f"killed by signal {-exitcode}"
        hint = "; out of memory?" if -exitcode == signal.SIGKILL else ""
        return f"killed by signal {-exitcode} ({name}{hint})"
    return f"exit code {exitcode}"


def crash_record(trial: Trial, how: str) -> TrialRecord:
    """The record of a trial whose worker died: a CRASH, not a failed task."""
    record = error_record(
        trial,
        f"worker process died ({how}) while running seed {trial.seed}",
        f"crash: worker died ({how})",
    )
    record.status = CRASH
    return record


# ---------------------------------------------------------------- local processes


THREAD_VARIABLES = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "LP_NUM_THREADS")
"""Thread pools a worker sizes to its share of the cores before its libraries start them:
OpenMP and MKL (torch) and Mesa's llvmpipe/lavapipe rasteriser threads. numpy's BLAS gets
one thread in every worker (:mod:`acfbt.threads`)."""


def worker_threads(workers: int, cores: int | None = None) -> int:
    """Threads per worker so that ``workers`` workers share the cores without
    oversubscription (each gets its share, at least one)."""
    cores = cores if cores is not None else (os.cpu_count() or 1)
    return max(1, cores // max(1, workers))


def limit_threads(threads: int) -> None:
    """Size this process's thread pools to ``threads`` (before torch or SAPIEN load; a
    value the user set in the environment is kept) and numpy's BLAS to one."""
    single_threaded_blas()
    for name in THREAD_VARIABLES:
        os.environ.setdefault(name, str(threads))


def _worker_main(conn: Connection, trial_fn: str, provider_fn: str, threads: int) -> None:
    """A worker: answer each trial received with its record until None or the pipe closes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when to stop
    limit_threads(threads)
    worker = WorkerContext(provider_fn)
    try:
        while True:
            try:
                trial = conn.recv()
            except (EOFError, OSError):
                break
            if trial is None:
                break
            record = execute(trial_fn, trial, worker)
            worker.trials += 1
            conn.send(record)
    finally:
        try:
            worker.close()
        finally:
            conn.close()


class _Proc:
    def __init__(self, ctx: Any, trial_fn: str, provider_fn: str, threads: int) -> None:
        self.conn, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(
            target=_worker_main, args=(child, trial_fn, provider_fn, threads), daemon=True
        )
        self.proc.start()
        child.close()
        self.trial: Trial | None = None
        self.unsent = False

    def send(self, trial: Trial | None) -> bool:
        try:
            self.conn.send(trial)
        except OSError:
            return False
        return True


class LocalBackend:
    """``workers`` "spawn" processes on this machine."""

    def __init__(
        self,
        workers: int = 1,
        trial_fn: str = DEFAULT_TRIAL_FN,
        provider_fn: str = DEFAULT_PROVIDER_FN,
    ) -> None:
        self.workers = max(1, workers)
        self.trial_fn = trial_fn
        self.provider_fn = provider_fn
        self.replaced = 0

    def run(self, trials: list[Trial]) -> Iterator[TrialRecord]:
        ctx = mp.get_context("spawn")
        pending = deque(trials)
        threads = worker_threads(min(self.workers, len(trials)))
        procs: list[_Proc] = []
        clean = False
        try:
            for _ in range(min(self.workers, len(pending))):
                procs.append(_Proc(ctx, self.trial_fn, self.provider_fn, threads))
            for p in procs:
                self._feed(p, pending)
            while any(p.trial is not None for p in procs):
                busy = [p for p in procs if p.trial is not None]
                waitables: list[Any] = [p.conn for p in busy] + [p.proc.sentinel for p in busy]
                ready = set(wait(waitables))
                for p in busy:
                    if p.conn not in ready and p.proc.sentinel not in ready:
                        continue
                    record = self._receive(p)
                    if record is not None:
                        yield record
                        self._feed(p, pending)
                        continue
                    if p.proc.is_alive() and p.proc.sentinel not in ready:
                        continue  # spurious wake-up
                    # the worker died while running p.trial
                    p.proc.join(timeout=STOP_TIMEOUT)
                    dead = p.trial
                    p.conn.close()
                    procs.remove(p)
                    if dead is not None and p.unsent:
                        pending.appendleft(dead)  # it never reached the worker
                    elif dead is not None:
                        yield crash_record(dead, _death(p.proc.exitcode))
                    if pending:
                        fresh = _Proc(ctx, self.trial_fn, self.provider_fn, threads)
                        self.replaced += 1
                        procs.append(fresh)
                        self._feed(fresh, pending)
            clean = True
        finally:
            self._stop(procs, graceful=clean)

    @staticmethod
    def _receive(p: _Proc) -> TrialRecord | None:
        try:
            if p.conn.poll():
                record = p.conn.recv()
                p.trial = None
                return record
        except (EOFError, OSError):
            pass
        return None

    @staticmethod
    def _feed(p: _Proc, pending: deque[Trial]) -> None:
        """Give an idle worker the next trial, or tell it to stop when there is none."""
        if pending:
            p.trial = pending.popleft()
            p.unsent = not p.send(p.trial)  # a dead worker: the loop sees it and requeues
        else:
            p.send(None)
            p.trial = None

    @staticmethod
    def _stop(procs: list[_Proc], graceful: bool) -> None:
        for p in procs:
            if graceful:
                p.send(None)
            else:
                p.proc.terminate()
        for p in procs:
            p.proc.join(timeout=STOP_TIMEOUT if graceful else 2.0)
            if p.proc.is_alive():
                p.proc.kill()
                p.proc.join(timeout=2.0)
            p.conn.close()


# ---------------------------------------------------------------- ray actors


class _RayWorker:
    """A Ray actor holding one WorkerContext (its env lives as long as the actor)."""

    def __init__(self, trial_fn: str, provider_fn: str) -> None:
        self.trial_fn = trial_fn
        self.worker = WorkerContext(provider_fn)

    def run(self, trial: Trial) -> TrialRecord:
        return execute(self.trial_fn, trial, self.worker)

    def close(self) -> None:
        self.worker.close()


class RayBackend:
    """``workers`` Ray actors, on ``address`` (an existing cluster) or a local Ray started
    with ``num_cpus=workers``."""

    def __init__(
        self,
        workers: int = 1,
        trial_fn: str = DEFAULT_TRIAL_FN,
        provider_fn: str = DEFAULT_PROVIDER_FN,
        address: str | None = None,
    ) -> None:
        self.workers = max(1, workers)
        self.trial_fn = trial_fn
        self.provider_fn = provider_fn
        self.address = address

    def _init(self) -> bool:
        """Start or join Ray; True when this call started it (and must shut it down)."""
        try:
            import ray
        except ImportError:
            raise UserError("--backend ray needs ray: pip install 'acfbt[ray]'") from None
        if ray.is_initialized():
            return False
        single_threaded_blas()  # the actors get this process's value, before they load numpy
        env = {
            "PYTHONPATH": os.pathsep.join(p for p in sys.path if p and os.path.isdir(p)),
            BLAS_THREADS: os.environ[BLAS_THREADS],
        }
        kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        try:
            if self.address is not None:
                ray.init(address=self.address, runtime_env={"env_vars": env}, **kwargs)
            else:
                ray.init(num_cpus=self.workers, runtime_env={"env_vars": env}, **kwargs)
        except ConnectionError as exc:
            raise UserError(f"cannot reach the Ray cluster at {self.address}: {exc}") from None
        return True

    def run(self, trials: list[Trial]) -> Iterator[TrialRecord]:
        import ray
        from ray.exceptions import RayActorError

        started = self._init()
        actor_cls = ray.remote(num_cpus=1, max_restarts=0)(_RayWorker)
        pending = deque(trials)
        actors: list[Any] = []
        inflight: dict[Any, tuple[Any, Trial]] = {}

        def submit(actor: Any) -> None:
            if pending:
                trial = pending.popleft()
                inflight[actor.run.remote(trial)] = (actor, trial)

        try:
            for _ in range(min(self.workers, len(pending))):
                actor = actor_cls.remote(self.trial_fn, self.provider_fn)
                actors.append(actor)
                submit(actor)
            while inflight:
                done, _ = ray.wait(list(inflight), num_returns=1)
                ref = done[0]
                actor, trial = inflight.pop(ref)
                try:
                    record = ray.get(ref)
                except RayActorError as exc:
                    record = crash_record(trial, f"ray actor died: {type(exc).__name__}")
                    actors.remove(actor)
                    ray.kill(actor, no_restart=True)
                    actor = actor_cls.remote(self.trial_fn, self.provider_fn)
                    actors.append(actor)
                except ray.exceptions.RayTaskError as exc:
                    record = error_record(trial, str(exc), f"error: {type(exc).__name__}")
                yield record
                submit(actor)
        finally:
            for actor in actors:
                try:
                    ray.get(actor.close.remote(), timeout=STOP_TIMEOUT)
                except Exception:  # closing is best effort; the actor is killed next
                    pass
                ray.kill(actor, no_restart=True)
            if started:
                ray.shutdown()
