"""Where to put a held object down so it does not stand in the way of the next grasp.

The robot reaches an object from its own side: the arm sweeps the corridor between the
base and the object. A container put back where it was grasped can stand in another
object's corridor (drink serve: a mug in front of the bottle poured next), so ``clear_spots``
lists the nearest table spots that keeps every other object's corridor free and a
gap to every object. A mug is taken by its handle, from beside it: :func:`ways_in` adds the
spot the hand stands at to take the handle, so a bottle put down is not left in that way.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.core.vocabulary import PartClass
from acfbt.skills.grasping.candidates import PRE_GRASP_DISTANCE
from acfbt.skills.world_model import anchor

CORRIDOR_HALF_WIDTH = 0.10
"""Half width (m) of the strip between the base and an object that the arm sweeps to
reach it (a Panda hand is about 0.2 m across the fingers' opening direction)."""
MIN_GAP = 0.13
"""Least distance (m) between the placed object's centre and another object's."""
REACH = (0.35, 0.72)
"""Horizontal distances (m) from the base at which a tabletop place is comfortably reachable."""
CLEAR_RADII = (0.0, 0.06, 0.09, 0.12, 0.15, 0.18, 0.22, 0.26, 0.30, 0.34)
"""Rings (m) around the origin searched for a clear spot, nearest first. They reach past the
fan of corridors to three objects around a mug in the middle of the table (scenario "a mug
put back in the bottle's way": no spot within 22 cm was clear, and the mug went back into
the bottle's corridor)."""


def ways_in(obj: ObjectACFs, pre_distance: float = PRE_GRASP_DISTANCE) -> list[np.ndarray]:
    """The points the arm goes to in order to take ``obj`` (world): its anchor, and for a
    handle the hand's pre-grasp spot beside it, ``pre_distance`` back along the handle axis
    (the grasp comes from the handle's outer side; scenario "a bottle put down in a mug
    handle's way")."""
    points = [anchor(obj)]
    if obj.has(PartClass.HANDLE):
        handle = obj.part(PartClass.HANDLE)
        points.append(handle.keypoint - pre_distance * handle.axis)
    return points


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def blocks(spot, other, base, half_width: float = CORRIDOR_HALF_WIDTH) -> bool:
    """Whether an object at ``spot`` (x, y) stands in the corridor from ``base`` to
    ``other`` (the strip the arm sweeps to reach it, up to the object itself)."""
    spot, other, base = (np.asarray(v, dtype=np.float64)[:2] for v in (spot, other, base))
    return _segment_distance(spot, base, other) < half_width


def clear_spots(
    origin: Sequence[float],
    others: Sequence[Sequence[float]],
    base: Sequence[float],
    *,
    radii: Sequence[float] | None = None,
    directions: int = 16,
    min_gap: float = MIN_GAP,
    half_width: float = CORRIDOR_HALF_WIDTH,
    reach: tuple[float, float] = REACH,
) -> list[np.ndarray]:
    """Spots (x, y) on rings of ``radii`` (default ``CLEAR_RADII``) around ``origin``
    (``directions`` per ring), nearest the origin first (on a ring, nearest the base first),
    that are within ``reach`` of ``base``, at least ``min_gap`` from each of ``others`` and in
    none of their corridors."""
    radii = CLEAR_RADII if radii is None else radii
    origin = np.asarray(origin, dtype=np.float64)[:2]
    base = np.asarray(base, dtype=np.float64)[:2]
    others = [np.asarray(o, dtype=np.float64)[:2] for o in others]
    out: list[np.ndarray] = []
    for r in radii:
        angles = [0.0] if r == 0.0 else np.linspace(0.0, 2 * np.pi, directions, endpoint=False)
        ring = [origin + r * np.array([np.cos(a), np.sin(a)]) for a in angles]
        ok = [
            s
            for s in ring
            if reach[0] <= np.linalg.norm(s - base) <= reach[1]
            and all(np.linalg.norm(s - o) >= min_gap for o in others)
            and not any(blocks(s, o, base, half_width) for o in others)
        ]
        out += sorted(ok, key=lambda s: float(np.linalg.norm(s - base)))
    return out
