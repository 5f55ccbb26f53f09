"""Procedural object families with ground-truth part frames.

Each family turns shape parameters into primitives (``ShapeKit``) and into the ACF of each
part, in the object frame, following the paper's labelling conventions (DESIGN.md):

- container: keypoint at the centre of the container's geometry; axis bottom -> top;
- handle: keypoint on the handle; axis from the handle's outer side toward the container;
- stir: the straight handle of a spoon/spatula/hammer; axis from the tail end toward the head;
- scoop: keypoint at the centre of the concave surface; axis its upward normal.

The object frame has its origin on the table under the object, z up. A family samples
parameters from a training range or from a disjoint "novel" range (held-out instances).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from acfbt.core.vocabulary import SPLITS
from acfbt.tasks.objects.shapes import ShapeKit

Range = tuple[float, float]


@dataclass(frozen=True)
class ParamSpace:
    """Per parameter a training range; the parameters in ``novel`` get a disjoint range
    for held-out instances, the rest share the training range."""

    train: dict[str, Range]
    novel: dict[str, Range]

    def sample(self, rng: np.random.Generator, split: str) -> dict[str, float]:
        if split not in SPLITS:
            raise ValueError(f"unknown shape split {split!r}; expected one of {SPLITS}")
        ranges = dict(self.train)
        if split == "novel":  # held-out parameters from their novel ranges
            ranges.update(self.novel)
        return {k: float(rng.uniform(*r)) for k, r in ranges.items()}

    def in_training_box(self, params: dict[str, float]) -> bool:
        return all(lo - 1e-9 <= params[k] <= hi + 1e-9 for k, (lo, hi) in self.train.items())


@dataclass
class PartFrame:
    """Ground truth of one part in the object frame: keypoint and axis endpoints e1 -> e2."""

    keypoint: np.ndarray
    endpoints: tuple[np.ndarray, np.ndarray]

    @property
    def axis(self) -> np.ndarray:
        d = self.endpoints[1] - self.endpoints[0]
        return d / np.linalg.norm(d)


@dataclass
class Cavity:
    """The liquid-holding volume of a container, in the object frame: a frustum about the
    z axis from ``floor_z`` to ``rim_z``, round, or elliptical with its y radius ``aspect``
    times its x radius (an oval bottle's body)."""

    floor_z: float
    rim_z: float
    radius_bottom: float
    radius_top: float
    aspect: float = 1.0

    def radius_at(self, z: np.ndarray) -> np.ndarray:
        t = np.clip((z - self.floor_z) / max(self.rim_z - self.floor_z, 1e-6), 0.0, 1.0)
        return self.radius_bottom + t * (self.radius_top - self.radius_bottom)

    def contains(self, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Boolean per object-frame point: inside the cavity (up to ``margin`` above the rim)."""
        points = np.asarray(points).reshape(-1, 3)
        z = points[:, 2]
        rx = self.radius_at(z) + 0.002
        if self.aspect == 1.0:
            across = np.hypot(points[:, 0], points[:, 1]) <= rx
        else:
            ry = self.aspect * self.radius_at(z) + 0.002
            across = (points[:, 0] / rx) ** 2 + (points[:, 1] / ry) ** 2 <= 1.0
        return (z >= self.floor_z - 0.01) & (z <= self.rim_z + margin) & across


@dataclass
class ObjectModel:
    """One generated instance: its primitives, part frames, and physical facts."""

    category: str
    params: dict[str, float]
    kit: ShapeKit
    parts: dict[str, PartFrame]
    footprint_radius: float
    mass_density: float = 800.0
    cavity: Cavity | None = None
    linked: dict[str, str] = field(default_factory=dict)
    colors: tuple[tuple[str, tuple[float, float, float]], ...] | None = None
    """Its own colours per part (a YCB object's); None: the scene draws one at random."""


class Family:
    """Base class: a category's parameter space and its geometry."""

    category: str = ""
    space: ParamSpace

    def sample(self, rng: np.random.Generator, split: str = "train") -> dict[str, float]:
        return self.space.sample(rng, split)

    def build(self, params: dict[str, float]) -> ObjectModel:
        raise NotImplementedError


def _container_kit(
    kit: ShapeKit,
    r_in0: float,
    r_in1: float,
    height: float,
    wall: float,
    bottom: float,
    segments: int,
) -> None:
    kit.cylinder_z("container", [0, 0, bottom / 2], r_in0 + wall, bottom / 2)
    kit.ring("container", bottom, height, r_in0, r_in1, wall, segments)


def _container_frame(height: float) -> PartFrame:
    return PartFrame(np.array([0.0, 0.0, height / 2]), (np.zeros(3), np.array([0.0, 0.0, height])))


class BowlFamily(Family):
    """Wide, short, flared containers; receivers for pouring and stirring."""

    category = "bowl"
    space = ParamSpace(
        train={
            "r_bottom": (0.038, 0.048),
            "flare": (0.010, 0.022),
            "height": (0.060, 0.075),
            "wall": (0.005, 0.007),
        },
        novel={"r_bottom": (0.048, 0.054), "flare": (0.022, 0.028)},
    )

    def build(self, params):
        p = params
        kit = ShapeKit(density=1500.0)
        r0, r1 = p["r_bottom"], p["r_bottom"] + p["flare"]
        bottom = 0.008
        _container_kit(kit, r0, r1, p["height"], p["wall"], bottom, 20)
        return ObjectModel(
            self.category,
            p,
            kit,
            {"container": _container_frame(p["height"])},
            footprint_radius=r1 + p["wall"],
            cavity=Cavity(bottom, p["height"], r0, r1),
        )


class MugFamily(Family):
    """Cylindrical cups with a C-shaped handle on the object's +x side."""

    category = "mug"
    space = ParamSpace(
        train={
            "radius": (0.030, 0.036),
            "height": (0.080, 0.095),
            "wall": (0.005, 0.006),
            "handle_gap": (0.024, 0.030),
            "bar_thickness": (0.010, 0.013),
            "bar_width": (0.014, 0.018),
            "handle_span": (0.048, 0.058),
        },
        novel={"radius": (0.036, 0.039), "handle_gap": (0.030, 0.033), "height": (0.095, 0.102)},
    )

    def build(self, params):
        p = params
        kit = ShapeKit(density=900.0)
        bottom = 0.008
        r, h, wall = p["radius"], p["height"], p["wall"]
        _container_kit(kit, r, r, h, wall, bottom, 18)
        r_out = r + wall
        z_mid = h * 0.55
        span, gap, bt, bw = p["handle_span"], p["handle_gap"], p["bar_thickness"], p["bar_width"]
        strut_t = 0.008
        x_bar = r_out + gap + bt / 2
        strut_len = gap + bt + 0.004
        for z in (z_mid - span / 2 + strut_t / 2, z_mid + span / 2 - strut_t / 2):
            kit.box(
                "handle",
                [r_out - 0.002 + strut_len / 2, 0, z],
                [strut_len / 2, bw / 2, strut_t / 2],
            )
        kit.box("handle", [x_bar, 0, z_mid], [bt / 2, bw / 2, span / 2])
        handle = PartFrame(
            np.array([x_bar, 0.0, z_mid]),
            (np.array([x_bar + bt / 2, 0.0, z_mid]), np.array([r_out, 0.0, z_mid])),
        )
        return ObjectModel(
            self.category,
            p,
            kit,
            {"container": _container_frame(h), "handle": handle},
            footprint_radius=x_bar + bt / 2,
            cavity=Cavity(bottom, h, r, r),
            linked={"handle": "container", "container": "handle"},
        )


class BottleFamily(Family):
    """Tall containers with a shoulder and a neck."""

    category = "bottle"
    space = ParamSpace(
        train={
            "radius": (0.024, 0.029),
            "body_height": (0.120, 0.150),
            "neck_radius": (0.014, 0.016),
            "neck_height": (0.018, 0.026),
            "shoulder_height": (0.018, 0.028),
            "wall": (0.005, 0.006),
        },
        novel={"radius": (0.029, 0.031), "body_height": (0.150, 0.165)},
    )

    def build(self, params):
        p = params
        kit = ShapeKit(density=900.0)
        bottom = 0.008
        r, hb, rn, hn, wall = (
            p["radius"],
            p["body_height"],
            p["neck_radius"],
            p["neck_height"],
            p["wall"],
        )
        hs = p["shoulder_height"]
        _container_kit(kit, r, r, hb, wall, bottom, 18)
        kit.ring("container", hb, hb + hs, r, rn, wall, 18)  # a conical shoulder
        kit.ring("container", hb + hs, hb + hs + hn, rn, rn, wall * 0.8, 12)
        height = hb + hs + hn
        return ObjectModel(
            self.category,
            p,
            kit,
            {"container": _container_frame(height)},
            footprint_radius=r + wall,
            cavity=Cavity(bottom, height, r, r),
        )


def spoon_rim(
    kit: ShapeKit, cx: float, hl: float, hw: float, plate: float, rim: float, wall: float
) -> None:
    """A low rim of ``wall``-thick bars along a head plate's sides and tip (centre ``cx``,
    ``hl`` long, ``hw`` wide, ``plate`` thick): it makes the head concave."""
    for sx, sy, hx, hy in (
        (cx, hw / 2 - wall, hl / 2, wall),
        (cx, -hw / 2 + wall, hl / 2, wall),
        (cx + hl / 2 - wall, 0, wall, hw / 2),
    ):
        kit.box("scoop", [sx, sy, plate + rim / 2], [hx, hy, rim / 2])


def scoop_frame(cx: float, plate: float) -> PartFrame:
    """A head's scoop frame: on the plate's top at its centre, pointing up."""
    return PartFrame(
        np.array([cx, 0.0, plate]),
        (np.array([cx, 0.0, plate]), np.array([cx, 0.0, plate + 0.05])),
    )


class _UtensilFamily(Family):
    """A straight handle (the stir part) along +x from tail to head, and a head at +x.

    The handle is thick enough to pinch from above (a chunky utensil) and lies on the table.
    """

    head_kind = "spoon"

    def build(self, params):
        p = params
        kit = ShapeKit(density=700.0)
        L, w, t = p["handle_length"], p["handle_width"], p["handle_thickness"]
        # handle from x = -L (tail) to x = 0 (neck), resting on the table
        kit.box("stir", [-L / 2, 0, t / 2], [L / 2, w / 2, t / 2])
        parts = {
            "stir": PartFrame(
                np.array([-L / 2, 0.0, t / 2]),
                (np.array([-L, 0.0, t / 2]), np.array([0.0, 0.0, t / 2])),
            )
        }
        linked = {}
        reach = L
        if self.head_kind in ("spoon", "spatula"):
            hl, hw = p["head_length"], p["head_width"]
            plate = 0.006
            cx = hl / 2 - 0.004
            kit.box("scoop", [cx, 0, plate / 2], [hl / 2, hw / 2, plate / 2])
            if self.head_kind == "spoon":  # a low rim makes the head concave
                spoon_rim(kit, cx, hl, hw, plate, p["rim_height"], 0.002)
            parts["scoop"] = scoop_frame(cx, plate)
            linked = {"stir": "scoop", "scoop": "stir"}
            reach = L + hl
        else:  # hammer head across the handle end
            hl, hw = p["head_length"], p["head_width"]
            kit.box(None, [hw / 2, 0, hw / 2], [hw / 2, hl / 2, hw / 2])
            reach = L + hw
        return ObjectModel(
            self.category, p, kit, parts, footprint_radius=reach / 2 + 0.01, linked=linked
        )


class SpoonFamily(_UtensilFamily):
    category = "spoon"
    head_kind = "spoon"
    space = ParamSpace(
        train={
            "handle_length": (0.120, 0.150),
            "handle_width": (0.016, 0.020),
            "handle_thickness": (0.018, 0.022),
            "head_length": (0.036, 0.044),
            "head_width": (0.030, 0.036),
            "rim_height": (0.006, 0.008),
        },
        novel={"handle_length": (0.150, 0.165), "head_length": (0.044, 0.048)},
    )


class SpatulaFamily(_UtensilFamily):
    category = "spatula"
    head_kind = "spatula"
    space = ParamSpace(
        train={
            "handle_length": (0.120, 0.150),
            "handle_width": (0.016, 0.020),
            "handle_thickness": (0.018, 0.022),
            "head_length": (0.045, 0.060),
            "head_width": (0.040, 0.050),
        },
        novel={"handle_length": (0.150, 0.165), "head_width": (0.050, 0.056)},
    )


class HammerFamily(_UtensilFamily):
    category = "hammer"
    head_kind = "hammer"
    space = ParamSpace(
        train={
            "handle_length": (0.130, 0.160),
            "handle_width": (0.018, 0.022),
            "handle_thickness": (0.018, 0.022),
            "head_length": (0.070, 0.090),
            "head_width": (0.024, 0.030),
        },
        novel={"handle_length": (0.160, 0.175), "head_length": (0.090, 0.100)},
    )


FAMILIES: dict[str, Family] = {
    f.category: f
    for f in (
        BottleFamily(),
        BowlFamily(),
        MugFamily(),
        SpoonFamily(),
        SpatulaFamily(),
        HammerFamily(),
    )
}


def get_family(category: str) -> Family:
    if category not in FAMILIES:
        raise ValueError(
            f"unknown object category {category!r}; expected one of: {', '.join(FAMILIES)}"
        )
    return FAMILIES[category]
