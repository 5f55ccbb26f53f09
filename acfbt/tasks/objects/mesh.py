"""Objects built from a mesh file and its ACF sidecar (``acfbt.tasks.objects.sidecar``).

``load_mesh_object(mesh, acfs)`` gives an ``ObjectModel`` like the procedural families do:
the visual is the mesh cut into one submesh per part (named ``part#i`` so segmentation
maps render shapes to parts), the collision is the mesh's coacd hulls
(``acfbt.tasks.objects.decompose``), and the part frames and cavity come from the sidecar.
Units, the sidecar's transform and ``scale`` are applied to the mesh, the hulls and the
frames alike. The object-frame files (part submeshes, hulls) are written once into
``cache_root()/objects/<key>/``.

``check_mesh_object`` checks the sidecar and the mesh (it loads, has faces, the face
selections take faces, the object rests on z = 0, the frames lie on the object) without
running coacd or touching the simulator: it is the light check a task validator calls.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from acfbt.core.located import TreeError, TreeValidationError
from acfbt.tasks.objects.decompose import Decomposition, cache_key, cache_root, decompose
from acfbt.tasks.objects.sidecar import Sidecar, read_sidecar

if TYPE_CHECKING:
    import sapien
    import trimesh

    from acfbt.tasks.objects.families import ObjectModel

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb")
REST_TOLERANCE = 0.001
"""How far (m) the lowest point may sit from z = 0 in the object frame."""
FRAME_MARGIN = 0.01
"""How far (m) a keypoint or axis endpoint may lie outside the mesh's bounding box."""
OBJECTS_FORMAT = 1
DEFAULT_COLOR = (0.7, 0.7, 0.7)


@dataclass(frozen=True)
class Hull:
    """One convex collision piece in the object frame: its file, part and volume (m^3)."""

    path: Path
    part: str
    volume: float


@dataclass
class MeshKit:
    """The ``ShapeKit`` interface for a mesh object: per-part visual submeshes and convex
    hulls, all in the object frame (metres); the scene sets ``physical``, ``slippery`` and
    ``colors`` before ``apply``. ``friction`` (the sidecar's) applies when ``physical`` is
    unset; container hulls take ``slippery`` so particles flow off the walls."""

    visuals: list[tuple[str, Path]]
    hulls: list[Hull]
    bounds: tuple[np.ndarray, np.ndarray]
    density: float
    friction: float = 1.0
    physical: sapien.physx.PhysxMaterial | None = None
    slippery: sapien.physx.PhysxMaterial | None = None
    colors: dict[str, tuple[float, float, float]] = field(default_factory=dict)

    def apply(self, builder) -> list[str]:
        """Add the visuals (named ``part#i``) and the convex hulls to ``builder``; returns the
        visual names in order."""
        import sapien

        names = []
        for i, (part, path) in enumerate(self.visuals):
            color = self.colors.get(part, DEFAULT_COLOR)
            material = sapien.render.RenderMaterial(base_color=[*color, 1.0], roughness=0.6)
            name = f"{part}#{i}"
            builder.add_visual_from_file(str(path), material=material, name=name)
            names.append(name)
        physical = self.physical
        if physical is None:
            physical = sapien.physx.PhysxMaterial(self.friction, self.friction, 0.0)
        slippery = self.slippery if self.slippery is not None else physical
        for hull in self.hulls:
            builder.add_convex_collision_from_file(
                str(hull.path),
                material=slippery if hull.part == "container" else physical,
                density=self.density,
            )
        return names

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """Object-frame bounds of the mesh."""
        return self.bounds[0].copy(), self.bounds[1].copy()


@dataclass
class _Prepared:
    """A checked sidecar with its mesh in the sidecar's object frame (before ``scale``)."""

    sidecar: Sidecar
    mesh_path: Path
    rotation: np.ndarray
    translate: np.ndarray  # mesh units, after the rotation
    vertices: np.ndarray  # object frame, metres
    faces: np.ndarray
    labels: np.ndarray  # per face: its part, or "body"

    @property
    def metres(self) -> float:
        return self.sidecar.metres_per_unit

    def to_object(self, points: np.ndarray, scale: float) -> np.ndarray:
        """Mesh-file coordinates -> object frame (metres), ``scale`` included."""
        return scale * self.metres * (np.asarray(points) @ self.rotation.T + self.translate)


def check_mesh_object(mesh: str | Path, acfs: str | Path, scale: float = 1.0) -> list[TreeError]:
    """Every located error of the sidecar ``acfs`` and of ``mesh`` against it (empty when the
    object loads). Runs no decomposition and imports neither coacd nor the simulator."""
    _check_scale(scale)
    return _prepare(Path(mesh), Path(acfs))[1]


