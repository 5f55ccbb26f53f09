"""The loaded, validated form of a tree file: subtree calls expanded, parameters validated.

The builder (``acfbt.trees.builder``) turns a ``TreeSpec`` into py_trees behaviours.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from acfbt.skills.api import SkillParams
from acfbt.skills.motion.timing import ACCELERATION_SCALING, VELOCITY_SCALING
from acfbt.skills.registry import SkillEntry
from acfbt.tasks.task import DEFAULT_MAX_SIM_TIME, TaskDef


@dataclass(frozen=True)
class TaskSpec:
    """``task:`` of a tree file: a task id and its options (clutter, ...); ``definition``
    holds an inline task (``scene:``/``goal:`` in the tree file), else the id is looked up
    in the task registry when the env is built."""

    id: str
    options: dict[str, Any] = field(default_factory=dict)
    definition: TaskDef | None = None

    def resolve(self) -> TaskDef:
        """The task's definition (inline, or registered under ``id``)."""
        if self.definition is not None:
            return self.definition
        from acfbt.tasks.registry import get_task

        return get_task(self.id)

    def max_sim_time(self) -> float:
        """The task's simulated-time limit; 120 s for an id no task file declares (an
        episode factory of the caller's own, as in tests)."""
        from acfbt.tasks.registry import REGISTRY

        if self.definition is None and self.id not in REGISTRY.all():
            return DEFAULT_MAX_SIM_TIME
        return self.resolve().max_sim_time


@dataclass(frozen=True)
class PerceptionSpec:
    """``perception:`` of a tree file: an estimator name and its options."""

    name: str = "oracle"
    options: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class MotionSpec:
    """``motion:`` of a tree file: the fractions of the Panda's datasheet joint velocity and
    acceleration limits the tree's motions are timed within, as MoveIt's scaling factors.
    A skill's own speeds (a pour's tilt, a stir's strokes) are fractions of these limits.
    ``ik_restarts`` bounds the random restarts of every IK query (None: each caller's own
    rounds), and with it what a failing candidate search costs."""

    velocity_scaling: float = VELOCITY_SCALING
    acceleration_scaling: float = ACCELERATION_SCALING
    ik_restarts: int | None = None


@dataclass(frozen=True)
class Scope:
    """A blackboard scope: the root tree or one subtree call.

    A local key ``k`` lives at ``remap[k]`` when the caller remapped it with ``with:``,
    otherwise at ``prefix + k`` (py_trees absolute key names, such as ``/pour_into[0]/pourer``).
    """

    prefix: str = "/"
    remap: tuple[tuple[str, str], ...] = ()

    def full_key(self, key: str) -> str:
        for local, full in self.remap:
            if local == key:
                return full
        return self.prefix + key

    def key_map(self) -> dict[str, str]:
        return dict(self.remap)


@dataclass
class NodeSpec:
    """One node of the expanded tree.

    ``kind`` is the node type: a composite (``sequence``, ``selector``, ``parallel``), a
    decorator (``retry``, ``timeout``, ...), ``call`` or ``skill``. ``options`` holds the
    composite/decorator options (``memory``, ``policy``, ``times``, ``seconds``);
    ``skill``/``params`` are set for skills, ``subtree`` for calls (whose one child is the
    subtree's root). ``scope`` is the blackboard scope the node's references resolve in.
    """

    kind: str
    name: str
    children: list[NodeSpec] = field(default_factory=list)
    options: dict[str, Any] = field(default_factory=dict)
    skill: SkillEntry | None = None
    params: SkillParams | None = None
    subtree: str | None = None
    bindings: dict[str, Any] = field(default_factory=dict)
    scope: Scope = field(default_factory=Scope)
    file: str = ""
    line: int = 0

    def walk(self):
        """This node and all below it, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()


@dataclass
class TreeSpec:
    """A validated tree file, ready to build and run."""

    name: str
    file: str
    root: NodeSpec
    task: TaskSpec | None = None
    perception: PerceptionSpec = field(default_factory=PerceptionSpec)
    motion: MotionSpec = field(default_factory=MotionSpec)
    blackboard: dict[str, Any] = field(default_factory=dict)
    subtrees: tuple[str, ...] = ()
    description: str = ""
