"""Points grouped by the voxel they fall in: one mean per occupied voxel.

The voxels are found by sorting one integer key per point, not the points' rows of integer
coordinates: numpy sorts rows as opaque records, ten times slower and holding the
interpreter all along (a 150 ms stall of the tick for an obstacle cloud), while a numeric
sort is fast and lets the ticking thread run. The voxels come out in the same order (their
coordinates' lexicographic order), with the same sums."""

from __future__ import annotations

import numpy as np

_KEY_LIMIT = 2**62


def voxel_groups(points: np.ndarray, size: float) -> tuple[np.ndarray, np.ndarray]:
    """``(inverse, counts)``: for each point the index of its ``size``-sided voxel (voxels
    numbered in lexicographic order of their integer coordinates, as
    ``np.unique(axis=0)`` numbers them), and how many points each voxel holds. ``points`` is
    (N, D) with N > 0."""
    cells = np.floor(np.asarray(points) / size).astype(np.int64)
    cells -= cells.min(axis=0)
    span = cells.max(axis=0) + 1
    if float(np.prod(span.astype(np.float64))) < _KEY_LIMIT:
        key = np.zeros(len(cells), dtype=np.int64)
        for d in range(cells.shape[1]):
            key = key * span[d] + cells[:, d]
        _, inverse, counts = np.unique(key, return_inverse=True, return_counts=True)
    else:  # a cloud too wide for one key: sort the rows
        _, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    return inverse.reshape(-1), counts


def voxel_means(points: np.ndarray, size: float) -> np.ndarray:
    """The mean (float64) of the points of each occupied ``size``-sided voxel, in the order
    of :func:`voxel_groups`."""
    pts = np.asarray(points, dtype=np.float64)
    inverse, counts = voxel_groups(pts, size)
    sums = np.stack(
        [
            np.bincount(inverse, weights=pts[:, d], minlength=len(counts))
            for d in range(pts.shape[1])
        ],
        axis=1,
    )
    return sums / counts[:, None]
