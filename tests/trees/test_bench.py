"""The benchmark functions run and return their keys (timing targets are checked elsewhere)."""

from __future__ import annotations

from acfbt.bench.tree import bench_tree_overhead
from acfbt.bench.validate import REPEATS, bench_validate_library


def test_bench_tree_overhead():
    out = bench_tree_overhead(ticks=50, repeats=1)
    assert {"yaml_us_per_tick", "handbuilt_us_per_tick", "overhead_ratio"} <= set(out)
    assert out["yaml_us_per_tick"] > 0 and out["handbuilt_us_per_tick"] > 0


def test_bench_validate_library(fixtures):
    paths = sorted(fixtures.glob("*.yaml"))
    out = bench_validate_library(paths)
    assert out["files"] == len(paths) and out["invalid"] == 0
    assert out["wall_s"] > 0 and out["rss_mb"] > 0 and out["heavy_modules_loaded"] == []
    runs = out["wall_s_runs"]
    assert len(runs) == REPEATS and out["wall_s"] == sorted(runs)[REPEATS // 2]  # the median


def test_live_display_updates():
    from acfbt.trees.cli import _LiveDisplay
    from acfbt.trees.executor import TickInfo

    live = _LiveDisplay()
    live.start()
    live.update(TickInfo(1, 0.1, "t/grasp", "RUNNING", "step 1"))
    live.stop()
