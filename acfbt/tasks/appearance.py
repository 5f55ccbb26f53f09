"""Appearance randomisation for perception datasets (domain randomisation).

Two levels, chosen per dataset split (``acfbt dataset generate --appearance``):

- ``plain``: the objects keep the colours the scene gave them (a procedural object's one
  random colour, a YCB object's own); only the lights' intensity varies.
- ``randomized``: what an object looks like says nothing about what it is. Every object
  gets a material drawn independently of its category (full hue, saturation and value
  range, greys, whites and blacks included; matte, glossy or metallic; sometimes a
  striped, checked or mottled texture), one for the whole object or one per part; the
  table gets a tinted wood, a plain colour or a procedural texture; the two lights get a
  random intensity, colour temperature and direction, the scene a random ambient light;
  each RGB-D camera's eye and target move by up to 3 cm.

Nothing here runs in episodes: a task's scene looks the same for every seed's episode.
"""

from __future__ import annotations

import colorsys
from dataclasses import dataclass

import numpy as np

APPEARANCES = ("plain", "randomized")


@dataclass(frozen=True)
class Material:
    """A drawn surface: linear RGB base colour, metallic, roughness and an optional
    texture (H, W, 4 uint8 RGBA) over the colour."""

    color: tuple[float, float, float]
    metallic: float
    roughness: float
    texture: np.ndarray | None = None


GREY_SHARE = 0.2
"""Share of draws that are greys (whites and blacks included): saturation below 0.08."""
METAL_SHARE = 0.2
GLOSSY_SHARE = 0.2
TEXTURE_SHARE = 0.25
SHARED_PART_SHARE = 0.6
"""Share of objects whose parts all take one material (else one per part)."""
CAMERA_JITTER = 0.03
"""Metres each camera's eye and target move at most, per axis."""


def random_color(rng: np.random.Generator) -> tuple[float, float, float]:
    """A colour from the whole HSV cube: a grey (white to black) or any hue at any
    saturation and value."""
    if rng.random() < GREY_SHARE:
        sat, val = rng.uniform(0.0, 0.08), rng.uniform(0.03, 1.0)
    else:
        sat, val = rng.uniform(0.1, 1.0), rng.uniform(0.1, 1.0)
    return tuple(float(c) for c in colorsys.hsv_to_rgb(rng.uniform(0, 1), sat, val))


def random_texture(rng: np.random.Generator, a, b, size: int = 64) -> np.ndarray:
    """A size x size RGBA texture mixing colours ``a`` and ``b``: stripes, checks or
    smooth noise, at a random scale."""
    kind = int(rng.integers(3))
    u, v = np.meshgrid(
        np.linspace(0, 1, size, endpoint=False), np.linspace(0, 1, size, endpoint=False)
    )
    cycles = float(rng.integers(2, 12))
    if kind == 0:  # stripes at a random angle
        angle = rng.uniform(0, np.pi)
        t = (np.sin(2 * np.pi * cycles * (u * np.cos(angle) + v * np.sin(angle))) > 0).astype(float)
    elif kind == 1:  # checks
        t = ((np.floor(u * cycles) + np.floor(v * cycles)) % 2).astype(float)
    else:  # smooth noise: a coarse random grid, bilinearly upsampled
        n = int(rng.integers(3, 9))
        grid = rng.uniform(0, 1, (n + 1, n + 1))
        x, y = u * n, v * n
        i, j = np.floor(x).astype(int), np.floor(y).astype(int)
        fx, fy = x - i, y - j
        t = (
            grid[j, i] * (1 - fx) * (1 - fy)
            + grid[j, i + 1] * fx * (1 - fy)
            + grid[j + 1, i] * (1 - fx) * fy
            + grid[j + 1, i + 1] * fx * fy
        )
    rgb = (1 - t)[..., None] * np.asarray(a) + t[..., None] * np.asarray(b)
    rgba = np.concatenate([rgb, np.ones((size, size, 1))], -1)
    return (np.clip(rgba, 0, 1) * 255).astype(np.uint8)


def random_material(rng: np.random.Generator) -> Material:
    """A material drawn without regard to what it covers: matte, glossy or metallic, and
    sometimes textured with a second colour."""
    color = random_color(rng)
    kind = rng.random()
    if kind < METAL_SHARE:
        metallic, roughness = rng.uniform(0.7, 1.0), rng.uniform(0.05, 0.4)
    elif kind < METAL_SHARE + GLOSSY_SHARE:
        metallic, roughness = 0.0, rng.uniform(0.05, 0.25)
    else:
        metallic, roughness = 0.0, rng.uniform(0.35, 0.95)
    texture = (
        random_texture(rng, color, random_color(rng)) if rng.random() < TEXTURE_SHARE else None
    )
    return Material(color, float(metallic), float(roughness), texture)


def object_materials(rng: np.random.Generator, parts: list[str]) -> dict[str, Material]:
    """A material per part name: one shared by all parts, or one drawn for each."""
    if rng.random() < SHARED_PART_SHARE:
        shared = random_material(rng)
        return {p: shared for p in parts}
    return {p: random_material(rng) for p in parts}


def table_material(rng: np.random.Generator) -> tuple[str, Material]:
    """The table top's look: ``wood`` (its texture, tinted), ``plain`` or ``texture``."""
    kind = ("wood", "plain", "texture")[int(rng.integers(3))]
    color = random_color(rng)
    roughness = float(rng.uniform(0.3, 1.0))
    if kind == "wood":
        tint = 0.5 + 0.5 * np.asarray(color)  # a wood stays recognisably grained
        return kind, Material(tuple(float(c) for c in tint), 0.0, roughness)
    if kind == "plain":
        return kind, Material(color, 0.0, roughness)
    texture = random_texture(rng, color, random_color(rng), size=256)
    return kind, Material(color, 0.0, roughness, texture)


def light_color(rng: np.random.Generator) -> list[float]:
    """A light's colour: intensity 0.4-1.6 at a colour temperature from warm to cool."""
    warm, cool = np.array([1.0, 0.82, 0.62]), np.array([0.72, 0.85, 1.0])
    t = rng.uniform(0, 1)
    return (rng.uniform(0.4, 1.6) * ((1 - t) * warm + t * cool)).tolist()


def light_direction(rng: np.random.Generator) -> np.ndarray:
    """A unit direction pointing down from somewhere in the upper hemisphere (15-80 degrees
    from straight down)."""
    tilt, azimuth = np.deg2rad(rng.uniform(15, 80)), rng.uniform(0, 2 * np.pi)
    return np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), -np.cos(tilt)])
