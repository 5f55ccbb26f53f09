"""Metrics: per-part-class average precision at angle|distance thresholds (paper: 10°|2cm,
15°|2cm, 10°|5cm, 15°|5cm) and object-level mug detection AP.

Matching (per image, per class): detections are taken by decreasing confidence; one is a
true positive when some not-yet-matched GT part of its class lies within BOTH thresholds
(keypoint distance <= d, axis angle <= a), the closest such GT being consumed; otherwise a
false positive. AP is the area under the interpolated precision-recall curve (VOC,
all points): precision made monotone from the right, summed over the recall steps.
Mug detection: a detected mug matches a GT mug (not yet matched, same image) whose
container keypoint is within 5 cm of the detection's container keypoint.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from acfbt.core.angles import angle_deg
from acfbt.core.vocabulary import PartClass

THRESHOLDS: dict[str, tuple[float, float]] = {
    "10deg_2cm": (10.0, 0.02),
    "15deg_2cm": (15.0, 0.02),
    "10deg_5cm": (10.0, 0.05),
    "15deg_5cm": (15.0, 0.05),
}
MUG_MATCH_M = 0.05


def voc_ap(tp: Sequence[bool], num_gt: int) -> float | None:
    """AP of detections already sorted by decreasing confidence (``tp`` flags); None if no GT."""
    if num_gt <= 0:
        return None
    tp_a = np.asarray(tp, dtype=float)
    if tp_a.size == 0:
        return 0.0
    ctp, cfp = np.cumsum(tp_a), np.cumsum(1.0 - tp_a)
    recall = np.concatenate([[0.0], ctp / num_gt, [1.0]])
    precision = np.concatenate([[0.0], ctp / np.maximum(ctp + cfp, 1e-12), [0.0]])
    precision = np.maximum.accumulate(precision[::-1])[::-1]
    steps = np.nonzero(recall[1:] != recall[:-1])[0] + 1
    return float(np.sum((recall[steps] - recall[steps - 1]) * precision[steps]))


axis_angle_deg = angle_deg
"""Angle between directed axes, degrees (:func:`acfbt.core.angles.angle_deg`)."""


@dataclass
class Detection:
    """A scored part estimate in one image."""

    image: int
    confidence: float
    keypoint: np.ndarray
    axis: np.ndarray


@dataclass
class Truth:
    keypoint: np.ndarray
    axis: np.ndarray


def match(
    detections: list[Detection],
    truths: dict[int, list[Truth]],
    angle_deg: float,
    dist_m: float,
    use_angle: bool = True,
) -> list[bool]:
    """TP flags of ``detections`` in decreasing-confidence order under the module's rule."""
    used = {k: np.zeros(len(v), bool) for k, v in truths.items()}
    flags = []
    for d in sorted(detections, key=lambda d: -d.confidence):
        gts = truths.get(d.image, [])
        best, best_dist = -1, np.inf
        for j, g in enumerate(gts):
            if used[d.image][j]:
                continue
            dist = float(np.linalg.norm(g.keypoint - d.keypoint))
            if (
                dist <= dist_m
                and (not use_angle or axis_angle_deg(d.axis, g.axis) <= angle_deg)
                and dist < best_dist
            ):
                best, best_dist = j, dist
        if best >= 0:
            used[d.image][best] = True
        flags.append(best >= 0)
    return flags


