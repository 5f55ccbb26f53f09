"""A skill as a short script of phases (plan, move, grip, check), run non-blocking.

Each phase starts lazily (planning from the state the robot is actually in), streams at
most ``context.steps_per_tick`` control steps per ``update()``, and may check the result
when done. A failing phase either fails the skill with a reason or, through
``recover()``, replaces the remaining phases (the next grasp candidate, say).
"""

from __future__ import annotations

import functools
import re
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import py_trees

from acfbt.skills import background
from acfbt.skills.api import Skill
from acfbt.skills.motion.planner import FREE
from acfbt.skills.motion.stream import make_action


class SkillFailure(Exception):
    """Raised inside a skill's planning to fail it with a message."""


def summarise_reasons(reasons: list[str], most: int = 3) -> str:
    """Why a search over candidates failed, the commonest reasons first with their counts
    ("5x no collision-free IK at waypoint N of N; 3x pose above unreachable"): the last
    candidate's reason alone can hide what stopped the others."""
    if not reasons:
        return "no candidates"
    # reasons that differ only in their numbers (waypoint 7 of 18, 8 of 18) count together
    counts = Counter(re.sub(r"\d+(\.\d+)?", "N", why) for why in reasons)
    shown = [f"{n}x {why}" if n > 1 else why for why, n in counts.most_common(most)]
    if len(counts) > most:
        rest = len(counts) - most
        shown.append(f"{rest} other reason{'s' if rest > 1 else ''}")
    return "; ".join(shown)


class HoldStream:
    """``steps`` control steps holding ``q`` with a gripper command (open/close/wait)."""

    def __init__(self, q: np.ndarray, gripper: float, steps: int) -> None:
        self.action = make_action(q, gripper)
        self.remaining = int(steps)

    @property
    def done(self) -> bool:
        return self.remaining <= 0

    def next_chunk(self, max_steps: int) -> list[np.ndarray]:
        n = min(max_steps, self.remaining)
        self.remaining -= n
        return [self.action] * n


@dataclass
class Phase:
    """One step of a skill: ``start()`` returns a stream (or raises SkillFailure);
    ``check()`` runs when the stream is done and returns an error message or None."""

    label: str
    start: Callable[[], object]
    check: Callable[[], str | None] | None = None
    gripper: float | None = None


