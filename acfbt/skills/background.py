"""Background work of skills: planning, candidate search and inference off the tick.

A skill that has to think submits the work as a :class:`Job` and returns RUNNING at once;
a later tick collects the result. Jobs run one at a time, in order, in a single worker
thread: the planning scene is never used by two jobs at once, and a job abandoned by a
halted skill finishes (or stops at its next :func:`checkpoint`) before the next one starts.

While any job is outstanding (submitted, not yet collected or abandoned) the executor
does not advance the simulation: the world waits for the robot to think, so a seed gives
the same simulated episode however long the thinking takes. Ticks meanwhile return within
milliseconds, so a tree can be ticked at 10 Hz or faster and a ``timeout {wall_seconds}``
can interrupt a search.
"""

from __future__ import annotations

import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from concurrent.futures import wait as wait_futures
from typing import Any

SWITCH_INTERVAL_S = 0.001
"""Python's thread switch interval once a worker exists (its default is 5 ms)."""

_executor: ThreadPoolExecutor | None = None
_outstanding: set[Job | Hold] = set()
_main_calls: deque[tuple[Callable[[], Any], Future]] = deque()
_state = threading.local()


class Cancelled(Exception):
    """Raised inside a job at a :func:`checkpoint` after its skill was halted."""


class Job:
    """One piece of a skill's work, running (or queued) in the worker thread."""

    def __init__(self, fn: Callable[[], Any], label: str) -> None:
        self.label = label
        self.cancelled = False
        _outstanding.add(self)
        self._future: Future = _pool().submit(self._run, fn)

    def _run(self, fn: Callable[[], Any]) -> Any:
        _state.job = self
        try:
            if self.cancelled:
                raise Cancelled(self.label)
            return fn()
        finally:
            _state.job = None

    def done(self) -> bool:
        return self._future.done()

    def result(self) -> Any:
        """The job's return value (its exception re-raised here); the job is collected."""
        _outstanding.discard(self)
        return self._future.result()

    def cancel(self) -> None:
        """Abandon the job: it stops at its next checkpoint and its result is dropped."""
        self.cancelled = True
        self._future.cancel()
        _outstanding.discard(self)


class Hold:
    """A skill working in slices over several ticks (one camera per tick) with no job
    running: the simulation waits for it as for a job, until ``release()``."""

    def __init__(self, label: str) -> None:
        self.label = label
        _outstanding.add(self)

    def release(self) -> None:
        _outstanding.discard(self)


def _pool() -> ThreadPoolExecutor:
    global _executor
    if _executor is None:
        # the worker's Python (IK restarts, candidate loops) hands the interpreter back to
        # the ticking thread every millisecond instead of every 5 ms
        sys.setswitchinterval(SWITCH_INTERVAL_S)
        _executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="acfbt-skill")
    return _executor


def submit(fn: Callable[[], Any], label: str = "") -> Job:
    """Run ``fn()`` in the worker thread; collect it with ``job.result()`` once ``done()``."""
    return Job(fn, label)


def hold(label: str) -> Hold:
    """Keep the simulation still until the returned hold is released."""
    return Hold(label)


def outstanding() -> frozenset[Job | Hold]:
    """Jobs submitted and neither collected nor abandoned, and holds not released: the
    simulation waits for them."""
    return frozenset(_outstanding)


def abandon_all() -> int:
    """Abandon every outstanding job and release every hold; how many there were. Work
    left over from an earlier run (a skill built but never ticked to its end, or never
    halted) belongs to no skill of the next run, whose executor would otherwise wait on
    it for ever, never stepping the world (scenario "a job left over from an earlier
    run")."""
    left = list(_outstanding)
    for item in left:
        if isinstance(item, Job):
            item.cancel()
        else:
            item.release()
    return len(left)


def on_main(fn: Callable[[], Any]) -> Any:
    """``fn()`` on the ticking thread, in the next pause between two ticks (one call per
    pause): work that must not run in the worker, such as asking the renderer for pictures
    (:func:`acfbt.skills.cameras.take_pictures`). Outside a job it simply calls ``fn()``."""
    if not in_job():
        return fn()
    request: Future = Future()
    _main_calls.append((fn, request))
    return request.result()


def _serve_main() -> bool:
    """Run one queued :func:`on_main` call here; whether there was one."""
    if not _main_calls:
        return False
    fn, request = _main_calls.popleft()
    try:
        request.set_result(fn())
    except BaseException as exc:  # handed to the job that asked
        request.set_exception(exc)
    return True


def wait(timeout: float) -> None:
    """The pause between two ticks while the robot thinks: serve one :func:`on_main` call
    if a job asked for one, else block up to ``timeout`` seconds until an outstanding job
    is done or asks (instead of spinning)."""
    if _serve_main():
        return
    futures = [job._future for job in _outstanding if isinstance(job, Job)]
    end = time.perf_counter() + timeout
    while futures and not _main_calls:
        left = end - time.perf_counter()
        if left <= 0:
            return
        done, _ = wait_futures(futures, timeout=min(left, 0.002), return_when="FIRST_COMPLETED")
        if done:
            return


def drain(timeout: float = 600.0) -> None:
    """Block until every job submitted so far (abandoned ones too) has finished, serving
    their :func:`on_main` calls: after an episode, before the next one plans. Without a
    worker (nothing ever thought) there is nothing to wait for."""
    if _executor is None:
        return
    marker = _executor.submit(lambda: None)
    end = time.perf_counter() + timeout
    while not marker.done():
        if not _serve_main():
            wait_futures([marker], timeout=0.002)
        if time.perf_counter() > end:
            raise TimeoutError("a skill's background work did not finish")


def checkpoint() -> None:
    """Inside a job: raise :class:`Cancelled` if its skill was halted (called between IK
    solves and planner queries, so a halt stops a search within milliseconds)."""
    job = getattr(_state, "job", None)
    if job is not None and job.cancelled:
        raise Cancelled(job.label)


def in_job() -> bool:
    """Whether the caller runs inside a job (the worker thread)."""
    return getattr(_state, "job", None) is not None
