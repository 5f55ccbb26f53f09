"""One planning call's outcome."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acfbt.skills.motion.timing import Trajectory

SUCCESS = "Success"


@dataclass
class PlanResult:
    """One planning call's outcome.

    ``status``: "Success" or the reason (mplib's message or ours); ``method``: what
    produced the path ("screw", "rrt", "screw->rrt", "none" for an already reached goal);
    ``path``: (N, 7) geometric waypoints; ``trajectory``: the path timed at the control
    period; ``planning_ms`` / ``toppra_ms``: wall time of search and of timing.
    """

    status: str
    method: str = ""
    path: np.ndarray | None = None
    trajectory: Trajectory | None = None
    planning_ms: float = 0.0
    toppra_ms: float = 0.0
    goal_qpos: np.ndarray | None = None
    attempts: list[str] = field(default_factory=list)

    @property
    def success(self) -> bool:
        return self.status == SUCCESS and self.trajectory is not None

    def __bool__(self) -> bool:
        return self.success
