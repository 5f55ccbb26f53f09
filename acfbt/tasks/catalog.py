"""The ACF task ids and their one-line summaries, importable without the simulator.

Tree validation checks ``task:`` against this table (and the ids plugins declare) so that
validating a file does not import ManiSkill (seconds); a test keeps it equal to the
registered built-in tasks.
"""

from __future__ import annotations

TASKS: dict[str, str] = {
    "ACF-DrinkServe-v1": "serve a drink: pour from a mug and from a bottle into a bowl, then stir.",
    "ACF-GraspBottle-v1": "grasp a bottle around its body and lift it.",
    "ACF-GraspMug-v1": "grasp a mug by its handle and lift it.",
    "ACF-GraspSpoon-v1": "grasp a spoon by its stir part (the handle) and lift it.",
    "ACF-Pour-v1": "pour the liquid of a pourer (a mug or a bottle) into a bowl.",
    "ACF-Scene-v1": "none; a tabletop of random ACF objects for perception datasets.",
    "ACF-Stir-v1": "grasp a spoon and stir the liquid in a bowl.",
}


def task_ids() -> list[str]:
    """The built-in task ids and those plugins declare (their packages not imported)."""
    from acfbt.tasks.registry import REGISTRY

    return sorted(set(TASKS) | REGISTRY.plugin_names())
