"""A skill as a short script of phases (plan, move, grip, check), run non-blocking.

Each phase starts lazily (planning from the state the robot is actually in), streams at
most ``context.steps_per_tick`` control steps per ``update()``, and may check the result
when done. A failing phase either fails the skill with a reason or, through
``recover()``, replaces the remaining phases (the next grasp candidate, say).
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import py_trees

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
    """Base of skills that run a list of phases; subclasses implement ``script()``."""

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
        self._failed: str | None = None
        try:
            self._phases = list(self.script())
        except SkillFailure as exc:
            self._phases = []
            self._failed = str(exc)
        except (KeyError, ValueError) as exc:  # unresolved references, bad frames
            self._phases = []
            self._failed = str(exc).strip("'\"")
        self.feedback_message = (
            self._phases[0].label if self._phases else (self._failed or "nothing to do")
        )

    def _fail_phase(self, phase: Phase, message: str) -> str | None:
        replacement = self.recover(phase, message)
        if replacement is None:
            return message
        self._phases = list(replacement)
        self._stream = None
        return None

    def update(self) -> py_trees.common.Status:
        if self._failed is not None:
            return self.fail(self._failed)
        budget = self.context.steps_per_tick
        sent = 0
        while True:
            if not self._phases:
                return self.succeed(self.done_message())
            phase = self._phases[0]
            if self._stream is None:
                self.feedback_message = phase.label
                try:
                    self._stream = phase.start()
                except SkillFailure as exc:
                    error = self._fail_phase(phase, str(exc))
                    if error is not None:
                        self._failed = error
                        return self.fail(error)
                    continue
                if phase.gripper is not None:
                    self.robot.gripper = phase.gripper
            if sent >= budget:
                return self.running(phase.label)
            chunk = self._stream.next_chunk(budget - sent)
            for action in chunk:
                self.robot.step(action)
                self.robot.hold_q = np.asarray(action[:7], dtype=np.float64)
            sent += len(chunk)
            if self._stream.done:
                self._stream = None
                self._phases.pop(0)
                error = phase.check() if phase.check is not None else None
                if error is not None:
                    error = self._fail_phase(phase, error)
                    if error is not None:
                        self._failed = error
                        return self.fail(error)
            elif not chunk:
                return self.running(phase.label)

    def terminate(self, new_status: py_trees.common.Status) -> None:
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


def gripping(robot, gripper: float, seconds: float = 0.5):
    """A phase start function: hold the arm and move the gripper for ``seconds``."""

    def start():
        steps = max(1, int(round(seconds / robot.control_timestep)))
        return HoldStream(robot.hold_q if robot.hold_q is not None else robot.q(), gripper, steps)

    return start
