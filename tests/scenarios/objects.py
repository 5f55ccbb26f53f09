"""Detections the scenarios build by hand: what an estimator would report."""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ACF, WORLD, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass


def bowl(keypoint, confidence: float, frame: str = WORLD, object_id: str = "det_0") -> ObjectACFs:
    """A bowl seen by its container part alone, axis up, in ``frame``."""
    part = ACF.from_unnormalised(
        PartClass.CONTAINER, np.asarray(keypoint, float), [0, 0, 1.0],
        confidence=confidence, frame=frame,
    )  # fmt: skip
    return ObjectACFs(object_id, Category.BOWL, {PartClass.CONTAINER: part}, confidence=confidence)
