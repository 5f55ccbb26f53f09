"""The env of a task file: its scene built on the ACF table, its goal judged every episode.

One ManiSkill env class (``ACF-Task-v1``) serves every task: ``gym.make("ACF-Task-v1",
task=TaskDef, ...)``. Scene objects become roles (named by their ``as:``); the goal's
predicates are built fresh at each reset, stepped after every control step when they watch
the episode, and asked for their value at the end.
"""

from __future__ import annotations

import numpy as np
from mani_skill.utils.registration import register_env

from acfbt.core.acf import ObjectACFs
from acfbt.tasks.envs.base import MAX_EPISODE_STEPS, ACFTableEnv, Role
from acfbt.tasks.geometry import pose_matrix
from acfbt.tasks.layout import Workspace
from acfbt.tasks.objects import FAMILIES
from acfbt.tasks.predicate import Value, build_goal, predicates_in
from acfbt.tasks.task import SceneObject, TaskDef

ENV_ID = "ACF-Task-v1"


def _region(r) -> Workspace:
    (x0, y0), (x1, y1) = r
    return Workspace(x=(x0, x1), y=(y0, y1))


def role_of(obj: SceneObject, region) -> Role:
    """The env role of one scene object."""
    return Role(
        obj.name,
        obj.families,
        yaw=obj.yaw if obj.yaw is not None else (-np.pi, np.pi),
        region=_region(obj.region or region),
        split=obj.split,
        mesh=(obj.mesh, obj.acfs, obj.scale, obj.collision) if obj.is_mesh else None,
        colors=obj.colors,
        alternatives=tuple(
            ((o.mesh, o.acfs, o.scale, o.collision), o.colors) for o in obj.alternatives
        ),
    )


class EnvState:
    """The :class:`acfbt.tasks.predicate.SceneState` of an ACF table env."""

    def __init__(self, env: ACFTableEnv) -> None:
        self.env = env
        self.rest = {o.name: pose_matrix(o.actor.pose.sp) for o in env.plan.objects}

    def time(self) -> float:
        return self.env.sim_time

    def pose(self, name: str) -> np.ndarray:
        return self.env.object_pose(name)

    def rest_pose(self, name: str) -> np.ndarray:
        return self.rest[name]

    def acfs(self, name: str) -> ObjectACFs:
        return self.env.object_acfs(self.env.object(name))

    def in_cavity(self, container: str, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        return self.env.in_cavity(container, points, margin)

    def particles(self, source: str | None = None) -> np.ndarray:
        sources = [source] if source is not None else list(self.env.particles)
        arrays = [self.env.particle_positions(s) for s in sources]
        return np.concatenate(arrays) if arrays else np.zeros((0, 3))

    def particles_at_start(self, source: str) -> int:
        return sum(spec.count for spec in self.env.plan.liquids if spec.container == source)

    def on_table(self, points: np.ndarray) -> np.ndarray:
        return self.env.on_table(points)

    def grasping(self, name: str) -> bool:
        return bool(self.env.grasped([name]))

    def tcp(self) -> np.ndarray:
        return np.asarray(self.env.agent.tcp.pose.sp.p, dtype=np.float64)


@register_env(ENV_ID, max_episode_steps=MAX_EPISODE_STEPS)
class TaskEnv(ACFTableEnv):
    """**Task:** the one a task file declares (``task=TaskDef``).

    **Randomisations:** per scene object its family (one of those listed), shape (train or
    novel split), colour, yaw (in its range) and position (in its region); the number and
    families (or YCB objects) of distractors per clutter level; particle positions in filled
    containers. A YCB object has its own colours.

    **Success:** the task's goal (predicates on simulator state) holds at the end.
    """

    def __init__(self, *args, task: TaskDef, **kwargs) -> None:
        self.task = task
        self.pcm = task.physics.pcm
        self.particle_max_depenetration_velocity = task.physics.particle_max_depenetration_velocity
        scene = task.scene
        self.roles = tuple(role_of(o, scene.region) for o in scene.objects)
        self.distractor_categories = scene.distractors.pool(tuple(FAMILIES))
        self.default_distractors = dict(scene.distractors.count)
        self.fills = {o.name: (o.fill, o.liquid_color) for o in scene.objects if o.fill}
        kwargs.setdefault("clutter", scene.clutter)
        kwargs.setdefault("split", scene.split)
        self.goal = None
        super().__init__(*args, **kwargs)

    def reset_trackers(self) -> None:
        self.state = EnvState(self)
        self.goal = build_goal(self.task.goal)
        self.tracked = [p for p in predicates_in(self.goal) if p.tracks]
        for predicate in predicates_in(self.goal):
            predicate.reset(self.state)

    def track(self) -> None:
        for predicate in self.tracked:
            predicate.step(self.state)

    def goal_value(self) -> Value | None:
        return None if self.goal is None else self.goal.value(self.state)
