"""Perception: the ACF vocabulary, estimators, datasets, the ACF network and metrics."""

from acfbt.perception.acf import ACF, ObjectACFs
from acfbt.perception.vocabulary import Category, PartClass

__all__ = ["ACF", "ObjectACFs", "Category", "PartClass"]
