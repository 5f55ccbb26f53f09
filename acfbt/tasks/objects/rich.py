"""Richer procedural shapes, for perception datasets only (``--shapes rich``).

The families in ``families.py`` are the paper's evaluation objects: straight cylinders,
C-shaped box handles, chunky utensils. A network trained on them alone learns those
proportions. These variants widen every category, drawn independently per object, with
ground truth by the same conventions (``families.py``'s docstring):

- mugs: straight or tapered bodies, 6-12 cm tall, with or without a lip; round, oval or
  angular handles, 5-13 mm thick;
- bowls: straight-flared or curved walls, 4-9 cm tall and 9-19 cm across, with or
  without a lip;
- bottles: round or box bodies, tapered or not, 10-22 cm tall, with a conical or curved
  shoulder and a long or short neck;
- spoons, spatulas, hammers: thin or chunky handles (3-22 mm), straight or tapered, box or
  round; spoon heads round or oval discs with a low rim, or rimmed plates of real spoon
  proportions; thin spatula plates; hammer heads of many sizes.

Task episodes never use them: what the paper's tasks measure stays the paper's objects.
"""

from __future__ import annotations

import numpy as np

from acfbt.tasks.objects.families import (
    Cavity,
    ObjectModel,
    PartFrame,
    _container_frame,
    get_family,
    scoop_frame,
    spoon_rim,
)
from acfbt.tasks.objects.shapes import ShapeKit

SHAPES = ("paper", "rich")
"""A dataset scene's shapes: ``paper`` (the families'), ``rich`` (these variants, mostly)."""

RICH_SHARE = 0.6
"""Share of the objects of a ``--shapes rich`` scene drawn from these variants (the rest
from the families' training ranges)."""


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _profile_wall(
    kit: ShapeKit, radii: list[float], heights: list[float], wall: float, segments: int
) -> None:
    """A container wall through inner radii at heights (a curved or straight profile)."""
    for (z0, z1), (r0, r1) in zip(zip(heights, heights[1:]), zip(radii, radii[1:])):
        kit.ring("container", z0, z1, r0, r1, wall, segments)


def _lip(kit: ShapeKit, z_top: float, r_in: float, wall: float, segments: int, rng) -> None:
    """A thickened rim: a short ring just below the top, thicker than the wall."""
    height = _u(rng, 0.004, 0.008)
    kit.ring("container", z_top - height, z_top, r_in, r_in, wall + _u(rng, 0.002, 0.005), segments)


def _box_walls(kit: ShapeKit, ax: float, ay: float, z0: float, z1: float, wall: float) -> None:
    """Four flat walls around an ax x ay (half extents, inside) box body."""
    hz, zc = (z1 - z0) / 2, (z0 + z1) / 2
    kit.box("container", [ax + wall / 2, 0, zc], [wall / 2, ay + wall, hz], slippery=True)
    kit.box("container", [-ax - wall / 2, 0, zc], [wall / 2, ay + wall, hz], slippery=True)
    kit.box("container", [0, ay + wall / 2, zc], [ax, wall / 2, hz], slippery=True)
    kit.box("container", [0, -ay - wall / 2, zc], [ax, wall / 2, hz], slippery=True)


def _arc_handle(
    kit: ShapeKit, x_body: float, z_mid: float, reach: float, half_span: float, t: float, w: float
) -> float:
    """A round or oval handle on +x: boxes along the half ellipse from the body's side
    (x_body) out to ``reach`` and back, ``half_span`` high; returns its outermost x."""
    n = 9
    angles = np.linspace(-np.pi / 2, np.pi / 2, n + 1)
    pts = np.stack([x_body + reach * np.cos(angles), z_mid + half_span * np.sin(angles)], 1)
    for a, b in zip(pts, pts[1:]):
        d = b - a
        length = float(np.linalg.norm(d)) + t * 0.5
        pitch = np.arctan2(d[0], d[1])  # the segment's tilt from vertical, about y
        c, s = np.cos(pitch), np.sin(pitch)
        rotation = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        center = [0.5 * (a[0] + b[0]), 0.0, 0.5 * (a[1] + b[1])]
        kit.box("handle", center, [t / 2, w / 2, length / 2], rotation=rotation)
    return x_body + reach + t / 2


