"""``timeout``: fail a child that runs too long, in simulated or in wall-clock seconds.

py_trees' own ``Timeout`` uses the wall clock only; a tree author mostly means simulated
time (what the robot spends), and wall time where a search must not hold up the tree.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import py_trees
from py_trees.common import Status


class Timeout(py_trees.decorators.Decorator):
    """Fail, halting the child, once it has run longer than ``seconds`` on ``clock``.

    ``clock`` returns the simulated time (``SkillContext.sim_time``) or, with
    ``unit="wall"``, ``time.perf_counter``. The child's ``terminate()`` is called with
    INVALID when the timeout fires.
    """

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        seconds: float,
        clock: Callable[[], float],
        unit: str = "simulated",
    ) -> None:
        super().__init__(name=name, child=child)
        self.seconds = float(seconds)
        self.clock = clock
        self.unit = unit
        self.start = 0.0

    def initialise(self) -> None:
        self.start = self.clock()
        self.feedback_message = ""

    def update(self) -> Status:
        status = self.decorated.status
        elapsed = self.clock() - self.start
        if status == Status.RUNNING and elapsed >= self.seconds:
            self.decorated.stop(Status.INVALID)
            self.feedback_message = f"timed out after {self.seconds:g} s of {self.unit} time"
            return Status.FAILURE
        if status == Status.RUNNING:
            self.feedback_message = f"{self.seconds - elapsed:.2f} s left"
        else:
            self.feedback_message = f"child finished after {elapsed:.2f} s"
        return status


def wall_clock() -> float:
    """Wall-clock seconds (monotonic)."""
    return time.perf_counter()
