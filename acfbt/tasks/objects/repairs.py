"""Mesh repairs of scanned objects, recorded as code: an asset lists the repairs its scan
needs (``repairs:`` in ``asset.yaml``, by name with parameters, applied in order), and the
repaired mesh is written once to ``cache_root()/ycb/``, keyed by the source's hash and the
repairs. Its bytes are not the same on every machine (numpy's AVX-512 and AVX2 loops round
the normals and offsets differently in the last bit), so what identifies it is what it was
made from: ``repaired_identity``, recorded beside it (``<mesh>.repairs.json``,
``decompose.provenance_path``), and the committed convex parts of an asset name that
(``decompose.mesh_identity``), not the repaired file's bytes.

- ``largest_component``: keep the largest connected piece (scans carry specks of a few
  faces that are no part of the object);
- ``rebuild_inner_bottom``: replace the inside of a thin-walled container below ``cut_z``
  by a surface of revolution: the scan's inner surface there is cut away (the faces
  reached from the inner floor without crossing ``cut_z``) and a new one, from the floor to
  the cut, is stitched to the cut's edge. For scans whose inner bottom is wrong: the YCB
  mug's has a bulge 2 cm into the cup where its inner fillet should be. ``profile`` lists
  ``[radius, height]`` points from the floor up (heights above the scan's lowest point);
- ``hollow``: make a closed shell a container that can be poured from: cut it open at
  ``cut_z`` (above the scan's lowest point) and give it an inner surface ``wall`` inside
  the outer one, joined to it by a flat rim at the cut. For the YCB bottles, scanned as
  closed solids with their caps on.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from acfbt.errors import UserError

REPAIRS: dict[str, Callable[..., Any]] = {}
SEGMENTS = 96
"""Segments of a surface of revolution a repair adds."""


def repair(name: str):
    """Register a repair: ``fn(mesh, **params) -> mesh`` (trimesh meshes, mesh units)."""

    def add(fn):
        REPAIRS[name] = fn
        return fn

    return add


@repair("largest_component")
def largest_component(mesh):
    """The largest connected piece of ``mesh``."""
    return max(mesh.split(only_watertight=False), key=lambda piece: len(piece.faces))


def _boundary(faces: np.ndarray) -> np.ndarray:
    """The edges (as they run in their faces) that only one face of ``faces`` has: where
    a cut left the surface open."""
    import trimesh

    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    once = trimesh.grouping.group_rows(np.sort(directed, axis=1), require_count=1)
    return directed[np.asarray(once).reshape(-1)]


def _loop(edges: np.ndarray) -> list[int]:
    """The vertices of boundary ``edges`` in order around their one closed loop."""
    nxt: dict[int, list[int]] = defaultdict(list)
    for a, b in edges:
        nxt[a].append(b)
        nxt[b].append(a)
    if any(len(n) != 2 for n in nxt.values()):
        raise UserError("rebuild_inner_bottom: the cut's edge is not one simple loop")
    start = int(edges[0][0])
    order, prev, cur = [start], None, start
    while True:
        a, b = nxt[cur]
        step = b if a == prev else a
        if step == start:
            break
        order.append(step)
        prev, cur = cur, step
    if len(order) != len(nxt):
        raise UserError("rebuild_inner_bottom: the cut leaves more than one edge loop")
    return order


def _around(loop: list[int], angle: Callable[[int], float]) -> tuple[list[int], np.ndarray]:
    """``loop`` (a cycle of vertices about the axis) turned counter-clockwise and started at
    the vertex nearest angle 0, with each vertex's angle unwrapped along the loop."""
    a = np.array([angle(k) for k in loop])
    steps = (np.diff(np.append(a, a[0])) + np.pi) % (2 * np.pi) - np.pi
    if steps.sum() < 0:
        loop, a = loop[::-1], a[::-1]
    start = int(np.argmin(a))
    loop, a = loop[start:] + loop[:start], np.roll(a, -start)
    steps = (np.diff(a) + np.pi) % (2 * np.pi) - np.pi
    return loop, np.concatenate([[a[0]], a[0] + np.cumsum(steps)])


