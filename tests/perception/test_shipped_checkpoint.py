"""The shipped ACFNet checkpoint: small enough to ship, and accurate on freshly generated scenes.

Four uncluttered test-split scenes (8 camera views) are rendered here from a fixed seed that
no dataset of the README recipe uses; the checkpoint must reach the issue's floor of 0.5
mean AP at 15 deg | 5 cm on them.
"""

from __future__ import annotations

import pytest

from acfbt.datasets.generate import generate_dataset
from acfbt.perception.acfnet import (
    DEFAULT_CHECKPOINT,
    GENERAL_CHECKPOINT,
    FramePredictor,
    load_model,
)
from acfbt.perception.evaluate import evaluate_dataset


def test_checkpoint_ships_within_the_size_limit():
    assert DEFAULT_CHECKPOINT.is_file(), f"no checkpoint at {DEFAULT_CHECKPOINT}"
    assert DEFAULT_CHECKPOINT.stat().st_size <= 20 * 2**20


@pytest.fixture(scope="module")
def fresh_test_scenes(tmp_path_factory):
    root = tmp_path_factory.mktemp("shipped_ckpt")
    generate_dataset(
        root, scenes=4, split="test", seed=7_000_000, clutter="uncluttered", progress=False
    )
    return root


VECTOR_CHECKPOINT = DEFAULT_CHECKPOINT.with_name("acfnet_vector.pt")
"""The ACF-Vector ablation (the axis regressed as a unit vector), shipped beside it."""


@pytest.mark.parametrize(
    "checkpoint,variant",
    [
        (DEFAULT_CHECKPOINT, "endpoints"),
        (VECTOR_CHECKPOINT, "vector"),
        (GENERAL_CHECKPOINT, "endpoints"),
    ],
    ids=["endpoints", "vector", "general"],
)
def test_shipped_checkpoint_reaches_half_map_at_15deg_5cm(fresh_test_scenes, checkpoint, variant):
    assert checkpoint.stat().st_size <= 20 * 2**20
    model = load_model(checkpoint)
    assert model.config.variant == variant
    predictor = FramePredictor(model)
    report, _ = evaluate_dataset(fresh_test_scenes, predictor.predict, split="test")
    mean = report["map"]["mean"]["15deg_5cm"]
    assert report["images"] == 8
    assert mean >= 0.5, f"mean AP at 15deg|5cm {mean:.3f} < 0.5: {report['map']}"
