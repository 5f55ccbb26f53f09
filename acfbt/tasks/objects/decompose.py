"""Convex decomposition of a mesh file with coacd, cached per file and parameters.

A movable object needs convex collision shapes (PhysX does not simulate a non-convex mesh
on a dynamic body); coacd cuts the mesh into convex hulls. It runs here through its Python
API in a child process (``sys.executable -c``) rather than through SAPIEN's
``decomposition="coacd"``, whose spawn process silently yields no shapes in a script without
an ``if __name__ == "__main__":`` guard. The child also isolates a coacd crash and keeps its
log off our output.

The result is cached under ``cache_root()/meshes/<key>/`` where ``key`` is the SHA-256 of
the mesh file's bytes (a repaired scan's: what it was made from, ``mesh_identity``)
and the parameters: a copy of the mesh (``source.<ext>``), the hulls
(``hull_000.obj`` ...) in the mesh's own units and frame, and ``decomposition.json`` with
the parameters, the source hash, each hull's volume and the coacd wall time. A second call
with the same mesh and parameters reads the cache and runs nothing.

Parameters (the sidecar's ``collision:`` key, ``CollisionParams``): ``threshold`` is
coacd's concavity limit, relative to the mesh size, and trades cavities against time. 0.05
pushes thin parts into 1-1.5 mm walls and can close a cavity whose wall is thin relative to
the object; 0.02 with no hull limit keeps them open but is slow on a large mesh (YCB mug,
16k faces: 229 hulls, 161 s). A mesh that is not manifold (open, or with intersecting
components) is first voxel-remeshed by coacd at ``preprocess_resolution``, which makes
many more triangles and costs several times the time.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import ClassVar

from acfbt.errors import UserError

CACHE_FORMAT = 1
"""Bumped when the cache folder's layout or the worker changes: old entries are ignored."""


@dataclass(frozen=True)
class CollisionParams:
    """coacd's settings for one object (the sidecar's ``collision:`` mapping).

    The defaults are coacd's own. Measured on ``examples/meshes/jug.obj`` (620 faces, 5 mm
    wall, 2 shared cores), counting hulls, coacd time, and the share of points sampled in
    the cavity / in the handle gap that fall inside a hull:

    - threshold 0.05 (default): 19 hulls, 7 s, cavity 0 %, gap 0 %;
    - 0.05 with mcts_iterations 60, resolution 1000: 22 hulls, 4.6 s, gap 0.5 %;
    - 0.1: 12 hulls, 5 s, cavity 2.5 % (a hull starts to fill the cup);
    - 0.03: 28 hulls, 10 s; 0.02: 41 hulls, 11 s (both 0 %, 0 %: tighter walls, more
      shapes to simulate, no gain on this wall).
    """

    threshold: float = 0.05
    max_convex_hull: int = -1
    preprocess_mode: str = "auto"
    preprocess_resolution: int = 50
    resolution: int = 2000
    mcts_iterations: int = 150
    mcts_nodes: int = 20
    mcts_max_depth: int = 3
    seed: int = 0

    FIELDS: ClassVar[dict[str, tuple]] = {
        "threshold": (float, lambda v: 0.0 < v <= 1.0, "in (0, 1]"),
        "max_convex_hull": (int, lambda v: v == -1 or v >= 1, "-1 (no limit) or >= 1"),
        "preprocess_mode": (str, None, ("auto", "on", "off")),
        "preprocess_resolution": (int, lambda v: 10 <= v <= 200, "in 10..200"),
        "resolution": (int, lambda v: 100 <= v <= 20000, "in 100..20000"),
        "mcts_iterations": (int, lambda v: 1 <= v <= 1000, "in 1..1000"),
        "mcts_nodes": (int, lambda v: 1 <= v <= 100, "in 1..100"),
        "mcts_max_depth": (int, lambda v: 1 <= v <= 10, "in 1..10"),
        "seed": (int, lambda v: v >= 0, ">= 0"),
    }
    """Per key: its type, a range check and the hint for an error (the allowed strings)."""

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