def load_mesh_object(
    mesh: str | Path,
    acfs: str | Path,
    scale: float = 1.0,
    collision: str | Path | None = None,
) -> ObjectModel:
    """The ``ObjectModel`` of a mesh file and its sidecar, uniformly scaled by ``scale`` about
    the object-frame origin (the mass scales with the volume, the density stays).
    ``collision``: the folder of committed convex parts (a YCB asset's), else coacd's cache.

    ``TreeValidationError`` with every error of ``check_mesh_object``; ``UserError`` when the
    mesh cannot be decomposed. coacd runs only when the cache has no entry for these bytes
    and parameters.
    """
    from acfbt.tasks.objects.families import Cavity, ObjectModel, PartFrame

    _check_scale(scale)
    prepared, errors = _prepare(Path(mesh), Path(acfs))
    if errors or prepared is None:
        raise TreeValidationError(errors)
    side = prepared.sidecar
    decomposition = decompose(prepared.mesh_path, side.collision, committed=collision)
    vertices = scale * prepared.vertices
    kit_files = _object_files(prepared, decomposition, scale)
    volume = sum(h.volume for h in kit_files.hulls)
    mass = side.mass * scale**3
    density = mass / volume
    kit = MeshKit(
        visuals=kit_files.visuals,
        hulls=kit_files.hulls,
        bounds=(vertices.min(axis=0), vertices.max(axis=0)),
        density=density,
        friction=side.friction,
    )
    parts = {
        name: PartFrame(scale * p.keypoint, (scale * p.endpoints[0], scale * p.endpoints[1]))
        for name, p in side.parts.items()
    }
    cavity = None
    container = side.parts.get("container")
    if container is not None and container.cavity is not None:
        c = container.cavity
        cavity = Cavity(
            scale * c.floor_z,
            scale * c.rim_z,
            scale * c.radius_bottom,
            scale * c.radius_top,
            c.aspect,
        )
    return ObjectModel(
        category=side.category,
        params={},
        kit=kit,
        parts=parts,
        footprint_radius=float(np.max(np.hypot(vertices[:, 0], vertices[:, 1]))),
        mass_density=density,
        cavity=cavity,
        linked=dict(side.linked),
    )


def _check_scale(scale: float) -> None:
    if not (isinstance(scale, (int, float)) and np.isfinite(scale) and scale > 0):
        raise ValueError(f"scale must be a positive number, got {scale!r}")


# --- checking ----------------------------------------------------------------------------


def _load_trimesh(path: Path) -> tuple[trimesh.Trimesh | None, list[TreeError]]:
    """The mesh as trimesh loads it (``process=False``: faces in file order), or its error."""
    display = str(path)

    def error(message: str) -> tuple[None, list[TreeError]]:
        return None, [TreeError(display, 1, 1, message)]

    if not path.is_file():
        return error("mesh file not found" if not path.exists() else "mesh path is not a file")
    if path.suffix.lower() not in MESH_SUFFIXES:
        return error(f"unsupported mesh format {path.suffix!r} (use {', '.join(MESH_SUFFIXES)})")
    import trimesh

    try:
        loaded = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many types on a broken file
        return error(f"cannot load mesh: {type(exc).__name__}: {exc}")
    faces = getattr(loaded, "faces", None)
    if faces is None or len(faces) == 0:
        return error("mesh has no faces (an object needs a surface to collide with)")
    if not np.all(np.isfinite(loaded.vertices)):
        return error("mesh has non-finite vertex coordinates")
    return loaded, []


def _prepare(mesh: Path, acfs: Path) -> tuple[_Prepared | None, list[TreeError]]:
    """The sidecar and the mesh checked against each other."""
    from scipy.spatial.transform import Rotation

    sidecar, errors = read_sidecar(acfs)
    loaded, mesh_errors = _load_trimesh(mesh)
    errors = errors + mesh_errors
    if sidecar is None or loaded is None:
        return None, sorted(set(errors))
    raw = np.asarray(loaded.vertices, dtype=float)
    faces = np.asarray(loaded.faces, dtype=np.int64)
    rotation = Rotation.from_euler("xyz", sidecar.rotate_deg, degrees=True).as_matrix()
    rotated = raw @ rotation.T
    if sidecar.translate is None:
        low, high = rotated.min(axis=0), rotated.max(axis=0)
        translate = -np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, low[2]])
    else:
        translate = sidecar.translate
    vertices = sidecar.metres_per_unit * (rotated + translate)
    labels, label_errors = _face_labels(sidecar, vertices, faces)
    errors += label_errors
    errors += _placement_errors(sidecar, vertices)
    if errors:
        return None, sorted(set(errors))
    return _Prepared(sidecar, mesh, rotation, translate, vertices, faces, labels), []


