"""``acfbt assets check``: is a YCB asset fit for a scene? Four measurements.

- **collision**: the committed convex parts are there, made from the mesh (a repaired
  scan's package file and repairs) and the sidecar's collision settings, with a volume;
- **cavity**: of points sampled uniformly in the sidecar's cavity, under 1 % fall inside a
  convex part (the decomposition has not closed the container); a container declared
  ``closed`` holds no liquid and passes with that said;
- **drop**: the object, filled when it has a cavity, is lifted 3 cm above its rest and let
  fall onto the table; after 2 s it stands within 5 deg of upright, on the table;
- **liquid**: after the same 2 s at most 1 % of the fill (60 particles, or as many as the
  cavity holds) has left the cavity.

The last two run the simulator (the object alone on the table, the arm still at its ready
pose). Each result carries its measured value.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from acfbt.tasks.objects.ycb import mesh_path, read_asset

CAVITY_BLOCKED_MAX = 0.01
DROP_HEIGHT_M = 0.03
SETTLE_S = 2.0
UPRIGHT_TOL_DEG = 5.0
REST_TOL_M = 0.005
LIQUID_LOST_MAX = 0.01
FILL = 60
CAVITY_SAMPLES = 20000


@dataclass(frozen=True)
class Check:
    """One measurement of an asset: its name, whether it passed, its value and the words."""

    name: str
    ok: bool
    value: float | int | None
    text: str


def _hull_planes(path) -> tuple[np.ndarray, np.ndarray]:
    """(normals, offsets) of a convex part's faces: a point p is inside if n.p <= d."""
    import trimesh

    hull = trimesh.load(path, force="mesh").convex_hull
    normals = hull.face_normals
    return normals, np.einsum("ij,ij->i", normals, hull.triangles[:, 0])


def fill_count(cavity, most: int = FILL) -> int:
    """``most`` particles, or as many as the cavity holds when fewer (a small cup)."""
    from acfbt.tasks.liquid import PARTICLE_RADIUS, fill_positions

    rng = np.random.default_rng(0)
    for count in range(most, 0, -1):
        try:
            fill_positions(cavity, count, PARTICLE_RADIUS, rng)
            return count
        except ValueError:
            continue
    return 0


def cavity_points(cavity, n: int = CAVITY_SAMPLES, seed: int = 0) -> np.ndarray:
    """``n`` points uniform in the cavity's frustum (object frame)."""
    rng = np.random.default_rng(seed)
    z = rng.uniform(cavity.floor_z, cavity.rim_z, n)
    frac = (z - cavity.floor_z) / (cavity.rim_z - cavity.floor_z)
    radius = cavity.radius_bottom + (cavity.radius_top - cavity.radius_bottom) * frac
    r = radius * np.sqrt(rng.uniform(0.0, 1.0, n))
    a = rng.uniform(0.0, 2 * np.pi, n)
    return np.stack([r * np.cos(a), cavity.aspect * r * np.sin(a), z], axis=1)


def blocked_fraction(model, n: int = CAVITY_SAMPLES) -> float:
    """The share of the cavity's sample points inside any of the model's convex parts."""
    points = cavity_points(model.cavity, n)
    blocked = np.zeros(len(points), dtype=bool)
    for hull in model.kit.hulls:
        normals, offsets = _hull_planes(hull.path)
        blocked |= np.all(points @ normals.T - offsets <= 1e-9, axis=1)
    return float(blocked.mean())


def _static_checks(asset) -> tuple[list[Check], Any]:
    from acfbt.errors import UserError
    from acfbt.tasks.objects.mesh import load_mesh_object

    try:
        model = load_mesh_object(mesh_path(asset), asset.acfs, 1.0, asset.collision)
    except UserError as exc:
        return [Check("collision", False, None, str(exc))], None
    volume = sum(h.volume for h in model.kit.hulls)
    checks = [
        Check(
            "collision",
            bool(model.kit.hulls) and volume > 0,
            len(model.kit.hulls),
            f"{len(model.kit.hulls)} convex parts, {volume * 1e6:.1f} cm^3",
        )
    ]
    if model.cavity is None:
        checks.append(Check("cavity", True, None, "closed: holds no liquid"))
    else:
        blocked = blocked_fraction(model)
        checks.append(
            Check(
                "cavity",
                blocked < CAVITY_BLOCKED_MAX,
                round(blocked, 5),
                f"{100 * blocked:.2f} % of the cavity inside a convex part "
                f"(at most {100 * CAVITY_BLOCKED_MAX:.0f} %)",
            )
        )
    return checks, model


