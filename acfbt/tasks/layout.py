"""Seeded placement of objects on the table without overlap, at a clutter level.

Footprints are oriented rectangles (an object's table-plane bounding box at its yaw),
inflated by half the level's gap; overlap is tested with separating axes. Placement is
rejection sampling inside the reachable workspace. A scene that cannot be placed raises
``PlacementError`` after a bounded number of tries, never overlapping objects or hanging.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CLUTTER_LEVELS = ("uncluttered", "cluttered")


class PlacementError(ValueError):
    """The requested objects do not fit on the table at this clutter level."""


@dataclass(frozen=True)
class Workspace:
    """Rectangle of the table (world x, y) where object centres may go; Panda base at x=-0.615."""

    x: tuple[float, float] = (-0.22, 0.16)
    y: tuple[float, float] = (-0.32, 0.32)

    @property
    def area(self) -> float:
        return (self.x[1] - self.x[0]) * (self.y[1] - self.y[0])


@dataclass(frozen=True)
class ClutterSpec:
    gap: float  # minimum free distance between footprints
    workspace: Workspace


CLUTTER = {
    "uncluttered": ClutterSpec(gap=0.05, workspace=Workspace()),
    "cluttered": ClutterSpec(gap=0.008, workspace=Workspace(x=(-0.18, 0.12), y=(-0.24, 0.24))),
}


def clutter_spec(level: str) -> ClutterSpec:
    if level not in CLUTTER:
        raise ValueError(f"unknown clutter level {level!r}; expected one of: {', '.join(CLUTTER)}")
    return CLUTTER[level]


@dataclass(frozen=True)
class Footprint:
    """An object's table-plane box in its own frame: centre offset and half extents."""

    offset: tuple[float, float]
    half: tuple[float, float]


def _corners(fp: Footprint, xy: np.ndarray, yaw: float, pad: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    r = np.array([[c, -s], [s, c]])
    hx, hy = fp.half[0] + pad, fp.half[1] + pad
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]]) + np.asarray(fp.offset)
    return local @ r.T + xy


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test of two convex quadrilaterals (4, 2)."""
    for poly in (a, b):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def place_footprints(
    footprints: list[Footprint],
    yaws: list[float],
    rng: np.random.Generator,
    level: str = "uncluttered",
    regions: dict[int, Workspace] | None = None,
    tries: int = 300,
) -> np.ndarray:
    """Non-overlapping centres (N, 2) for objects at the given yaws. ``regions`` narrows
    where particular objects may go (task objects within easy reach)."""
    spec = clutter_spec(level)
    regions = regions or {}
    pad = spec.gap / 2
    needed = sum(4 * (f.half[0] + pad) * (f.half[1] + pad) for f in footprints)
    if needed > 0.8 * spec.workspace.area:
        raise PlacementError(
            f"{len(footprints)} objects need about {needed:.3f} m^2 of table but the {level} workspace "
            f"has {spec.workspace.area:.3f} m^2; use fewer objects or the cluttered level"
        )
    centres = np.full((len(footprints), 2), np.nan)
    placed: list[np.ndarray] = []
    order = sorted(
        range(len(footprints)),
        key=lambda i: (i not in regions, -footprints[i].half[0] * footprints[i].half[1]),
    )
    for i in order:
        ws = regions.get(i, spec.workspace)
        for _ in range(tries):
            xy = np.array([rng.uniform(*ws.x), rng.uniform(*ws.y)])
            quad = _corners(footprints[i], xy, yaws[i], pad)
            if not any(_overlap(quad, other) for other in placed):
                centres[i] = xy
                placed.append(quad)
                break
        else:
            raise PlacementError(
                f"could not place object {i + 1} of {len(footprints)} (footprint {2 * footprints[i].half[0]:.2f} x "
                f"{2 * footprints[i].half[1]:.2f} m) without overlap after {tries} tries at clutter level {level!r}; "
                "use fewer objects"
            )
    return centres


def footprints_overlap(
    fp_a: Footprint, xy_a, yaw_a, fp_b: Footprint, xy_b, yaw_b, pad: float = 0.0
) -> bool:
    """Whether two placed footprints overlap (for tests and checks)."""
    return _overlap(
        _corners(fp_a, np.asarray(xy_a), yaw_a, pad), _corners(fp_b, np.asarray(xy_b), yaw_b, pad)
    )
