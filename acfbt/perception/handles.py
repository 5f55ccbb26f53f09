"""A mug's handle found in the depth points around its perceived body.

The network's handle is one or two dozen pixels of a thin part and is the part it misses
most on shapes it was not trained on; its container (the whole body) it finds within a few
millimetres. A handle is what stands out of that body: around the container's axis the
seen surface keeps to the body's radius at every bearing but the handle's, where it
reaches a few centimetres further. A neighbour standing close is told apart by what a
handle does not do: stand on the table, rise above the rim, span a wide arc or go on
further out. ``fit_handle`` finds that bearing and puts the handle's ACF on the bar (the
paper's convention: the keypoint in the middle of the part, the axis from the handle's
outer side toward the container); ``refine.refine_handles`` uses it for every upright
mug, in place of the network's handle or where it saw none. The thresholds were chosen on
the rich val split (``--shapes rich``), never on a YCB view.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acfbt.core.acf import ACF
from acfbt.core.vocabulary import PartClass


@dataclass(frozen=True)
class HandleFit:
    """Geometry of the search (metres, degrees)."""

    reach: float = 0.06
    """How far beyond the body's radius a handle may reach (a neighbour further out is not it)."""
    stand_out: float = 0.012
    """How far beyond the body's radius the seen surface must reach at a bearing to be a handle."""
    bin_deg: float = 10.0
    """Width of the bearing bins around the container's axis."""
    min_points: int = 12
    """Fewest seen points outside the body that make a handle."""
    max_tilt_deg: float = 30.0
    """Only containers standing this near upright (a lying mug's height is not known)."""
    bar: float = 0.008
    """Points this near the handle's outermost reach are its bar (the rest its arms)."""
    max_radius: float = 0.08
    """The widest body searched (its radius)."""
    max_width_deg: float = 70.0
    """The widest a handle spans in bearing around the axis (a neighbour spans more)."""
    table_gap: float = 0.003
    """Points lower than this above the table are the table."""
    rim_gap: float = 0.003
    """Points higher than this above the rim are no mug's."""
    handle_above_table: float = 0.006
    """A handle starts higher than this above the table; what stands out of the body lower
    stands on the table: a neighbour."""
    beyond: float = 0.03
    """How far past a handle's reach a neighbour's points are looked for."""
    max_beside: float = 0.15
    """A run of bearings with more neighbour points (on the table, above the rim, further
    out) than this share of its handle points is a neighbour; of the runs left, the one with
    the most points is the handle."""


def _runs(occupied: np.ndarray) -> list[np.ndarray]:
    """The runs of neighbouring occupied bins (indices), around the circle."""
    n = len(occupied)
    if occupied.all():
        return [np.arange(n)]
    start = int(np.flatnonzero(~occupied)[0])
    runs, run = [], []
    for k in range(start, start + n + 1):
        if occupied[k % n]:
            run.append(k % n)
        elif run:
            runs.append(np.array(run))
            run = []
    return runs


def fit_handle(
    points: np.ndarray, container: ACF, table_z: float = 0.0, fit: HandleFit | None = None
) -> ACF | None:
    """The handle of an upright container from its seen ``points`` (N x 3, the same frame
    as ``container``, world: z up, the table at ``table_z``); None where nothing stands out
    of the body at any bearing, or the container is not upright."""
    fit = fit or HandleFit()
    a = container.axis / np.linalg.norm(container.axis)
    if a[2] < np.cos(np.radians(fit.max_tilt_deg)):
        return None
    c = container.keypoint
    half = float(c[2] - table_z) / a[2]  # the keypoint is the body's centre
    if half <= 0.0:
        return None
    d = np.asarray(points, dtype=np.float64).reshape(-1, 3) - c
    t = d @ a
    radial = d - t[:, None] * a
    rho = np.linalg.norm(radial, axis=1)
    u = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    bearing = np.degrees(np.arctan2(radial @ np.cross(a, u), radial @ u)) % 360.0
    nbins = int(round(360.0 / fit.bin_deg))
    bins = (bearing // fit.bin_deg).astype(int) % nbins
    above_table = d[:, 2] + c[2] - table_z
    lifted = above_table > fit.table_gap  # not the table
    body_height = lifted & (t < half)  # above the table, below the rim
    # the body's radius: the median over bearings of the furthest seen point near the
    # axis at each (a handle covers a few bins of many)
    inner = body_height & (rho < fit.max_radius)
    reach_per_bin = np.full(nbins, -np.inf)
    np.maximum.at(reach_per_bin, bins[inner], rho[inner])
    if np.count_nonzero(np.isfinite(reach_per_bin)) < 3:
        return None
    body = float(np.median(reach_per_bin[np.isfinite(reach_per_bin)]))
    band = (rho > body + fit.stand_out) & (rho < body + fit.reach)
    out = band & body_height & (above_table > fit.handle_above_table)
    # beside it, what stands on the table or rises above the rim is a neighbour
    beside = band & ((lifted & ~out & (t < half)) | (t >= half + fit.rim_gap))
    # and what goes on further out than a handle reaches
    beside |= lifted & (rho >= body + fit.reach) & (rho < body + fit.reach + fit.beyond)
    counts = np.bincount(bins[out], minlength=nbins)
    others = np.bincount(bins[beside], minlength=nbins)
    best, best_n = None, 0
    for run in _runs(counts > 0):
        n = int(counts[run].sum())
        narrow = len(run) * fit.bin_deg <= fit.max_width_deg
        alone = others[run].sum() <= fit.max_beside * n
        if narrow and alone and n > best_n:
            best, best_n = run, n
    if best is None or best_n < fit.min_points:
        return None
    handle = out & np.isin(bins, best)
    outer = float(rho[handle].max())
    on_bar = handle & (rho > outer - fit.bar)
    direction = radial[on_bar].sum(0)
    direction -= (direction @ a) * a
    direction /= np.linalg.norm(direction)
    height = 0.5 * (t[on_bar].min() + t[on_bar].max())
    radius = float(np.median(rho[on_bar]))
    keypoint = c + height * a + radius * direction
    return ACF(
        PartClass.HANDLE,
        keypoint,
        -direction,
        confidence=container.confidence,
        frame=container.frame,
    )
