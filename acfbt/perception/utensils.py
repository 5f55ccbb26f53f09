"""A lying utensil's stir and scoop ACFs fitted to the depth points around it.

The network finds a spoon where it lies, but its stir axis and keypoint are read from a
part a few pixels wide and are off by more than its accuracy asks on shapes it was not
trained on. The depth points say more: a utensil on the table is a long, thin blob of
points a little above it, narrow along its handle and wider at its head. ``fit_utensil``
grows that blob from the network's stir and scoop keypoints, takes its long axis, finds
the head at its wider end and the neck where the width first grows, and puts the ACFs by
the paper's conventions: the stir keypoint in the middle of the handle (tail to neck),
its axis from the tail toward the head (with the handle's rise); the scoop keypoint at
the centre of the head, its axis up. ``refine.refine_utensils`` uses it for every lying
spoon, spatula and hammer. The thresholds were chosen on the rich val split (``--shapes
rich``), never on a YCB view.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial import cKDTree

from acfbt.core.acf import ACF


@dataclass(frozen=True)
class UtensilFit:
    """Geometry of the fit (metres, degrees)."""

    lifted: float = 0.002
    """Points lower than this above the table are the table."""
    top: float = 0.04
    """Points higher than this above the table are no lying utensil's."""
    link: float = 0.01
    """Points nearer each other than this belong to the same blob."""
    seed_radius: float = 0.015
    """The blob grows from the points this near the network's stir or scoop keypoint."""
    min_points: int = 20
    """Fewest lifted points within ``max_length`` of the network's stir that make a fit
    (the blob grown from them may still be smaller)."""
    min_length: float = 0.08
    """The shortest utensil (a shorter blob is a piece of one, or something else)."""
    max_length: float = 0.4
    """The longest utensil; also how far from the network's keypoint points are looked for."""
    max_width: float = 0.12
    """The widest utensil across its long axis (a wider blob has grown into a neighbour)."""
    step: float = 0.01
    """Length of the slices along the long axis whose widths find the head."""
    head_ratio: float = 1.5
    """A slice this many times wider than the handle is the head's."""
    max_tilt_deg: float = 30.0
    """Only utensils lying this near flat (one standing in a cup is not a blob on the table)."""


def _grown(points: np.ndarray, seeds: np.ndarray, link: float) -> np.ndarray:
    """Which ``points`` are joined to a seed by steps shorter than ``link`` (a mask)."""
    tree = cKDTree(points)
    reached = seeds.copy()
    frontier = np.flatnonzero(seeds)
    while len(frontier):
        hits = tree.query_ball_point(points[frontier], link)
        new = np.unique(np.fromiter((j for h in hits for j in h), dtype=np.int64))
        new = new[~reached[new]] if len(new) else new
        reached[new] = True
        frontier = new
    return reached


