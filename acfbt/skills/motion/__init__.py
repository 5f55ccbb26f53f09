"""The motion layer: mplib planning, toppra timing, trajectory streaming, obstacle clouds.

``planner`` imports mplib lazily (at ``MotionPlanner`` construction), so importing this
package is cheap.
"""

from acfbt.skills.motion.planner import MotionPlanner, PlanningError, PlanResult
from acfbt.skills.motion.stream import (
    GRIPPER_CLOSED,
    GRIPPER_OPEN,
    TrajectoryStream,
    hold_action,
    make_action,
)
from acfbt.skills.motion.timing import (
    PANDA_ACC_LIMITS,
    PANDA_VEL_LIMITS,
    TimingError,
    Trajectory,
    time_parameterize,
)

__all__ = [
    "GRIPPER_CLOSED",
    "GRIPPER_OPEN",
    "PANDA_ACC_LIMITS",
    "PANDA_VEL_LIMITS",
    "MotionPlanner",
    "PlanResult",
    "PlanningError",
    "TimingError",
    "Trajectory",
    "TrajectoryStream",
    "hold_action",
    "make_action",
    "time_parameterize",
]
