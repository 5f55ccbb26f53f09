"""Objects from mesh files: the ACF sidecar's located errors, the cached convex
decomposition, and the example jug as a model, a SAPIEN actor and a body that stands."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from acfbt.core.located import TreeValidationError
from acfbt.errors import UserError
from acfbt.tasks.objects import decompose as decompose_module
from acfbt.tasks.objects import load_mesh_object
from acfbt.tasks.objects.decompose import CollisionParams, cache_key, decompose, file_sha256
from acfbt.tasks.objects.mesh import check_mesh_object
from acfbt.tasks.objects.sidecar import read_sidecar

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "meshes"
JUG = EXAMPLES / "jug.obj"
JUG_ACFS = EXAMPLES / "jug.acf.yaml"

# A valid sidecar of the jug; the tests below change one line at a time (line numbers
# are those of this text).
JUG_SIDECAR = """\
units: m
category: mug
transform: {translate: [0, 0, 0]}
mass: 0.2
parts:
  container:
    keypoint: [0, 0, 0.05]
    axis: [[0, 0, 0], [0, 0, 0.1]]
    faces: rest
    cavity: {floor_z: 0.008, rim_z: 0.1, radius_bottom: 0.035, radius_top: 0.035}
  handle:
    keypoint: [0.076, 0, 0.055]
    axis: [[0.082, 0, 0.055], [0.04, 0, 0.055]]
    faces: {box: [[0.0402, -0.02, 0.0], [0.1, 0.02, 0.1]]}