def _widths(s: np.ndarray, w: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Slice index of every point along ``s`` and each slice's width across (NaN where a
    slice has fewer than two points)."""
    n = max(1, int(np.ceil((s.max() - s.min()) / step)))
    index = np.minimum(((s - s.min()) / step).astype(int), n - 1)
    widths = np.full(n, np.nan)
    for i in range(n):
        across = w[index == i]
        if len(across) >= 2:
            widths[i] = np.ptp(across)
    return index, widths


@dataclass(frozen=True)
class LyingBlob:
    """The depth points of a utensil lying on the table, in its own axes: ``s`` along its
    long axis ``along`` and ``w`` across it (``across``), both from ``centre``."""

    points: np.ndarray
    centre: np.ndarray
    along: np.ndarray
    across: np.ndarray
    s: np.ndarray
    w: np.ndarray


def lying_blob(
    points: np.ndarray,
    stir: ACF,
    scoop: ACF | None = None,
    table_z: float = 0.0,
    fit: UtensilFit | None = None,
) -> LyingBlob | None:
    """The blob of the seen ``points`` (N x 3, world: z up, the table at ``table_z``) a
    little above the table joined to those around ``stir``'s (and ``scoop``'s) keypoint,
    in its long axes; None where ``stir`` is tipped more than ``fit.max_tilt_deg``, too
    few points are there, or the blob is shorter or longer than a utensil or wider than
    ``fit.max_width`` (grown into a neighbour)."""
    fit = fit or UtensilFit()
    if abs(stir.axis[2]) / np.linalg.norm(stir.axis) > np.sin(np.radians(fit.max_tilt_deg)):
        return None
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    height = points[:, 2] - table_z
    near = np.linalg.norm(points[:, :2] - stir.keypoint[:2], axis=1) < fit.max_length
    candidates = points[(height > fit.lifted) & (height < fit.top) & near]
    if len(candidates) < fit.min_points:
        return None
    seeds = np.linalg.norm(candidates - stir.keypoint, axis=1) < fit.seed_radius
    if scoop is not None:
        seeds |= np.linalg.norm(candidates - scoop.keypoint, axis=1) < fit.seed_radius
    if seeds.sum() < 3:
        return None
    blob = candidates[_grown(candidates, seeds, fit.link)]
    centre = blob.mean(0)
    flat = blob[:, :2] - centre[:2]
    long_axis = np.linalg.eigh(flat.T @ flat)[1][:, -1]
    along = np.array([long_axis[0], long_axis[1], 0.0])
    across = np.array([-long_axis[1], long_axis[0], 0.0])
    s, w = (blob - centre) @ along, (blob - centre) @ across
    if not fit.min_length <= np.ptp(s) <= fit.max_length or np.ptp(w) > fit.max_width:
        return None
    return LyingBlob(blob, centre, along, across, s, w)


def seen_width(
    points: np.ndarray,
    stir: ACF,
    scoop: ACF | None = None,
    table_z: float = 0.0,
    fit: UtensilFit | None = None,
) -> float | None:
    """The widest (m) the seen ``points`` show the utensil lying where ``stir`` is across
    its long axis, slice by slice (a spoon's bowl, a spatula's blade, a hammer's head);
    None where they make no utensil's blob (``lying_blob``)."""
    fit = fit or UtensilFit()
    blob = lying_blob(points, stir, scoop, table_z, fit)
    if blob is None:
        return None
    widths = _widths(blob.s, blob.w, fit.step)[1]
    return None if np.isnan(widths).all() else float(np.nanmax(widths))


def fit_utensil(
    points: np.ndarray,
    stir: ACF,
    scoop: ACF | None = None,
    table_z: float = 0.0,
    fit: UtensilFit | None = None,
) -> tuple[ACF, ACF | None] | None:
    """The stir ACF (and the scoop's, where ``scoop`` was seen) of the utensil lying
    where the network saw ``stir``, from the seen ``points`` (N x 3, the same frame as the
    ACFs, world: z up, the table at ``table_z``); None where its points do not make a
    utensil's blob (too few, too short or wide, no wider head) or it does not lie flat."""
    fit = fit or UtensilFit()
    found = lying_blob(points, stir, scoop, table_z, fit)
    if found is None:
        return None
    blob, centre, s, w = found.points, found.centre, found.s, found.w
    along, across = found.along, found.across
    index, widths = _widths(s, w, fit.step)
    n = len(widths)
    quarter = max(1, n // 4)
    if np.isnan(widths[:quarter]).all() or np.isnan(widths[-quarter:]).all():
        return None
    if np.nanmedian(widths[:quarter]) > np.nanmedian(widths[-quarter:]):
        # the head at the low end: turn the blob round (tail at slice 0, head at the end)
        along, across, s, w = -along, -across, -s, -w
        index, widths = (n - 1) - index, widths[::-1]
    handle_width = np.nanmedian(widths[: max(1, n // 2)])
    head_slices = np.flatnonzero(widths > fit.head_ratio * handle_width)
    head_slices = head_slices[head_slices >= n // 3]
    if len(head_slices) == 0:
        return None
    handle = index < head_slices[0]
    head = ~handle
    if handle.sum() < 5 or head.sum() < 5:
        return None
    tail, neck = s.min(), s[head].min()
    keypoint = centre + along * 0.5 * (tail + neck) + across * np.median(w[handle])
    keypoint[2] = np.median(blob[handle, 2])
    rise = np.polyfit(s[handle], blob[handle, 2], 1)[0] if handle.sum() > 10 else 0.0
    axis = along + np.array([0.0, 0.0, rise])
    new_stir = replace(stir, keypoint=keypoint, axis=axis / np.linalg.norm(axis))
    if scoop is None:
        return new_stir, None
    centre_of_head = centre + along * 0.5 * (s[head].min() + s[head].max())
    centre_of_head += across * np.median(w[head])
    centre_of_head[2] = np.median(blob[head, 2])
    return new_stir, replace(scoop, keypoint=centre_of_head, axis=np.array([0.0, 0.0, 1.0]))
