"""Detections the scenarios build by hand: what an estimator would report."""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ACF, WORLD, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass


def bowl(keypoint, confidence: float, frame: str = WORLD, object_id: str = "det_0") -> ObjectACFs:
    """A bowl seen by its container part alone, axis up, in ``frame``."""
    return container(Category.BOWL, keypoint, confidence, frame=frame, object_id=object_id)


def container(
    category: Category,
    keypoint,
    confidence: float,
    handle=None,
    frame: str = WORLD,
    object_id: str = "det_0",
) -> ObjectACFs:
    """A standing container of ``category`` in ``frame``, axis up; with a handle part at
    ``handle`` where given."""
    at = {PartClass.CONTAINER: keypoint, PartClass.HANDLE: handle}
    parts = {
        part: ACF.from_unnormalised(
            part, np.asarray(point, float), [0, 0, 1.0], confidence=confidence, frame=frame
        )
        for part, point in at.items()
        if point is not None
    }
    return ObjectACFs(object_id, category, parts, confidence=confidence)


def utensil(
    stir_at,
    scoop_at,
    confidence: float,
    category: Category = Category.SPOON,
    object_id: str = "det_0",
) -> ObjectACFs:
    """A utensil lying on the table as the network names it (``category``): its stir at
    ``stir_at`` (x, y), its axis toward the scoop at ``scoop_at``, that axis up; both 2 cm
    above the table."""
    parts = {
        PartClass.STIR: ACF.from_unnormalised(
            PartClass.STIR,
            [*stir_at, 0.02],
            [*np.subtract(scoop_at, stir_at), 0.0],
            confidence=confidence,
        ),
        PartClass.SCOOP: ACF(PartClass.SCOOP, [*scoop_at, 0.02], [0, 0, 1.0], confidence),
    }
    return ObjectACFs(object_id, category, parts, confidence=confidence)


def utensil_between(
    tail, tip, confidence: float, category: Category = Category.SPOON, object_id: str = "det_0"
) -> ObjectACFs:
    """:func:`utensil` lying from ``tail`` to ``tip`` (x, y): its stir 30 % of the way,
    mid-handle, its scoop 80 %, mid-head (a head past 60 % of the length, as
    :func:`lying_utensil_points` draws it with ``neck=0.6``)."""
    tail, tip = np.asarray(tail, float), np.asarray(tip, float)
    return utensil(
        tail + 0.3 * (tip - tail), tail + 0.8 * (tip - tail), confidence, category, object_id
    )


def body_points(centre, a: float, b: float, top: float, n: int = 360) -> np.ndarray:
    """Points on the side of an upright elliptic cylinder standing on the table (half axes
    ``a`` on x, ``b`` on y, ``top`` high): what the cameras see of a body, all round."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rings = [
        np.stack([centre[0] + a * np.cos(t), centre[1] + b * np.sin(t), np.full(n, z)], axis=1)
        for z in np.arange(0.005, top, 0.004)
    ]
    return np.concatenate(rings)


def lying_utensil_points(
    tail, tip, neck: float, handle_width: float, head_width: float, top: float = 0.015
) -> np.ndarray:
    """Points on top of a utensil lying on the table from ``tail`` to ``tip`` (x, y): a
    handle ``handle_width`` wide up to ``neck`` (its fraction of the length), then a head
    ``head_width`` wide, ``top`` above the table, 2 mm apart: what the cameras see of it."""
    tail, tip = np.asarray(tail, float), np.asarray(tip, float)
    along = (tip - tail) / np.linalg.norm(tip - tail)
    across = np.array([-along[1], along[0]])
    length = float(np.linalg.norm(tip - tail))
    points = []
    for s in np.arange(0.0, length, 0.002):
        width = handle_width if s < neck * length else head_width
        for w in np.arange(-width / 2, width / 2 + 1e-9, 0.002):
            points.append([*(tail + s * along + w * across), top])
    return np.asarray(points)
