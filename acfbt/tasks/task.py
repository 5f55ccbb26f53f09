"""A task as data: the scene (what is on the table) and the goal (what counts as done).

Parsed from a task file or a tree file's inline ``task:`` by :mod:`acfbt.tasks.taskfile`;
built into a ManiSkill env by :mod:`acfbt.tasks.envs.task_env`. Plain frozen dataclasses,
picklable, so evaluation workers receive them as they are.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

REACH = ((-0.14, -0.22), (0.10, 0.22))
"""Default region of a task's own objects: comfortably inside the Panda's reach."""
DEFAULT_DISTRACTORS = {"uncluttered": (1, 2), "cluttered": (3, 5)}
CYAN = (0.1, 0.75, 0.95)
DEFAULT_MAX_SIM_TIME = 120.0
"""Simulated seconds an episode of a task runs before it times out, unless it says otherwise."""


@dataclass(frozen=True)
class SceneObject:
    """One named object of the scene (``as:``): from a procedural family, a mesh file, or a
    YCB asset (a mesh file with its shipped sidecar and convex parts)."""

    name: str
    families: tuple[str, ...] = ()
    """One is drawn per episode (``family: [mug, bottle]``); empty for a mesh object."""
    mesh: str | None = None
    acfs: str | None = None
    scale: float = 1.0
    collision: str | None = None
    """The committed convex parts' folder of a YCB asset (``ycb:``); None: coacd's cache."""
    ycb: str | None = None
    """The YCB asset id the mesh, sidecar and parts come from (``ycb: 024_bowl``)."""
    colors: tuple[tuple[str, tuple[float, float, float]], ...] | None = None
    """A YCB object's own colours per part (its asset's); None: a random colour."""
    alternatives: tuple[SceneObject, ...] = ()
    """Other YCB objects it may be drawn as instead, each with equal chance
    (``ycb: [025_mug, 006_mustard_bottle]``: this one is the first)."""
    split: str | None = None
    """Shape range (train | novel); None: the task's ``split`` option."""
    fill: int = 0
    """Liquid particles spawned in its cavity at reset."""
    liquid_color: tuple[float, float, float] = CYAN
    yaw: tuple[float, float] | None = None
    """Yaw range in radians; None: any yaw."""
    region: tuple[tuple[float, float], tuple[float, float]] | None = None
    """Where its centre may be placed ((x0, y0), (x1, y1)); None: the scene's region."""

    @property
    def is_mesh(self) -> bool:
        return self.mesh is not None


@dataclass(frozen=True)
class Distractors:
    """Extra random objects: how many per clutter level (a range), from which families."""

    count: dict[str, tuple[int, int]] = field(default_factory=lambda: dict(DEFAULT_DISTRACTORS))
    families: tuple[str, ...] = ()
    """Empty: every family (unless ``ycb`` names the pool)."""
    ycb: tuple[str, ...] = ()
    """YCB asset ids drawn from as well (``ycb: [033_spatula, 048_hammer]``); with no
    ``families`` given, the pool is these alone."""

    def pool(self, every_family: tuple[str, ...]) -> tuple[str, ...]:
        """What a distractor is drawn from: family names and YCB ids (``ycb:ID``)."""
        families = self.families or (() if self.ycb else every_family)
        return (*families, *(f"ycb:{i}" for i in self.ycb))


@dataclass(frozen=True)
class Scene:
    objects: tuple[SceneObject, ...] = ()
    distractors: Distractors = field(default_factory=Distractors)
    clutter: str = "uncluttered"
    split: str = "train"
    region: tuple[tuple[float, float], tuple[float, float]] = REACH

    def object(self, name: str) -> SceneObject:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(f"the scene has no object {name!r}")


@dataclass(frozen=True)
class Physics:
    """The task's simulator settings where they differ from ManiSkill's defaults."""

    pcm: bool = True
    """PhysX's persistent contact manifolds. Off for a scene where a scanned utensil's
    slender convex parts stir a bowl full of particles: the manifolds flung particles and
    bowl at metres per second (scenario "a scanned spoon stirring a bowl of two pours")."""

    particle_max_depenetration_velocity: float | None = None
    """The fastest (m/s) PhysX may push a liquid particle out of a shape it overlaps; None
    keeps PhysX's (unbounded). Bounded for a scanned mug whose thin convex parts a particle
    sinks into while the mug is carried and tilted: pushed out at once, the particle is
    flung across the table (scenario "a mug's liquid flung out of its scanned walls")."""


@dataclass(frozen=True)
class GoalNode:
    """A goal tree: a predicate with its (validated, YAML-named) parameters, or a combinator
    (``all``, ``any``, ``not``) with children."""

    name: str
    params: dict[str, Any] = field(default_factory=dict)
    children: tuple[GoalNode, ...] = ()

    def words(self) -> str:
        """The goal in one line (``more than 0.7 of what leaves pourer poured into cup, and
        pourer upright within 10 deg``)."""
        if self.name in ("all", "any"):
            joint = ", and " if self.name == "all" else ", or "
            return joint.join(c.words() for c in self.children)
        if self.name == "not":
            return f"not ({self.children[0].words()})"
        from acfbt.tasks.predicate import predicate_classes

        cls = predicate_classes().get(self.name)
        if cls is None:
            args = ", ".join(f"{k}={v}" for k, v in self.params.items())
            return f"{self.name}({args})"
        return cls.words(self.params)


@dataclass(frozen=True)
class TaskDef:
    """One task: id, description, scene, goal and its simulated-time limit."""

    id: str
    scene: Scene
    goal: GoalNode
    description: str = ""
    max_sim_time: float = DEFAULT_MAX_SIM_TIME
    source: str = "built-in"
    file: str = ""
    physics: Physics = field(default_factory=Physics)

    def objects_in_words(self) -> str:
        """``pourer: bottle (60 particles), cup: mug (novel)``."""
        out = []
        for o in self.scene.objects:
            ycb = "/".join(x.ycb or "" for x in (o, *o.alternatives))
            what = "/".join(o.families) or (f"ycb {ycb}" if o.ycb else f"mesh {o.mesh}")
            extra = [f"{o.fill} particles"] if o.fill else []
            extra += [o.split] if o.split else []
            out.append(f"{o.name}: {what}" + (f" ({', '.join(extra)})" if extra else ""))
        return ", ".join(out)
