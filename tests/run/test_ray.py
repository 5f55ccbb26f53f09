"""The Ray backend gives the same records as the local one for the same seeds."""

from __future__ import annotations

import pytest

from acfbt.run.runner import evaluate
from acfbt.run.suite import plan_trials, tree_rows

from .trialfns import PROVIDER_FN, TRIAL_FN

ray = pytest.importorskip("ray")


def _comparable(records):
    return sorted(
        (r.row, r.seed, r.status, r.task_success, r.reason, r.failure_reason, r.sim_time, r.ticks)
        for r in records
    )


def test_ray_matches_local(fixtures, calls, monkeypatch):
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    rows = tree_rows([fixtures / "scoping.yaml", fixtures / "retry.yaml"], trials=3)
    plan = plan_trials(rows, seed=2)
    fakes = {"trial_fn": TRIAL_FN, "provider_fn": PROVIDER_FN}
    local = evaluate(plan, workers=2, backend="local", **fakes)
    for p in calls.iterdir():
        p.unlink()
    remote = evaluate(plan, workers=2, backend="ray", **fakes)
    assert len(remote) == len(plan)
    assert _comparable(remote) == _comparable(local)
    # the actors, like local workers, run numpy's BLAS on one thread
    seen = {p.read_text() for p in calls.iterdir()}
    assert seen and all("OPENBLAS_NUM_THREADS=1" in s for s in seen), seen
