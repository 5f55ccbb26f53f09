"""The shipped acfnet checkpoint on a small, fixed, freshly generated test set.

The set is generated here from the simulator (4 uncluttered scenes, 8 camera views, seeds
never used for training), so the check measures the shipped network, not a cached score.
"""

from __future__ import annotations

import pytest

from acfbt.perception.acfnet import DEFAULT_CHECKPOINT, FramePredictor, load_model
from acfbt.perception.evaluate import evaluate_dataset
from acfbt.perception.generate import generate_dataset

TEST_SEED = 7_000_000


@pytest.fixture(scope="module")
def fixed_test_set(tmp_path_factory):
    root = tmp_path_factory.mktemp("acf_fixed")
    generate_dataset(root, scenes=4, split="test", seed=TEST_SEED, clutter="uncluttered", progress=False)
    return root


def test_a_checkpoint_is_shipped():
    assert DEFAULT_CHECKPOINT.is_file(), f"no checkpoint at {DEFAULT_CHECKPOINT}"
    assert DEFAULT_CHECKPOINT.stat().st_size <= 20 * 1024 * 1024


def test_shipped_checkpoint_reaches_half_map_at_15deg_5cm(fixed_test_set):
    predictor = FramePredictor(load_model(DEFAULT_CHECKPOINT))
    report, _ = evaluate_dataset(fixed_test_set, predictor.predict, split="test")
    assert report["images"] == 8
    mean = report["map"]["mean"]["15deg_5cm"]
    assert mean >= 0.5, f"mean AP at 15deg|5cm {mean:.3f} < 0.5: {report['map']}"
