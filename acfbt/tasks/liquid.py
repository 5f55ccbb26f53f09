"""Liquid as small rigid spheres (neither SAPIEN 3 nor ManiSkill 3 simulates fluids).

Low-friction spheres of a few millimetres flow out of a tilted container and pile up in a
receiver; counting them inside a container's cavity measures a pour.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import sapien

from acfbt.tasks.objects import Cavity

PARTICLE_RADIUS = 0.0045
PARTICLE_FRICTION = 0.03
PARTICLE_DENSITY = 1000.0


@dataclass(frozen=True)
class LiquidSpec:
    """Particles spawned inside one container at reset."""

    container: str  # object name in the scene
    count: int
    color: tuple[float, float, float]
    radius: float = PARTICLE_RADIUS


def build_particles(
    scene,
    spec: LiquidSpec,
    name: str,
    contact_offset: float | None = None,
    max_depenetration_velocity: float | None = None,
):
    """Build ``spec.count`` sphere actors; returns the list of ManiSkill actors.
    ``contact_offset``: their PhysX contact offset in metres (None: the scene's, ManiSkill's
    0.02). PhysX pairs two shapes once they are closer than the sum of their offsets, so a
    smaller one makes fewer particle contacts to solve: cheaper physics, later contacts.
    ``max_depenetration_velocity``: the fastest (m/s) PhysX pushes a particle out of a shape
    it overlaps (None: PhysX's, unbounded)."""
    material = sapien.physx.PhysxMaterial(PARTICLE_FRICTION, PARTICLE_FRICTION, 0.0)
    render = sapien.render.RenderMaterial(base_color=[*spec.color, 1.0])
    actors = []
    for i in range(spec.count):
        b = scene.create_actor_builder()
        b.add_sphere_collision(radius=spec.radius, material=material, density=PARTICLE_DENSITY)
        b.add_sphere_visual(radius=spec.radius, material=render)
        b.set_initial_pose(sapien.Pose(p=[0, 0, -1 - 0.02 * i]))
        actors.append(b.build(name=f"{name}_{i}"))
    if contact_offset is not None:
        for shape in particle_shapes(actors):
            shape.set_contact_offset(contact_offset)
    if max_depenetration_velocity is not None:
        for body in particle_bodies(actors):
            body.set_max_depenetration_velocity(max_depenetration_velocity)
    return actors


def particle_bodies(actors) -> Iterator:
    """The PhysX rigid bodies of particle actors."""
    for actor in actors:
        for entity in actor._objs:
            yield entity.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)


def particle_shapes(actors) -> Iterator:
    """The PhysX collision shapes of particle actors (one sphere each)."""
    for body in particle_bodies(actors):
        yield from body.get_collision_shapes()


def fill_positions(
    cavity: Cavity, count: int, radius: float, rng: np.random.Generator
) -> np.ndarray:
    """Object-frame sphere centres stacked in layers inside ``cavity`` (jittered grid)."""
    pitch = 2.0 * radius * 1.08
    rx = cavity.radius_bottom - radius - 0.002
    ry = cavity.aspect * cavity.radius_bottom - radius - 0.002
    grid = np.arange(-rx, rx + 1e-9, pitch)

    def fits(x: float, y: float) -> bool:
        if cavity.aspect == 1.0:
            return bool(np.hypot(x, y) <= rx)
        return ry > 0 and (x / rx) ** 2 + (y / ry) ** 2 <= 1.0

    layer = np.array([(x, y) for x in grid for y in grid if fits(x, y)])
    if len(layer) == 0:
        raise ValueError(
            f"container cavity of radius {cavity.radius_bottom:.3f} m is too small for particles"
        )
    points = []
    z = cavity.floor_z + radius + 0.001
    while len(points) < count:
        if z > cavity.rim_z - radius:
            raise ValueError(
                f"{count} particles of radius {radius} m do not fit in the container cavity"
            )
        for xy in layer:
            if len(points) == count:
                break
            jitter = rng.uniform(-0.0004, 0.0004, size=2)
            points.append([xy[0] + jitter[0], xy[1] + jitter[1], z])
        z += pitch
    return np.asarray(points)


def inside_mask(
    points_world: np.ndarray, object_pose: np.ndarray, cavity: Cavity, margin: float = 0.0
) -> np.ndarray:
    """Which world points lie inside a container's cavity (the container at ``object_pose``)."""
    world2obj = np.linalg.inv(object_pose)
    local = points_world @ world2obj[:3, :3].T + world2obj[:3, 3]
    return cavity.contains(local, margin=margin)


def spilled_mask(
    points_world: np.ndarray, inside_any: np.ndarray, table_z: float = 0.0
) -> np.ndarray:
    """Particles resting low on the table and inside no container."""
    return (points_world[:, 2] < table_z + 0.03) & ~inside_any
