"""What skills that work with a held utensil in a container share: the preconditions
(a held spoon with stir and scoop parts, a receiver with a container part) and the frame
built from a utensil's two axes."""

from __future__ import annotations

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.skills.scripted import SkillFailure


def frame_from_axes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Orthonormal frame (3x3, columns) with first axis ``a`` and second ``b`` (b made
    orthogonal to a): a utensil's stir axis and scoop axis."""
    a = a / np.linalg.norm(a)
    b = b - np.dot(b, a) * a
    b /= np.linalg.norm(b)
    return np.stack([a, b, np.cross(a, b)], axis=1)


def held_spoon(robot, action: str) -> ObjectACFs:
    """The held object's current ACFs; SkillFailure unless it has stir and scoop parts."""
    if robot.held is None:
        raise SkillFailure(f"{action} needs a held spoon; grasp one first")
    spoon = robot.held_acfs_world()
    if not (spoon.has("stir") and spoon.has("scoop")):
        raise SkillFailure(f"the held {spoon.category.value} has no stir and scoop parts")
    return spoon


def container_part(world, ref, verb: str) -> tuple[ObjectACFs, ACF]:
    """The referenced object and its container ACF; SkillFailure when it has none."""
    receiver = world.get(ref)
    if not receiver.has("container"):
        raise SkillFailure(f"{receiver.object_id} has no container part to {verb}")
    return receiver, receiver.part("container")
