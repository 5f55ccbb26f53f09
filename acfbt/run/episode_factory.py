"""The real episode: a ManiSkill ACF task env, the robot session (planner, streaming),
the configured estimator and a fresh world model, reset with the trial's seed.

``EpisodePool`` keeps one env, planner and estimator per (task, perception) and resets
them per trial, so batch evaluation does not rebuild the simulator every episode.
"""

from __future__ import annotations

import numpy as np

from acfbt.errors import UserError
from acfbt.skills.context import SkillContext
from acfbt.skills.world_model import WorldModel
from acfbt.trees.spec import PerceptionSpec, TaskSpec


def _estimator(spec: PerceptionSpec, seed: int):
    from acfbt.perception.estimators import make_estimator

    options = dict(spec.options)
    if spec.name == "oracle":
        options.setdefault("seed", seed)
    try:
        return make_estimator(spec.name, **options)
    except (ValueError, TypeError, FileNotFoundError) as exc:
        raise UserError(f"perception {spec.name!r}: {exc}") from None


class SimEpisode:
    """One seeded episode of a task env (the ``Episode`` protocol)."""

    def __init__(self, env, robot, estimator, seed: int, owns_env: bool) -> None:
        self.env = env
        self.u = env.unwrapped
        self.robot = robot
        self.seed = seed
        self._owns_env = owns_env
        env.reset(seed=seed)
        robot.reset(seed)
        self.context = SkillContext(
            env=self.u, robot=robot, estimator=estimator, world=WorldModel(), seed=seed
        )

    def sim_time(self) -> float:
        return self.u.sim_time

    def evaluate(self) -> tuple[bool, str, list[dict]]:
        """The goal's verdict: success, each predicate's line joined, each predicate's value."""
        value = self.u.goal_value()
        if value is None:
            return False, "this scene has no goal", []
        return bool(value.ok), value.text, [leaf.to_json() for leaf in value.leaves()]

    def idle_step(self) -> None:
        self.robot.hold_step()

    def frame(self) -> np.ndarray | None:
        return self.u.render_human()

    def frame_camera(self) -> tuple[np.ndarray, np.ndarray]:
        """Intrinsics and OpenCV camera-to-world pose of the ``frame()`` camera."""
        return self.u.human_camera_model()

    def close(self) -> None:
        if self._owns_env:
            self.env.close()


def _build(task_spec: TaskSpec):
    from acfbt.skills.robot import RobotSession
    from acfbt.tasks.registry import make_env

    try:
        # the executor asks the evaluator once, at the end: no per-step info["success"]
        env = make_env(
            task_spec.resolve(), **{"evaluate_every_step": False, **dict(task_spec.options)}
        )
    except ValueError as exc:
        raise UserError(f"task {task_spec.id}: {exc}") from None
    # the first picture in a process builds the renderer's pipelines (about 0.5 s on
    # lavapipe, with acfbt.tasks.brdf_lut's table in place of SAPIEN's 5-s one): part of
    # building the env, not of the first episode's first observation
    env.unwrapped.observe()
    return env, RobotSession(env)


def make_episode(task_spec: TaskSpec, perception_spec: PerceptionSpec, seed: int) -> SimEpisode:
    """A fresh env for one episode (closed with the episode)."""
    env, robot = _build(task_spec)
    return SimEpisode(env, robot, _estimator(perception_spec, seed), seed, owns_env=True)


class EpisodePool:
    """Reuses one env + robot session per task spec across episodes."""

    def __init__(self) -> None:
        self._cache: dict[str, tuple] = {}

    def get(self, task_spec: TaskSpec, perception_spec: PerceptionSpec, seed: int) -> SimEpisode:
        key = repr((task_spec.id, task_spec.definition, sorted(dict(task_spec.options).items())))
        if key not in self._cache:
            self._cache[key] = _build(task_spec)
        env, robot = self._cache[key]
        return SimEpisode(env, robot, _estimator(perception_spec, seed), seed, owns_env=False)

    def close(self) -> None:
        for env, _ in self._cache.values():
            env.close()
        self._cache.clear()
