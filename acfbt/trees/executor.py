"""Run a validated tree against an ``Episode``: tick until it finishes or the time is up.

A tick that sent no control step (the simulated time did not move) is followed by one
``episode.idle_step()``, so simulated time always advances. The tree's outcome and the task
evaluator's verdict are reported separately: they can differ.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, TextIO

from py_trees.blackboard import Blackboard
from py_trees.common import Status

from acfbt.skills import background
from acfbt.trees.builder import BuiltTree, build_tree
from acfbt.trees.episode import Episode
from acfbt.trees.ports import BlackboardKeyError
from acfbt.trees.spec import TreeSpec
from acfbt.trees.trace import TraceRecorder, jsonable

STALL_TICKS = 1000
"""Ticks in a row without simulated time advancing after which the episode is broken."""
WAIT_S = 0.02
"""The pause between two ticks while a skill thinks (the tree is ticked at about 50 Hz)."""
MAX_THINK_S = 900.0
"""Wall seconds a skill may think without the world moving before the run is stopped."""


@dataclass(frozen=True)
class TickInfo:
    """What a live display or video overlay shows after a tick."""

    tick: int
    sim_time: float
    active: str
    status: str
    feedback: str
    wall_ms: float = 0.0
    """Wall-clock milliseconds the tick took (the tree's answer, and an idle step or the
    pause while a skill thinks)."""
    waiting: bool = False
    """The tree only polled a skill's background work: not counted in ``tick``."""


@dataclass
class RunResult:
    """The outcome of one run.

    ``status``: the tree's (``SUCCESS``, ``FAILURE``, or ``TIMEOUT`` when the simulated time
    limit stopped it); ``task_success``/``reason``: the task evaluator's verdict.
    """

    tree: str
    task: str | None
    seed: int | None
    status: str
    task_success: bool
    reason: str
    sim_time: float
    wall_time: float
    ticks: int
    error: str | None = None
    goal: list[dict] | None = None
    """Each goal predicate's value (``predicate``, ``ok``, ``text``, ``value``)."""

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def run_tree(
    spec: TreeSpec,
    episode: Episode,
    max_sim_time: float = 120.0,
    *,
    seed: int | None = None,
    trace: str | Path | TextIO | None = None,
    on_tick: Callable[[TickInfo], None] | None = None,
    built: BuiltTree | None = None,
) -> RunResult:
    """Build ``spec`` with ``episode.context`` and tick it until SUCCESS, FAILURE or
    ``max_sim_time`` simulated seconds; then ask the task evaluator.

    ``trace``: a path or a text stream for the JSON Lines trace. ``on_tick`` is called after
    every tick (live display, video). The episode is not closed here.
    """
    start_wall = time.perf_counter()
    background.abandon_all()  # nothing outstanding belongs to this run's skills yet
    robot = episode.context.robot
    if robot is not None:  # set on every run: a reused env keeps nothing of the last tree's
        robot.set_motion_scaling(spec.motion.velocity_scaling, spec.motion.acceleration_scaling)
        robot.set_ik_restarts(spec.motion.ik_restarts)
    built = built or build_tree(spec, episode.context)
    root = built.root
    sink, owned = _open(trace)
    recorder = TraceRecorder(built.nodes, built.write_log, Blackboard.storage, sink=sink)
    paths = built.path_of() if on_tick is not None else {}
    ticks, stall, error = 0, 0, None
    thought: float | None = None  # wall clock when the current thinking began
    world = episode.context.world
    world_version = world.version
    try:
        recorder.record(0, episode.sim_time(), event="start", tree=spec.file or None)
        outcome = "TIMEOUT"
        while episode.sim_time() < max_sim_time:
            before = episode.sim_time()
            tick_start = time.perf_counter()
            thinking = background.outstanding()
            try:
                root.tick_once()
            except BlackboardKeyError as exc:
                error = str(exc)
                root.stop(Status.INVALID)
                outcome = "FAILURE"
                ticks += 1
                break
            finished = root.status in (Status.SUCCESS, Status.FAILURE)
            advanced = episode.sim_time() != before
            still = background.outstanding()
            # a wait: the tree only polled a skill's background work (the same jobs before
            # and after, the world not stepped); not counted, so a seed's ticks and trace do
            # not depend on how long the thinking takes
            waiting = bool(thinking) and thinking == still and not advanced and not finished
            if not waiting:
                ticks += 1
            if not finished and not advanced:
                if still:  # the world waits while the robot thinks
                    thought = thought or tick_start
                    if time.perf_counter() - thought > MAX_THINK_S:
                        raise RuntimeError(
                            f"a skill thought for over {MAX_THINK_S:.0f} s of wall time"
                        )
                    background.wait(WAIT_S)
                else:
                    episode.idle_step()
                    stall = stall + 1 if episode.sim_time() == before else 0
                    if stall >= STALL_TICKS:
                        raise RuntimeError(f"simulated time stuck at {before} for {stall} ticks")
            if not still:
                thought = None
            wall_ms = (time.perf_counter() - tick_start) * 1000
            if sink is not None:
                objects = None
                if world.version != world_version:
                    world_version, objects = world.version, world.snapshot()
                recorder.record(ticks, episode.sim_time(), wall_ms=wall_ms, world=objects)
            else:
                built.write_log.clear()
            if on_tick is not None:
                tip = root.tip() or root
                on_tick(
                    TickInfo(
                        ticks,
                        episode.sim_time(),
                        paths.get(id(tip), tip.name),
                        tip.status.name,
                        tip.feedback_message,
                        wall_ms,
                        waiting,
                    )
                )
            if finished:
                outcome = root.status.name
                break
        if outcome == "TIMEOUT" or error is not None:
            if root.status == Status.RUNNING:
                root.stop(Status.INVALID)
            recorder.record(ticks, episode.sim_time(), event="halt")
        verdict = episode.evaluate()
        success, reason = verdict[0], verdict[1]
        goal = jsonable(verdict[2]) if len(verdict) > 2 else None
        if error is not None and not reason:
            reason = error
        result = RunResult(
            tree=spec.name,
            task=spec.task.id if spec.task is not None else None,
            seed=seed,
            status=outcome,
            task_success=bool(success),
            reason=str(reason),
            sim_time=round(episode.sim_time(), 6),
            wall_time=round(time.perf_counter() - start_wall, 6),
            ticks=ticks,
            error=error,
            goal=goal,
        )
        end = {
            "tick": ticks,
            "sim_time": result.sim_time,
            "event": "end",
            "status": result.status,
            "task_success": result.task_success,
            "reason": result.reason,
        }
        if goal is not None:  # each goal predicate's value
            end["goal"] = goal
        recorder.emit(end)
        return result
    finally:
        background.drain()  # a halted skill's search ends before the next episode plans
        if owned and sink is not None:
            sink.close()


def _open(trace: str | Path | TextIO | None) -> tuple[TextIO | None, bool]:
    if trace is None:
        return None, False
    if isinstance(trace, str | Path):
        path = Path(trace)
        path.parent.mkdir(parents=True, exist_ok=True)
        return path.open("w", encoding="utf-8"), True
    return trace, False
