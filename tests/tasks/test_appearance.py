"""Appearance randomisation for datasets: the whole colour range, materials apart from
category, the table, lights and cameras moved, determinism, and plain splits kept plain."""

import colorsys

import numpy as np
import pytest

from acfbt.datasets.generate import default_appearance, generate_dataset
from acfbt.errors import UserError
from acfbt.tasks import appearance as look


def test_colours_cover_greys_whites_blacks_and_every_hue():
    rng = np.random.default_rng(0)
    hsv = np.array([colorsys.rgb_to_hsv(*look.random_color(rng)) for _ in range(4000)])
    grey = hsv[:, 1] < 0.08
    assert 0.15 < grey.mean() < 0.3
    assert (grey & (hsv[:, 2] > 0.9)).any() and (grey & (hsv[:, 2] < 0.1)).any()  # white, black
    coloured = hsv[~grey]
    assert np.histogram(coloured[:, 0], bins=12, range=(0, 1))[0].min() > 100  # every hue
    assert (coloured[:, 1] > 0.9).any() and (coloured[:, 2] < 0.2).any()  # vivid and dark


def test_materials_are_matte_glossy_or_metallic_and_sometimes_textured():
    rng = np.random.default_rng(1)
    draws = [look.random_material(rng) for _ in range(500)]
    metal = np.mean([m.metallic > 0.5 for m in draws])
    glossy = np.mean([m.metallic == 0 and m.roughness < 0.3 for m in draws])
    textured = [m.texture for m in draws if m.texture is not None]
    assert 0.12 < metal < 0.3 and 0.12 < glossy < 0.3
    assert 0.15 < len(textured) / len(draws) < 0.35
    assert all(t.shape == (64, 64, 4) and t.dtype == np.uint8 for t in textured)
    assert all(t[..., :3].std() > 0 for t in textured)  # two colours, not one


def test_parts_share_a_material_or_draw_their_own():
    rng = np.random.default_rng(2)
    shared = 0
    for _ in range(300):
        m = look.object_materials(rng, ["container", "handle"])
        shared += m["container"] is m["handle"]
    assert 0.5 < shared / 300 < 0.7


def test_light_directions_point_down_from_the_upper_hemisphere():
    rng = np.random.default_rng(3)
    for _ in range(100):
        d = look.light_direction(rng)
        assert abs(np.linalg.norm(d) - 1) < 1e-9
        assert -np.cos(np.deg2rad(15)) - 1e-9 <= d[2] <= -np.cos(np.deg2rad(80)) + 1e-9


def test_training_splits_are_randomized_and_test_splits_plain():
    assert default_appearance("train") == default_appearance("val") == "randomized"
    assert {default_appearance(s) for s in ("test", "novel", "ycb")} == {"plain"}


def test_the_ycb_split_keeps_its_objects_own_colours(tmp_path):
    with pytest.raises(UserError, match="own colours"):
        generate_dataset(tmp_path, scenes=1, split="ycb", appearance="randomized")
    with pytest.raises(UserError, match="unknown appearance"):
        generate_dataset(tmp_path, scenes=1, split="train", appearance="wild")


def _look(env, seed, appearance, rng_seed=0):
    env.reset(seed=seed)
    u = env.unwrapped
    u.randomize_appearance(np.random.default_rng(rng_seed), appearance=appearance)
    return u.observe()


def test_a_randomized_scene_is_repainted_and_seen_from_a_moved_camera(env_cache):
    env = env_cache("ACF-Scene-v1", clutter="uncluttered", split="train")
    plain = _look(env, 5, "plain")
    randomized = _look(env, 5, "randomized")
    again = _look(env, 5, "randomized")
    u = env.unwrapped
    for name in plain:
        a, b = plain[name], randomized[name]
        np.testing.assert_array_equal(b.rgb, again[name].rgb)  # the same draw, the same look
        assert np.linalg.norm(a.cam2world[:3, 3] - b.cam2world[:3, 3]) > 1e-3
        # the stored camera pose follows the jitter: the table's pixels lie on the table
        table = (b.object_seg == 0) & ~b.robot_mask & (b.depth > 0)
        assert np.abs(np.median(b.points_world()[table][:, 2])) < 0.005
        for obj in u.plan.objects:  # each object's pixels changed colour
            aid = next(k for k, v in b.object_labels.items() if v == obj.name)
            ma, mb = a.object_seg == aid, b.object_seg == aid
            if ma.sum() > 30 and mb.sum() > 30:
                assert np.abs(a.rgb[ma].mean(0) - b.rgb[mb].mean(0)).max() > 3
    other = _look(env, 5, "randomized", rng_seed=1)
    assert not np.array_equal(other["left"].rgb, randomized["left"].rgb)