@dataclass(frozen=True)
class Decomposition:
    """Cached convex hulls of one mesh file, in the file's own units and frame."""

    folder: Path
    hulls: tuple[Path, ...]
    volumes: tuple[float, ...]  # per hull, in (mesh units)^3
    source_sha256: str
    params: CollisionParams
    seconds: float  # coacd's wall time when the entry was made
    cached: bool  # whether this call found the entry instead of running coacd


def cache_root() -> Path:
    """``$ACFBT_CACHE``, else ``$XDG_CACHE_HOME/acfbt``, else ``~/.cache/acfbt``."""
    if os.environ.get("ACFBT_CACHE"):
        return Path(os.environ["ACFBT_CACHE"])
    if os.environ.get("XDG_CACHE_HOME"):
        return Path(os.environ["XDG_CACHE_HOME"]) / "acfbt"
    return Path.home() / ".cache" / "acfbt"


def file_sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


PROVENANCE_SUFFIX = ".repairs.json"
"""Beside a repaired mesh (``repairs.repaired_mesh``): its source's hash, the repairs,
their ``repaired_identity`` and the repaired file's own hash (a record that does not
match its file is not trusted)."""


def provenance_path(mesh: Path) -> Path:
    """Where ``repairs.repaired_mesh`` records what ``mesh`` was made from."""
    return mesh.with_name(mesh.name + PROVENANCE_SUFFIX)


def recorded_identity(mesh: Path) -> str | None:
    """``repairs.repaired_identity`` of ``mesh`` as its record says, where the record is
    there and names the file's present bytes; else None."""
    try:
        record = json.loads(provenance_path(mesh).read_text())
        if record["mesh_sha256"] == file_sha256(mesh):
            return str(record["identity"])
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return None


def mesh_identity(mesh: str | Path) -> str:
    """The SHA-256 that names ``mesh`` for its convex parts: ``repairs.repaired_identity``
    for a mesh ``repairs.repaired_mesh`` wrote (and nothing changed since: its bytes differ
    between CPUs), else the file's bytes'."""
    return recorded_identity(Path(mesh)) or file_sha256(mesh)


