"""The one object through which skills reach the env, robot, planner, estimator and world.

Handed in at tree construction; skills never use globals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from acfbt.skills.world_model import WorldModel


@dataclass
class SkillContext:
    """Everything a skill may touch during an episode.

    ``env``: the ManiSkill task env (``acfbt.tasks`` ACF env, unwrapped);
    ``robot``: the motion layer (planning, timing, streaming; ``acfbt.skills.motion``);
    ``estimator``: the configured ACF estimator (``acfbt.perception.estimators``);
    ``world``: detected objects and their ACFs;
    ``steps_per_tick``: the most control steps a skill sends per ``update()``.
    """

    env: Any
    robot: Any = None
    estimator: Any = None
    world: WorldModel = field(default_factory=WorldModel)
    steps_per_tick: int = 5
    seed: int = 0

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the episode's reset."""
        return float(self.env.sim_time) if self.env is not None else 0.0