"""


def _sidecar(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "jug.acf.yaml"
    path.write_text(text)
    return path


def _errors(tmp_path: Path, text: str, mesh: Path = JUG) -> list[str]:
    return [str(e) for e in check_mesh_object(mesh, _sidecar(tmp_path, text))]


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    """A fresh decomposition cache for one test."""
    root = tmp_path / "cache"
    monkeypatch.setenv("ACFBT_CACHE", str(root))
    return root


@pytest.fixture(scope="module")
def jug(tmp_path_factory):
    """The example jug loaded once into a module-wide cache (one coacd run, about 7 s)."""
    root = tmp_path_factory.mktemp("jug-cache")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ACFBT_CACHE", str(root))
        model = load_mesh_object(JUG, JUG_ACFS)
    return model, root


# --- the sidecar ---------------------------------------------------------------------------


def test_the_example_and_the_base_sidecar_are_valid(tmp_path):
    assert check_mesh_object(JUG, JUG_ACFS) == []
    assert _errors(tmp_path, JUG_SIDECAR) == []


def test_unknown_part_class_is_located_with_a_suggestion(tmp_path):
    path = tmp_path / "jug.acf.yaml"
    errors = _errors(tmp_path, JUG_SIDECAR.replace("  handle:", "  handel:"))
    assert errors == [
        f"{path}:5:1: missing part 'handle' (a mug has: container, handle)",
        f"{path}:11:3: unknown part class 'handel'; did you mean 'handle'? "
        "(part classes: container, handle, stir, scoop)",
    ]


def test_part_the_category_does_not_have_is_located(tmp_path):
    path = tmp_path / "jug.acf.yaml"
    text = JUG_SIDECAR + "  stir:\n    keypoint: [0, 0, 0]\n"
    assert _errors(tmp_path, text) == [
        f"{path}:15:3: a mug has no 'stir' part (a mug has: container, handle)"
    ]


def test_bad_vector_is_located_at_the_value(tmp_path):
    path = tmp_path / "jug.acf.yaml"
    text = JUG_SIDECAR.replace("keypoint: [0.076, 0, 0.055]", "keypoint: [0.076, 0]")
    assert _errors(tmp_path, text) == [
        f"{path}:12:15: keypoint must be a list of 3 numbers [x, y, z], got [0.076, 0]"
    ]


def test_cavity_on_a_handle_is_located_at_its_key(tmp_path):
    path = tmp_path / "jug.acf.yaml"
    text = JUG_SIDECAR + "    cavity: closed\n"
    assert _errors(tmp_path, text) == [f"{path}:15:5: only a container has a cavity, not a handle"]


def test_missing_files_are_located_at_their_first_line(tmp_path):
    missing = tmp_path / "nowhere.acf.yaml"
    assert [str(e) for e in check_mesh_object(JUG, missing)] == [
        f"{missing}:1:1: sidecar file not found"
    ]
    mesh = tmp_path / "nowhere.obj"
    assert _errors(tmp_path, JUG_SIDECAR, mesh=mesh) == [f"{mesh}:1:1: mesh file not found"]


def test_every_error_comes_at_once_and_loading_raises_a_user_error(tmp_path, cache):
    text = (
        JUG_SIDECAR.replace("units: m", "units: meters")
        .replace("mass: 0.2", "mass: 0")
        .replace("axis: [[0, 0, 0], [0, 0, 0.1]]", "axis: [[0, 0, 0.1], [0, 0, 0.1]]")
        .replace("floor_z: 0.008", "floor_z: 0.2")
    )
    path = _sidecar(tmp_path, text)
    expected = [
        f"{path}:1:8: unknown units 'meters' (expected one of: m, cm, mm)",
        f"{path}:4:7: mass (kg) must be > 0, got 0",
        f"{path}:8:11: axis endpoints coincide; the axis needs two distinct points e1 -> e2",
        f"{path}:10:23: cavity floor_z (0.2) must lie below rim_z (0.1)",
    ]
    assert [str(e) for e in check_mesh_object(JUG, path)] == expected
    with pytest.raises(TreeValidationError) as info:
        load_mesh_object(JUG, path)
    assert isinstance(info.value, UserError)
    assert str(info.value) == "\n".join(expected)
    assert not cache.exists()  # nothing was decomposed


@pytest.mark.parametrize(
    ("old", "new", "where", "message"),
    [
        (
            "faces: {box: [[0.0402, -0.02, 0.0], [0.1, 0.02, 0.1]]}",
            "faces: {box: [[0.2, -0.02, 0.0], [0.3, 0.02, 0.1]]}",
            "14:12",
            "the faces of 'handle' select no face of the mesh",
        ),
        (
            "faces: {box: [[0.0402, -0.02, 0.0], [0.1, 0.02, 0.1]]}",
            "faces: [[0, 9], [600, 700]]",
            "14:21",
            "face range [600, 700] goes past the mesh's last face (619)",
        ),
        (
            "transform: {translate: [0, 0, 0]}",
            "transform: {translate: [0, 0, 0.005]}",
            "3:24",
            "the mesh's lowest point is at z = 0.0050 m in the object frame",
        ),
        (
            "keypoint: [0.076, 0, 0.055]",
            "keypoint: [76, 0, 55]",
            "12:15",
            "the handle keypoint [76.0, 0.0, 55.0] lies off the object",
        ),
        ("category: mug", "category: mugg", "2:11", "unknown category 'mugg'; did you mean 'mug'?"),
        ("units: m", "units: m\ncolour: red", "2:1", "unknown key 'colour' in an ACF sidecar"),
    ],
    ids=["box-selects-nothing", "range-past-end", "not-resting", "mm-keypoint", "category", "key"],
)
def test_mesh_dependent_and_other_errors_are_located(tmp_path, old, new, where, message):
    path = tmp_path / "jug.acf.yaml"
    errors = _errors(tmp_path, JUG_SIDECAR.replace(old, new))
    assert len(errors) == 1, errors
    assert errors[0].startswith(f"{path}:{where}: {message}")


def test_collision_settings_and_default_links_are_read(tmp_path):
    text = JUG_SIDECAR + "collision: {threshold: 3e-2, max_convex_hull: 12}\n"
    sidecar, errors = read_sidecar(_sidecar(tmp_path, text))
    assert errors == []
    assert sidecar.collision == CollisionParams(threshold=0.03, max_convex_hull=12)
    assert sidecar.linked == {"container": "handle", "handle": "container"}
    bad = JUG_SIDECAR + "collision: {threshold: 2, max_hulls: 3}\n"
    path = tmp_path / "jug.acf.yaml"
    assert _errors(tmp_path, bad) == [
        f"{path}:15:24: threshold must be in (0, 1], got 2.0",
        f"{path}:15:27: unknown key 'max_hulls' in collision; did you mean 'max_convex_hull'? "
        "(known: threshold, max_convex_hull, preprocess_mode, preprocess_resolution, "
        "resolution, mcts_iterations, mcts_nodes, mcts_max_depth, seed)",
    ]


# --- the decomposition and its cache -------------------------------------------------------


def _box(tmp_path: Path, name: str = "box.obj") -> Path:
    """A 100 x 60 x 40 mm box far off the origin, in millimetres, its 60 mm side up along y
    (as many exported meshes are)."""
    import trimesh

    box = trimesh.creation.box([100.0, 60.0, 40.0])
    box.apply_translation([500.0, 530.0, 520.0])
    path = tmp_path / name
    path.write_text(trimesh.exchange.obj.export_obj(box, include_normals=False))
    return path


def _refuse(*args, **kwargs):
    raise AssertionError("coacd ran although the cache holds the decomposition")


def test_decomposition_is_cached_and_a_hit_runs_nothing(tmp_path, cache, monkeypatch):
    mesh = _box(tmp_path)
    first = decompose(mesh)
    sha = file_sha256(mesh)
    assert not first.cached and len(first.hulls) >= 1
    assert first.folder == cache / "meshes" / cache_key(sha, CollisionParams())
    assert (first.folder / "source.obj").read_bytes() == mesh.read_bytes()
    record = json.loads((first.folder / "decomposition.json").read_text())
    assert record["source_sha256"] == sha
    assert record["params"] == CollisionParams().as_dict()
    assert sum(first.volumes) == pytest.approx(100 * 60 * 40, rel=0.01)  # mm^3
    monkeypatch.setattr(decompose_module, "_run_worker", _refuse)
    second = decompose(mesh)
    assert second.cached
    assert second.hulls == first.hulls and second.volumes == first.volumes


def test_cache_key_follows_the_bytes_and_the_parameters(tmp_path, cache, monkeypatch):
    mesh = _box(tmp_path)
    decompose(mesh)
    calls = []

    def failing(args, timeout):
        calls.append(args)
        return subprocess.CompletedProcess(args, 1, "", "coacd: boom")

    monkeypatch.setattr(decompose_module, "_run_worker", failing)
    decompose(mesh)  # a hit
    assert calls == []
    key = cache_key(file_sha256(mesh), CollisionParams())
    assert cache_key(file_sha256(mesh), CollisionParams(threshold=0.1)) != key
    with pytest.raises(UserError, match="boom"):
        decompose(mesh, CollisionParams(threshold=0.1))
    assert len(calls) == 1
    mesh.write_text(mesh.read_text() + "# the same shape, other bytes\n")
    assert cache_key(file_sha256(mesh), CollisionParams()) != key
    with pytest.raises(UserError, match="boom"):
        decompose(mesh)
    assert len(calls) == 2
    assert sorted(p.name for p in (cache / "meshes").iterdir()) == [key]  # no partial entry


def test_a_mesh_without_faces_is_refused_naming_its_path(tmp_path, cache):
    mesh = tmp_path / "points.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    with pytest.raises(UserError) as info:
        decompose(mesh)
    assert str(info.value).startswith(f"{mesh}: ") and "no faces" in str(info.value)
    assert [str(e) for e in check_mesh_object(mesh, JUG_ACFS)] == [
        f"{mesh}:1:1: mesh has no faces (an object needs a surface to collide with)"
    ]


def test_a_decomposition_without_hulls_is_refused_naming_its_path(tmp_path, cache, monkeypatch):
    mesh = _box(tmp_path)
    empty = decompose_module._RESULT + json.dumps(
        {"hulls": [], "volumes": [], "seconds": 0.1, "raw": 2}
    )
    monkeypatch.setattr(
        decompose_module,
        "_run_worker",
        lambda args, timeout: subprocess.CompletedProcess(args, 0, empty + "\n", ""),
    )
    with pytest.raises(UserError, match="no hull with a volume") as info:
        decompose(mesh)
    assert str(info.value).startswith(f"{mesh}: ")
    assert list((cache / "meshes").iterdir()) == []


def test_units_rotation_and_the_default_translate_place_the_object(tmp_path, cache):
    mesh = _box(tmp_path)
    acfs = tmp_path / "box.acf.yaml"
    acfs.write_text(
        textwrap.dedent(
            """\
            units: mm
            category: bottle
            transform: {rotate_deg: [90, 0, 0]}   # y up -> z up
            mass: 0.5
            parts:
              container:
                keypoint: [0, 0, 0.03]
                axis: [[0, 0, 0], [0, 0, 0.06]]
                faces: rest
                cavity: closed
            """
        )
    )
    model = load_mesh_object(mesh, acfs)
    low, high = model.kit.aabb()
    np.testing.assert_allclose(low, [-0.05, -0.02, 0.0], atol=1e-9)
    np.testing.assert_allclose(high, [0.05, 0.02, 0.06], atol=1e-9)
    assert model.cavity is None and model.category == "bottle"
    assert model.footprint_radius == pytest.approx(np.hypot(0.05, 0.02))
    volume = sum(h.volume for h in model.kit.hulls)
    assert volume == pytest.approx(0.1 * 0.04 * 0.06, rel=0.01)
    assert model.mass_density == pytest.approx(0.5 / volume)
    assert {h.part for h in model.kit.hulls} == {"container"}
    import trimesh

    hull = trimesh.load(str(model.kit.hulls[0].path), force="mesh")
    np.testing.assert_allclose(hull.bounds, [low, high], atol=1e-6)  # object frame, metres


# --- the example jug -----------------------------------------------------------------------


def _load_jug(root: Path, monkeypatch, scale: float = 1.0):
    """The jug from the module's cache; coacd must not run again."""
    monkeypatch.setenv("ACFBT_CACHE", str(root))
    monkeypatch.setattr(decompose_module, "_run_worker", _refuse)
    return load_mesh_object(JUG, JUG_ACFS, scale=scale)


