"""The paper's part classes, object categories and their relations, as data.

Source: the paper's Table "Object-Part-Action" (see ``shared/reference/acf-paper.tex``).
"""

from __future__ import annotations

from enum import Enum


class PartClass(str, Enum):
    """An affordance part of an object; each carries one ACF."""

    CONTAINER = "container"
    HANDLE = "handle"
    STIR = "stir"
    SCOOP = "scoop"


class Category(str, Enum):
    """An object category; its parts follow from ``OBJECT_PARTS``."""

    BOTTLE = "bottle"
    BOWL = "bowl"
    MUG = "mug"
    SPOON = "spoon"
    SPATULA = "spatula"
    HAMMER = "hammer"


class Action(str, Enum):
    GRASP = "grasp"
    STIR = "stir"
    SCOOP = "scoop"
    CONTAIN = "contain"
    POUR = "pour"


OBJECT_PARTS: dict[Category, tuple[PartClass, ...]] = {
    Category.BOTTLE: (PartClass.CONTAINER,),
    Category.BOWL: (PartClass.CONTAINER,),
    Category.MUG: (PartClass.CONTAINER, PartClass.HANDLE),
    Category.SPOON: (PartClass.STIR, PartClass.SCOOP),
    Category.SPATULA: (PartClass.STIR, PartClass.SCOOP),
    Category.HAMMER: (PartClass.STIR,),
}
"""Which parts each category has (paper Table "Object-Part-Action")."""

PART_ACTIONS: dict[PartClass, tuple[Action, ...]] = {
    PartClass.CONTAINER: (Action.GRASP, Action.CONTAIN, Action.POUR),
    PartClass.HANDLE: (Action.GRASP,),
    PartClass.STIR: (Action.GRASP, Action.STIR, Action.SCOOP),
    PartClass.SCOOP: (Action.SCOOP,),
}
"""Which actions each part affords (paper Table "Object-Part-Action")."""

LINKED_PART: dict[PartClass, PartClass] = {
    PartClass.HANDLE: PartClass.CONTAINER,
    PartClass.CONTAINER: PartClass.HANDLE,
    PartClass.STIR: PartClass.SCOOP,
    PartClass.SCOOP: PartClass.STIR,
}
"""The part a part-affinity field points to, within one object (where the object has it)."""


def parse_part(value: str | PartClass) -> PartClass:
    """A PartClass from its name, with an error listing the valid names."""
    try:
        return PartClass(value)
    except ValueError:
        valid = ", ".join(p.value for p in PartClass)
        raise ValueError(f"unknown part class {value!r}; expected one of: {valid}") from None


def parse_category(value: str | Category) -> Category:
    """A Category from its name, with an error listing the valid names."""
    try:
        return Category(value)
    except ValueError:
        valid = ", ".join(c.value for c in Category)
        raise ValueError(f"unknown object category {value!r}; expected one of: {valid}") from None


SPLITS = ("train", "novel")
"""Shape splits of the object families: the training ranges and the held-out ("novel") ones."""


def category_from_parts(parts: set[PartClass]) -> list[Category]:
    """Categories whose part set equals ``parts`` (several when geometry must decide)."""
    return [c for c, p in OBJECT_PARTS.items() if set(p) == set(parts)]