def _scene_task(asset, fill: int):
    """A task with the object alone on the table (no distractors), filled with ``fill``."""
    from acfbt.tasks.objects.ycb import scene_object
    from acfbt.tasks.task import Distractors, GoalNode, Scene, TaskDef

    none = Distractors(count={"uncluttered": (0, 0), "cluttered": (0, 0)})
    scene = Scene(objects=(scene_object(asset, "object", fill=fill),), distractors=none)
    return TaskDef(
        id=f"ACF-AssetCheck-{asset.id}",
        scene=scene,
        goal=GoalNode("upright", {"object": "object"}),
        description=f"{asset.id} alone on the table",
        source="acfbt assets check",
    )


def _sim_checks(asset, model, seed: int) -> tuple[list[Check], dict]:
    """Drop the (filled) object onto the table and let it settle; the env is returned
    open in ``scene`` for a picture, and closed by the caller."""
    import sapien
    import torch

    from acfbt.tasks.registry import make_env

    fill = fill_count(model.cavity) if model.cavity is not None else 0
    env = make_env(_scene_task(asset, fill), evaluate_every_step=False)
    env.reset(seed=seed)
    u = env.unwrapped
    obj = u.object("object")
    actors = [obj.actor, *u.particles.get("object", [])]
    for actor in actors:  # lift the object and its fill together, at rest
        pose = actor.pose.sp
        actor.set_pose(sapien.Pose(p=pose.p + np.array([0, 0, DROP_HEIGHT_M]), q=pose.q))
        actor.set_linear_velocity(torch.zeros(3))
        actor.set_angular_velocity(torch.zeros(3))
    q = u.agent.robot.get_qpos()[0].numpy()
    hold = np.concatenate([q[:7], [1.0]])
    for _ in range(int(round(SETTLE_S / u.control_timestep))):
        env.step(hold)
    pose = u.object_pose("object")
    tilt = float(np.degrees(np.arccos(np.clip(pose[2, 2], -1.0, 1.0))))
    z = float(pose[2, 3])
    checks = [
        Check(
            "drop",
            tilt <= UPRIGHT_TOL_DEG and abs(z) <= REST_TOL_M,
            round(tilt, 2),
            f"dropped {100 * DROP_HEIGHT_M:.0f} cm: {tilt:.1f} deg from upright "
            f"(at most {UPRIGHT_TOL_DEG:.0f}), base at z = {1000 * z:+.1f} mm",
        )
    ]
    if fill:
        report = u.liquid_report("object")
        lost = 1.0 - report["object"] / max(report["total"], 1)
        checks.append(
            Check(
                "liquid",
                lost <= LIQUID_LOST_MAX,
                report["object"],
                f"{report['object']} of {report['total']} particles still in the cavity "
                f"after {SETTLE_S:.0f} s ({100 * lost:.1f} % lost, at most "
                f"{100 * LIQUID_LOST_MAX:.0f} %)",
            )
        )
    else:
        checks.append(Check("liquid", True, None, "no cavity: nothing to hold"))
    return checks, {"env": env}


def check_asset(asset_id: str, *, sim: bool = True, seed: int = 0) -> dict[str, Any]:
    """The four checks of ``asset_id`` (``sim=False``: the two without the simulator).
    ``{"asset", "ok", "checks": [...]}``, and ``"scene"`` (the settled env, for a picture;
    the caller closes it) when the simulator ran."""
    asset = read_asset(asset_id)
    checks, model = _static_checks(asset)
    scene: dict = {}
    if sim and model is not None:
        more, scene = _sim_checks(asset, model, seed)
        checks += more
    out: dict[str, Any] = {
        "asset": asset_id,
        "ok": all(c.ok for c in checks),
        "checks": [asdict(c) for c in checks],
    }
    if scene:
        out["scene"] = scene
    return out