def test_the_example_is_commit_sized_and_small():
    import trimesh

    assert JUG.stat().st_size < 300_000
    mesh = trimesh.load(str(JUG), force="mesh")
    assert len(mesh.faces) < 3000
    assert all(part.is_watertight for part in mesh.split(only_watertight=False))


def test_jug_model_has_the_paper_frames_its_cavity_and_rests_on_the_table(jug):
    from acfbt.tasks.objects import Cavity

    model, _ = jug
    assert model.category == "mug" and model.params == {}
    assert model.linked == {"handle": "container", "container": "handle"}
    low, high = model.kit.aabb()
    np.testing.assert_allclose(low, [-0.04, -0.04, 0.0], atol=1e-4)
    np.testing.assert_allclose(high, [0.082, 0.04, 0.1], atol=5e-4)
    # the circle about the container axis that holds the jug: out to the handle's corner
    assert model.footprint_radius == pytest.approx(np.hypot(0.082, 0.008), abs=5e-4)
    container, handle = model.parts["container"], model.parts["handle"]
    np.testing.assert_allclose(container.axis, [0, 0, 1])
    np.testing.assert_allclose(container.keypoint, [0, 0, (low[2] + high[2]) / 2], atol=1e-9)
    toward = container.keypoint - handle.keypoint
    toward[2] = 0
    assert np.dot(handle.axis, toward / np.linalg.norm(toward)) > 0.99
    assert model.cavity == Cavity(0.008, 0.1, 0.035, 0.035)
    # the handle keypoint lies in the handle's bar, and the bar leaves room for a finger
    import trimesh

    visuals = dict(model.kit.visuals)
    assert list(visuals) == ["container", "handle"]
    bar = trimesh.intersections.mesh_plane(
        trimesh.load(str(visuals["handle"]), force="mesh"), [0, 0, 1], [0, 0, 0.055]
    )
    x_in, x_out = bar[..., 0].min(), bar[..., 0].max()
    assert x_in <= handle.keypoint[0] <= x_out
    assert 0.010 <= x_out - x_in <= 0.015  # what the fingers close across
    assert x_in - 0.04 >= 0.025  # clear of the body (outer radius 4 cm)
    assert handle.endpoints[0][0] == pytest.approx(x_out, abs=1e-3)


