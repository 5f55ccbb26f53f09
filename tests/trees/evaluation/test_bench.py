"""The evaluation benchmark runs (with fake trials) and skips without its tree."""

from __future__ import annotations

from acfbt.trees.evaluation.bench import bench_eval_workers

from .trialfns import PROVIDER_FN, TRIAL_FN


def test_bench_eval_workers_with_fakes(fixtures, calls):
    out = bench_eval_workers(
        4, tree=fixtures / "scoping.yaml", trial_fn=TRIAL_FN, provider_fn=PROVIDER_FN
    )
    assert out["trials"] == 4 and out["errors_1w"] == 0 and out["errors_2w"] == 0
    assert out["trials_per_min_1w"] > 0 and out["trials_per_min_2w"] > 0
    assert out["ratio_2w_over_1w"] > 0 and out["ratio_2w_over_1w_after_startup"] > 0


def test_bench_eval_workers_skips_without_tree(tmp_path):
    assert "skipped" in bench_eval_workers(2, tree=tmp_path / "none.yaml")