@dataclass
class PartAP:
    """Accumulates per-class detections and GT over images; ``table()`` gives the APs."""

    detections: dict[PartClass, list[Detection]] = field(default_factory=dict)
    truths: dict[PartClass, dict[int, list[Truth]]] = field(default_factory=dict)

    def add(self, image: int, detections: Sequence, truths: Sequence) -> None:
        """``detections``: objects with part/keypoint/axis/confidence; ``truths``: with part/keypoint/axis."""
        for d in detections:
            self.detections.setdefault(d.part, []).append(
                Detection(image, float(d.confidence), d.keypoint, d.axis)
            )
        for t in truths:
            self.truths.setdefault(t.part, {}).setdefault(image, []).append(
                Truth(t.keypoint, t.axis)
            )

    def ap(self, part: PartClass, angle_deg: float, dist_m: float) -> float | None:
        truths = self.truths.get(part, {})
        flags = match(self.detections.get(part, []), truths, angle_deg, dist_m)
        return voc_ap(flags, sum(len(v) for v in truths.values()))

    def table(
        self, thresholds: dict[str, tuple[float, float]] = THRESHOLDS
    ) -> dict[str, dict[str, float | None]]:
        """{part: {threshold: AP}, ..., "mean": {...}} (None where a class has no GT; the mean skips those)."""
        out: dict[str, dict[str, float | None]] = {}
        for part in PartClass:
            out[part.value] = {k: self.ap(part, a, d) for k, (a, d) in thresholds.items()}
        out["mean"] = {}
        for k in thresholds:
            vals = [out[p.value][k] for p in PartClass if out[p.value][k] is not None]
            out["mean"][k] = float(np.mean(vals)) if vals else None
        return out


@dataclass
class ObjectAP:
    """Object detection AP by container keypoint distance (mugs), kept per group (clutter level)."""

    radius_m: float = MUG_MATCH_M
    detections: dict[str, list[Detection]] = field(default_factory=dict)
    truths: dict[str, dict[int, list[Truth]]] = field(default_factory=dict)

    def add(
        self,
        group: str,
        image: int,
        detections: Sequence[tuple[float, np.ndarray]],
        truths: Sequence[np.ndarray],
    ) -> None:
        """``detections``: (confidence, container keypoint); ``truths``: container keypoints."""
        z = np.zeros(3)
        self.detections.setdefault(group, []).extend(
            Detection(image, c, np.asarray(k), z) for c, k in detections
        )
        self.truths.setdefault(group, {}).setdefault(image, []).extend(
            Truth(np.asarray(k), z) for k in truths
        )

    def ap(self, group: str) -> float | None:
        truths = self.truths.get(group, {})
        flags = match(self.detections.get(group, []), truths, 180.0, self.radius_m, use_angle=False)
        return voc_ap(flags, sum(len(v) for v in truths.values()))


NAMING_MATCH_M = 0.05
MISSED = "missed"


@dataclass
class Naming:
    """What each ground-truth object is named: a confusion of object categories per group.

    A GT object is anchored at its container part (else its stir part); the estimator's
    object nearest to it with the same part class, within ``radius_m`` of its keypoint,
    names it; with none there it counts as ``missed``. It says *why* a mug's detection AP
    is low (the mug taken for a bowl, or not seen) and whether a spoon is found at all.
    """

    radius_m: float = NAMING_MATCH_M
    counts: dict[str, dict[str, dict[str, int]]] = field(default_factory=dict)

    def add(self, group: str, truths: Sequence, objects: Sequence) -> None:
        """``truths``: GT parts (object_id, category, part, keypoint) of one view;
        ``objects``: the estimator's ``ObjectACFs`` in it."""
        anchors: dict[str, tuple[str, PartClass, np.ndarray]] = {}
        for t in truths:
            stir_first = t.part == PartClass.STIR and t.object_id not in anchors
            if t.part == PartClass.CONTAINER or stir_first:
                anchors[t.object_id] = (t.category, t.part, np.asarray(t.keypoint))
        table = self.counts.setdefault(group, {})
        for category, part, keypoint in anchors.values():
            best, best_dist = MISSED, self.radius_m
            for o in objects:
                acf = o.parts.get(part)
                if acf is None:
                    continue
                dist = float(np.linalg.norm(np.asarray(acf.keypoint) - keypoint))
                if dist <= best_dist:
                    best, best_dist = o.category.value, dist
            row = table.setdefault(category, {})
            row[best] = row.get(best, 0) + 1

    def table(self) -> dict[str, dict[str, dict[str, int]]]:
        """{group: {GT category: {named category or "missed": count}}}, sorted."""
        return {
            g: {c: dict(sorted(r.items())) for c, r in sorted(rows.items())}
            for g, rows in sorted(self.counts.items())
        }
