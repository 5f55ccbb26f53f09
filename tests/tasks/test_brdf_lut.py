"""The split-sum BRDF table acfbt gives SAPIEN's cameras: the right integral, and pictures
bit for bit those SAPIEN's own (generated) table gives."""

from __future__ import annotations

import numpy as np
import pytest

from acfbt.tasks import brdf_lut
from acfbt.tasks.brdf_lut import split_sum_table


def _direct(n_dot_v: float, roughness: float, n: int, rng) -> tuple[float, float]:
    """The same integral by uniform sampling of the light direction over the hemisphere:
    the GGX distribution and Smith-Schlick visibility written out, no importance sampling."""
    a = roughness**2
    k = a / 2
    z, phi = rng.random(n), 2 * np.pi * rng.random(n)
    s = np.sqrt(1 - z**2)
    light = np.stack([s * np.cos(phi), s * np.sin(phi), z], 1)
    view = np.array([np.sqrt(1 - n_dot_v**2), 0.0, n_dot_v])
    half = light + view
    half /= np.linalg.norm(half, axis=1, keepdims=True)
    n_dot_h, v_dot_h, n_dot_l = half[:, 2], half @ view, light[:, 2]
    d = a**2 / (np.pi * (n_dot_h**2 * (a**2 - 1) + 1) ** 2)
    g = (n_dot_v / (n_dot_v * (1 - k) + k)) * (n_dot_l / (n_dot_l * (1 - k) + k))
    weight = d * g / (4 * n_dot_v) * 2 * np.pi  # f / F0 * n.l over the pdf 1 / 2pi
    fresnel = (1 - v_dot_h) ** 5
    return float(((1 - fresnel) * weight).mean()), float((fresnel * weight).mean())


def test_the_table_is_the_ggx_split_sum_integral():
    table = split_sum_table(16, 2048)
    rng = np.random.default_rng(0)
    for row, col in [(8, 8), (2, 14), (5, 3), (14, 14), (12, 6)]:  # roughness >= 0.2
        expected = _direct((row + 0.5) / 16, (col + 0.5) / 16, 2_000_000, rng)
        assert table[row, col] == pytest.approx(expected, abs=0.01), (row, col)


def test_the_table_keeps_energy_and_has_no_bias_on_a_mirror_seen_head_on():
    table = split_sum_table()
    assert table.shape == (brdf_lut.SIZE, brdf_lut.SIZE, 2) and table.dtype == np.float32
    assert np.all(table >= 0) and np.all(table.sum(axis=2) <= 1.0 + 1e-5)
    assert table[-1, 0] == pytest.approx([1.0, 0.0], abs=1e-3)  # n.v ~ 1, roughness ~ 0


def _pictures(env, seed: int) -> dict[str, np.ndarray]:
    u = env.unwrapped
    u.reset(seed=seed)
    u.capture()
    return {
        f"{name}/{i}": t.numpy().copy()
        for name, textures in u.pictures().items()
        for i, t in enumerate(textures[:3])
    }


def test_pictures_are_those_of_sapiens_own_table(env_cache, monkeypatch):
    from acfbt.tasks.envs import base
    from acfbt.tasks.registry import make_env

    ours = _pictures(env_cache("ACF-GraspMug-v1"), seed=7)
    monkeypatch.setattr(base, "give_table", lambda scene: None)
    env = make_env("ACF-GraspMug-v1")  # its cameras get no table: SAPIEN generates its own
    try:
        theirs = _pictures(env, seed=7)
    finally:
        env.close()
    assert ours.keys() == theirs.keys() and len(ours) == 6
    for key in ours:
        if key.endswith("/2"):  # segmentation: the second env's shapes have other ids
            assert _same_partition(ours[key], theirs[key]), key
        else:  # colour, position
            assert np.array_equal(ours[key], theirs[key]), key


def _same_partition(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two id images label the same pixels alike (ids matched one to one)."""
    a, b = a.reshape(-1, a.shape[-1]), b.reshape(-1, b.shape[-1])
    pairs = len(np.unique(np.concatenate([a, b], axis=1), axis=0))
    return a.shape == b.shape and pairs == len(np.unique(a, axis=0)) == len(np.unique(b, axis=0))