def rich_mug(rng: np.random.Generator) -> ObjectModel:
    kit = ShapeKit(density=900.0)
    bottom, wall = 0.008, _u(rng, 0.003, 0.007)
    h = _u(rng, 0.060, 0.120)
    r0 = _u(rng, 0.025, 0.042)
    r1 = r0 + (_u(rng, -0.006, 0.010) if rng.random() < 0.5 else 0.0)
    kit.cylinder_z("container", [0, 0, bottom / 2], r0 + wall, bottom / 2)
    kit.ring("container", bottom, h, r0, r1, wall, 20)
    if rng.random() < 0.4:
        _lip(kit, h, r1, wall, 20, rng)
    z_mid = h * _u(rng, 0.45, 0.6)
    r_side = r0 + (r1 - r0) * (z_mid - bottom) / (h - bottom) + wall  # the body's outside there
    t, w = _u(rng, 0.005, 0.013), _u(rng, 0.008, 0.018)
    half_span = min(_u(rng, 0.018, 0.035), 0.45 * h)
    if rng.random() < 0.6:  # round or oval
        x_out = _arc_handle(kit, r_side - 0.003, z_mid, _u(rng, 0.018, 0.035), half_span, t, w)
    else:  # angular: two struts and a bar
        gap = _u(rng, 0.015, 0.032)
        x_bar = r_side + gap + t / 2
        strut = 0.006
        for z in (z_mid - half_span + strut / 2, z_mid + half_span - strut / 2):
            length = gap + t + 0.004
            kit.box("handle", [r_side - 0.002 + length / 2, 0, z], [length / 2, w / 2, strut / 2])
        kit.box("handle", [x_bar, 0, z_mid], [t / 2, w / 2, half_span])
        x_out = x_bar + t / 2
    x_key = x_out - t / 2
    handle = PartFrame(
        np.array([x_key, 0.0, z_mid]),
        (np.array([x_out, 0.0, z_mid]), np.array([r_side, 0.0, z_mid])),
    )
    params = {"rich": 1.0, "radius": r0, "radius_top": r1, "height": h, "wall": wall}
    return ObjectModel(
        "mug",
        params,
        kit,
        {"container": _container_frame(h), "handle": handle},
        footprint_radius=x_out,
        cavity=Cavity(bottom, h, r0, r1),
        linked={"handle": "container", "container": "handle"},
    )


def rich_bowl(rng: np.random.Generator) -> ObjectModel:
    kit = ShapeKit(density=1500.0)
    bottom, wall = 0.006, _u(rng, 0.003, 0.007)
    h = _u(rng, 0.040, 0.090)
    r0 = _u(rng, 0.025, 0.055)
    r1 = min(r0 + _u(rng, 0.005, 0.045), 0.092)
    kit.cylinder_z("container", [0, 0, bottom / 2], r0 + wall, bottom / 2)
    if rng.random() < 0.5:  # curved: the flare grows fastest near the bottom
        ts = np.linspace(0, 1, 5)
        radii = [r0 + (r1 - r0) * float(np.sqrt(t)) for t in ts]
        _profile_wall(kit, radii, [bottom + (h - bottom) * float(t) for t in ts], wall, 24)
    else:
        kit.ring("container", bottom, h, r0, r1, wall, 24)
    if rng.random() < 0.4:
        _lip(kit, h, r1, wall, 24, rng)
    params = {"rich": 1.0, "r_bottom": r0, "r_top": r1, "height": h, "wall": wall}
    return ObjectModel(
        "bowl",
        params,
        kit,
        {"container": _container_frame(h)},
        footprint_radius=r1 + wall + 0.005,
        cavity=Cavity(bottom, h, r0, r1),
    )


def rich_bottle(rng: np.random.Generator) -> ObjectModel:
    kit = ShapeKit(density=900.0)
    bottom, wall = 0.008, _u(rng, 0.004, 0.006)
    hb = _u(rng, 0.070, 0.160)
    hs, hn = _u(rng, 0.010, 0.040), _u(rng, 0.010, 0.045)
    rn = _u(rng, 0.008, 0.018)
    if rng.random() < 0.3:  # a box body (a cleaner's or a sauce bottle's)
        ax, ay = _u(rng, 0.022, 0.045), _u(rng, 0.014, 0.030)
        kit.box("container", [0, 0, bottom / 2], [ax + wall, ay + wall, bottom / 2])
        _box_walls(kit, ax, ay, bottom, hb, wall)
        r_top = min(ax, ay)
        kit.box("container", [0, 0, hb + 0.002], [ax + wall, ay + wall, 0.002])  # a flat top
        kit.ring("container", hb, hb + hs, r_top, rn, wall, 16)
        r0, footprint = min(ax, ay), float(np.hypot(ax, ay)) + wall
    else:
        r0 = _u(rng, 0.020, 0.045)
        r_top = r0 + (_u(rng, -0.008, 0.004) if rng.random() < 0.5 else 0.0)
        r_top = max(r_top, rn + 0.004)
        kit.cylinder_z("container", [0, 0, bottom / 2], r0 + wall, bottom / 2)
        kit.ring("container", bottom, hb, r0, r_top, wall, 20)
        if rng.random() < 0.5:  # a curved shoulder
            ts = np.linspace(0, 1, 4)
            radii = [rn + (r_top - rn) * float(np.cos(t * np.pi / 2)) for t in ts]
            _profile_wall(kit, radii, [hb + hs * float(t) for t in ts], wall, 20)
        else:
            kit.ring("container", hb, hb + hs, r_top, rn, wall, 20)
        footprint = max(r0, r_top) + wall
    kit.ring("container", hb + hs, hb + hs + hn, rn, rn, wall * 0.8, 12)
    height = hb + hs + hn
    params = {"rich": 1.0, "radius": r0, "body_height": hb, "neck_radius": rn, "wall": wall}
    return ObjectModel(
        "bottle",
        params,
        kit,
        {"container": _container_frame(height)},
        footprint_radius=footprint,
        cavity=Cavity(bottom, height, r0, r0),
    )


