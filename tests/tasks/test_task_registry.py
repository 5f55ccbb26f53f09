"""Tasks are registered by id in the one registry type: built-ins, plugins, duplicates."""

from __future__ import annotations

import pytest

from acfbt.core.registry import RegistryError
from acfbt.tasks import registry


def test_every_built_in_task_is_registered_and_known_to_maniskill():
    from mani_skill.utils.registration import REGISTERED_ENVS

    from acfbt.tasks.catalog import TASKS

    entries = registry.REGISTRY.all()
    assert set(TASKS) <= set(entries)
    for task_id, entry in entries.items():
        assert entry.source == "built-in"
        assert REGISTERED_ENVS[task_id].cls is entry.obj


def test_a_new_task_class_is_registered_with_maniskill_and_a_second_use_of_its_id_refused():
    from mani_skill.utils.registration import REGISTERED_ENVS

    from acfbt.tasks.envs.tasks import GraspMugEnv

    class HandleUpMugEnv(GraspMugEnv):
        """**Task:** grasp a mug by its handle and lift it (a user's variant)."""

    try:
        with registry.REGISTRY.isolated(load_builtins=True):
            registry.register_task("My-HandleUpMug-v1", source="mypkg")(HandleUpMugEnv)
            assert "My-HandleUpMug-v1" in registry.task_ids()
            assert REGISTERED_ENVS["My-HandleUpMug-v1"].cls is HandleUpMugEnv
            assert registry.task_summaries()["My-HandleUpMug-v1"].startswith("grasp a mug")
            with pytest.raises(
                RegistryError, match="registered twice: by built-in .* and by mypkg"
            ):
                registry.register_task("ACF-GraspMug-v1", source="mypkg")(HandleUpMugEnv)
    finally:
        REGISTERED_ENVS.pop("My-HandleUpMug-v1", None)


def test_an_object_that_is_not_a_task_env_is_refused():
    with registry.REGISTRY.isolated():
        with pytest.raises(RegistryError, match="is not a task env class"):
            registry.register_task("Not-A-Task-v1")(object())
