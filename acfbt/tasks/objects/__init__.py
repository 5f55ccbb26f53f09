"""Procedural object families (bottle, mug, bowl, spoon, spatula, hammer) and their parts."""

from acfbt.tasks.objects.families import FAMILIES, Cavity, ObjectModel, PartFrame, get_family

__all__ = ["FAMILIES", "Cavity", "ObjectModel", "PartFrame", "get_family"]
