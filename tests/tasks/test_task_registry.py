"""Tasks are registered by id from task files: the library, plugins, duplicates, bad files."""

from __future__ import annotations

import pytest

from acfbt.core.located import TreeValidationError
from acfbt.core.registry import RegistryError
from acfbt.errors import UserError
from acfbt.tasks import registry
from acfbt.tasks.registry import LIBRARY

PAPER_TASKS = {
    "ACF-GraspMug-v1",
    "ACF-GraspBottle-v1",
    "ACF-GraspSpoon-v1",
    "ACF-Pour-v1",
    "ACF-Stir-v1",
    "ACF-DrinkServe-v1",
}


def test_the_paper_tasks_are_library_task_files():
    tasks = registry.tasks()
    assert PAPER_TASKS <= set(tasks)
    for task_id in PAPER_TASKS:
        task = tasks[task_id]
        assert task.source == "built-in" and task.file.startswith(str(LIBRARY))
    drink = tasks["ACF-DrinkServe-v1"]
    assert [o.name for o in drink.scene.objects] == ["mug", "bottle", "receiver", "spoon"]
    assert drink.goal.name == "all" and [c.name for c in drink.goal.children] == [
        "poured",
        "poured",
        "stirred",
    ]


def test_a_task_file_registers_under_its_id_and_a_second_use_of_an_id_is_refused(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(
        "id: My-Lift-v1\nscene:\n  objects:\n    - {family: bowl, as: dish}\n"
        "goal:\n  lifted: {object: dish, height: 0.05}\n"
    )
    clash = tmp_path / "clash.yaml"
    clash.write_text(path.read_text().replace("My-Lift-v1", "ACF-GraspMug-v1"))
    with registry.REGISTRY.isolated(load_builtins=True):
        task = registry.register_task_file(path, source="mypkg")
        assert registry.get_task("My-Lift-v1") is task and "My-Lift-v1" in registry.task_ids()
        with pytest.raises(RegistryError, match="registered twice: by built-in .* and by mypkg"):
            registry.register_task_file(clash, source="mypkg")


def test_an_object_that_is_not_a_task_file_is_refused():
    with registry.REGISTRY.isolated():
        with pytest.raises(RegistryError, match="is not a task file path"):
            registry.REGISTRY.decorator("Not-A-Task-v1")(object())


def test_an_unknown_task_id_names_the_nearest():
    with pytest.raises(UserError, match="did you mean 'ACF-Pour-v1'"):
        registry.get_task("ACF-Poor-v1")


def test_a_plugin_task_file_with_mistakes_reports_them_located(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(
        "scene:\n  objects:\n    - {family: mugg, as: cup}\ngoal:\n  lifted: {object: cup}\n"
    )
    with registry.REGISTRY.isolated(load_builtins=True):
        registry.REGISTRY.add("Bad-v1", str(path), "mypkg")
        with pytest.raises(TreeValidationError) as err:
            registry.get_task("Bad-v1")
    assert [str(e).split("/")[-1] for e in err.value.errors] == [
        "bad.yaml:3:16: unknown family 'mugg'; did you mean 'mug'? (families: bottle, bowl, mug, "
        "spoon, spatula, hammer; or 'mesh:' for a mesh file)"
    ]
