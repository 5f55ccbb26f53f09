"""Perception: estimators (oracle, the learned ACF network), datasets, training, metrics.

The ACF types they produce live in :mod:`acfbt.core` (re-exported here)."""

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.vocabulary import Category, PartClass

__all__ = ["ACF", "ObjectACFs", "Category", "PartClass"]
