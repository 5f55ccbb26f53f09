"""Primitive kit: boxes and cylinders added to an ActorBuilder as collision + visual, each
tagged with the part it belongs to, so part masks and ground truth can be derived.

SAPIEN cylinders lie along their local x axis; ``cylinder_z`` stands one up along z.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from acfbt.tasks.geometry import X_TO_Z, pose, rot_z

if TYPE_CHECKING:  # sapien is imported where shapes are built: checking a file needs none
    import sapien


@dataclass
class Primitive:
    """One solid of an object, in the object frame (for ground-truth checks and tests)."""

    kind: str  # "box" or "cylinder"
    part: str | None  # part class name, or None for structure that carries no ACF
    center: np.ndarray
    rotation: np.ndarray
    half_size: np.ndarray  # box half extents, or (half_length, radius, radius) for a cylinder
    slippery: bool = False  # a liquid-holding wall: low friction so particles flow off it

    def contains(self, point: np.ndarray, tol: float = 1e-4) -> bool:
        local = self.rotation.T @ (np.asarray(point) - self.center)
        if self.kind == "box":
            return bool(np.all(np.abs(local) <= self.half_size + tol))
        return bool(
            abs(local[0]) <= self.half_size[0] + tol
            and np.hypot(local[1], local[2]) <= self.half_size[1] + tol
        )


@dataclass
class ShapeKit:
    """Collects primitives of one object; ``apply`` writes them into an ActorBuilder."""

    physical: sapien.physx.PhysxMaterial | None = None
    slippery: sapien.physx.PhysxMaterial | None = None
    density: float = 800.0
    colors: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    primitives: list[Primitive] = field(default_factory=list)

    def box(
        self,
        part: str | None,
        center,
        half_size,
        yaw: float = 0.0,
        rotation=None,
        slippery: bool = False,
    ) -> None:
        rotation = rot_z(yaw) if rotation is None else np.asarray(rotation)
        self.primitives.append(
            Primitive(
                "box",
                part,
                np.asarray(center, float),
                rotation,
                np.asarray(half_size, float),
                slippery,
            )
        )

    def cylinder_z(self, part: str | None, center, radius: float, half_height: float) -> None:
        self.primitives.append(
            Primitive(
                "cylinder",
                part,
                np.asarray(center, float),
                X_TO_Z,
                np.array([half_height, radius, radius]),
            )
        )

    def ring(
        self,
        part: str,
        z0: float,
        z1: float,
        r_in0: float,
        r_in1: float,
        thickness: float,
        segments: int,
    ) -> None:
        """A wall of ``segments`` boxes from height z0 to z1 whose inner radius goes r_in0 -> r_in1."""
        height = z1 - z0
        tilt = np.arctan2(r_in1 - r_in0, height)
        slant = np.hypot(height, r_in1 - r_in0)
        r_mid = 0.5 * (r_in0 + r_in1) + thickness / 2
        half_tangent = (max(r_in0, r_in1) + thickness) * np.tan(np.pi / segments) * 1.08
        for i in range(segments):
            yaw = 2 * np.pi * i / segments
            # tilt the wall outward about the tangential axis (local y before yaw)
            rotation = rot_z(yaw) @ _rot_y(tilt)
            center = [r_mid * np.cos(yaw), r_mid * np.sin(yaw), z0 + height / 2]
            self.box(
                part,
                center,
                [thickness / 2, half_tangent, slant / 2],
                rotation=rotation,
                slippery=True,
            )

    def annulus(
        self, part: str, z: float, r_in: float, r_out: float, thickness: float, segments: int
    ) -> None:
        """A flat ring (a bottle's shoulder) of ``segments`` boxes at height z (its centre)."""
        half_tangent = r_out * np.tan(np.pi / segments) * 1.08
        for i in range(segments):
            yaw = 2 * np.pi * i / segments
            rm = 0.5 * (r_in + r_out)
            self.box(
                part,
                [rm * np.cos(yaw), rm * np.sin(yaw), z],
                [(r_out - r_in) / 2, half_tangent, thickness / 2],
                yaw=yaw,
                slippery=True,
            )

    def apply(self, builder) -> list[str]:
        """Add every primitive to ``builder``; returns the visual names in order."""
        import sapien

        names = []
        for i, prim in enumerate(self.primitives):
            part = prim.part or "body"
            color = self.colors.get(part, (0.7, 0.7, 0.7))
            material = sapien.render.RenderMaterial(base_color=[*color, 1.0], roughness=0.6)
            name = f"{part}#{i}"
            p = pose(prim.center, prim.rotation)
            physical = (
                self.slippery if prim.slippery and self.slippery is not None else self.physical
            )
            if prim.kind == "box":
                builder.add_box_collision(
                    pose=p, half_size=prim.half_size, material=physical, density=self.density
                )
                builder.add_box_visual(
                    pose=p, half_size=prim.half_size, material=material, name=name
                )
            else:
                hl, r = float(prim.half_size[0]), float(prim.half_size[1])
                builder.add_cylinder_collision(
                    pose=p, radius=r, half_length=hl, material=physical, density=self.density
                )
                builder.add_cylinder_visual(
                    pose=p, radius=r, half_length=hl, material=material, name=name
                )
            names.append(name)
        return names

    def part_primitives(self, part: str) -> list[Primitive]:
        return [p for p in self.primitives if p.part == part]

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """Object-frame bounding box (conservative, from primitive corner extents)."""
        lows, highs = [], []
        for prim in self.primitives:
            ext = np.abs(prim.rotation) @ (
                prim.half_size
                if prim.kind == "box"
                else np.array([prim.half_size[0], prim.half_size[1], prim.half_size[1]])
            )
            lows.append(prim.center - ext)
            highs.append(prim.center + ext)
        return np.min(lows, axis=0), np.max(highs, axis=0)


def _rot_y(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    # positive angle leans the box's top outward (+x) when the wall sits at +x
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
