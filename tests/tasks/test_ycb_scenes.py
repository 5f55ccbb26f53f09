"""YCB objects in scenes: their own colours, a scene object drawn from several YCB objects,
YCB distractors, the hollowing repair of a closed bottle scan, elliptical cavities and
 the ``ycb`` suite."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from acfbt.core.located import TreeValidationError
from acfbt.errors import UserError
from acfbt.tasks.envs.base import _own_colors
from acfbt.tasks.envs.task_env import role_of
from acfbt.tasks.liquid import fill_positions
from acfbt.tasks.objects import ycb
from acfbt.tasks.objects.families import Cavity
from acfbt.tasks.objects.repairs import hollow
from acfbt.tasks.task import REACH, Distractors
from acfbt.tasks.taskfile import load_task_file


def _task(tmp_path, objects: str, distractors: str = "0"):
    path = tmp_path / "t.yaml"
    path.write_text(
        f"id: T-v1\nscene:\n  objects:\n{objects}  distractors: {distractors}\n"
        "goal:\n  upright: {object: a}\n"
    )
    return load_task_file(path)


def test_an_asset_brings_its_own_colours_and_a_part_it_does_not_name_takes_its_first():
    mug = ycb.read_asset("025_mug")
    assert dict(mug.colors) == {"container": (0.72, 0.06, 0.06)}
    colors = _own_colors(mug.colors)
    assert colors["handle"] == colors["container"] == (0.72, 0.06, 0.06)
    hammer = dict(ycb.read_asset("048_hammer").colors)
    assert _own_colors(tuple(hammer.items()))["container"] == hammer["body"]


def test_a_colour_outside_0_1_is_refused(assets, edit):
    edit(assets / "024_bowl" / "asset.yaml", "[0.72, 0.06, 0.06]", "[1.72, 0.06, 0.06]")
    with pytest.raises(UserError, match=r"'colors' maps a part .* to \[r, g, b\] in 0\.\.1"):
        ycb.read_asset("024_bowl")


def test_a_scene_object_drawn_from_two_ycb_objects_is_either_with_the_same_settings(tmp_path):
    task = _task(tmp_path, "    - {ycb: [025_mug, 006_mustard_bottle], as: a, fill: 20}\n")
    obj = task.scene.object("a")
    assert obj.ycb == "025_mug" and [o.ycb for o in obj.alternatives] == ["006_mustard_bottle"]
    assert obj.alternatives[0].fill == 20 and obj.alternatives[0].name == "a"
    role = role_of(obj, REACH)
    drawn = {role.build(np.random.default_rng(seed), "train").category for seed in range(12)}
    assert drawn == {"mug", "bottle"}
    assert "ycb 025_mug/006_mustard_bottle" in task.objects_in_words()


def test_a_single_mesh_object_draws_nothing_from_the_seeds_stream(tmp_path):
    task = _task(tmp_path, "    - {ycb: 025_mug, as: a}\n")
    role = role_of(task.scene.object("a"), REACH)
    rng, untouched = np.random.default_rng(7), np.random.default_rng(7)
    model = role.build(rng, "train")
    assert model.category == "mug" and dict(model.colors) == {"container": (0.72, 0.06, 0.06)}
    assert rng.random() == untouched.random()  # the scene's later draws are as before


@pytest.mark.parametrize(
    "entry,error",
    [
        ("{ycb: [025_mug, 024_bowll], as: a}", "no YCB asset '024_bowll'"),
        ("{ycb: [], as: a}", "a list of them to draw from"),
    ],
)
def test_mistakes_in_a_ycb_list_are_located(tmp_path, entry, error):
    with pytest.raises(TreeValidationError, match=error):
        _task(tmp_path, f"    - {entry}\n")


def test_ycb_distractors_are_drawn_from_the_named_objects_of_other_categories(tmp_path):
    task = _task(
        tmp_path,
        "    - {ycb: 025_mug, as: a}\n",
        "{count: 3, ycb: [019_pitcher_base, 033_spatula, 048_hammer]}",
    )
    d = task.scene.distractors
    assert d.ycb == ("019_pitcher_base", "033_spatula", "048_hammer")
    assert d.pool(("bottle", "mug")) == (
        "ycb:019_pitcher_base",
        "ycb:033_spatula",
        "ycb:048_hammer",
    )
    assert Distractors(families=("spoon",), ycb=("033_spatula",)).pool(()) == (
        "spoon",
        "ycb:033_spatula",
    )
    from acfbt.tasks.envs.base import _category

    assert _category("ycb:019_pitcher_base") == "mug"  # dropped from a mug task's pool


def test_an_unknown_ycb_distractor_is_located(tmp_path):
    with pytest.raises(TreeValidationError, match=r"t\.yaml:5:.*no YCB asset '033_spatul'"):
        _task(tmp_path, "    - {ycb: 025_mug, as: a}\n", "{count: 1, ycb: [033_spatul]}")


def test_hollowing_a_closed_shell_opens_it_and_leaves_a_wall_of_the_asked_thickness():
    solid = trimesh.creation.cylinder(radius=0.03, height=0.1, sections=48)
    solid.apply_translation([0, 0, 0.05])
    solid = solid.subdivide_to_size(0.004)  # vertices along the side, as a scan has
    shell = hollow(solid, cut_z=0.09, wall=0.003, smooth=0)
    assert shell.is_watertight and shell.volume > 0
    assert shell.vertices[:, 2].max() == pytest.approx(0.09)
    mid = shell.vertices[np.abs(shell.vertices[:, 2] - 0.05) < 0.01]
    radii = np.unique(np.round(np.hypot(mid[:, 0], mid[:, 1]), 4))
    assert radii.min() == pytest.approx(0.027, abs=2e-4) and radii.max() == pytest.approx(0.03)
    expected = np.pi * 0.09 * (0.03**2 - 0.027**2) + np.pi * 0.027**2 * 0.003
    assert shell.volume == pytest.approx(expected, rel=0.1)  # a wall and a floor, no more


def test_hollowing_refuses_an_open_mesh_and_a_wall_out_of_range():
    cup = trimesh.creation.cylinder(radius=0.03, height=0.1)
    cup.update_faces(cup.face_normals[:, 2] < 0.9)  # the top cap removed: open
    with pytest.raises(UserError, match="not closed"):
        hollow(cup, cut_z=0.05, wall=0.003)
    with pytest.raises(UserError, match="wall must be"):
        hollow(trimesh.creation.box([0.05] * 3), cut_z=0.03, wall=0.05)


def test_an_elliptical_cavity_holds_its_fill_and_counts_points_within_the_ellipse():
    oval = Cavity(0.01, 0.15, 0.04, 0.016, aspect=0.6)
    points = fill_positions(oval, 48, 0.0045, np.random.default_rng(0))
    assert len(points) == 48
    assert np.all(((points[:, 0] / 0.04) ** 2 + (points[:, 1] / 0.024) ** 2) <= 1.0)
    assert oval.contains(np.array([[0.035, 0.0, 0.02]]))[0]
    assert not oval.contains(np.array([[0.0, 0.035, 0.02]]))[0]


def test_a_round_cavity_counts_and_fills_as_it_always_did():
    round_ = Cavity(0.008, 0.1, 0.035, 0.035)
    rng = np.random.default_rng(0)
    points = rng.uniform(-0.04, 0.04, (2000, 3)) + [0, 0, 0.05]
    r = np.hypot(points[:, 0], points[:, 1])
    old = (
        (points[:, 2] >= -0.002)
        & (points[:, 2] <= 0.1)
        & (r <= round_.radius_at(points[:, 2]) + 0.002)
    )
    assert np.array_equal(round_.contains(points), old)


def test_a_sidecar_cavity_aspect_above_one_is_located(assets, edit):
    from acfbt.tasks.objects.sidecar import read_sidecar

    path = assets / "006_mustard_bottle" / "acf.yaml"
    side, errors = read_sidecar(path)
    assert not errors and side.parts["container"].cavity.aspect < 1
    edit(path, "aspect: 0.", "aspect: 1.")
    side, errors = read_sidecar(path)
    assert side is None
    assert "cavity aspect is the y radius over the x radius, at most 1" in str(errors[0])


def test_the_ycb_suite_is_the_paper_rows_on_the_ycb_trees():
    from acfbt.run.suite import PAPER_SUITE, paper_rows

    rows = paper_rows(suite="ycb")
    assert [r.name for r in rows] == [name for name, *_ in PAPER_SUITE]
    assert all(r.tree.name.startswith("ycb_") and r.trials == 100 for r in rows)
    assert [r.paper_rate for r in rows] == [rate / 100 for _, _, rate, _ in PAPER_SUITE]


@pytest.mark.slow
def test_a_finger_passing_near_the_mustard_bottles_shoulder_leaves_it_standing():
    """Scenario "a finger near a scanned bottle's shoulder": a finger-sized box (the Panda
    finger's collision box) is brought to 1 cm off the shoulder of the hollowed mustard
    bottle from 24 directions at 4 heights. With a 2.5 or 4 mm wall cut into 126-203
    slender parts, PhysX's persistent contact manifolds reported 2-4 cm penetrations there
    and flung the bottle at up to 12 m/s; the shipped 6 mm wall must leave it standing."""
    import sapien

    from acfbt.tasks.objects.asset_check import _scene_task
    from acfbt.tasks.registry import make_env

    env = make_env(_scene_task(ycb.read_asset("006_mustard_bottle"), 0), evaluate_every_step=False)
    try:
        env.reset(seed=0)
        u = env.unwrapped
        body = u.object("object").actor._bodies[0]
        builder = u.scene.create_actor_builder()
        builder.add_box_collision(half_size=[0.0088, 0.0076, 0.0092])
        builder.initial_pose = sapien.Pose([2.0, 2.0, 2.0])
        finger = builder.build_kinematic(name="finger")._bodies[0]
        for _ in range(100):
            u.scene.step()
        rest = u.object_pose("object")
        flung = []
        for height in (0.12, 0.135, 0.145, 0.155):
            for angle in np.linspace(0, 2 * np.pi, 24, endpoint=False):
                direction = np.array([np.cos(angle), np.sin(angle), 0.0])
                start = rest[:3, 3] + [0, 0, height]
                finger.entity.set_pose(sapien.Pose(start + 0.15 * direction))
                for k in range(1, 120):  # 1 mm a step, to 1 cm off the collision shapes
                    finger.set_kinematic_target(sapien.Pose(start + (0.15 - 0.001 * k) * direction))
                    u.scene.step()
                    gaps = [
                        p.separation
                        for c in u.scene.px.get_contacts()
                        if {"finger", "object"}
                        <= {b.entity.name.split("_", 1)[-1] for b in c.bodies}
                        for p in c.points
                    ]
                    if np.linalg.norm(body.linear_velocity) > 0.05:
                        flung.append((height, round(float(np.degrees(angle)))))
                        break
                    if gaps and min(gaps) < 0.01:
                        break
                finger.entity.set_pose(sapien.Pose([2.0, 2.0, 2.0]))
                for _ in range(3):
                    u.scene.step()
        assert not flung, f"the bottle moved when the finger came near at {flung}"
    finally:
        env.close()
