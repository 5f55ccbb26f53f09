"""Failure classes and seed ranges, as the results page shows them."""

from __future__ import annotations

import pytest

from acfbt.run.taxonomy import failure_class
from acfbt.seeds import REPORT_SEED, describe, seed_range


@pytest.mark.parametrize(
    "reason, cls",
    [
        ("stir/select[0]: no bowl in the world model (run detect first?)", "perception: no bowl detected"),
        ("ycb_grasp_mug/select: no mug affording handle in the world model (run detect first?)", "perception: no mug with its handle seen"),
        ("ycb_grasp_bottle/select: no bottle seen at most 8.0 cm across (bottle_2 8.2 cm)", "perception: every bottle seen wider than allowed"),
        ("ycb_stir/select[1]: no object affording scoop seen at most 6.0 cm across (spoon_2 8.1 cm)", "perception: every object with its scoop seen wider than allowed"),
        ("drink_serve/pour_into[0]/sequence/retry/sequence/grasp: object mug_3 (mug) has no handle part; it has: container", "perception: handle part not seen"),
        ("grasp_mug/retry/sequence/grasp: no reachable grasp among 30 candidates (17x pre-grasp in collision)", "grasp: no reachable candidate"),
        ("grasp_mug/lift: object slipped during lift", "lift: object slipped"),
        ("pour/robust_pour/fallback/pour[0]: the pourer slipped from the hand during 'tilt 130 deg to pour'", "pour: pourer slipped"),
        ("ycb_drink_serve/stir: the spoon slipped from the hand during 'bring the spoon head-down above the container'", "stir: spoon slipped"),
        ("x/put_down/sequence/fallback/robust_place/place: the held object slipped from the hand during 'carry above the place'", "place: object slipped"),
        ("evaluator: the bowl received 27 of 40 particles poured from the mug (ratio 0.68 <= 0.7)", "pour: ratio below target"),
        ("drink_serve/home: planner found no path home: Goal in collision: panda_link4-point_cloud", "home: no path (home)"),
        ("crash: worker died (killed by signal 11 (SIGSEGV))", "crash (worker died)"),
        ("timeout: root/pour", "timeout"),
        ("root/wiggle[2]: joint 4 stuck at 0.31 rad; gave up", "wiggle: joint N stuck at N rad"),
        (None, "unknown"),
    ],
)  # fmt: skip
def test_failure_classes(reason, cls):
    assert failure_class(reason) == cls


def test_seed_ranges():
    assert REPORT_SEED == 100000
    assert [seed_range(s) for s in (0, 4999, 5000, 100000, 100099)] == [
        "development", "development", "other", "report", "report"
    ]  # fmt: skip
    assert describe(list(range(100000, 100100))) == "100000-100099 (report)"
    assert describe([7, 100000, 100002]) == "7 (development); 100000-100002, 2 seeds (report)"
    assert describe([]) == "none"
