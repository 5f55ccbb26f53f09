"""The parts the depth points place better than the network, applied to a view or the
fused objects.

Two fits read the seen surface instead of the network's thin parts: a mug's handle
(``handles: depth``, ``perception.handles``) and a lying utensil's stir and scoop
(``utensils: depth``, ``perception.utensils``). Each is chosen by its own option, so an
estimator's behaviour is what its tree file says; ``network`` keeps the network's part.
"""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.core.observation import CameraFrame
from acfbt.perception.handles import refine_handles
from acfbt.perception.inference import PartDetection
from acfbt.perception.utensils import refine_utensils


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
