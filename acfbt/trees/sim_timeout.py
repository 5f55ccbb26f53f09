"""A timeout decorator on simulated time (py_trees' ``Timeout`` uses the wall clock)."""

from __future__ import annotations

from collections.abc import Callable

import py_trees
from py_trees.common import Status


class SimTimeout(py_trees.decorators.Decorator):
    """Fail, halting the child, once it has run longer than ``seconds`` of simulated time.

    ``clock`` returns the simulated time (``SkillContext.sim_time``). The child's
    ``terminate()`` is called with INVALID when the timeout fires.
    """

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        seconds: float,
        clock: Callable[[], float],
    ) -> None:
        super().__init__(name=name, child=child)
        self.seconds = float(seconds)
        self.clock = clock
        self.start = 0.0

    def initialise(self) -> None:
        self.start = self.clock()
        self.feedback_message = ""

    def update(self) -> Status:
        status = self.decorated.status
        elapsed = self.clock() - self.start
        if status == Status.RUNNING and elapsed >= self.seconds:
            self.decorated.stop(Status.INVALID)
            self.feedback_message = f"timed out after {self.seconds:g} s of simulated time"
            return Status.FAILURE
        if status == Status.RUNNING:
            self.feedback_message = f"{self.seconds - elapsed:.2f} s left"
        else:
            self.feedback_message = f"child finished after {elapsed:.2f} s"
        return status
