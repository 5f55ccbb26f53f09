"""The dense per-pixel representation shared by targets, the network and decoding.

Each network pixel is a seed: the frame's pixel it samples, back-projected with the
intrinsics (paper: "3D seed points ... restored through an inverted camera intrinsic
transformation"). Per part class the network predicts offsets seed -> keypoint, seed ->
endpoint 1 (tail) and seed -> endpoint 2 (head) in the camera frame (metres), or a unit
axis (ACF-Vector), and a 2D part-affinity unit vector (image coordinates) toward the
linked part's keypoint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acfbt.core.observation import CameraFrame
from acfbt.core.vocabulary import LINKED_PART, PartClass, parse_part
from acfbt.perception.sample import GTPart

PART_CLASSES: tuple[PartClass, ...] = tuple(PartClass)
"""Part classes in channel order; segmentation class ``i + 1`` is ``PART_CLASSES[i]`` (0: background)."""
NUM_CLASSES = len(PART_CLASSES) + 1
VARIANTS = ("endpoints", "vector")


def class_index(part: PartClass | str) -> int:
    """Segmentation class id of ``part`` (1..4; 0 is background)."""
    return PART_CLASSES.index(parse_part(part)) + 1


@dataclass
class SeedGrid:
    """Network-resolution pixels: which frame pixels they sample and their 3D seeds."""

    rows: np.ndarray  # (h,) source row of each grid row
    cols: np.ndarray  # (w,) source column of each grid column
    points: np.ndarray  # (h, w, 3) float32, camera frame
    valid: np.ndarray  # (h, w) bool, depth > 0

    @property
    def shape(self) -> tuple[int, int]:
        return self.valid.shape

    def sample(self, image: np.ndarray) -> np.ndarray:
        """Nearest-sample a full-resolution per-pixel array onto the grid."""
        return image[np.ix_(self.rows, self.cols)]

    def pixel_coords(self) -> np.ndarray:
        """(h, w, 2) full-resolution (u, v) of each grid pixel."""
        u, v = np.meshgrid(self.cols.astype(np.float32), self.rows.astype(np.float32))
        return np.stack([u, v], axis=-1)


def seed_grid(frame: CameraFrame, size: tuple[int, int] | None = None) -> SeedGrid:
    """The seed grid of ``frame`` at ``size`` = (width, height) (None: full resolution)."""
    h, w = frame.shape
    ow, oh = size if size is not None else (w, h)
    rows = np.minimum((np.arange(oh) * h / oh + 0.5 * h / oh).astype(np.int64), h - 1)
    cols = np.minimum((np.arange(ow) * w / ow + 0.5 * w / ow).astype(np.int64), w - 1)
    pts = frame.points_camera()[np.ix_(rows, cols)].astype(np.float32)
    depth = frame.depth[np.ix_(rows, cols)]
    valid = np.isfinite(depth) & (depth > 0)
    pts[~valid] = 0.0
    return SeedGrid(rows=rows, cols=cols, points=pts, valid=valid)


def project(points: np.ndarray, intrinsics: np.ndarray) -> np.ndarray:
    """Pinhole projection of (..., 3) camera-frame points to (..., 2) pixel coordinates."""
    z = np.maximum(points[..., 2:3], 1e-6)
    uvw = points @ np.asarray(intrinsics, dtype=np.float64).T
    return uvw[..., :2] / z


@dataclass
class DenseTargets:
    """Per-pixel training targets on a seed grid (arrays h x w x k)."""

    cls: np.ndarray  # (h, w) int64 segmentation class
    mask: np.ndarray  # (h, w) bool: on a part AND valid depth (M* of Eq. 1)
    keypoint: np.ndarray  # (h, w, 3) seed -> keypoint
    endpoint1: np.ndarray  # (h, w, 3) seed -> tail endpoint
    endpoint2: np.ndarray  # (h, w, 3) seed -> head endpoint
    axis: np.ndarray  # (h, w, 3) unit axis n*
    paf: np.ndarray  # (h, w, 2) unit image vector toward the linked part's keypoint
    paf_mask: np.ndarray  # (h, w) bool: mask pixels whose object has the linked part
    instance: np.ndarray  # (h, w) int32 part_seg id (0: none)


def build_targets(frame: CameraFrame, parts: list[GTPart], grid: SeedGrid) -> DenseTargets:
    """Dense targets from camera-frame GT parts (``parts[i].seg_ids`` join them to ``part_seg``)."""
    h, w = grid.shape
    seg = grid.sample(frame.part_seg).astype(np.int32)
    t = DenseTargets(
        cls=np.zeros((h, w), np.int64),
        mask=np.zeros((h, w), bool),
        keypoint=np.zeros((h, w, 3), np.float32),
        endpoint1=np.zeros((h, w, 3), np.float32),
        endpoint2=np.zeros((h, w, 3), np.float32),
        axis=np.zeros((h, w, 3), np.float32),
        paf=np.zeros((h, w, 2), np.float32),
        paf_mask=np.zeros((h, w), bool),
        instance=np.zeros((h, w), np.int32),
    )
    by_object: dict[tuple[str, PartClass], GTPart] = {(p.object_id, p.part): p for p in parts}
    for p in parts:
        if p.seg_id is None:
            continue
        on = p.mask(seg)
        if not on.any():
            continue
        t.cls[on] = class_index(p.part)
        t.instance[on] = p.seg_id
        m = on & grid.valid
        t.mask |= m
        pts = grid.points[m]
        t.keypoint[m] = p.keypoint - pts
        t.endpoint1[m] = p.endpoints[0] - pts
        t.endpoint2[m] = p.endpoints[1] - pts
        t.axis[m] = p.axis
        linked = by_object.get((p.object_id, LINKED_PART[p.part]))
        if linked is not None:
            d = project(linked.keypoint, frame.intrinsics) - project(p.keypoint, frame.intrinsics)
            n = float(np.linalg.norm(d))
            if n > 1e-6:
                t.paf[m] = d / n
                t.paf_mask |= m
    return t


@dataclass
class DensePrediction:
    """A network's per-pixel output for ONE image, in physical units (numpy, channel first).

    ``endpoint1/endpoint2`` (endpoints variant) or ``axis`` (vector variant) is None.
    """

    seg_prob: np.ndarray  # (5, h, w) class probabilities
    keypoint: np.ndarray  # (4, 3, h, w) metres
    endpoint1: np.ndarray | None
    endpoint2: np.ndarray | None
    axis: np.ndarray | None  # (4, 3, h, w)
    paf: np.ndarray  # (4, 2, h, w)

    @property
    def variant(self) -> str:
        return "vector" if self.endpoint1 is None else "endpoints"


def prediction_from_targets(t: DenseTargets, variant: str = "endpoints") -> DensePrediction:
    """A perfect prediction (the targets written into each pixel's class channel); for tests."""
    h, w = t.cls.shape
    k = len(PART_CLASSES)
    prob = np.zeros((NUM_CLASSES, h, w), np.float32)
    prob[t.cls, np.arange(h)[:, None], np.arange(w)[None, :]] = 1.0

    def per_class(field: np.ndarray) -> np.ndarray:
        out = np.zeros((k, field.shape[-1], h, w), np.float32)
        rr, cc = np.nonzero(t.cls > 0)
        out[t.cls[rr, cc] - 1, :, rr, cc] = field[rr, cc]
        return out

    return DensePrediction(
        seg_prob=prob,
        keypoint=per_class(t.keypoint),
        endpoint1=per_class(t.endpoint1) if variant == "endpoints" else None,
        endpoint2=per_class(t.endpoint2) if variant == "endpoints" else None,
        axis=per_class(t.axis) if variant == "vector" else None,
        paf=per_class(t.paf),
    )