def _face_labels(
    sidecar: Sidecar, vertices: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, list[TreeError]]:
    """Per face its part ("body" where none claims it), and the selection errors."""
    errors: list[TreeError] = []
    n = len(faces)
    centroids = vertices[faces].mean(axis=1)
    labels = np.full(n, "body", dtype=object)
    claimed = np.zeros(n, dtype=bool)
    for name, part in sidecar.parts.items():
        sel = part.faces
        if sel.kind == "rest":
            continue
        mask = np.zeros(n, dtype=bool)
        if sel.kind == "box":
            low, high = sel.box
            mask = np.all((centroids >= low) & (centroids <= high), axis=1)
        else:
            for (first, last), node in zip(sel.ranges, sel.range_nodes):
                if last >= n:
                    errors.append(
                        node.error(
                            f"face range [{first}, {last}] goes past the mesh's last face ({n - 1})"
                        )
                    )
                    continue
                mask[first : last + 1] = True
        if not mask.any():
            where = _describe_bounds(vertices)
            errors.append(
                sel.node.error(
                    f"the faces of {name!r} select no face of the mesh "
                    f"(the mesh spans {where} in the object frame)"
                )
            )
            continue
        overlap = mask & claimed
        if overlap.any():
            others = sorted(set(labels[overlap]))
            errors.append(
                sel.node.error(
                    f"the faces of {name!r} take {int(overlap.sum())} faces "
                    f"that {', '.join(others)} already takes"
                )
            )
        labels[mask & ~claimed] = name
        claimed |= mask
    for name, part in sidecar.parts.items():
        if part.faces.kind == "rest":
            if claimed.all():
                errors.append(
                    part.faces.node.error(
                        f"'rest' leaves no face for {name!r}: the other parts take them all"
                    )
                )
            labels[~claimed] = name
    return labels, errors


def _describe_bounds(vertices: np.ndarray) -> str:
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    return f"{np.round(low, 4).tolist()} to {np.round(high, 4).tolist()}"


def _placement_errors(sidecar: Sidecar, vertices: np.ndarray) -> list[TreeError]:
    """The object rests on z = 0 and its frames and cavity lie on it (a units slip in the
    mesh or the frames shows here)."""
    errors = []
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    if abs(low[2]) > REST_TOLERANCE:
        errors.append(
            sidecar.node("transform", "translate").error(
                f"the mesh's lowest point is at z = {low[2]:.4f} m in the object frame; the object "
                "must rest on z = 0 (leave out 'translate' to rest it there)"
            )
        )
    lo, hi = low - FRAME_MARGIN, high + FRAME_MARGIN
    bounds = _describe_bounds(vertices)
    for name, part in sidecar.parts.items():
        if np.any(part.keypoint < lo) or np.any(part.keypoint > hi):
            node = part.node.value["keypoint"]
            errors.append(
                node.error(
                    f"the {name} keypoint {np.round(part.keypoint, 4).tolist()} "
                    f"lies off the object (it spans {bounds}; parts are in "
                    "object-frame metres)"
                )
            )
        if any(np.any(e < lo) or np.any(e > hi) for e in part.endpoints):
            node = part.node.value["axis"]
            errors.append(
                node.error(
                    f"an endpoint of the {name} axis lies off the object (it "
                    f"spans {bounds}; parts are in object-frame metres)"
                )
            )
        cavity = part.cavity
        if cavity is not None:
            widest = max(cavity.radius_bottom, cavity.radius_top)
            half_x, half_y = (high[0] - low[0]) / 2, (high[1] - low[1]) / 2
            if cavity.aspect == 1.0:  # round: within the wider of the two
                too_wide = widest > max(half_x, half_y) + FRAME_MARGIN
            else:  # elliptical: x radius within x, y radius within y
                too_wide = widest > half_x + FRAME_MARGIN or (
                    widest * cavity.aspect > half_y + FRAME_MARGIN
                )
            if cavity.rim_z > high[2] + FRAME_MARGIN or cavity.floor_z < -FRAME_MARGIN or too_wide:
                node = part.node.value["cavity"]
                errors.append(
                    node.error(
                        f"the cavity does not fit in the object (it spans "
                        f"{bounds}; the cavity is in object-frame metres)"
                    )
                )
    return errors