def test_jug_collision_keeps_the_cavity_open_and_weighs_the_sidecar_mass(jug):
    from scipy.spatial import ConvexHull

    model, _ = jug
    hulls = model.kit.hulls
    assert {h.part for h in hulls} == {"container", "handle"}
    assert model.kit.density * sum(h.volume for h in hulls) == pytest.approx(0.2)
    rng = np.random.default_rng(0)
    n = 2000
    r = 0.033 * np.sqrt(rng.uniform(0, 1, n))
    a = rng.uniform(0, 2 * np.pi, n)
    points = np.stack([r * np.cos(a), r * np.sin(a), rng.uniform(0.012, 0.098, n)], axis=1)
    inside = np.zeros(n, dtype=bool)
    for hull in hulls:
        import trimesh

        eq = ConvexHull(trimesh.load(str(hull.path), force="mesh").vertices).equations
        inside |= np.all(points @ eq[:, :3].T + eq[:, 3] <= 0, axis=1)
    assert inside.mean() < 0.01  # particles poured in stay in the cup, not in a hull


def test_scale_applies_to_mesh_frames_and_cavity_without_a_new_decomposition(jug, monkeypatch):
    model, root = jug
    half = _load_jug(root, monkeypatch, scale=0.5)
    for got, want in zip(half.kit.aabb(), model.kit.aabb()):
        np.testing.assert_allclose(got, 0.5 * want, atol=1e-9)
    for name, frame in model.parts.items():
        np.testing.assert_allclose(half.parts[name].keypoint, 0.5 * frame.keypoint)
        np.testing.assert_allclose(half.parts[name].endpoints, 0.5 * np.array(frame.endpoints))
    assert half.cavity.radius_top == pytest.approx(0.5 * model.cavity.radius_top)
    assert half.cavity.rim_z == pytest.approx(0.5 * model.cavity.rim_z)
    assert half.mass_density == pytest.approx(model.mass_density)
    volume = sum(h.volume for h in half.kit.hulls)
    assert volume == pytest.approx(sum(h.volume for h in model.kit.hulls) / 8)


