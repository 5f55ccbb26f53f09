"""Write ``jug.obj`` beside this script: a mug-like jug with an open cup and a handle loop.

The cup is a revolved profile (a real wall and bottom, open at the top); the handle is a
rectangular bar swept along a rounded "C" on the +x side whose ends stop 0.5 mm short of
the wall. Both are closed surfaces that do not intersect, so the mesh passes coacd's
manifold check as it is (a handle sunk into the wall sent coacd into a voxel remesh of
100k triangles: 51 s instead of 7 s; joining them needs a boolean union, i.e. another
package).
Units: metres, z up, base at z = 0.

Sizes (see ``jug.acf.yaml`` for the frames that follow from them):
- cup: outer radius 40 mm, height 100 mm, wall 5 mm, bottom 8 mm;
- handle: bar 12 mm thick (x) by 16 mm wide (y) and 58 mm tall, 30 mm clear of the body,
  so the Panda hand (80 mm stroke) closes across the bar with room for the inner finger.

Run: ``python examples/meshes/make_jug.py`` (deterministic; rewrites ``jug.obj``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

RADIUS = 0.040
HEIGHT = 0.100
WALL = 0.005
BOTTOM = 0.008
SECTIONS = 64

HANDLE_GAP = 0.030  # body outer surface -> inner face of the bar
HANDLE_THICKNESS = 0.012  # along x, what the fingers close across
HANDLE_WIDTH = 0.016  # along y
HANDLE_SPAN = 0.058  # outer height of the loop
HANDLE_Z = 0.055  # centre height of the loop
CORNER = 0.008  # centreline bend radius of the loop's corners
CLEARANCE = 0.0005  # the handle ends stop this short of the wall (see the docstring)


def cup() -> trimesh.Trimesh:
    """The open cup: the (r, z) profile outer base -> outer rim -> inner rim -> inner floor."""
    r_in = RADIUS - WALL
    profile = np.array(
        [
            [0.0, 0.0],
            [RADIUS, 0.0],
            [RADIUS, HEIGHT],
            [r_in, HEIGHT],
            [r_in, BOTTOM],
            [0.0, BOTTOM],
        ]
    )
    return trimesh.creation.revolve(profile, sections=SECTIONS)


def _handle_path(points_per_corner: int = 6) -> np.ndarray:
    """Centreline of the loop in the xz plane: out from the wall, up the bar, back in."""
    x_in = RADIUS + CLEARANCE
    x_bar = RADIUS + HANDLE_GAP + HANDLE_THICKNESS / 2
    z_lo = HANDLE_Z - HANDLE_SPAN / 2 + HANDLE_THICKNESS / 2
    z_hi = HANDLE_Z + HANDLE_SPAN / 2 - HANDLE_THICKNESS / 2
    path = [[x_in, z_lo]]
    for centre, start in (
        ((x_bar - CORNER, z_lo + CORNER), -np.pi / 2),
        ((x_bar - CORNER, z_hi - CORNER), 0.0),
    ):
        for a in np.linspace(start, start + np.pi / 2, points_per_corner):
            path.append([centre[0] + CORNER * np.cos(a), centre[1] + CORNER * np.sin(a)])
    path.append([x_in, z_hi])
    return np.array(path)


def handle() -> trimesh.Trimesh:
    """A rectangular section (thickness in the loop's plane, width along y) swept along the
    path, with mitred joints and capped ends: a closed surface."""
    path = _handle_path()
    tangents = np.gradient(path, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    normals = np.stack([tangents[:, 1], -tangents[:, 0]], axis=1)  # in-plane, outward of the loop
    # a mitre keeps the section's thickness constant through each bend
    seg = np.diff(path, axis=0)
    seg /= np.linalg.norm(seg, axis=1, keepdims=True)
    seg_normals = np.stack([seg[:, 1], -seg[:, 0]], axis=1)
    for i in range(1, len(path) - 1):
        cos = float(np.dot(normals[i], seg_normals[i]))
        normals[i] /= max(cos, 0.5)
    h, w = HANDLE_THICKNESS / 2, HANDLE_WIDTH / 2
    corners = [(-h, -w), (h, -w), (h, w), (-h, w)]
    vertices = []
    for p, n in zip(path, normals):
        for dn, dy in corners:
            xz = p + dn * n
            vertices.append([xz[0], dy, xz[1]])
    vertices = np.array(vertices)
    faces = []
    for i in range(len(path) - 1):
        a, b = 4 * i, 4 * (i + 1)
        for k in range(4):
            k1 = (k + 1) % 4
            faces += [[a + k, b + k, b + k1], [a + k, b + k1, a + k1]]
    last = 4 * (len(path) - 1)
    faces += [[0, 2, 1], [0, 3, 2], [last, last + 1, last + 2], [last, last + 2, last + 3]]
    mesh = trimesh.Trimesh(vertices, np.array(faces), process=True)
    trimesh.repair.fix_normals(mesh)
    return mesh


def jug() -> trimesh.Trimesh:
    """Cup and handle as one mesh (two closed components)."""
    return trimesh.util.concatenate([cup(), handle()])


def main() -> None:
    out = Path(__file__).with_name("jug.obj")
    mesh = jug()
    out.write_text(trimesh.exchange.obj.export_obj(mesh, include_normals=False, digits=6))
    print(f"{out}: {len(mesh.faces)} faces, bounds {mesh.bounds.round(4).tolist()}")


if __name__ == "__main__":
    main()