# --- object-frame files ------------------------------------------------------------------


@dataclass
class _ObjectFiles:
    visuals: list[tuple[str, Path]]
    hulls: list[Hull]


def _object_files(prepared: _Prepared, decomposition: Decomposition, scale: float) -> _ObjectFiles:
    """The part submeshes and hulls in the object frame, from the cache or written once."""
    import trimesh

    order = [*prepared.sidecar.parts, "body"]
    present = [p for p in order if np.any(prepared.labels == p)]
    digest = hashlib.sha256()
    digest.update(
        json.dumps(
            {
                "format": OBJECTS_FORMAT,
                # which hulls: the cache folder's name for coacd's cache, the same for a
                # committed folder (whose name says nothing)
                "decomposition": cache_key(decomposition.source_sha256, decomposition.params),
                "mesh": decomposition.source_sha256,
                "scale": scale,
                "metres": prepared.metres,
            }
        ).encode()
    )
    digest.update(np.round(prepared.rotation, 12).tobytes())
    digest.update(np.round(prepared.translate, 12).tobytes())
    digest.update("\n".join(prepared.labels.tolist()).encode())
    folder = cache_root() / "objects" / digest.hexdigest()
    record_path = folder / "object.json"
    if record_path.is_file():
        try:
            record = json.loads(record_path.read_text())
            files = _files_from_record(folder, record)
            if all(p.is_file() for _, p in files.visuals) and all(
                h.path.is_file() for h in files.hulls
            ):
                return files
        except (OSError, ValueError, KeyError):
            pass
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{folder.name[:16]}-", dir=folder.parent))
    try:
        vertices = scale * prepared.vertices
        record: dict[str, Any] = {"format": OBJECTS_FORMAT, "visuals": [], "hulls": []}
        for part in present:
            sub = trimesh.Trimesh(vertices, prepared.faces[prepared.labels == part], process=False)
            sub.remove_unreferenced_vertices()
            shaded = trimesh.graph.smooth_shade(sub, angle=np.radians(30))
            name = f"visual_{part}.obj"
            (work / name).write_text(
                trimesh.exchange.obj.export_obj(
                    shaded, include_normals=True, include_color=False, include_texture=False
                )
            )
            record["visuals"].append([part, name])
        centroids = vertices[prepared.faces].mean(axis=1)
        for i, (path, volume) in enumerate(zip(decomposition.hulls, decomposition.volumes)):
            hull = trimesh.load(str(path), force="mesh", process=False)
            points = prepared.to_object(hull.vertices, scale)
            part = _hull_part(points, centroids, prepared.labels)
            name = f"hull_{i:03d}.obj"
            out = trimesh.Trimesh(points, hull.faces, process=False)
            (work / name).write_text(trimesh.exchange.obj.export_obj(out, include_normals=False))
            record["hulls"].append([name, part, volume * (scale * prepared.metres) ** 3])
        (work / "object.json").write_text(json.dumps(record, indent=2) + "\n")
        if folder.exists():  # a stale or partial entry: replace it
            shutil.rmtree(folder, ignore_errors=True)
        try:
            os.replace(work, folder)
        except OSError:  # another process wrote it meanwhile
            pass
    finally:
        if work.exists():
            shutil.rmtree(work, ignore_errors=True)
    return _files_from_record(folder, json.loads(record_path.read_text()))


def _files_from_record(folder: Path, record: dict[str, Any]) -> _ObjectFiles:
    if record.get("format") != OBJECTS_FORMAT:
        raise ValueError("old object cache format")
    return _ObjectFiles(
        visuals=[(part, folder / name) for part, name in record["visuals"]],
        hulls=[Hull(folder / name, part, float(v)) for name, part, v in record["hulls"]],
    )


def _hull_part(points: np.ndarray, centroids: np.ndarray, labels: np.ndarray) -> str:
    """The part most of whose face centroids lie in the hull; else the part of the face
    nearest the hull's centre."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        eq = ConvexHull(points).equations
        inside = np.all(centroids @ eq[:, :3].T + eq[:, 3] <= 1e-3, axis=1)
    except (QhullError, ValueError):
        inside = np.zeros(len(centroids), dtype=bool)
    if inside.any():
        names, counts = np.unique(labels[inside].astype(str), return_counts=True)
        return str(names[np.argmax(counts)])
    nearest = np.argmin(np.linalg.norm(centroids - points.mean(axis=0), axis=1))
    return str(labels[nearest])