def _jug_actor(scene, model, pose=None):
    import sapien

    kit = model.kit
    kit.physical = sapien.physx.PhysxMaterial(1.0, 1.0, 0.0)
    kit.slippery = sapien.physx.PhysxMaterial(0.05, 0.05, 0.0)
    kit.colors = {"container": (0.8, 0.3, 0.2), "handle": (0.2, 0.3, 0.8)}
    builder = scene.create_actor_builder()
    names = kit.apply(builder)
    builder.set_initial_pose(pose or sapien.Pose())
    return builder.build(name="jug"), names


def test_jug_builds_in_a_bare_sapien_scene(jug, monkeypatch):
    import sapien

    model = _load_jug(jug[1], monkeypatch)
    scene = sapien.Scene()
    scene.add_ground(0.0)
    actor, names = _jug_actor(scene, model)
    body = actor.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
    shapes = body.collision_shapes
    assert len(shapes) == len(model.kit.hulls) >= 1  # none silently dropped by cooking
    assert sorted({round(s.physical_material.static_friction, 3) for s in shapes}) == [0.05, 1.0]
    assert body.mass == pytest.approx(0.2, rel=0.05)
    render = actor.find_component_by_type(sapien.render.RenderBodyComponent)
    assert names == ["container#0", "handle#1"]
    assert [s.name for s in render.render_shapes] == names
    colors = [s.parts[0].material.base_color[:3] for s in render.render_shapes]
    np.testing.assert_allclose(colors, [(0.8, 0.3, 0.2), (0.2, 0.3, 0.8)], atol=1e-6)


@pytest.mark.slow
def test_jug_dropped_on_the_ground_settles_upright(jug, monkeypatch):
    import sapien
    from scipy.spatial.transform import Rotation

    model = _load_jug(jug[1], monkeypatch)
    scene = sapien.Scene()
    scene.set_timestep(1 / 240)
    scene.add_ground(0.0)
    tilted = Rotation.from_euler("x", 6, degrees=True).as_quat()  # xyzw
    start = sapien.Pose(p=[0, 0, 0.03], q=[tilted[3], *tilted[:3]])
    actor, _ = _jug_actor(scene, model, start)
    body = actor.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
    lowest = np.inf
    for _ in range(480):  # 2 s
        scene.step()
        lowest = min(lowest, float(body.entity_pose.p[2]))
    w, x, y, z = body.entity_pose.q
    up = Rotation.from_quat([x, y, z, w]).apply([0, 0, 1])
    assert np.degrees(np.arccos(np.clip(up[2], -1, 1))) < 5.0
    assert lowest > -0.005
    assert abs(float(body.entity_pose.p[2])) < 0.005
    assert np.linalg.norm(body.linear_velocity) < 1e-2


def test_checking_loads_no_decomposer_simulator_network_or_planner():
    code = (
        "import json, sys\n"
        "from acfbt.tasks.objects.mesh import check_mesh_object\n"
        "errors = check_mesh_object(sys.argv[1], sys.argv[2])\n"
        "heavy = [m for m in ('coacd', 'sapien', 'mani_skill', 'torch', 'mplib') if m in sys.modules]\n"
        "print(json.dumps({'errors': [str(e) for e in errors], 'heavy': heavy}))\n"
    )
    res = subprocess.run(
        [sys.executable, "-c", code, str(JUG), str(JUG_ACFS)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout.strip().splitlines()[-1]) == {"errors": [], "heavy": []}
