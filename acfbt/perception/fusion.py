"""Fusing the cameras' detections in the world frame.

Objects from all views (already in the world frame) are taken by decreasing confidence;
one joins an earlier fused object when they share a part class whose keypoints are within
``merge_radius_m`` (~3 cm). A fused part's keypoint is the confidence-weighted mean, its
axis the normalised confidence-weighted mean axis, its confidence the maximum.

Then ``suppress_interpenetrating`` drops a fused container that could only stand where a
more confident one of its category stands: their bodies would interpenetrate.
"""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ACF, WORLD, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass, category_from_parts

MIN_CONTAINER_SEPARATION_M = {
    Category.BOWL: 0.085,
    Category.MUG: 0.055,
    Category.BOTTLE: 0.04,
}
"""Least distance (m) between the container keypoints of two containers of a category that
stand side by side: twice the thinnest body radius at the keypoint's height over the
families' train and novel ranges (bowl 0.048, mug 0.033, bottle 0.025; ``tasks.objects
.families``) less 1 cm for keypoint error (scenario "second bowl ghost beside a real one": a
less confident bowl a few cm from the real one, its keypoint under the table top, would be
the nearest bowl, and the pours and the stir would aim at it)."""


def _fuse_part(acfs: list[ACF]) -> ACF:
    w = np.array([max(a.confidence, 1e-6) for a in acfs])
    kp = (w[:, None] * np.stack([a.keypoint for a in acfs])).sum(0) / w.sum()
    axes = np.stack([a.axis for a in acfs])
    axis = (w[:, None] * axes).sum(0)
    if np.linalg.norm(axis) < 1e-6:
        axis = acfs[int(np.argmax(w))].axis
    return ACF.from_unnormalised(acfs[0].part, kp, axis, confidence=float(w.max()), frame=WORLD)


def fuse_objects(objects: list[ObjectACFs], merge_radius_m: float = 0.03) -> list[ObjectACFs]:
    """Merge world-frame detections of the same object seen by several cameras."""
    clusters: list[dict] = []  # {"parts": {PartClass: [ACF]}, "cats": {cat: weight}}
    for obj in sorted(objects, key=lambda o: -o.confidence):
        target = None
        for c in clusters:
            for part, acf in obj.parts.items():
                if part in c["parts"]:
                    mean = np.mean([a.keypoint for a in c["parts"][part]], axis=0)
                    if np.linalg.norm(mean - acf.keypoint) < merge_radius_m:
                        target = c
                        break
            if target is not None:
                break
        if target is None:
            target = {"parts": {}, "cats": {}, "conf": []}
            clusters.append(target)
        for part, acf in obj.parts.items():
            target["parts"].setdefault(part, []).append(acf)
        target["cats"][obj.category] = target["cats"].get(obj.category, 0.0) + obj.confidence
        target["conf"].append(obj.confidence)
    fused = []
    for c in clusters:
        parts: dict[PartClass, ACF] = {p: _fuse_part(a) for p, a in c["parts"].items()}
        options = category_from_parts(set(parts))
        votes = {k: v for k, v in c["cats"].items() if not options or k in options}
        category = max(votes or c["cats"], key=lambda k: (votes or c["cats"])[k])
        fused.append((float(max(c["conf"])), category, parts))
    fused.sort(key=lambda f: -f[0])
    return [
        ObjectACFs(f"det_{i}", cat, parts, confidence=conf)
        for i, (conf, cat, parts) in enumerate(fused)
    ]


def suppress_interpenetrating(
    objects: list[ObjectACFs],
    min_separation_m: dict[Category, float] = MIN_CONTAINER_SEPARATION_M,
) -> list[ObjectACFs]:
    """Keep, by decreasing confidence, each container whose keypoint is at least its
    category's ``min_separation_m`` from every kept container of that category (two
    bodies cannot share the space); other objects pass."""
    kept: list[ObjectACFs] = []
    for obj in sorted(objects, key=lambda o: -o.confidence):
        gap = min_separation_m.get(obj.category)
        if gap is not None and obj.has(PartClass.CONTAINER):
            here = obj.part(PartClass.CONTAINER).keypoint
            if any(
                k.category == obj.category
                and k.has(PartClass.CONTAINER)
                and np.linalg.norm(k.part(PartClass.CONTAINER).keypoint - here) < gap
                for k in kept
            ):
                continue
        kept.append(obj)
    return kept