def _handle(kit: ShapeKit, rng, length: float) -> float:
    """A utensil's handle (the stir part) from x = -length to 0 on the table: thin or
    chunky, straight or tapered, box or round; returns its thickness."""
    t = _u(rng, 0.003, 0.022)
    w = max(_u(rng, 0.008, 0.022), t)
    if rng.random() < 0.25 and t > 0.006:  # round
        kit.primitives.append(_cylinder_x("stir", [-length / 2, 0, t / 2], length / 2, t / 2))
    elif rng.random() < 0.5:  # tapered: narrow at the neck, wide at the tail
        neck = _u(rng, 0.4, 0.8) * w
        kit.box("stir", [-length * 0.75, 0, t / 2], [length / 4, w / 2, t / 2])
        kit.box("stir", [-length * 0.25, 0, t / 2], [length / 4, neck / 2, t / 2])
    else:
        kit.box("stir", [-length / 2, 0, t / 2], [length / 2, w / 2, t / 2])
    return t


def _cylinder_x(part: str, center, half_length: float, radius: float):
    from acfbt.tasks.objects.shapes import Primitive

    return Primitive(
        "cylinder",
        part,
        np.asarray(center, float),
        np.eye(3),
        np.array([half_length, radius, radius]),
    )


def _stir_frame(length: float, t: float) -> PartFrame:
    return PartFrame(
        np.array([-length / 2, 0.0, t / 2]),
        (np.array([-length, 0.0, t / 2]), np.array([0.0, 0.0, t / 2])),
    )


def rich_utensil(category: str, rng: np.random.Generator) -> ObjectModel:
    kit = ShapeKit(density=700.0)
    length = _u(rng, 0.090, 0.180)
    t = _handle(kit, rng, length)
    parts = {"stir": _stir_frame(length, t)}
    linked: dict[str, str] = {}
    if category == "hammer":
        hl, hw = _u(rng, 0.050, 0.110), _u(rng, 0.016, 0.035)
        kit.box(None, [hw / 2, 0, hw / 2], [hw / 2, hl / 2, hw / 2])
        reach = length + hw
    else:
        plate = _u(rng, 0.002, 0.006)
        if category == "spoon":
            hl, hw = _u(rng, 0.030, 0.060), _u(rng, 0.020, 0.045)
        else:
            hl, hw = _u(rng, 0.040, 0.090), _u(rng, 0.030, 0.070)
        cx = hl / 2 - 0.004
        if category == "spoon" and rng.random() < 0.5:  # a round or oval disc with a low rim
            r = hw / 2
            for x in np.linspace(cx - max(hl / 2 - r, 0), cx + max(hl / 2 - r, 0), 3):
                kit.cylinder_z("scoop", [float(x), 0, plate / 2], r, plate / 2)
            rim = _u(rng, 0.002, 0.006)
            kit.ring("scoop", plate, plate + rim, r - 0.002, r - 0.002, 0.002, 16)
        else:
            kit.box("scoop", [cx, 0, plate / 2], [hl / 2, hw / 2, plate / 2])
            if category == "spoon":
                spoon_rim(kit, cx, hl, hw, plate, _u(rng, 0.002, 0.008), 0.0015)
        parts["scoop"] = scoop_frame(cx, plate)
        linked = {"stir": "scoop", "scoop": "stir"}
        reach = length + hl
    params = {"rich": 1.0, "handle_length": length, "handle_thickness": t}
    return ObjectModel(
        category, params, kit, parts, footprint_radius=reach / 2 + 0.01, linked=linked
    )


def rich_model(category: str, rng: np.random.Generator) -> ObjectModel:
    """An object of ``category``: one of this module's variants (``RICH_SHARE`` of the
    time), else a family's training-range shape."""
    if rng.random() >= RICH_SHARE:
        family = get_family(category)
        return family.build(family.sample(rng, "train"))
    if category == "mug":
        return rich_mug(rng)
    if category == "bowl":
        return rich_bowl(rng)
    if category == "bottle":
        return rich_bottle(rng)
    return rich_utensil(category, rng)
