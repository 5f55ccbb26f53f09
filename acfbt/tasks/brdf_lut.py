"""The split-sum BRDF table that SAPIEN's default shader samples, computed here in numpy.

SAPIEN's rasteriser weighs the environment map's specular reflection by a table of
(scale, bias) over (roughness, n.v) (Karis 2013, "Real Shading in Unreal Engine 4"). When
a camera is not given one it generates its own on the first picture of the process, with
a compute shader that takes about 5 s on Mesa lavapipe (a CPU renderer, no disk shader
cache), whatever the table's size: half of a command's start-up. This module computes the
same integral with numpy in a few milliseconds and hands it to every camera before its
first picture. The scenes here have no environment map, so the specular term it weighs is
zero and the pictures are bit for bit those SAPIEN's own table gives (a test compares
them); with an environment map they would differ only by the table's resolution.
"""

from __future__ import annotations

import functools

import numpy as np

SIZE = 32
"""Texels per side (the table is smooth; the shader samples it bilinearly)."""
SAMPLES = 512
"""Importance samples per texel."""
TEXTURE_NAME = "BRDFLUT"
"""The name SAPIEN's shaders bind the table by."""


def _hammersley(n: int) -> np.ndarray:
    """(n, 2) points of the Hammersley set: i/n and the radical inverse of i in base 2."""
    i = np.arange(n, dtype=np.uint32)
    bits = (i << 16) | (i >> 16)
    bits = ((bits & 0x55555555) << 1) | ((bits & 0xAAAAAAAA) >> 1)
    bits = ((bits & 0x33333333) << 2) | ((bits & 0xCCCCCCCC) >> 2)
    bits = ((bits & 0x0F0F0F0F) << 4) | ((bits & 0xF0F0F0F0) >> 4)
    bits = ((bits & 0x00FF00FF) << 8) | ((bits & 0xFF00FF00) >> 8)
    return np.stack([i / n, bits.astype(np.float64) / 2.0**32], axis=1)


def split_sum_table(size: int = SIZE, samples: int = SAMPLES) -> np.ndarray:
    """(size, size, 2) float32: row ``j`` is n.v = (j + 0.5) / size, column ``i`` is
    roughness (i + 0.5) / size; channels: the scale and the bias of F0 in the GGX
    specular integral (Smith-Schlick visibility with k = roughness^2 / 2)."""
    texel = (np.arange(size) + 0.5) / size
    n_dot_v = texel[:, None, None]  # rows
    rough = texel[None, :, None]  # columns
    a = rough**2
    xi = _hammersley(samples)
    phi = 2.0 * np.pi * xi[None, None, :, 0]
    cos_h = np.sqrt((1.0 - xi[None, None, :, 1]) / (1.0 + (a**2 - 1.0) * xi[None, None, :, 1]))
    sin_h = np.sqrt(1.0 - cos_h**2)
    hx, hz = np.cos(phi) * sin_h, cos_h  # the half vector (its y does not enter below)
    vx, vz = np.sqrt(1.0 - n_dot_v**2), n_dot_v  # the view vector in the x-z plane
    v_dot_h = vx * hx + vz * hz
    n_dot_l = 2.0 * v_dot_h * hz - vz
    k = a / 2.0
    smith = (n_dot_v / (n_dot_v * (1 - k) + k)) * (n_dot_l / (n_dot_l * (1 - k) + k))
    lit = n_dot_l > 0
    visibility = np.where(lit, smith * np.maximum(v_dot_h, 0) / (hz * n_dot_v), 0.0)
    fresnel = (1.0 - np.maximum(v_dot_h, 0)) ** 5
    scale = ((1.0 - fresnel) * visibility).mean(axis=2)
    bias = (fresnel * visibility).mean(axis=2)
    return np.stack([scale, bias], axis=2).astype(np.float32)


@functools.cache
def _texture():
    import sapien

    return sapien.render.RenderTexture(
        split_sum_table(), 2, "R32G32Sfloat", filter_mode="linear", address_mode="edge"
    )


def give_table(scene) -> None:
    """Bind the table to every camera of ``scene`` (a ManiSkill scene: its sensors and its
    human-view cameras), so that no first picture generates SAPIEN's own."""
    cameras = [*scene.sensors.values(), *scene.human_render_cameras.values()]
    for sensor in cameras:
        for camera in getattr(getattr(sensor, "camera", None), "_render_cameras", ()):
            camera.set_texture(TEXTURE_NAME, _texture())