class ScriptedSkill(Skill):
    """Base of skills that run a list of phases; subclasses implement ``script()``.

    The thinking (``script()``, and between two streams the finished phase's ``check()``,
    ``recover()`` and the next phase's ``start()``) runs as a background job
    (:mod:`acfbt.skills.background`): a tick that would wait for it returns RUNNING at once,
    and the simulation waits until it is done. Only streaming a motion steps the simulation,
    at most ``context.steps_per_tick`` control steps per tick.
    """

    def script(self) -> list[Phase]:
        raise NotImplementedError

    def recover(self, phase: Phase, message: str) -> list[Phase] | None:
        """Phases to run instead after ``phase`` failed; None fails the skill."""
        return None

    def done_message(self) -> str:
        return f"{self.skill_name} done"

    @property
    def robot(self):
        return self.context.robot

    def initialise(self) -> None:
        self._stream = None
        self._phase: Phase | None = None
        self._phases: list[Phase] = []
        self._job = background.submit(self._prepare, f"{self.skill_name}: script")
        self.feedback_message = "planning"

    # --- the thinking, in the worker thread (touches no simulator state but reads) --------
    def _prepare(self) -> tuple[str, Any]:
        try:
            phases = list(self.script())
        except SkillFailure as exc:
            return "fail", str(exc)
        except (KeyError, ValueError) as exc:  # unresolved references, bad frames
            return "fail", str(exc).strip("'\"")
        return self._advance(phases, None)  # no phases: nothing to do, done

    def _advance(self, phases: list[Phase], finished: Phase | None) -> tuple[str, Any]:
        """Between two streams: check the ``finished`` phase, then start the next of
        ``phases`` (a failure hands over to ``recover()``). ``("stream", (phase, stream,
        rest))``, ``("done", None)`` or ``("fail", reason)``."""
        if finished is not None and finished.check is not None:
            error = finished.check()
            if error is not None:
                replacement = self.recover(finished, error)
                if replacement is None:
                    return "fail", error
                phases = list(replacement)
        while phases:
            phase = phases[0]
            try:
                stream = phase.start()
            except SkillFailure as exc:
                replacement = self.recover(phase, str(exc))
                if replacement is None:
                    return "fail", str(exc)
                phases = list(replacement)
                continue
            return "stream", (phase, stream, phases[1:])
        return "done", None

    # --- the tick --------------------------------------------------------------------------
    def update(self) -> py_trees.common.Status:
        budget = self.context.steps_per_tick
        sent = 0
        while True:
            if self._job is not None:
                if not self._job.done():
                    return self.running(self.feedback_message)
                outcome, value = self._job.result()
                self._job = None
                if outcome == "fail":
                    return self.fail(value)
                if outcome == "done":
                    return self.succeed(self.done_message())
                self._phase, self._stream, self._phases = value
                self.feedback_message = self._phase.label
                if self._phase.gripper is not None:
                    self.robot.gripper = self._phase.gripper
            if sent >= budget:
                return self.running(self._phase.label)
            chunk = self._stream.next_chunk(budget - sent)
            for action in chunk:
                self.robot.step(action)
                self.robot.hold_q = np.asarray(action[:7], dtype=np.float64)
            sent += len(chunk)
            if self._stream.done:
                finished, rest, self._stream = self._phase, list(self._phases), None
                self._job = background.submit(
                    functools.partial(self._advance, rest, finished),
                    f"{self.skill_name}: after {finished.label}",
                )
                # the next phase starts from this state, in a later tick
                return self.running(finished.label)
            if not chunk:
                return self.running(self._phase.label)

    def terminate(self, new_status: py_trees.common.Status) -> None:
        if getattr(self, "_job", None) is not None:  # halted while thinking: the search
            self._job.cancel()  # stops at its next checkpoint, its result is dropped
            self._job = None
        if new_status == py_trees.common.Status.INVALID and self.context.robot is not None:
            self.robot.hold_here()  # interrupted: hold still where the arm is
            self._stream = None


def planned(
    robot,
    target: np.ndarray,
    label: str,
    *,
    planners: Sequence[str] = FREE,
    gripper: float | None = None,
):
    """A phase start function: plan to a TCP pose with ``planners`` (names of
    ``acfbt.skills.motion.planner.PLANNERS``, in order); SkillFailure with the reason."""

    def start():
        result = robot.plan_pose(target() if callable(target) else target, label, planners=planners)
        if not result.success:
            raise SkillFailure(f"planner found no path to {label}: {result.status}")
        return robot.stream(result, gripper)

    return start


def still_holding(robot, message: str):
    """A phase check: where the object the world model holds has slipped from the hand (the
    gripper closed on nothing), let go of it in the world model too and fail with
    ``message``."""

    def check():
        if robot.held is not None and not robot.holds_something():
            robot.release_hold()
            return message
        return None

    return check


def holding_phase(robot, what: str, label: str, start: Callable[[], object]) -> Phase:
    """A phase ``label`` with ``start`` that fails with "``what`` slipped from the hand
    during '``label``'" where the held object is gone from the hand once it is done
    (``still_holding``): a skill whose object slipped did not do its job."""
    return Phase(
        label, start, still_holding(robot, f"{what} slipped from the hand during '{label}'")
    )


def gripping(robot, gripper: float, seconds: float = 0.5):
    """A phase start function: hold the arm and move the gripper for ``seconds``."""

    def start():
        steps = max(1, int(round(seconds / robot.control_timestep)))
        return HoldStream(robot.hold_q if robot.hold_q is not None else robot.q(), gripper, steps)

    return start
