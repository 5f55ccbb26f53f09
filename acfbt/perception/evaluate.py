"""Evaluation on stored views (per image, camera frame, as the paper's per-image metric).

For every stored view the predictor gives part detections and objects in the camera
frame; these are scored against the view's visible GT parts (``metrics.PartAP``) and GT
mugs (``metrics.ObjectAP``, grouped by the sample's clutter level); ``metrics.Naming``
counts what each GT object is named (its category, another, or missed).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from acfbt.core.acf import ObjectACFs
from acfbt.core.observation import CameraFrame
from acfbt.core.vocabulary import Category, PartClass
from acfbt.perception.dataset import ACFDataset
from acfbt.perception.inference import PartDetection
from acfbt.perception.metrics import THRESHOLDS, Naming, ObjectAP, PartAP
from acfbt.perception.sample import Sample

Predict = Callable[[CameraFrame], tuple[list[PartDetection], list[ObjectACFs]]]
MIN_GT_PIXELS = 10


def evaluate_samples(
    samples, predict: Predict, min_gt_pixels: int = MIN_GT_PIXELS
) -> tuple[dict, PartAP]:
    """Score ``predict`` on an iterable of ``Sample``; returns (report, the PartAP accumulator)."""
    parts_ap, mugs, naming = PartAP(), ObjectAP(), Naming()
    times, n = [], 0
    for i, s in enumerate(samples):
        s: Sample
        t0 = time.perf_counter()
        dets, objects = predict(s.frame)
        times.append((time.perf_counter() - t0) * 1000)
        visible = s.visible_parts(min_gt_pixels)
        parts_ap.add(i, dets, visible)
        group = "cluttered" if s.meta.get("clutter") == "cluttered" else "uncluttered"
        gt_mugs = [
            p.keypoint
            for p in visible
            if p.category == Category.MUG.value and p.part == PartClass.CONTAINER
        ]
        det_mugs = [
            (o.confidence, o.parts[PartClass.CONTAINER].keypoint)
            for o in objects
            if o.category == Category.MUG and PartClass.CONTAINER in o.parts
        ]
        mugs.add(group, i, det_mugs, gt_mugs)
        naming.add(group, visible, objects)
        n += 1
    report = {
        "map": parts_ap.table(),
        "detection_ap": {
            "mug_uncluttered": mugs.ap("uncluttered"),
            "mug_cluttered": mugs.ap("cluttered"),
        },
        "named": naming.table(),
        "latency_ms": float(np.mean(times)) if times else None,
        "images": n,
    }
    return report, parts_ap


def evaluate_dataset(
    data: Path,
    predict: Predict,
    split: str | None = None,
    limit: int | None = None,
    min_gt_pixels: int = MIN_GT_PIXELS,
) -> tuple[dict, PartAP]:
    """Evaluate on ``data`` (a split dir, or ``data/split``; default ``test`` when present)."""
    data = Path(data)
    if split is None and (data / "test").is_dir() and not (data / "manifest.jsonl").is_file():
        split = "test"
    ds = ACFDataset(data, split)
    idx = range(len(ds)) if limit is None else range(min(limit, len(ds)))
    return evaluate_samples((ds.sample(i) for i in idx), predict, min_gt_pixels)


def plot_accuracy(parts_ap: PartAP, path: Path) -> Path:
    """AP vs keypoint-distance threshold (at 15°) and vs angle threshold (at 5 cm), per class, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dists = np.linspace(0.0, 0.10, 21)
    angles = np.linspace(0.0, 30.0, 16)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for part in PartClass:
        if not parts_ap.truths.get(part):
            continue
        a.plot(dists * 100, [parts_ap.ap(part, 15.0, d) for d in dists], label=part.value)
        b.plot(angles, [parts_ap.ap(part, g, 0.05) for g in angles], label=part.value)
    a.set(xlabel="keypoint distance threshold (cm), angle <= 15°", ylabel="AP", ylim=(0, 1.05))
    b.set(xlabel="axis angle threshold (°), distance <= 5 cm", ylabel="AP", ylim=(0, 1.05))
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


__all__ = ["THRESHOLDS", "evaluate_dataset", "evaluate_samples", "plot_accuracy"]
