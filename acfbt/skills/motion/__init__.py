"""The motion layer: mplib planning, toppra timing, trajectory streaming, obstacle clouds.

Names are loaded on first use (PEP 562), so importing one module of the package (say the
``Kinematics`` protocol a skill's context names) does not import the planner; ``planner``
imports mplib lazily too, at ``MotionPlanner`` construction.
"""

from __future__ import annotations

from acfbt.core.lazy import lazy_attributes

_NAMES = {
    "MotionPlanner": "acfbt.skills.motion.planner",
    "PlanningError": "acfbt.skills.motion.planner",
    "PlanResult": "acfbt.skills.motion.planner",
    "GRIPPER_CLOSED": "acfbt.skills.motion.stream",
    "GRIPPER_OPEN": "acfbt.skills.motion.stream",
    "TrajectoryStream": "acfbt.skills.motion.stream",
    "hold_action": "acfbt.skills.motion.stream",
    "make_action": "acfbt.skills.motion.stream",
    "PANDA_ACC_LIMITS": "acfbt.skills.motion.timing",
    "PANDA_VEL_LIMITS": "acfbt.skills.motion.timing",
    "TimingError": "acfbt.skills.motion.timing",
    "Trajectory": "acfbt.skills.motion.timing",
    "time_parameterize": "acfbt.skills.motion.timing",
}

__all__ = sorted(_NAMES)


__getattr__ = lazy_attributes(__name__, _NAMES)
