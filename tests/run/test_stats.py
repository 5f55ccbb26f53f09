"""Wilson intervals and per-row statistics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acfbt.run.results import TrialRecord
from acfbt.run.stats import summarize, wilson
from acfbt.run.suite import Row


@pytest.mark.parametrize(
    "k,n,expected",
    [
        (0, 10, (0.0, 0.2775)),
        (5, 10, (0.2366, 0.7634)),
        (10, 10, (0.7225, 1.0)),
        (1, 10, (0.0179, 0.4042)),
        (213, 340, (0.5739, 0.6762)),
    ],
)
def test_wilson_known_values(k, n, expected):
    lo, hi = wilson(k, n)
    assert lo == pytest.approx(expected[0], abs=1e-4)
    assert hi == pytest.approx(expected[1], abs=1e-4)
    assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_wilson_edges():
    assert wilson(0, 0) == (0.0, 1.0)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0
    with pytest.raises(ValueError):
        wilson(11, 10)


def _rec(seed, ok, failure=None, status="SUCCESS", sim=1.0, wall=0.5):
    return TrialRecord(
        row="r", tree="/t.yaml", seed=seed, perception="oracle", status=status,
        task_success=ok, reason="", failure_reason=failure, sim_time=sim, wall_time=wall,
        ticks=3,
    )  # fmt: skip


def test_summarize_counts_only_planned_seeds():
    row = Row(name="r", tree=Path("/t.yaml"), trials=4, perception="oracle", paper_rate=0.5)
    recs = [
        _rec(10, True),
        _rec(11, False, "t/grasp: missed", status="FAILURE", sim=3.0),
        _rec(12, False, "crash: worker died", status="ERROR", sim=0.0, wall=0.0),
        _rec(13, False, "t/grasp: missed", status="FAILURE", sim=2.0),
        _rec(99, True),  # not planned: ignored
    ]
    (s,) = summarize([row], recs, seed=10)
    assert (s.trials, s.successes, s.rate) == (4, 1, 0.25)
    assert s.failures == {"t/grasp: missed": 2, "crash: worker died": 1}
    assert s.mean_sim_time == pytest.approx(2.0)  # errors excluded from the means
    assert s.ci95 == pytest.approx(wilson(1, 4))
    assert s.to_json()["paper_rate"] == 0.5


def test_the_tail_is_the_95th_percentile_of_the_wall_times():
    row = Row(name="r", tree=Path("/t.yaml"), trials=21, perception="oracle")
    recs = [_rec(i, True, wall=float(i)) for i in range(20)] + [_rec(20, True, wall=100.0)]
    (s,) = summarize([row], recs, seed=0)
    assert s.median_wall_time == 10.0
    # ranks 19 and 20 of 0..20: 19 s and 100 s, linear between them as numpy's percentile
    assert s.p95_wall_time == pytest.approx(float(np.percentile([*range(20), 100.0], 95)))
    assert s.p95_wall_time == pytest.approx(19.0)


def test_summarize_finds_a_library_trees_records_from_another_checkout():
    """A library tree's row (an absolute path in this checkout) counts the records its trials
    wrote, and those a clone elsewhere wrote (``acfbt eval`` printed 0 of them before)."""
    here = Path(__file__).resolve().parents[2] / "acfbt" / "trees" / "library" / "grasp_mug.yaml"
    row = Row(name="grasp_mug", tree=here, trials=2, perception="oracle")
    recs = [_rec(10, True), _rec(11, False, "t/grasp: missed", status="FAILURE")]
    recs[0].tree = str(here)
    recs[1].tree = "/tmp/elsewhere/acfbt/trees/library/grasp_mug.yaml"
    (s,) = summarize([row], recs, seed=10)
    assert (s.trials, s.successes) == (2, 1)
