"""Shared fixtures: a tiny synthetic dataset (no simulator needed)."""

from __future__ import annotations

import pytest

from acfbt.datasets.generate import write_synthetic_dataset
from acfbt.perception.network import NetworkConfig

SMALL = NetworkConfig(base_channels=8, input_width=64, input_height=48)


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("acf_data")
    write_synthetic_dataset(root, scenes=3, split="train", seed=0, width=96, height=72)
    write_synthetic_dataset(root, scenes=1, split="val", seed=1, width=96, height=72)
    return root


@pytest.fixture
def small_config() -> NetworkConfig:
    return NetworkConfig(**SMALL.to_dict())