def _zip(upper: list[int], lower: list[int], angle: Callable[[int], float]) -> list[list[int]]:
    """Triangles joining two closed loops about the axis (a strip between them), using only
    consecutive vertices of each so that the loops' edges are the strip's."""
    upper, au = _around(upper, angle)
    lower, al = _around(lower, angle)
    au, al = np.append(au, au[0] + 2 * np.pi), np.append(al, al[0] + 2 * np.pi)
    tris, i, j, nu, nl = [], 0, 0, len(upper), len(lower)
    while i < nu or j < nl:
        a, b = upper[i % nu], lower[j % nl]
        if j >= nl or (i < nu and au[i + 1] < al[j + 1]):
            tris.append([a, upper[(i + 1) % nu], b])
            i += 1
        else:
            tris.append([a, lower[(j + 1) % nl], b])
            j += 1
    return tris


@repair("rebuild_inner_bottom")
def rebuild_inner_bottom(mesh, axis: list[float], cut_z: float, profile: list[list[float]]):
    """See the module docstring; ``axis``: the container's axis [x, y] in mesh units."""
    import trimesh

    v, f = mesh.vertices, mesh.faces
    centre = np.asarray(axis, dtype=np.float64)
    base = float(v[:, 2].min())
    r = np.linalg.norm(v[:, :2] - centre, axis=1)
    z = v[:, 2] - base
    faces_c = mesh.triangles_center
    fr = np.linalg.norm(faces_c[:, :2] - centre, axis=1)
    floor = np.where((fr < 0.2 * profile[0][0]) & (mesh.face_normals[:, 2] > 0.7))[0]
    if len(floor) == 0:
        raise UserError("rebuild_inner_bottom: no inner floor face near the axis")
    seed = int(floor[np.argmax(faces_c[floor, 2])])
    outer_r = max(p[0] for p in profile) * 1.05
    allowed = np.all(z[f] < cut_z, axis=1) & np.all(r[f] < outer_r, axis=1)
    neighbours: dict[int, list[int]] = defaultdict(list)
    for a, b in mesh.face_adjacency:
        neighbours[int(a)].append(int(b))
        neighbours[int(b)].append(int(a))
    region, stack = {seed}, [seed]
    while stack:
        for nb in neighbours[stack.pop()]:
            if nb not in region and allowed[nb]:
                region.add(nb)
                stack.append(nb)
    keep = np.ones(len(f), dtype=bool)
    keep[list(region)] = False
    kept = f[keep]
    boundary = np.sort(_boundary(kept), axis=1)

    def angle(k: int) -> float:
        d = verts[k, :2] - centre
        return float(np.arctan2(d[1], d[0]) % (2 * np.pi))

    verts = v.copy()
    loop = _loop(boundary)
    # the new surface: one ring per profile point (floor first), and the floor's centre
    theta = 2 * np.pi * (np.arange(SEGMENTS) + 0.5) / SEGMENTS
    rings, points = [], []
    for k, (radius, height) in enumerate(profile):
        first = len(verts) + k * SEGMENTS
        rings.append(list(range(first, first + SEGMENTS)))
        points.append(
            np.stack(
                [
                    centre[0] + radius * np.cos(theta),
                    centre[1] + radius * np.sin(theta),
                    np.full(SEGMENTS, base + height),
                ],
                axis=1,
            )
        )
    hub = len(verts) + SEGMENTS * len(profile)
    points.append(np.array([[centre[0], centre[1], base + profile[0][1]]]))
    verts = np.concatenate([verts, *points])
    tris: list[list[int]] = [
        [hub, rings[0][k], rings[0][(k + 1) % SEGMENTS]] for k in range(SEGMENTS)
    ]  # the floor: a fan
    for lower, upper in zip(rings[:-1], rings[1:], strict=True):
        tris += _zip(upper, lower, angle)
    tris += _zip(loop, rings[-1], angle)
    out = trimesh.Trimesh(verts, np.concatenate([kept, np.asarray(tris)]), process=True)
    trimesh.repair.fix_winding(out)
    if not out.is_watertight:
        raise UserError("rebuild_inner_bottom: the rebuilt mesh is not closed")
    if out.volume < 0:
        out.invert()
    return out


def _smoothed_normals(mesh, rounds: int) -> np.ndarray:
    """Vertex normals averaged with their neighbours' ``rounds`` times (a scan's normals
    are noisy at the scale of its triangles; an offset along them would wrinkle)."""
    normals = np.array(mesh.vertex_normals)
    if rounds <= 0:
        return normals
    edges = mesh.edges_unique
    for _ in range(rounds):
        summed = normals.copy()
        np.add.at(summed, edges[:, 0], normals[edges[:, 1]])
        np.add.at(summed, edges[:, 1], normals[edges[:, 0]])
        normals = summed / np.linalg.norm(summed, axis=1, keepdims=True)
    return normals


