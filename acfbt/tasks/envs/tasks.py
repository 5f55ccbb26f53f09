"""The built-in ACF tasks (``acfbt.tasks.registry.register_task``; ManiSkill envs)."""

from __future__ import annotations

import numpy as np

from acfbt.tasks.envs.base import ACFTableEnv, Role
from acfbt.tasks.evaluators import GraspTracker, StirTracker, pour_result
from acfbt.tasks.layout import Workspace, clutter_spec
from acfbt.tasks.registry import register_task

HANDLE_TOWARD_ROBOT = (np.pi - np.deg2rad(110), np.pi + np.deg2rad(110))
"""Mug yaws whose handle (object +x) points within 110 degrees of the robot (world -x)."""

WIDE_REACH = Workspace(x=(-0.16, 0.10), y=(-0.23, 0.23))
NEAR_REACH = Workspace(x=(-0.13, 0.05), y=(-0.2, 0.2))
"""A spoon lying flat is grasped from above: it must lie nearer the robot than the cups."""
CYAN, YELLOW, AMBER = (0.1, 0.75, 0.95), (0.95, 0.85, 0.1), (0.85, 0.5, 0.15)


class _GraspTask(ACFTableEnv):
    """Shared evaluator of the grasp tasks: the ``target`` lifted 10 cm and held 1 s."""

    def reset_trackers(self) -> None:
        target = self.object("target")
        self.grasp = GraspTracker(rest_z=float(target.actor.pose.sp.p[2]))

    def track(self) -> None:
        target = self.object("target")
        z = float(target.actor.pose.sp.p[2])
        grasped = (
            bool(self.agent.is_grasping(target.actor)[0]) if z - self.grasp.rest_z > 0.02 else False
        )
        self.grasp.update(self.sim_time, z, grasped)

    def task_result(self):
        return self.grasp.result(f"the {self.object('target').category}")


@register_task("ACF-GraspMug-v1")
class GraspMugEnv(_GraspTask):
    """**Task:** grasp a mug by its handle and lift it.

    **Randomisations:** mug shape from the mug family (train or novel split); its yaw so the
    handle points within 110 degrees of the robot; position inside the reach region;
    distractors (bottle, bowl, spoon, spatula, hammer) and their shapes, colours, poses;
    clutter level.

    **Success:** the mug is lifted at least 10 cm above its rest height and held 1 s.
    """

    roles = (Role("target", ("mug",), yaw=HANDLE_TOWARD_ROBOT),)


@register_task("ACF-GraspBottle-v1")
class GraspBottleEnv(_GraspTask):
    """**Task:** grasp a bottle around its body and lift it.

    **Randomisations:** bottle shape (train or novel split), yaw, position; distractors
    (mug, bowl, spoon, spatula, hammer); clutter level.

    **Success:** the bottle is lifted at least 10 cm above its rest height and held 1 s.
    """

    roles = (Role("target", ("bottle",)),)


@register_task("ACF-GraspSpoon-v1")
class GraspSpoonEnv(_GraspTask):
    """**Task:** grasp a spoon by its stir part (the handle) and lift it.

    **Randomisations:** spoon shape (train or novel split), yaw, position; distractors
    (bottle, mug, bowl, spatula, hammer); clutter level.

    **Success:** the spoon is lifted at least 10 cm above its rest height and held 1 s.
    """

    roles = (Role("target", ("spoon",)),)


@register_task("ACF-Pour-v1")
class PourEnv(ACFTableEnv):
    """**Task:** pour the liquid of a pourer (a mug or a bottle) into a bowl.

    **Randomisations:** the pourer's category (mug or bottle) and shape, the bowl's shape;
    yaws (a mug's handle within 110 degrees of the robot), positions; distractors (spoon,
    spatula, hammer); clutter level. 48 particles of 4.5 mm radius start in the pourer.

    **Success:** particles received by the bowl / particles lost by the pourer > 0.7, with at
    least 30 % of the liquid poured.
    """

    roles = (
        Role("pourer", ("mug", "bottle"), yaw=HANDLE_TOWARD_ROBOT),
        Role("receiver", ("bowl",)),
    )
    distractor_categories = ("spoon", "spatula", "hammer")
    liquid_colors = {"pourer": CYAN}
    particles_per_pourer = 48

    def task_result(self):
        spec = self.plan.liquids[0]
        points = self.particle_positions("pourer")
        return pour_result(
            f"the {self.object('pourer').category}",
            "the bowl",
            spec.count,
            self.count_inside("pourer", points),
            self.count_inside("receiver", points),
        )


