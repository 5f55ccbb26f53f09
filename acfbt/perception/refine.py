"""The parts the depth points place better than the network, applied to a view or the
fused objects.

Two fits read the seen surface instead of the network's thin parts: a mug's handle
(``handles.fit_handle``; ``handles: depth``, ``perception.handles``) and a lying utensil's
stir and scoop (``utensils.fit_utensil``; ``utensils: depth``, ``perception.utensils``).
Each is chosen by its own option, so an estimator's behaviour is what its tree file says;
``network`` keeps the network's part. Both fit in the world (z up, the table at z = 0) and
``refit`` puts what they find back in each object's frame.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from acfbt.core.acf import ACF, WORLD, ObjectACFs
from acfbt.core.observation import CameraFrame
from acfbt.core.vocabulary import Category, PartClass
from acfbt.perception.handles import HandleFit, fit_handle
from acfbt.perception.inference import PartDetection
from acfbt.perception.utensils import UtensilFit, fit_utensil

WorldFit = Callable[[ObjectACFs, ObjectACFs], dict[PartClass, ACF] | None]
"""``fit(obj, in_world)``: the parts fitted to an object (``in_world``: its parts in the
world), in the world; None or empty where the fit keeps the object as it is."""


def refit(
    objects: list[ObjectACFs], to_world: np.ndarray | None, fit: WorldFit
) -> list[ObjectACFs]:
    """``objects`` (in the frame ``to_world`` maps to the world; None: the world) with the
    parts ``fit`` finds for each in the world put in the object's frame in place of its own
    (or added); objects it finds none for as they were."""
    to_world = np.eye(4) if to_world is None else np.asarray(to_world, dtype=np.float64)
    from_world = np.linalg.inv(to_world)
    out = []
    for obj in objects:
        fitted = fit(obj, obj.transformed(to_world, WORLD))
        if not fitted:
            out.append(obj)
            continue
        back = {k: acf.transformed(from_world, obj.frame) for k, acf in fitted.items()}
        out.append(replace(obj, parts={**obj.parts, **back}))
    return out


def refine_handles(
    objects: list[ObjectACFs],
    points_world: np.ndarray,
    to_world: np.ndarray | None = None,
    fit: HandleFit | None = None,
) -> list[ObjectACFs]:
    """``objects`` (``refit``) with each upright mug's handle fitted to the depth
    ``points_world`` (N x 3) where a handle stands out of its body, with the confidence of
    the network's handle where it saw one, else of the body; other objects, and mugs where
    nothing stands out, as they were."""

    def handle(obj: ObjectACFs, world: ObjectACFs) -> dict[PartClass, ACF] | None:
        if obj.category is not Category.MUG or not world.has(PartClass.CONTAINER):
            return None
        container = world.part(PartClass.CONTAINER)
        found = fit_handle(points_world, container, fit=fit)
        if found is None:
            return None
        seen = obj.parts.get(PartClass.HANDLE)
        confidence = container.confidence if seen is None else seen.confidence
        return {PartClass.HANDLE: replace(found, confidence=confidence)}

    return refit(objects, to_world, handle)


def refine_utensils(
    objects: list[ObjectACFs],
    points_world: np.ndarray,
    to_world: np.ndarray | None = None,
    fit: UtensilFit | None = None,
) -> list[ObjectACFs]:
    """``objects`` (``refit``) with each lying utensil's stir and scoop fitted to the depth
    ``points_world`` (N x 3) where they make a utensil's blob, at the network's
    confidences; other objects, and utensils whose points do not, as they were."""

    def utensil(obj: ObjectACFs, world: ObjectACFs) -> dict[PartClass, ACF] | None:
        if not world.has(PartClass.STIR):
            return None
        scoop = world.parts.get(PartClass.SCOOP)
        fitted = fit_utensil(points_world, world.part(PartClass.STIR), scoop, fit=fit)
        return None if fitted is None else {a.part: a for a in fitted if a is not None}

    return refit(objects, to_world, utensil)


def refine_objects(
    objects: list[ObjectACFs],
    points_world: np.ndarray,
    to_world: np.ndarray | None = None,
    handles: str = "depth",
    utensils: str = "depth",
) -> list[ObjectACFs]:
    """``objects`` (in the frame ``to_world`` maps to the world; None: the world) with the
    parts whose rule is ``depth`` fitted to the depth ``points_world`` (N x 3)."""
    if handles == "depth":
        objects = refine_handles(objects, points_world, to_world)
    if utensils == "depth":
        objects = refine_utensils(objects, points_world, to_world)
    return objects


def refine_view(
    parts: list[PartDetection],
    objects: list[ObjectACFs],
    frame: CameraFrame,
    points: np.ndarray | None = None,
    handles: str = "depth",
    utensils: str = "depth",
) -> tuple[list[PartDetection], list[ObjectACFs]]:
    """One view's part detections and objects (its camera frame) refined on the view's
    depth points (``points``, its ``seen_points()`` where the caller has them already;
    ``refine_objects``); each refitted part's detection follows its ACF, so the per-part
    metrics score the parts the robot uses."""
    points = frame.seen_points() if points is None else points
    refined = refine_objects(objects, points, frame.cam2world, handles, utensils)
    parts = list(parts)
    for before, after in zip(objects, refined, strict=True):
        for key, new in after.parts.items():
            old = before.parts.get(key)
            if new is old:
                continue
            if old is not None:
                parts = [
                    p
                    for p in parts
                    if p.part is not key or not np.allclose(p.keypoint, old.keypoint)
                ]
            parts.append(PartDetection(key, new.keypoint, new.axis, new.confidence, 0))
    return parts, refined
