"""The motion layer: mplib planning, toppra timing, trajectory streaming, obstacle clouds.

Names are loaded on first use (PEP 562), so importing one module of the package (say the
``Kinematics`` protocol a skill's context names) does not import the planner; ``planner``
imports mplib lazily too, at ``MotionPlanner`` construction.
"""

from __future__ import annotations

import importlib
from typing import Any

_NAMES = {
    "MotionPlanner": "planner",
    "PlanningError": "planner",
    "PlanResult": "planner",
    "GRIPPER_CLOSED": "stream",
    "GRIPPER_OPEN": "stream",
    "TrajectoryStream": "stream",
    "hold_action": "stream",
    "make_action": "stream",
    "PANDA_ACC_LIMITS": "timing",
    "PANDA_VEL_LIMITS": "timing",
    "TimingError": "timing",
    "Trajectory": "timing",
    "time_parameterize": "timing",
}

__all__ = sorted(_NAMES)


def __getattr__(name: str) -> Any:
    module = _NAMES.get(name)
    if module is None:
        raise AttributeError(f"module 'acfbt.skills.motion' has no attribute {name!r}")
    return getattr(importlib.import_module(f"acfbt.skills.motion.{module}"), name)