def cache_key(source_sha256: str, params: CollisionParams) -> str:
    """The cache folder's name: SHA-256 of the file's hash, the parameters and the format."""
    text = json.dumps(
        {"source": source_sha256, "params": params.as_dict(), "format": CACHE_FORMAT},
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()


_WORKER = r"""
import json, sys, time
from pathlib import Path
import numpy as np
import trimesh
import coacd

source, out, params = Path(sys.argv[1]), Path(sys.argv[2]), json.loads(sys.argv[3])
RESULT = sys.argv[4]
mesh = trimesh.load(source, force="mesh", process=True)
if len(getattr(mesh, "faces", ())) == 0:  # a vertex-only file loads as a point cloud
    print("the mesh has no faces", file=sys.stderr)
    sys.exit(3)
coacd.set_log_level("error")
start = time.perf_counter()
parts = coacd.run_coacd(coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)), **params)
seconds = time.perf_counter() - start
hulls, volumes = [], []
for vertices, faces in parts:
    try:
        hull = trimesh.Trimesh(vertices, faces).convex_hull
    except Exception:  # fewer than 4 independent points: no volume, PhysX cannot cook it
        continue
    if len(hull.faces) < 4 or not hull.volume > 0:
        continue
    name = f"hull_{len(hulls):03d}.obj"
    (out / name).write_text(trimesh.exchange.obj.export_obj(hull, include_normals=False))
    hulls.append(name)
    volumes.append(float(hull.volume))
print(RESULT + json.dumps({"hulls": hulls, "volumes": volumes, "seconds": seconds, "raw": len(parts)}))
"""


_RESULT = "ACFBT-DECOMPOSITION "
"""Marks the worker's result line among anything coacd prints."""


def _worker_result(stdout: str) -> dict | None:
    """The worker's result (the last marked line), or ``None``."""
    for line in reversed((stdout or "").splitlines()):
        if line.startswith(_RESULT):
            try:
                return json.loads(line[len(_RESULT) :])
            except ValueError:
                return None
    return None


def _run_worker(args: list[str], timeout: float) -> subprocess.CompletedProcess:
    """Run the coacd child process (tests replace this to prove a cache hit runs nothing)."""
    return subprocess.run(
        [sys.executable, "-c", _WORKER, *args], capture_output=True, text=True, timeout=timeout
    )


def decompose(
    mesh: str | Path,
    params: CollisionParams | None = None,
    timeout: float = 1800.0,
    committed: str | Path | None = None,
) -> Decomposition:
    """The convex hulls of ``mesh`` (from the cache, else from a coacd run that fills it).

    ``committed``: a folder of hulls shipped with an asset (the layout of a cache entry,
    without the source copy); they are used when made from this mesh and these parameters,
    and coacd never runs for such an object.

    ``UserError`` naming the file when it cannot be read, coacd fails or times out, no hull
    with a volume comes out (an object without collision falls through the table), or the
    committed hulls are missing or stale.
    """
    params = params or CollisionParams()
    path = Path(mesh)
    try:
        sha = mesh_identity(path)
    except OSError as exc:
        raise UserError(f"{path}: cannot read mesh file: {exc.strerror or exc}") from None
    if committed is not None:
        entry, why = _entry(Path(committed), sha, params)
        if entry is None:
            raise UserError(
                f"{committed}: the committed convex parts {why}; make them again with "
                "`acfbt assets build`"
            )
        return entry
    folder = cache_root() / "meshes" / cache_key(sha, params)
    found, _ = _entry(folder, sha, params)
    if found is not None:
        return found
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{folder.name[:16]}-", dir=folder.parent))
    try:
        source = work / f"source{path.suffix.lower()}"
        shutil.copyfile(path, source)
        start = time.perf_counter()
        try:
            args = [str(source), str(work), json.dumps(params.as_dict()), _RESULT]
            res = _run_worker(args, timeout)
        except subprocess.TimeoutExpired:
            raise UserError(
                f"{path}: convex decomposition took over {timeout:.0f} s; raise the sidecar's "
                "collision threshold or simplify the mesh"
            ) from None
        if res.returncode != 0:
            why = (res.stderr or "").strip().splitlines()[-1:] or [f"exit {res.returncode}"]
            raise UserError(f"{path}: convex decomposition (coacd) failed: {why[0]}")
        result = _worker_result(res.stdout)
        if result is None:
            raise UserError(f"{path}: convex decomposition (coacd) gave no readable result")
        if not result["hulls"]:
            raise UserError(
                f"{path}: convex decomposition gave no hull with a volume "
                f"({result['raw']} degenerate parts); the object would have no collision"
            )
        record = {
            "format": CACHE_FORMAT,
            "source": path.name,
            "source_sha256": sha,
            "params": params.as_dict(),
            "hulls": result["hulls"],
            "volumes": result["volumes"],
            "seconds": result["seconds"],
            "wall_s": time.perf_counter() - start,
        }
        (work / "decomposition.json").write_text(json.dumps(record, indent=2) + "\n")
        try:
            os.replace(work, folder)
        except OSError:  # another process filled the entry first: use theirs
            pass
    finally:
        if work.exists():
            shutil.rmtree(work, ignore_errors=True)
    entry, _ = _entry(folder, sha, params)
    if entry is None:
        raise UserError(f"{path}: the decomposition cache entry {folder} is unreadable")
    return Decomposition(**{**entry.__dict__, "cached": False})


def _entry(folder: Path, sha: str, params: CollisionParams) -> tuple[Decomposition | None, str]:
    """The entry in ``folder`` when complete and made from this mesh and params (and ""),
    else None and why not (the tail of a sentence about the convex parts)."""
    try:
        record = json.loads((folder / "decomposition.json").read_text())
    except (OSError, ValueError):
        return None, "are missing"
    if record.get("source_sha256") != sha:
        return None, "were made from another mesh (or other repairs of it)"
    if record.get("params") != params.as_dict():
        return None, "were made with other collision settings"
    hulls = tuple(folder / name for name in record.get("hulls", ()))
    if record.get("format") != CACHE_FORMAT or not hulls or not all(h.is_file() for h in hulls):
        return None, "are incomplete (a hull file is missing, or the format is an old one)"
    entry = Decomposition(
        folder, hulls, tuple(record["volumes"]), sha, params, float(record["seconds"]), True
    )
    return entry, ""
