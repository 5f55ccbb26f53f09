"""The richer dataset shapes (``--shapes rich``): ground truth by the families'
conventions, variety beyond the families' ranges, and episodes untouched."""

import numpy as np
import pytest

from acfbt.tasks.objects import FAMILIES, rich


def _models(category, n=40, seed=0):
    rng = np.random.default_rng(seed)
    if category in ("mug", "bowl", "bottle"):
        build = getattr(rich, f"rich_{category}")
        return [build(rng) for _ in range(n)]
    return [rich.rich_utensil(category, rng) for _ in range(n)]


def _top(prim) -> float:
    half = prim.half_size[0] if prim.kind == "cylinder" else prim.half_size[2]
    return float(prim.center[2] + half)


@pytest.mark.parametrize("category", ["bottle", "bowl", "mug"])
def test_a_container_frame_stands_up_through_its_centre(category):
    for model in _models(category):
        frame = model.parts["container"]
        np.testing.assert_allclose(frame.axis, [0, 0, 1])
        np.testing.assert_allclose(frame.keypoint[:2], [0, 0], atol=1e-9)
        tops = [_top(p) for p in model.kit.part_primitives("container")]
        assert frame.keypoint[2] == pytest.approx(max(tops) / 2, abs=0.006)


def test_a_handle_keypoint_lies_on_the_handle_and_its_axis_points_at_the_body():
    for model in _models("mug", n=80):
        handle = model.parts["handle"]
        prims = model.kit.part_primitives("handle")
        assert any(p.contains(handle.keypoint) for p in prims)
        assert any(p.contains(handle.endpoints[0], tol=1e-3) for p in prims)
        toward = model.parts["container"].keypoint - handle.keypoint
        toward[2] = 0
        assert np.dot(handle.axis, toward / np.linalg.norm(toward)) > 0.99


@pytest.mark.parametrize("category", ["spoon", "spatula", "hammer"])
def test_a_utensils_stir_runs_tail_to_head_and_its_scoop_faces_up(category):
    for model in _models(category):
        stir = model.parts["stir"]
        assert any(p.contains(stir.keypoint) for p in model.kit.part_primitives("stir"))
        np.testing.assert_allclose(stir.axis, [1, 0, 0], atol=1e-9)
        low, _ = model.kit.aabb()
        assert stir.endpoints[0][0] == pytest.approx(low[0], abs=1e-6)
        if category != "hammer":
            scoop = model.parts["scoop"]
            np.testing.assert_allclose(scoop.axis, [0, 0, 1])
            plate = model.kit.part_primitives("scoop")[0]
            assert scoop.keypoint[2] == pytest.approx(_top(plate), abs=1e-6)
            assert np.dot(scoop.keypoint - stir.keypoint, stir.axis) > 0


def test_the_variants_reach_beyond_the_families_training_ranges():
    """Thin utensils, round handles, tall and short mugs, box bottles."""
    spoons = _models("spoon", n=200)
    thickness = [m.params["handle_thickness"] for m in spoons]
    low, _ = FAMILIES["spoon"].space.train["handle_thickness"]
    assert np.mean(np.array(thickness) < low / 3) > 0.1
    assert any(p.kind == "cylinder" for m in spoons for p in m.kit.part_primitives("scoop"))
    mugs = _models("mug", n=200)
    heights = np.array([m.params["height"] for m in mugs])
    lo, hi = FAMILIES["mug"].space.train["height"]
    assert (heights < lo).mean() > 0.2 and (heights > hi).mean() > 0.1
    handle_boxes = {len(m.kit.part_primitives("handle")) for m in mugs}
    assert 3 in handle_boxes and 9 in handle_boxes  # angular and round handles
    bottles = _models("bottle", n=100)
    box_bodies = np.mean([m.kit.primitives[0].kind == "box" for m in bottles])
    assert 0.15 < box_bodies < 0.45


def test_rich_draws_the_variants_at_their_share():
    rng = np.random.default_rng(5)
    drawn = [rich.rich_model("mug", rng) for _ in range(400)]
    share = np.mean([m.params.get("rich", 0.0) == 1.0 for m in drawn])
    assert abs(share - rich.RICH_SHARE) < 0.07


def test_only_the_dataset_scene_takes_rich_shapes(env_cache):
    env = env_cache("ACF-Scene-v1", clutter="cluttered", split="train", shapes="rich")
    env.reset(seed=2)
    assert any(o.model.params.get("rich") for o in env.unwrapped.plan.objects)
    paper = env_cache("ACF-Scene-v1", clutter="cluttered", split="train")
    paper.reset(seed=2)
    assert not any(o.model.params.get("rich") for o in paper.unwrapped.plan.objects)
    with pytest.raises(ValueError, match="unknown shapes"):
        from acfbt.tasks.envs.scene import SceneEnv

        SceneEnv(shapes="wild")


def test_generate_writes_rich_scenes_and_refuses_them_for_a_task(tmp_path):
    from acfbt.datasets.generate import TaskScenes, generate_dataset
    from acfbt.errors import UserError
    from acfbt.perception.storage import read_manifest, read_sample

    split = generate_dataset(tmp_path, scenes=1, split="train", shapes="rich", progress=False)
    record = read_manifest(split)[0]
    meta = read_sample(split / record["file"]).meta
    assert meta["shapes"] == "rich" and meta["appearance"] == "randomized"
    with pytest.raises(UserError, match="a task's scenes keep theirs"):
        generate_dataset(tmp_path, scenes=1, shapes="rich", env_factory=TaskScenes("x"))
    with pytest.raises(UserError, match="unknown shapes"):
        generate_dataset(tmp_path, scenes=1, shapes="wild")
