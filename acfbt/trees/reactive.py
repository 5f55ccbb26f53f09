"""Reactive control and the decorators of BehaviorTree.CPP v4 that py_trees lacks.

- ``reactive_sequence`` / ``reactive_fallback`` are py_trees' memoryless ``Sequence`` /
  ``Selector``: every tick starts again at the first child, and a running child is halted
  (``stop(INVALID)``, so a skill holds the arm still) as soon as an earlier child fails
  (sequence) or succeeds or runs (fallback). BehaviorTree.CPP's ReactiveSequence and
  ReactiveFallback do the same.
- :class:`Guard`: a reactive sequence of a condition and one child, drawn as one node.
- :class:`Delay`: RUNNING for ``seconds`` of simulated time, then the child.
- :class:`RetryUntilSuccess`: the child again after each failure, until it succeeds (bound
  it with ``timeout``).
- ``run_once`` is py_trees' ``OneShot`` on completion: the child runs to its end once; later
  ticks return that end without ticking it (BehaviorTree.CPP's RunOnce with
  ``then_skip=false``; py_trees has no SKIPPED status).
"""

from __future__ import annotations

from collections.abc import Callable

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Status


class Guard(py_trees.composites.Sequence):
    """``guard {condition, child}``: the condition is ticked before the child every tick;
    the child is halted, and the guard fails, the tick the condition fails."""

    def __init__(self, name: str, condition: Behaviour, child: Behaviour) -> None:
        super().__init__(name=name, memory=False, children=[condition, child])

    def tick(self):
        for node in super().tick():
            if node is self:
                condition = self.children[0]
                self.feedback_message = (
                    f"condition failed: {condition.feedback_message}"
                    if condition.status == Status.FAILURE
                    else ""
                )
            yield node


class Delay(py_trees.decorators.Decorator):
    """RUNNING for ``seconds`` of simulated time (``clock``), then ticks the child and
    returns its status. Halting it restarts the wait."""

    def __init__(
        self, name: str, child: Behaviour, seconds: float, clock: Callable[[], float]
    ) -> None:
        super().__init__(name=name, child=child)
        self.seconds = float(seconds)
        self.clock = clock
        self.start = 0.0

    def initialise(self) -> None:
        self.start = self.clock()

    def tick(self):
        if self.status != Status.RUNNING:
            self.initialise()
            self.status = Status.RUNNING
        waited = self.clock() - self.start
        if waited < self.seconds:
            self.feedback_message = f"waiting {self.seconds - waited:.2f} s more"
            self.status = Status.RUNNING
            yield self
            return
        yield from super().tick()

    def update(self) -> Status:
        self.feedback_message = f"after {self.seconds:g} s: {self.decorated.status.name}"
        return self.decorated.status


class RetryUntilSuccess(py_trees.decorators.Decorator):
    """The child again after every failure (restarted on the next tick) until it succeeds;
    RUNNING meanwhile. Unbounded: put it under a ``timeout``."""

    def __init__(self, name: str, child: Behaviour) -> None:
        super().__init__(name=name, child=child)
        self.failures = 0

    def initialise(self) -> None:
        self.failures = 0

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.FAILURE:
            self.failures += 1
            self.feedback_message = (
                f"failed {self.failures} time(s): {self.decorated.feedback_message}; again"
            )
            return Status.RUNNING
        if status == Status.SUCCESS:
            self.feedback_message = f"succeeded after {self.failures} failure(s)"
        return status


def run_once(name: str, child: Behaviour) -> Behaviour:
    """``run_once {child}``: py_trees' OneShot on completion."""
    return py_trees.decorators.OneShot(
        name=name, child=child, policy=py_trees.common.OneShotPolicy.ON_COMPLETION
    )