class _StirMixin:
    """Tracks the spoon's scoop keypoint against the receiver's container keypoint."""

    def reset_trackers(self) -> None:
        self.stir = StirTracker()

    def track(self) -> None:
        spoon = self.object_acfs(self.object("spoon"))
        receiver = self.object("receiver")
        scoop = spoon.part("scoop").keypoint
        keypoint = self.object_acfs(receiver).part("container").keypoint
        inside = bool(
            receiver.model.cavity.contains(
                (np.linalg.inv(self.object_pose("receiver")) @ np.append(scoop, 1.0))[:3][None]
            )[0]
        )
        self.stir.update(scoop, keypoint, inside)


@register_task("ACF-Stir-v1")
class StirEnv(_StirMixin, ACFTableEnv):
    """**Task:** grasp a spoon and stir the liquid in a bowl.

    **Randomisations:** spoon and bowl shapes, yaws, positions; distractors (bottle, mug,
    spatula, hammer); clutter level. 32 particles of 4.5 mm radius start in the bowl.

    **Success:** the spoon's scoop keypoint comes within 2 cm of the bowl's container keypoint
    and travels at least 4 cm inside the bowl (a stirring motion).
    """

    roles = (Role("spoon", ("spoon",)), Role("receiver", ("bowl",)))
    distractor_categories = ("bottle", "mug", "spatula", "hammer")
    liquid_colors = {"receiver": AMBER}
    particles_per_pourer = 32

    def task_result(self):
        return self.stir.result("the spoon", "the bowl")


@register_task("ACF-DrinkServe-v1")
class DrinkServeEnv(_StirMixin, ACFTableEnv):
    """**Task:** serve a drink: pour from a mug and from a bottle into a bowl, then stir.

    **Randomisations:** the shapes of mug, bottle, bowl and spoon, their yaws (the mug's
    handle within 110 degrees of the robot) and positions; 0-1 distractors (spatula,
    hammer) uncluttered, 2-3 cluttered. 40 cyan particles start in the mug, 40 yellow in
    the bottle.

    **Success:** both pours succeed (for each pourer: received / lost > 0.7 with at least 30 %
    poured) and the stir succeeds (scoop keypoint within 2 cm of the bowl's keypoint, 4 cm of
    stirring inside it).
    """

    roles = (
        Role("mug", ("mug",), yaw=HANDLE_TOWARD_ROBOT, region=WIDE_REACH),
        Role("bottle", ("bottle",), region=WIDE_REACH),
        Role("receiver", ("bowl",), region=WIDE_REACH),
        Role("spoon", ("spoon",), region=NEAR_REACH),
    )
    distractor_categories = ("spatula", "hammer")
    default_distractors = {"uncluttered": (0, 1), "cluttered": (2, 3)}
    liquid_colors = {"mug": CYAN, "bottle": YELLOW}
    particles_per_pourer = 40

    def task_result(self):
        parts, metrics, ok = [], {}, True
        for source in ("mug", "bottle"):
            points = self.particle_positions(source)
            success, reason, m = pour_result(
                f"the {source}",
                "the bowl",
                self.num_particles,
                self.count_inside(source, points),
                self.count_inside("receiver", points),
            )
            ok &= success
            metrics[f"pour_{source}"] = m
            parts.append(("pour from the " + source, success, reason))
        success, reason, m = self.stir.result("the spoon", "the bowl")
        ok &= success
        metrics["stir"] = m
        parts.append(("stir", success, reason))
        failed = [f"{name}: {r}" for name, s, r in parts if not s]
        return ok, ("all of pour, pour, stir succeeded" if ok else "; ".join(failed)), metrics


@register_task("ACF-Scene-v1")
class SceneEnv(ACFTableEnv):
    """**Task:** none; a tabletop of random ACF objects for perception datasets.

    **Randomisations:** ``num_objects`` objects of any category (default 3-4 uncluttered,
    5-7 cluttered), or exactly the listed ``categories``; shapes from the train or novel
    split, colours, yaws, positions.

    **Success:** not defined (always False).
    """

    default_distractors = {"uncluttered": (3, 4), "cluttered": (5, 7)}

    def __init__(
        self, *args, num_objects: int | None = None, categories: list[str] | None = None, **kwargs
    ):
        anywhere = clutter_spec(kwargs.get("clutter", "uncluttered")).workspace
        self.roles = tuple(
            Role(f"object_{i}", (c,), region=anywhere) for i, c in enumerate(categories or ())
        )
        if categories is not None and num_objects is None:
            num_objects = 0
        super().__init__(*args, num_distractors=num_objects, **kwargs)

    def task_result(self):
        return False, "ACF-Scene-v1 has no task", {}
