"""Determinism, measured: one seeded episode run twice in separate processes on this
machine gives the same trace byte for byte (simulated time, node statuses, feedback,
blackboard; every field but each tick's ``wall_ms``) and the same verdict, with or without
a video being recorded."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from acfbt.trees.trace import without_wall_time

ROOT = Path(__file__).resolve().parents[1]
TREE = ROOT / "acfbt" / "trees" / "library" / "grasp_mug.yaml"
SEED = 7  # a development seed


def _run(tmp: Path, name: str, *extra: str) -> tuple[str, dict]:
    trace = tmp / f"{name}.trace.jsonl"
    res = subprocess.run(
        [sys.executable, "-m", "acfbt", "run", str(TREE), "--seed", str(SEED),
         "--perception", "acfnet", "--trace", str(trace), "--json", *extra],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert res.returncode in (0, 1), res.stderr
    verdict = json.loads(res.stdout)
    for key in ("wall_time", "startup_s"):  # the only fields that may differ
        verdict.pop(key, None)
    return without_wall_time(trace.read_text(encoding="utf-8")), verdict


def test_the_same_seed_gives_the_same_episode_in_another_process(tmp_path):
    first, verdict = _run(tmp_path, "plain")
    second, again = _run(tmp_path, "filmed", "--video", str(tmp_path / "episode.mp4"))
    assert (tmp_path / "episode.mp4").stat().st_size > 0
    assert len(first.splitlines()) > 5 and '"sim_time"' in first
    assert second == first
    assert again == verdict
    assert verdict["seed"] == SEED and isinstance(verdict["task_success"], bool)
