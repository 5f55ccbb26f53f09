"""The ``Episode`` protocol the executor runs a tree against, and the factory hook.

The real factory (``acfbt.run.episode_factory.make_episode``, the run layer, found by name
so the tree layer never imports it) builds the ManiSkill task
env, the motion layer and the estimator; tests hand in fakes.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

from acfbt.errors import UserError
from acfbt.skills.context import SkillContext
from acfbt.trees.spec import PerceptionSpec, TaskSpec

if TYPE_CHECKING:
    import numpy as np

FACTORY_MODULE = "acfbt.run.episode_factory"


class Episode(Protocol):
    """One reset task env with its skill context."""

    context: SkillContext
    """Handed to every skill."""

    def sim_time(self) -> float:
        """Simulated seconds since the reset."""

    def evaluate(self) -> tuple[bool, str] | tuple[bool, str, list[dict]]:
        """The task goal's verdict: (success, reason), optionally with each goal predicate's
        value (``{"predicate", "ok", "text", "value"}``)."""

    def idle_step(self) -> None:
        """One control step with the robot holding still (a tick that sent no control step)."""

    def frame(self) -> np.ndarray | None:
        """Human-view RGB (H, W, 3) uint8 for video, None without a camera."""

    def close(self) -> None:
        """Release the env."""


EpisodeFactory = Callable[[TaskSpec, PerceptionSpec, int], Episode]
"""``make_episode(task_spec, perception_spec, seed) -> Episode``."""


def default_factory() -> EpisodeFactory:
    """``make_episode`` of ``acfbt.run.episode_factory``, imported lazily."""
    try:
        module = importlib.import_module(FACTORY_MODULE)
    except ModuleNotFoundError as exc:
        if exc.name == FACTORY_MODULE:
            raise UserError(f"no episode factory: {FACTORY_MODULE} is not installed") from None
        raise
    return module.make_episode
