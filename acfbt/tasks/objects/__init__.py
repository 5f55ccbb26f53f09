"""Procedural object families (bottle, mug, bowl, spoon, spatula, hammer) and their parts."""

from acfbt.tasks.objects.families import FAMILIES, Cavity, ObjectModel, PartFrame, get_family
from acfbt.tasks.objects.mesh import load_mesh_object

__all__ = ["FAMILIES", "Cavity", "ObjectModel", "PartFrame", "get_family", "load_mesh_object"]
