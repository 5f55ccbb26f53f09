"""One labelled camera view: a ``CameraFrame`` plus the ground-truth parts it shows.

Ground truth arrives from the simulator in the world frame (``ground_truth_parts()``);
training targets and per-image metrics use the camera frame, so ``GTPart`` converts.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from acfbt.core.acf import check_transform
from acfbt.core.observation import CameraFrame
from acfbt.core.vocabulary import PartClass, parse_part


@dataclass(frozen=True)
class GTPart:
    """A ground-truth part ACF: keypoint, endpoints (tail, head) and unit axis (tail -> head).

    ``seg_ids`` are the part's ids in ``CameraFrame.part_seg`` of the view (one per render
    shape: a container's wall is dozens of shapes; empty: not visible).
    """

    object_id: str
    category: str
    part: PartClass
    keypoint: np.ndarray
    endpoints: np.ndarray
    axis: np.ndarray
    linked_object_part: str | None = None
    seg_ids: tuple[int, ...] = ()

    @property
    def seg_id(self) -> int | None:
        """The part's first segmentation id (None: not visible in the view)."""
        return self.seg_ids[0] if self.seg_ids else None

    def mask(self, part_seg: np.ndarray) -> np.ndarray:
        """Boolean image of this part's pixels in ``part_seg`` (all of its shapes)."""
        return np.isin(part_seg, np.asarray(self.seg_ids, dtype=np.int64))

    @classmethod
    def from_dict(cls, d: dict, seg_ids: tuple[int, ...] = ()) -> GTPart:
        """From a ``ground_truth_parts()`` dict; endpoints are ordered so e2 - e1 follows the axis."""
        axis = np.asarray(d["axis"], dtype=np.float64).reshape(3)
        axis = axis / max(np.linalg.norm(axis), 1e-12)
        ends = np.asarray(d["endpoints"], dtype=np.float64).reshape(2, 3)
        if np.dot(ends[1] - ends[0], axis) < 0:
            ends = ends[::-1].copy()
        return cls(
            object_id=str(d["object_id"]),
            category=str(d["category"]),
            part=parse_part(d["part"]),
            keypoint=np.asarray(d["keypoint"], dtype=np.float64).reshape(3),
            endpoints=ends,
            axis=axis,
            linked_object_part=d.get("linked_object_part"),
            seg_ids=tuple(int(i) for i in (seg_ids or d.get("seg_ids") or ())),
        )

    def to_dict(self) -> dict:
        return {
            "object_id": self.object_id,
            "category": self.category,
            "part": self.part.value,
            "keypoint": self.keypoint.tolist(),
            "endpoints": self.endpoints.tolist(),
            "axis": self.axis.tolist(),
            "linked_object_part": self.linked_object_part,
            "seg_id": self.seg_id,
            "seg_ids": list(self.seg_ids),
        }

    def transformed(self, transform: np.ndarray) -> GTPart:
        """This part re-expressed by the 4x4 rigid ``transform``."""
        t = check_transform("transform", transform)
        r, p = t[:3, :3], t[:3, 3]
        return replace(
            self,
            keypoint=r @ self.keypoint + p,
            endpoints=self.endpoints @ r.T + p,
            axis=r @ self.axis,
        )


@dataclass
class Sample:
    """One stored camera view: the frame, its GT parts in the CAMERA frame, and metadata."""

    frame: CameraFrame
    parts: list[GTPart]
    meta: dict = field(default_factory=dict)

    def visible_parts(self, min_pixels: int = 1) -> list[GTPart]:
        """Parts with at least ``min_pixels`` pixels of valid depth in this view."""
        out = []
        seg, valid = self.frame.part_seg, self.frame.depth > 0
        for p in self.parts:
            if p.seg_id is not None and int(np.count_nonzero(p.mask(seg) & valid)) >= min_pixels:
                out.append(p)
        return out


def attach_seg_ids(parts: list[dict], frame: CameraFrame) -> list[GTPart]:
    """Join world-frame GT part dicts with the frame's ``part_labels`` and move them to the camera frame."""
    by_key: dict[tuple[str, str], list[int]] = {}
    for sid, lab in sorted(frame.part_labels.items()):
        by_key.setdefault((str(lab.object_id), parse_part(lab.part).value), []).append(int(sid))
    world2cam = np.linalg.inv(check_transform("cam2world", frame.cam2world))
    out = []
    for d in parts:
        ids = tuple(by_key.get((str(d["object_id"]), parse_part(d["part"]).value), ()))
        out.append(GTPart.from_dict(d, seg_ids=ids).transformed(world2cam))
    return out