@repair("hollow")
def hollow(mesh, cut_z: float, wall: float, smooth: int = 2):
    """See the module docstring: every vertex below the cut gets a twin ``wall`` inside it
    along its (``smooth``-times averaged) normal; the twins make the inner surface, and
    each edge of the cut's loop is joined to its twin's by a quad of the rim."""
    import trimesh

    if not mesh.is_watertight:
        raise UserError("hollow: the mesh is not closed (repair it first: largest_component)")
    if not 0.0 < wall < 0.02:
        raise UserError(f"hollow: wall must be a thickness in (0, 0.02) m, got {wall}")
    base = float(mesh.vertices[:, 2].min())
    height = float(mesh.vertices[:, 2].max()) - base
    if not 2 * wall < cut_z < height:
        raise UserError(f"hollow: cut_z must lie between the base and the top (0-{height:.4f})")
    cut = base + cut_z
    v, f, *_ = trimesh.intersections.slice_faces_plane(
        mesh.vertices,
        mesh.faces,
        plane_normal=np.array([0.0, 0.0, -1.0]),
        plane_origin=np.array([0.0, 0.0, cut]),
    )
    body = trimesh.Trimesh(v, f, process=True)
    v, f = body.vertices, body.faces
    rim = _boundary(f)
    if len(rim) == 0:
        raise UserError("hollow: the cut leaves no opening")
    inner = v - wall * _smoothed_normals(body, smooth)
    inner[np.unique(rim), 2] = cut  # the rim is flat
    n = len(v)
    a, b = rim[:, 0], rim[:, 1]
    faces = np.concatenate(
        [f, f[:, ::-1] + n, np.stack([b, a, a + n], 1), np.stack([b, a + n, b + n], 1)]
    )
    out = trimesh.Trimesh(np.concatenate([v, inner]), faces, process=True)
    if not out.is_watertight or out.volume <= 0:
        raise UserError("hollow: the hollowed mesh is not closed (a smaller wall may help)")
    return out


REPAIRS_FORMAT = 1
"""The repairs' code version, part of ``repaired_identity``: bump it when a repair's code
changes what it makes (then ``acfbt assets build`` the repaired assets again);
tests/tasks/test_ycb_assets.py keeps a hash of the code to remind you."""


def repaired_identity(source_sha256: str, repairs: list[dict]) -> str:
    """What a repaired mesh is made from, as a SHA-256: its source's hash, its repairs and
    ``REPAIRS_FORMAT``."""
    text = json.dumps(
        {"source": source_sha256, "repairs": repairs, "format": REPAIRS_FORMAT}, sort_keys=True
    )
    return hashlib.sha256(text.encode()).hexdigest()


def _write_atomically(path: Path, write: Callable[[Path], None]) -> None:
    """``write(tmp)`` to a file of its own beside ``path``, then moved onto it: processes
    making the same file at once each write their own and the last one's stays."""
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-", suffix=path.suffix)
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def repaired_mesh(source: Path, source_sha256: str, repairs: list[dict]) -> Path:
    """The mesh ``source`` after ``repairs`` (each ``{name: {params}}``), written once to
    ``cache_root()/ycb/<key>.stl`` with what it was made from beside it (made again where
    that record is missing or does not match the file)."""
    import trimesh

    from acfbt.tasks.objects.decompose import (
        cache_root,
        file_sha256,
        provenance_path,
        recorded_identity,
    )

    for step in repairs:
        if not isinstance(step, dict) or len(step) != 1 or next(iter(step)) not in REPAIRS:
            raise UserError(
                f"{source.name}: unknown repair {step!r}; repairs: {', '.join(sorted(REPAIRS))}"
            )
    identity = repaired_identity(source_sha256, repairs)
    out = cache_root() / "ycb" / f"{source.stem}-{identity[:24]}.stl"
    if out.is_file() and recorded_identity(out) == identity:
        return out
    mesh = trimesh.load(source, force="mesh")  # merges the STL's per-face vertices
    for step in repairs:
        ((name, params),) = step.items()
        mesh = REPAIRS[name](mesh, **(params or {}))
    out.parent.mkdir(parents=True, exist_ok=True)
    _write_atomically(out, lambda tmp: mesh.export(tmp, file_type="stl"))
    record = {
        "source": source_sha256,
        "repairs": repairs,
        "format": REPAIRS_FORMAT,
        "identity": identity,
        "mesh_sha256": file_sha256(out),
    }
    text = json.dumps(record, indent=2) + "\n"
    _write_atomically(provenance_path(out), lambda tmp: tmp.write_text(text))
    return out
