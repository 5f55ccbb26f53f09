"""A small vectorised mean shift (Comaniciu & Meer 2002), used to cluster Hough votes.

Every point starts a mode; modes climb the kernel density of the points until they stop
moving; modes closer than ``bandwidth`` merge (densest first). Votes are few hundred to a
few thousand per part class, so the dense (modes x points) kernel matrix is fine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acfbt.core.voxels import voxel_groups


@dataclass
class MeanShiftResult:
    centers: np.ndarray  # (K, D), by decreasing support
    labels: np.ndarray  # (N,) cluster of each point
    counts: np.ndarray  # (K,) points per cluster


def _weights(d2: np.ndarray, bandwidth: float, kernel: str) -> np.ndarray:
    if kernel == "gaussian":
        return np.exp(d2 * np.asarray(-0.5 / bandwidth**2, dtype=d2.dtype))
    if kernel == "flat":
        return (d2 <= bandwidth**2).astype(np.float64)
    raise ValueError(f"unknown mean-shift kernel {kernel!r}; expected 'gaussian' or 'flat'")


def _sqdist(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum((a * a).sum(1)[:, None] + (b * b).sum(1)[None, :] - 2.0 * a @ b.T, 0.0)


def _bin_seeds(x: np.ndarray, bandwidth: float, max_seeds: int) -> np.ndarray:
    """One start per occupied voxel of side ``bandwidth`` (the mean of its points), the most
    populated ``max_seeds`` voxels; so every separated cluster gets a start."""
    if len(x) <= max_seeds:
        return x.copy()
    inverse, counts = voxel_groups(x, bandwidth)
    sums = np.zeros((len(counts), x.shape[1]), dtype=x.dtype)
    np.add.at(sums, inverse, x)
    means = sums / counts[:, None]
    return means[np.argsort(-counts, kind="stable")[:max_seeds]]


def mean_shift(
    points: np.ndarray,
    bandwidth: float = 0.02,
    kernel: str = "gaussian",
    max_iter: int = 20,
    tol: float = 1e-3,
    max_seeds: int = 128,
    max_points: int = 512,
    rng_seed: int = 0,
) -> MeanShiftResult:
    """Cluster ``points`` (N, D).

    Modes start from occupied bandwidth-sized voxels (at most ``max_seeds``, the fullest) and the density is estimated from at most
    ``max_points`` points (fixed random subsets, so the result is deterministic); every
    point is then labelled with its nearest cluster centre.
    """
    allx = np.asarray(points, dtype=np.float32)
    n = len(allx)
    if n == 0:
        return MeanShiftResult(
            np.zeros((0, allx.shape[1] if allx.ndim == 2 else 3)),
            np.zeros(0, int),
            np.zeros(0, int),
        )
    rng = np.random.default_rng(rng_seed)
    x = allx if n <= max_points else allx[rng.choice(n, max_points, replace=False)]
    start = _bin_seeds(x, bandwidth, max_seeds)
    modes = start.copy()
    active = np.ones(len(modes), bool)
    for _ in range(max_iter):
        if not active.any():
            break
        w = _weights(_sqdist(modes[active], x), bandwidth, kernel)
        s = w.sum(1, keepdims=True)
        new = np.where(s > 0, (w @ x) / np.maximum(s, 1e-300), modes[active])
        moved = np.linalg.norm(new - modes[active], axis=1)
        modes[active] = new
        idx = np.nonzero(active)[0]
        active[idx[moved < tol * max(bandwidth, 1e-12)]] = False
    density = _weights(_sqdist(modes, x), bandwidth, kernel).sum(1)
    close = _sqdist(modes, modes) < bandwidth**2
    taken = np.zeros(len(modes), bool)
    keep = []
    for i in np.argsort(-density, kind="stable"):
        if not taken[i]:
            keep.append(i)
            taken |= close[i]
    c = modes[keep]
    if len(allx) > len(x):  # refine the few centres against every point
        for _ in range(10):
            w = _weights(_sqdist(c, allx), bandwidth, kernel)
            sw = w.sum(1, keepdims=True)
            c = np.where(sw > 0, (w @ allx) / np.maximum(sw, 1e-300), c)
    labels = np.argmin(_sqdist(allx, c), axis=1)
    counts = np.bincount(labels, minlength=len(c))
    order = np.argsort(-counts, kind="stable")
    remap = np.empty_like(order)
    remap[order] = np.arange(len(order))
    return MeanShiftResult(centers=c[order], labels=remap[labels], counts=counts[order])


def dominant_mode(
    points: np.ndarray, bandwidth: float = 0.02, kernel: str = "gaussian", iters: int = 15
) -> np.ndarray:
    """The density mode reached by mean shift from the coordinate-wise median (one mode, O(N) per step)."""
    x = np.asarray(points, dtype=np.float64)
    m = np.median(x, axis=0)
    for _ in range(iters):
        w = _weights(((x - m) ** 2).sum(1)[None], bandwidth, kernel)[0]
        if w.sum() <= 0:
            break
        new = w @ x / w.sum()
        if np.linalg.norm(new - m) < 1e-6:
            m = new
            break
        m = new
    return m
