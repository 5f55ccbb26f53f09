"""Task files and inline tasks: parsed without the simulator, every mistake located."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from acfbt.core.located import TreeValidationError
from acfbt.tasks.predicate import predicate_classes
from acfbt.tasks.taskfile import load_task_file
from acfbt.trees.loader import load_tree, validate_file

TREE_HEAD = "name: mine\nperception: oracle\n"
TREE_BODY = "tree:\n  sequence:\n    - detect: {}\n"


def _tree(tmp_path, task: str):
    path = tmp_path / "mine.yaml"
    path.write_text(TREE_HEAD + textwrap.dedent(task) + TREE_BODY)
    return path


def _messages(path) -> list[str]:
    return [f"{e.line}:{e.col}: {e.message}" for e in validate_file(path)]


def test_an_inline_task_gives_the_tree_its_scene_and_goal(tmp_path):
    path = _tree(
        tmp_path,
        """\
        task:
          clutter: cluttered
          scene:
            objects:
              - {family: bottle, as: pourer, fill: 60}
              - {family: mug, as: cup, split: novel, yaw: {facing_robot: 110}}
            distractors: 2
            region: [[-0.22, -0.32], [0.16, 0.32]]
          goal:
            all:
              - poured: {from: pourer, into: cup, ratio: 0.7}
              - upright: {object: pourer}
          max_sim_time: 90
        """,
    )
    spec = load_tree(path)
    task = spec.task.resolve()
    assert spec.task.id == "mine-task" and spec.task.options == {"clutter": "cluttered"}
    assert task.max_sim_time == 90 and task.scene.distractors.count["cluttered"] == (2, 2)
    pourer, cup = task.scene.objects
    assert (pourer.fill, cup.split, pourer.families) == (60, "novel", ("bottle",))
    assert cup.yaw == pytest.approx((np.pi - np.deg2rad(110), np.pi + np.deg2rad(110)))
    assert task.scene.region == ((-0.22, -0.32), (0.16, 0.32))
    assert task.goal.words() == (
        "more than 0.7 of what leaves pourer (at least 0.3 of it) poured into cup, "
        "and pourer upright within 10.0 deg"
    )


def test_every_mistake_of_a_task_is_located_with_a_hint(tmp_path):
    path = _tree(
        tmp_path,
        """\
        task:
          scene:
            objects:
              - {family: mugg, as: cup}
              - {mesh: meshes/missing.obj, acfs: meshes/missing.acf.yaml, as: jug}
              - {family: spoon, as: spoon, fill: 10}
            clutter: messy
          goal:
            all:
              - poured: {from: pourer, into: cup, ration: 0.7}
              - pourd: {from: cup, into: jug}
              - upright: {object: cup, tol_deg: -5}
        """,
    )
    assert _messages(path) == [
        "6:18: unknown family 'mugg'; did you mean 'mug'? (families: bottle, bowl, mug, spoon, "
        "spatula, hammer; or 'mesh:' for a mesh file)",
        f"7:16: mesh file not found: {tmp_path / 'meshes' / 'missing.obj'}",
        "8:42: 'fill' needs a container; spoon holds no liquid (containers: bottle, bowl, mug)",
        "9:14: unknown clutter level 'messy' (levels: uncluttered, cluttered)",
        "12:43: unknown parameter 'ration' of 'poured'; did you mean 'ratio'? (parameters: "
        "from, into, ratio, min_poured)",
        "13:9: unknown goal predicate 'pourd'; did you mean 'poured'? (predicates: "
        f"{', '.join(sorted(predicate_classes()))}, all, any, not)",
        "14:41: 'upright' parameter 'tol_deg': Input should be greater than 0",
    ]


def test_a_goal_naming_an_undeclared_object_lists_the_scene_objects(tmp_path):
    path = _tree(
        tmp_path,
        """\
        task:
          scene:
            objects: [{family: bottle, as: pourer}, {family: bowl, as: bowl}]
          goal:
            poured: {from: pourer, into: cup}
        """,
    )
    assert _messages(path) == [
        "7:34: 'poured' names object 'cup', which the scene does not declare; scene objects: "
        "bowl, pourer"
    ]


def test_unknown_options_of_a_registered_task_are_errors_before_anything_starts(tmp_path):
    path = _tree(tmp_path, "task: {id: ACF-Pour-v1, clutter: messy, particles: 3}\n")
    assert _messages(path) == [
        "3:34: unknown clutter level 'messy' (levels: uncluttered, cluttered)",
        "3:41: unknown task option 'particles'; did you mean 'num_particles'? (options: "
        "clutter, split, num_distractors, num_particles, particle_contact_offset, camera_width, "
        "camera_height)",
    ]
    run = subprocess.run(
        [sys.executable, "-m", "acfbt", "run", str(path)], capture_output=True, text=True
    )
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert f"{path}:3:34: unknown clutter level 'messy'" in run.stderr + run.stdout


@pytest.mark.parametrize("value", ["0", "0.5", "true", "fast"])
def test_a_particle_contact_offset_out_of_range_is_an_error(tmp_path, value):
    path = _tree(tmp_path, f"task: {{id: ACF-Pour-v1, particle_contact_offset: {value}}}\n")
    assert _messages(path) == [
        "3:50: particle_contact_offset must be the particles' PhysX contact offset: metres, "
        "> 0 and <= 0.1"
    ]
    assert (
        _messages(_tree(tmp_path, "task: {id: ACF-Pour-v1, particle_contact_offset: 0.005}\n"))
        == []
    )


def test_a_task_file_on_its_own_and_its_errors(tmp_path):
    good = tmp_path / "Place-Mug-v1.yaml"
    good.write_text(
        "description: put the mug on the spot.\nscene:\n  objects: [{family: mug, as: mug}]\n"
        "goal:\n  all: [{at: {object: mug, position: [0.0, 0.1]}}, {upright: {object: mug}}]\n"
    )
    task = load_task_file(good)
    assert task.id == "Place-Mug-v1" and task.description == "put the mug on the spot."
    bad = tmp_path / "bad.yaml"
    bad.write_text("scene: {objects: []}\ngoal: {all: []}\nmax_sim: 3\n")
    with pytest.raises(TreeValidationError) as err:
        load_task_file(bad)
    assert [f"{e.line}:{e.col}: {e.message}" for e in err.value.errors] == [
        "1:18: 'scene' needs 'objects': a list of objects, each with 'as'",
        "2:13: 'all' takes a list of goals",
        "3:1: unknown task key 'max_sim'; did you mean 'max_sim_time'? (keys: id, description, "
        "scene, goal, max_sim_time, physics)",
    ]


def test_a_task_turns_the_contact_manifolds_off_and_its_mistakes_are_located(tmp_path):
    head = "scene:\n  objects: [{family: mug, as: mug}]\ngoal:\n  upright: {object: mug}\n"
    path = tmp_path / "T-v1.yaml"
    path.write_text(head)
    assert load_task_file(path).physics.pcm is True  # ManiSkill's default
    path.write_text(head + "physics: {pcm: false}\n")
    assert load_task_file(path).physics.pcm is False
    for physics, message in [
        ("{pcm: no_thanks}", "5:16: 'pcm' must be true or false, got 'no_thanks'"),
        (
            "{pmc: false}",
            "5:11: unknown physics key 'pmc'; did you mean 'pcm'? "
            "(keys: pcm, particle_max_depenetration_velocity)",
        ),
        ("false", "5:10: 'physics' must be a mapping such as {pcm: false}"),
    ]:
        path.write_text(head + f"physics: {physics}\n")
        with pytest.raises(TreeValidationError) as err:
            load_task_file(path)
        assert [f"{e.line}:{e.col}: {e.message}" for e in err.value.errors] == [message]


def test_a_task_bounds_how_fast_particles_are_pushed_out_and_its_mistakes_are_located(tmp_path):
    head = "scene:\n  objects: [{family: mug, as: mug}]\ngoal:\n  upright: {object: mug}\n"
    path = tmp_path / "T-v1.yaml"
    path.write_text(head)
    assert load_task_file(path).physics.particle_max_depenetration_velocity is None  # PhysX's
    path.write_text(head + "physics: {pcm: false, particle_max_depenetration_velocity: 0.3}\n")
    physics = load_task_file(path).physics
    assert physics.pcm is False and physics.particle_max_depenetration_velocity == 0.3
    for value in ("0", "-1", "fast", "true"):
        path.write_text(head + f"physics: {{particle_max_depenetration_velocity: {value}}}\n")
        with pytest.raises(TreeValidationError) as err:
            load_task_file(path)
        shown = {"fast": "'fast'", "true": "True"}.get(value, value)
        assert [f"{e.line}:{e.col}: {e.message}" for e in err.value.errors] == [
            f"5:48: 'particle_max_depenetration_velocity' must be a speed in m/s > 0, got {shown}"
        ]


def test_the_ycb_drink_serve_alone_turns_the_contact_manifolds_off():
    from acfbt.tasks.registry import get_task, task_ids

    off = {i for i in task_ids() if not get_task(i).physics.pcm}
    assert off == {"ACF-YCB-DrinkServe-v1"}


def test_the_ycb_drink_serve_alone_bounds_how_fast_particles_are_pushed_out():
    """Scenario "a mug's liquid flung out of its scanned walls": the library's rule."""
    from acfbt.tasks.registry import get_task, task_ids

    physics = {i: get_task(i).physics for i in task_ids()}
    bounded = {
        i: p.particle_max_depenetration_velocity
        for i, p in physics.items()
        if p.particle_max_depenetration_velocity is not None
    }
    assert bounded == {"ACF-YCB-DrinkServe-v1": 0.3}


def test_acfbt_validate_checks_task_files_too(tmp_path):
    from acfbt.tasks.registry import LIBRARY

    bad = tmp_path / "bad.yaml"
    bad.write_text("scene:\n  objects: [{family: mug, as: cup}]\ngoal:\n  upright: {object: cop}\n")
    run = subprocess.run(
        [sys.executable, "-m", "acfbt", "validate", str(LIBRARY / "pour.yaml"), str(bad)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert f"OK {LIBRARY / 'pour.yaml'}" in run.stdout
    assert (
        f"{bad}:4:21: 'upright' names object 'cop', which the scene does not declare; did you mean 'cup'?"
        in run.stderr
    )
