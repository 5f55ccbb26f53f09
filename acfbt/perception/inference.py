"""Decoding a dense prediction into part ACFs and objects (one camera view, camera frame).

1. Hough voting: pixels predicted as class c vote ``seed + keypoint offset``; mean shift
   clusters the votes into part instances (cluster centre = keypoint).
2. Axis: each instance's voters also vote both endpoints; each endpoint is the mean-shift
   mode of its votes reached from their median and the axis is ``normalise(e2 - e1)`` (paper: "a directed link
   between endpoints"); ACF-Vector: the normalised mean predicted axis.
3. Confidence: mean class probability of the voters x support ``n / (n + n0)``, where n is
   the number of votes within one bandwidth of the keypoint.
4. Part affinity fields: each handle (scoop) instance's mean PAF within its mask is its
   direction to the container (stir) it belongs to; the linked-class instance whose
   projected keypoint best agrees in direction, within a plausible 3D distance, is chosen.
5. Category from the part composition and geometry: with the camera's pose known, the
   container keypoint's height above the table (half the container's height) tells a bowl,
   a mug and a bottle apart, so a mug whose handle was not seen is still a mug, and a false
   handle does not make a bowl a mug; without it, the height/width aspect tells bowl from
   bottle. A "scoop" standing high above the table is a hammer's head, one whose top
   stays low a spatula's flat plate (without the table: the scoop's flatness).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass
from acfbt.perception.dense import PART_CLASSES, DensePrediction, SeedGrid, project
from acfbt.perception.fusion import suppress_interpenetrating
from acfbt.perception.meanshift import dominant_mode, mean_shift


@dataclass
class DecodeConfig:
    """Decoding thresholds (metres, pixels on the seed grid)."""

    bandwidth_m: float = 0.02
    kernel: str = "gaussian"
    min_pixels: int = 8
    max_instances: int = 8
    support_n0: float = 10.0
    max_seeds: int = 128
    max_points: int = 512
    link_min_cos: float = 0.5
    link_max_m: dict = field(
        default_factory=lambda: {PartClass.HANDLE: 0.15, PartClass.SCOOP: 0.25}
    )
    bowl_max_aspect: float = 0.8
    bottle_min_height_m: float = 0.065
    """Container keypoint heights above the table (m): a bottle's is at least this, a mug's
    at least ``mug_min_height_m`` (``mug_with_handle_min_height_m`` when a handle is linked),
    a bowl's lower (chosen on the val split: 348 of 362 decoded containers right, against
    304 of 362 by part composition and aspect; the families: bowl 30-38 mm, mug 40-51 mm,
    bottle from 78 mm)."""
    mug_min_height_m: float = 0.041
    mug_with_handle_min_height_m: float = 0.039
    hammer_head_min_height_m: float = 0.015
    """A "scoop" whose keypoint stands this high above the table is a hammer's head (a
    spoon's or spatula's head lies flat, its keypoint 6 mm up; a hammer's head is a block
    24-30 mm tall). Chosen on the val split: it turns 30 of 47 hammers decoded as spoons
    back into hammers, at the cost of 3 of 71 spoons and 3 of 81 spatulas."""
    spatula_head_max_top_m: float = 0.0105
    """A head whose voters' 75th-percentile height above the table stays below this is a
    spatula's flat plate (6 mm thick); a spoon's rim reaches 12-14 mm. Chosen on the val
    split with the shipped checkpoint: 124 of 126 spatula heads below, 112 of 115 spoon
    heads above (the 90th percentile mixed in handle pixels, 18-22 mm up, too often)."""
    spatula_max_rms_m: float = 0.002
    class_logit_bias: dict = field(
        default_factory=lambda: {PartClass.HANDLE: 0.5, PartClass.SCOOP: 0.5}
    )
    """Added to a part class's log-probability before the per-pixel argmax (logit
    adjustment for the rare thin parts, which a dense net calls container or stir when
    unsure). Chosen on the val split for the shipped checkpoint: mean AP at 15°|5cm 0.827
    with no bias, 0.844 with 0.5, 0.847 with 1.0; mug detection AP in clutter 0.887, 0.884,
    0.848: 0.5 keeps the mugs."""
    min_confidence: dict = field(default_factory=dict)
    """Per part class: detections less confident are dropped before parts are joined into
    objects (empty for the AP metrics, which rank every detection; see ``ROBOT_MIN_CONFIDENCE``)."""
    categories: str = "height"
    """How a container's category is decided with the table known: ``height`` (its keypoint
    height, the thresholds above: the paper families' proportions) or ``shape`` (its
    height over its seen width, and a linked handle; the thresholds below)."""
    bowl_max_shape: float = 0.85
    """``shape``: a container whose height (twice its keypoint's height above the table)
    over its seen width (twice the 90th-percentile voter distance from the vertical through
    its keypoint) is below this is a bowl; above ``bottle_min_shape`` a bottle; between, a
    mug; with a linked handle a mug from ``mug_with_handle_min_shape`` up. Chosen on the
    rich val split (``--shapes rich``: mugs 6-12 cm tall, bowls 4-9 cm, bottles 10-22 cm,
    whose heights overlap) with the general checkpoint: each threshold the middle of the
    range within 0.5 % of the best; 368 of 395 matched containers right, against 318 by
    ``height``."""
    bottle_min_shape: float = 1.5
    mug_with_handle_min_shape: float = 0.65
    handles: str = "network"
    """Where a mug's handle comes from: the network's handle part (``network``), or the
    depth points standing out of the mug's body where some do (``depth``,
    ``perception.handles``: the thin part the network misses most on shapes it has not
    seen; applied by ``FramePredictor`` and the estimator, which have the depth)."""
    utensils: str = "network"
    """Where a lying utensil's stir and scoop come from: the network's parts
    (``network``), or the blob of depth points it makes where they make one (``depth``,
    ``perception.utensils``)."""

    @property
    def fits_depth(self) -> bool:
        """Whether a part is fitted to the depth points (the view's points are needed)."""
        return "depth" in (self.handles, self.utensils)


ROBOT_MIN_CONFIDENCE = {
    PartClass.CONTAINER: 0.3,
    PartClass.HANDLE: 0.15,
    PartClass.STIR: 0.2,
    PartClass.SCOOP: 0.2,
}
"""What the robot's estimator keeps, chosen on the val split (every 3rd view): it keeps all
true containers and stirs, 87 % of true handles and 90 % of true scoops, and drops 44 %,
68 %, 0 % and 47 % of the false ones. A false handle beside a bottle made it a mug."""


@dataclass
class PartDetection:
    """One detected part instance in the camera frame."""

    part: PartClass
    keypoint: np.ndarray
    axis: np.ndarray
    confidence: float
    support: int
    endpoints: np.ndarray | None = None  # (2, 3) tail, head
    paf: np.ndarray | None = None  # (2,) mean image direction to the linked part
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # the voters' seeds

    def acf(self, frame: str) -> ACF:
        return ACF(
            self.part,
            self.keypoint,
            self.axis,
            confidence=float(np.clip(self.confidence, 0, 1)),
            frame=frame,
        )


def _normalise(v: np.ndarray, fallback=(0.0, 0.0, 1.0)) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.asarray(fallback, dtype=np.float64)


def segmentation_labels(seg_prob: np.ndarray, class_logit_bias: dict) -> np.ndarray:
    """Per-pixel class (0: background) from (K+1, h, w) probabilities, each part class's
    log-probability raised by its ``class_logit_bias``."""
    if not class_logit_bias:
        return seg_prob.argmax(0)
    scores = np.log(np.maximum(seg_prob, 1e-12))
    for part, bias in class_logit_bias.items():
        scores[PART_CLASSES.index(PartClass(part)) + 1] += float(bias)
    return scores.argmax(0)


def detect_parts(
    pred: DensePrediction, grid: SeedGrid, cfg: DecodeConfig | None = None
) -> list[PartDetection]:
    """Part instances by Hough voting + mean shift, per class (camera frame)."""
    cfg = cfg or DecodeConfig()
    labels = segmentation_labels(pred.seg_prob, cfg.class_logit_bias)
    out: list[PartDetection] = []
    for ci, part in enumerate(PART_CLASSES):
        m = (labels == ci + 1) & grid.valid
        if int(m.sum()) < cfg.min_pixels:
            continue
        seeds = grid.points[m].astype(np.float64)
        prob = pred.seg_prob[ci + 1][m]
        votes = seeds + pred.keypoint[ci][:, m].T
        ms = mean_shift(
            votes, cfg.bandwidth_m, cfg.kernel, max_seeds=cfg.max_seeds, max_points=cfg.max_points
        )
        for k, centre in enumerate(ms.centers[: cfg.max_instances]):
            members = ms.labels == k
            if int(members.sum()) < cfg.min_pixels:
                continue
            inliers = int((np.linalg.norm(votes[members] - centre, axis=1) < cfg.bandwidth_m).sum())
            if inliers < cfg.min_pixels // 2:
                continue
            conf = float(prob[members].mean()) * inliers / (inliers + cfg.support_n0)
            if conf < cfg.min_confidence.get(part, 0.0):
                continue
            ends = None
            if pred.endpoint1 is not None:
                e = []
                for field_ in (pred.endpoint1, pred.endpoint2):
                    ev = seeds[members] + field_[ci][:, m].T[members]
                    e.append(dominant_mode(ev, cfg.bandwidth_m, cfg.kernel))
                ends = np.stack(e)
                axis = _normalise(ends[1] - ends[0])
            else:
                axis = _normalise(pred.axis[ci][:, m].T[members].mean(0))
            paf = pred.paf[ci][:, m].T[members].mean(0)
            out.append(
                PartDetection(
                    part,
                    centre,
                    axis,
                    conf,
                    inliers,
                    ends,
                    paf / max(float(np.linalg.norm(paf)), 1e-9),
                    seeds[members],
                )
            )
    return out


def associate(
    parts: list[PartDetection], intrinsics: np.ndarray, cfg: DecodeConfig | None = None
) -> list[list[PartDetection]]:
    """Group parts into objects with the part-affinity fields; unlinked handles/scoops are dropped."""
    cfg = cfg or DecodeConfig()
    groups: list[list[PartDetection]] = [
        [p] for p in parts if p.part in (PartClass.CONTAINER, PartClass.STIR)
    ]
    pairs = []
    for si, s in enumerate(parts):
        target = {PartClass.HANDLE: PartClass.CONTAINER, PartClass.SCOOP: PartClass.STIR}.get(
            s.part
        )
        if target is None:
            continue
        us = project(s.keypoint, intrinsics)
        for gi, g in enumerate(groups):
            t = g[0]
            if t.part != target:
                continue
            dist = float(np.linalg.norm(t.keypoint - s.keypoint))
            limit = cfg.link_max_m[s.part]
            if dist > limit:
                continue
            du = project(t.keypoint, intrinsics) - us
            cos = (
                float(np.dot(s.paf, du / max(float(np.linalg.norm(du)), 1e-9)))
                if s.paf is not None
                else 1.0
            )
            if cos >= cfg.link_min_cos:
                pairs.append((cos - 0.5 * dist / limit, si, gi))
    used_s, used_g = set(), set()
    for _, si, gi in sorted(pairs, reverse=True):
        if si in used_s or gi in used_g:
            continue
        used_s.add(si)
        used_g.add(gi)
        groups[gi].append(parts[si])
    return groups


def container_shape(p: PartDetection, height_above_table) -> float:
    """Height over seen width of a standing container: its height is twice its keypoint's
    height above the table (the keypoint is its centre), its width twice the
    90th-percentile distance of its voters from the vertical through the keypoint."""
    rel = p.points - p.keypoint
    up = np.asarray([height_above_table(p.keypoint + e) for e in np.eye(3)]) - height_above_table(
        p.keypoint
    )
    along = rel @ up
    radial = np.linalg.norm(rel - along[:, None] * up, axis=1)
    width = 2.0 * float(np.percentile(radial, 90)) if len(radial) else 0.0
    return 2.0 * float(height_above_table(p.keypoint)) / max(width, 1e-6)


def container_aspect(p: PartDetection) -> float:
    """Height / width of a container: height from the endpoints (else the voters' extent
    along the axis), width as twice the 90th-percentile voter distance from the axis line."""
    rel = p.points - p.keypoint
    along = rel @ p.axis
    height = (
        float(np.linalg.norm(p.endpoints[1] - p.endpoints[0]))
        if p.endpoints is not None
        else float(np.ptp(along))
        if len(along)
        else 0.0
    )
    radial = np.linalg.norm(rel - along[:, None] * p.axis, axis=1)
    width = 2.0 * float(np.percentile(radial, 90)) if len(radial) else 0.0
    return height / max(width, 1e-6)


def scoop_flatness_rms(p: PartDetection) -> float:
    """RMS distance of the scoop's voters to their best-fit plane (a concave spoon is not flat)."""
    if len(p.points) < 10:
        return float("inf")
    q = p.points - p.points.mean(0)
    return float(np.linalg.svd(q, compute_uv=False)[-1] / np.sqrt(len(q)))


def categorise(
    group: list[PartDetection],
    cfg: DecodeConfig | None = None,
    height_above_table=None,
) -> Category | None:
    """The object category of a group of parts (None: no category has these parts).

    ``height_above_table`` (camera-frame point -> metres above the table), when the camera
    pose is known, decides containers by their keypoint height; see ``DecodeConfig``."""
    cfg = cfg or DecodeConfig()
    by = {p.part: p for p in group}
    kinds = set(by)
    if PartClass.CONTAINER in kinds and height_above_table is not None:
        if not kinds <= {PartClass.CONTAINER, PartClass.HANDLE}:
            return None
        if cfg.categories == "shape":
            shape = container_shape(by[PartClass.CONTAINER], height_above_table)
            if PartClass.HANDLE in kinds and shape >= cfg.mug_with_handle_min_shape:
                return Category.MUG
            if shape < cfg.bowl_max_shape:
                return Category.BOWL
            return Category.BOTTLE if shape > cfg.bottle_min_shape else Category.MUG
        h = float(height_above_table(by[PartClass.CONTAINER].keypoint))
        mug_min = (
            cfg.mug_with_handle_min_height_m if PartClass.HANDLE in kinds else cfg.mug_min_height_m
        )
        if h >= cfg.bottle_min_height_m:
            return Category.BOTTLE
        return Category.MUG if h >= mug_min else Category.BOWL
    if kinds == {PartClass.CONTAINER, PartClass.HANDLE}:
        return Category.MUG
    if kinds == {PartClass.STIR, PartClass.SCOOP}:
        head = by[PartClass.SCOOP]
        if height_above_table is not None:
            if height_above_table(head.keypoint) >= cfg.hammer_head_min_height_m:
                return Category.HAMMER
            if len(head.points):
                top = np.percentile([height_above_table(q) for q in head.points], 75)
                return Category.SPATULA if top < cfg.spatula_head_max_top_m else Category.SPOON
        flat = scoop_flatness_rms(by[PartClass.SCOOP]) < cfg.spatula_max_rms_m
        return Category.SPATULA if flat else Category.SPOON
    if kinds == {PartClass.STIR}:
        return Category.HAMMER
    if kinds == {PartClass.CONTAINER}:
        return (
            Category.BOWL
            if container_aspect(by[PartClass.CONTAINER]) < cfg.bowl_max_aspect
            else Category.BOTTLE
        )
    return None


def table_height_in_camera(cam2world: np.ndarray, table_z: float = 0.0):
    """Height above the table plane ``z = table_z`` (world) of a camera-frame point."""
    rot, origin = np.asarray(cam2world)[:3, :3], np.asarray(cam2world)[:3, 3]
    return lambda p: float(rot[2] @ np.asarray(p) + origin[2] - table_z)


def object_confidence(part_confidences: list[float]) -> float:
    """An object is there if any of its parts is (noisy-or, 1 - prod(1 - c)): a mug whose
    handle was seen as well as its body ranks above one seen by its body alone, where the
    mean would rank it below (on the val split's cluttered views the mug detection AP is
    0.906 with this rule, 0.884 with the mean)."""
    return float(1.0 - np.prod([1.0 - float(np.clip(c, 0.0, 1.0)) for c in part_confidences]))


def decode_objects(
    parts: list[PartDetection],
    intrinsics: np.ndarray,
    frame: str,
    cfg: DecodeConfig | None = None,
    cam2world: np.ndarray | None = None,
) -> list[ObjectACFs]:
    """Objects (camera frame ``frame``) from part detections, ordered by confidence.

    With ``cam2world`` the table plane (world z = 0) decides container categories and
    hammer heads; a handle linked to what its height says is a bowl or a bottle, and a
    "scoop" that is a hammer's head, are dropped. A container inside a more confident one
    of its category is dropped (``fusion.suppress_interpenetrating``)."""
    height = table_height_in_camera(cam2world) if cam2world is not None else None
    objects = []
    for g in associate(parts, intrinsics, cfg):
        cat = categorise(g, cfg, height)
        if cat is None:
            continue
        if cat in (Category.BOWL, Category.BOTTLE):
            g = [p for p in g if p.part != PartClass.HANDLE]
        if cat == Category.HAMMER:
            g = [p for p in g if p.part != PartClass.SCOOP]
        conf = object_confidence([p.confidence for p in g])
        objects.append((conf, cat, {p.part: p.acf(frame) for p in g}))
    objects.sort(key=lambda o: -o[0])
    # a view's second mug inside the first is the same mug seen twice (novel split,
    # cluttered: mug detection AP 0.897 without this, 0.904 with; val 0.906, 0.907)
    return suppress_interpenetrating(
        [
            ObjectACFs(f"det_{i}", cat, parts_, confidence=float(np.clip(conf, 0, 1)))
            for i, (conf, cat, parts_) in enumerate(objects)
        ]
    )


def decode_frame(
    pred: DensePrediction,
    grid: SeedGrid,
    intrinsics: np.ndarray,
    frame: str,
    cfg: DecodeConfig | None = None,
    cam2world: np.ndarray | None = None,
) -> tuple[list[PartDetection], list[ObjectACFs]]:
    """Parts and objects of one view in its camera frame (``cam2world``: see
    ``decode_objects``)."""
    parts = detect_parts(pred, grid, cfg)
    return parts, decode_objects(parts, intrinsics, frame, cfg, cam2world)
