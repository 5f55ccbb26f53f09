import numpy as np
import pytest

from acfbt.core.vocabulary import PartClass
from acfbt.perception.metrics import Detection, ObjectAP, PartAP, Truth, match, voc_ap
from acfbt.perception.sample import GTPart


def test_voc_ap_hand_computed():
    # 2 GT, 3 detections ranked TP, FP, TP: precision 1, 1/2, 2/3 at recall 1/2, 1/2, 1
    # interpolated: 1 on (0, 1/2], 2/3 on (1/2, 1]  ->  AP = 0.5 * 1 + 0.5 * 2/3
    assert voc_ap([True, False, True], 2) == pytest.approx(0.5 + 1 / 3)
    assert voc_ap([False, True, True], 2) == pytest.approx(2 / 3)  # interpolated 2/3 everywhere
    assert voc_ap([True, True], 2) == 1.0
    assert voc_ap([True], 2) == 0.5
    assert voc_ap([], 2) == 0.0
    assert voc_ap([False], 0) is None


def test_match_requires_both_thresholds_and_one_to_one():
    z = np.array([0, 0, 1.0])
    truths = {0: [Truth(np.zeros(3), z), Truth(np.array([1.0, 0, 0]), z)]}
    tilted = np.array([np.sin(np.radians(12)), 0, np.cos(np.radians(12))])
    dets = [
        Detection(0, 0.9, np.array([0.01, 0, 0]), z),  # TP (1 cm, 0 deg)
        Detection(0, 0.8, np.array([0.0, 0.01, 0]), z),  # FP: GT 0 already taken
        Detection(0, 0.7, np.array([1.0, 0.01, 0]), tilted),  # 12 deg: TP at 15, FP at 10
        Detection(1, 0.6, np.zeros(3), z),  # other image: FP
    ]
    assert match(dets, truths, 15.0, 0.02) == [True, False, True, False]
    assert match(dets, truths, 10.0, 0.02) == [True, False, False, False]
    assert match(dets, truths, 15.0, 0.005) == [False, False, False, False]


def _gt(part, kp, axis=(0, 0, 1.0)):
    a = np.asarray(axis, float)
    return GTPart("o", "mug", part, np.asarray(kp, float), np.stack([np.zeros(3), a]), a)


def test_part_ap_table_with_mean_over_classes_with_gt():
    acc = PartAP()
    gt = [
        _gt(PartClass.CONTAINER, [0, 0, 1]),
        _gt(PartClass.CONTAINER, [0.3, 0, 1]),
        _gt(PartClass.HANDLE, [0.1, 0, 1]),
    ]

    class D:
        def __init__(self, part, kp, conf):
            self.part, self.keypoint, self.axis, self.confidence = (
                part,
                np.asarray(kp, float),
                np.array([0, 0, 1.0]),
                conf,
            )

    dets = [
        D(PartClass.CONTAINER, [0, 0, 1.01], 0.9),
        D(PartClass.CONTAINER, [0.5, 0, 1], 0.8),
        D(PartClass.CONTAINER, [0.3, 0.03, 1], 0.7),
        D(PartClass.HANDLE, [0.1, 0, 1], 0.5),
    ]
    acc.add(0, dets, gt)
    t = acc.table()
    assert t["container"]["10deg_2cm"] == pytest.approx(0.5)
    assert t["container"]["10deg_5cm"] == pytest.approx(0.5 + 1 / 3)
    assert t["handle"]["15deg_2cm"] == 1.0
    assert t["stir"]["10deg_2cm"] is None
    assert t["mean"]["10deg_5cm"] == pytest.approx((0.5 + 1 / 3 + 1.0) / 2)


def test_object_ap_groups():
    acc = ObjectAP()
    acc.add("uncluttered", 0, [(0.9, [0, 0, 1.0]), (0.5, [1, 0, 1.0])], [[0.04, 0, 1.0]])
    acc.add("cluttered", 1, [(0.9, [0.2, 0, 1.0])], [[0, 0, 1.0]])
    assert acc.ap("uncluttered") == 1.0 and acc.ap("cluttered") == 0.0 and acc.ap("other") is None


def test_naming_takes_the_nearest_estimate_of_each_objects_anchor_part():
    """A mug taken for a bowl, a spoon for a hammer, a bowl seen by nothing: the
    confusion says so; an estimate of another part class there names nothing."""
    from types import SimpleNamespace as NS

    from acfbt.core.acf import ACF, ObjectACFs
    from acfbt.perception.metrics import Naming

    def gt(obj, category, part, kp):
        return NS(object_id=obj, category=category, part=part, keypoint=np.asarray(kp, float))

    def est(category, part, kp):
        acf = ACF(part, np.asarray(kp, float), np.array([0, 0, 1.0]), frame="camera")
        return ObjectACFs(f"est_{category}", category, {part: acf})

    truths = [
        gt("mug", "mug", PartClass.HANDLE, [0.1, 0, 1]),  # a handle does not anchor a mug
        gt("mug", "mug", PartClass.CONTAINER, [0, 0, 1]),
        gt("spoon", "spoon", PartClass.SCOOP, [0.5, 0, 1]),
        gt("spoon", "spoon", PartClass.STIR, [0.3, 0, 1]),
        gt("bowl", "bowl", PartClass.CONTAINER, [-0.3, 0, 1]),
    ]
    estimates = [
        est("mug", PartClass.CONTAINER, [0.04, 0, 1]),  # 4 cm off the mug
        est("bowl", PartClass.CONTAINER, [0.01, 0, 1]),  # 1 cm: the nearest names it
        est("hammer", PartClass.STIR, [0.31, 0, 1]),
        est("spoon", PartClass.STIR, [-0.3, 0, 1]),  # at the bowl, but no container
    ]
    naming = Naming()
    naming.add("cluttered", truths, estimates)
    naming.add("uncluttered", truths[1:2], [])
    assert naming.table() == {
        "cluttered": {"bowl": {"missed": 1}, "mug": {"bowl": 1}, "spoon": {"hammer": 1}},
        "uncluttered": {"mug": {"missed": 1}},
    }
