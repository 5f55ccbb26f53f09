"""Object size priors: the box a robot may assume for an object of a category.

The planner stands this box in for a held object. The extents are set by hand to the
procedural families' sizes (``acfbt.tasks.objects.families``): a prior for the category,
not a measurement of the object at hand.
"""

from __future__ import annotations

CATEGORY_SIZE = {
    "bottle": (0.075, 0.075, 0.20),
    "mug": (0.11, 0.11, 0.11),
    "bowl": (0.16, 0.16, 0.08),
    "spoon": (0.21, 0.04, 0.024),
    "spatula": (0.22, 0.056, 0.024),
    "hammer": (0.19, 0.10, 0.03),
}
"""Box extents (m: length, width, height) by category."""

DEFAULT_SIZE = (0.1, 0.1, 0.1)
"""The box of an object of a category without a prior."""


def size_prior(category: str) -> tuple[float, float, float]:
    """The box extents (m) of an object of ``category``."""
    return CATEGORY_SIZE.get(category, DEFAULT_SIZE)
