"""A tiny synthetic stand-in for the simulated world: primitive objects splatted into RGB-D.

``SyntheticSceneEnv`` mimics the interface the dataset generator and the oracle expect
(``reset``, ``unwrapped``, ``observe()``, ``ground_truth_parts()``, ``ground_truth_acfs()``,
``randomize_appearance(rng)``), so storage, training, inference and metrics are testable
without the simulator. Objects are point-sampled surfaces (cylinders, arcs, sticks,
discs) on a table plane, rendered with a z-buffer by two cameras.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.observation import CameraFrame, PartLabel

CATEGORIES = ("mug", "bottle", "bowl", "spoon", "spatula", "hammer")


@dataclass
class _Part:
    part: str
    points: np.ndarray  # (N, 3) world surface samples
    keypoint: np.ndarray
    endpoints: np.ndarray  # (2, 3) tail, head
    linked: str | None


@dataclass
class _Object:
    object_id: str
    category: str
    parts: list[_Part]
    extra: np.ndarray  # (M, 3) non-part surface (e.g. hammer head)
    colour: np.ndarray


def look_at(eye, target) -> np.ndarray:
    """cam2world of an OpenCV camera (x right, y down, z forward) at ``eye`` looking at ``target``."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, :3] = np.stack([x, y, z], axis=1)
    m[:3, 3] = eye
    return m


def _cylinder(rng, centre, radius, height, spacing):
    n = int(2 * np.pi * radius * height / spacing**2) + 50
    th, z = rng.uniform(0, 2 * np.pi, n), rng.uniform(0, height, n)
    side = np.stack([centre[0] + radius * np.cos(th), centre[1] + radius * np.sin(th), z], 1)
    m = int(np.pi * radius**2 / spacing**2) + 20
    rr, tt = radius * np.sqrt(rng.uniform(0, 1, m)), rng.uniform(0, 2 * np.pi, m)
    top = np.stack(
        [centre[0] + rr * np.cos(tt), centre[1] + rr * np.sin(tt), np.full(m, height * 0.85)], 1
    )
    return np.concatenate([side, top])


def _stick(rng, start, direction, length, width, height, spacing):
    side = np.cross(direction, [0, 0, 1.0])
    n = int(length * (2 * width + 2 * height) / spacing**2) + 50
    s = rng.uniform(0, length, n)
    a, b = rng.uniform(-width / 2, width / 2, n), rng.uniform(0, height, n)
    face = rng.integers(0, 2, n)
    b = np.where(face == 0, height, b)
    a = np.where(face == 1, np.sign(a) * width / 2, a)
    return start + s[:, None] * direction + a[:, None] * side + b[:, None] * np.array([0, 0, 1.0])


def _disc(rng, centre, radius, depth, spacing):
    m = int(np.pi * radius**2 / spacing**2) + 30
    rr, tt = radius * np.sqrt(rng.uniform(0, 1, m)), rng.uniform(0, 2 * np.pi, m)
    z = centre[2] + depth * (rr / radius) ** 2
    return np.stack([centre[0] + rr * np.cos(tt), centre[1] + rr * np.sin(tt), z], 1)


def make_object(
    rng: np.random.Generator, category: str, object_id: str, xy, yaw: float, spacing: float = 0.002
) -> _Object:
    """One primitive object of ``category`` standing/lying on the table at ``xy``."""
    x, y = float(xy[0]), float(xy[1])
    up = np.array([0, 0, 1.0])
    d = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    parts: list[_Part] = []
    extra = np.zeros((0, 3))
    if category in ("mug", "bottle", "bowl"):
        r, h = {
            "mug": (rng.uniform(0.035, 0.045), rng.uniform(0.08, 0.1)),
            "bottle": (rng.uniform(0.028, 0.035), rng.uniform(0.17, 0.22)),
            "bowl": (rng.uniform(0.06, 0.075), rng.uniform(0.045, 0.06)),
        }[category]
        base = np.array([x, y, 0.0])
        parts.append(
            _Part(
                "container",
                _cylinder(rng, base, r, h, spacing),
                base + up * h / 2,
                np.stack([base, base + up * h]),
                "handle" if category == "mug" else None,
            )
        )
        if category == "mug":
            ring = 0.025
            n = 1500
            phi = rng.uniform(-np.pi / 2, np.pi / 2, n)
            tube_a, tube_b = rng.uniform(0, 2 * np.pi, n), 0.007
            centre = base + up * h / 2 + d * r
            spine = centre + ring * (np.cos(phi)[:, None] * d + np.sin(phi)[:, None] * up)
            tangent_side = np.cross(d, up)
            radial = np.cos(phi)[:, None] * d + np.sin(phi)[:, None] * up
            pts = spine + tube_b * (
                np.cos(tube_a)[:, None] * radial + np.sin(tube_a)[:, None] * tangent_side
            )
            kp = centre + d * ring
            parts.append(_Part("handle", pts, kp, np.stack([kp, centre]), "container"))
    else:
        length = rng.uniform(0.1, 0.14) if category != "hammer" else rng.uniform(0.14, 0.18)
        tail = np.array([x, y, 0.0]) - d * length / 2
        head = tail + d * length
        stick = _stick(rng, tail, d, length, 0.014, 0.012, spacing)
        parts.append(
            _Part(
                "stir",
                stick,
                (tail + head) / 2 + up * 0.006,
                np.stack([tail + up * 0.006, head + up * 0.006]),
                "scoop" if category != "hammer" else None,
            )
        )
        if category in ("spoon", "spatula"):
            rad = 0.022 if category == "spoon" else 0.026
            c = head + d * rad + up * 0.004
            pts = _disc(rng, c, rad, 0.012 if category == "spoon" else 0.0, spacing)
            kp = c + up * (0.004 if category == "spoon" else 0.0)
            parts.append(_Part("scoop", pts, kp, np.stack([kp, kp + up * 0.03]), "stir"))
        else:
            extra = _stick(
                rng, head - np.cross(d, up) * 0.04, np.cross(d, up), 0.08, 0.03, 0.03, spacing
            )
    colour = rng.uniform(40, 230, 3)
    return _Object(object_id, category, parts, extra, colour)


class SyntheticSceneEnv:
    """A gym-like synthetic table scene with two RGB-D cameras ("left", "right")."""

    def __init__(
        self,
        num_objects: int = 3,
        width: int = 128,
        height: int = 96,
        clutter: str = "uncluttered",
        split: str = "train",
        categories: tuple[str, ...] = CATEGORIES,
    ) -> None:
        self.num_objects, self.width, self.height = num_objects, width, height
        self.clutter, self.split, self.categories = clutter, split, categories
        self.objects: list[_Object] = []
        self.cameras: dict[str, np.ndarray] = {}
        self._rng = np.random.default_rng(0)
        self.table_colour = np.array([150.0, 130.0, 110.0])

    @property
    def unwrapped(self) -> SyntheticSceneEnv:
        return self

    def reset(self, seed: int | None = None, options=None):
        rng = self._rng = np.random.default_rng(seed)
        n = self.num_objects + (2 if self.clutter == "cluttered" else 0)
        placed: list[np.ndarray] = []
        self.objects = []
        for i in range(n):
            for _ in range(100):
                xy = rng.uniform(-0.2, 0.2, 2)
                if all(np.linalg.norm(xy - p) > 0.16 for p in placed):
                    break
            placed.append(xy)
            cat = self.categories[int(rng.integers(len(self.categories)))]
            self.objects.append(
                make_object(rng, cat, f"obj_{i}", xy, float(rng.uniform(0, 2 * np.pi)))
            )
        self.cameras = {}
        for name, yaw in (("left", 0.3), ("right", -0.3)):
            yaw = yaw + rng.uniform(-0.05, 0.05)
            eye = np.array([0.5 * np.cos(yaw), 0.5 * np.sin(yaw), 0.42])
            self.cameras[name] = look_at(eye, [0.0, 0.0, 0.04])
        return {}, {}

    def randomize_appearance(self, rng: np.random.Generator, appearance: str = "plain") -> None:
        """Object and table colours: ``plain`` from a middle range, ``randomized`` from the
        whole range (blacks and whites included)."""
        low, high = (40, 230) if appearance == "plain" else (0, 255)
        for o in self.objects:
            o.colour = rng.uniform(low, high, 3)
        self.table_colour = rng.uniform(60, 200, 3)

    def intrinsics(self) -> np.ndarray:
        f = 0.9 * self.width
        return np.array([[f, 0, self.width / 2 - 0.5], [0, f, self.height / 2 - 0.5], [0, 0, 1.0]])

    def observe(self) -> dict[str, CameraFrame]:
        return {name: self._render(name, c2w) for name, c2w in self.cameras.items()}

    def _render(self, name: str, c2w: np.ndarray) -> CameraFrame:
        w, h, k = self.width, self.height, self.intrinsics()
        u, v = np.meshgrid(np.arange(w), np.arange(h))
        rays = np.stack(
            [(u - k[0, 2]) / k[0, 0], (v - k[1, 2]) / k[1, 1], np.ones_like(u, float)], -1
        )
        rw = rays @ c2w[:3, :3].T
        t = -c2w[2, 3] / np.where(np.abs(rw[..., 2]) > 1e-9, rw[..., 2], -1e-9)
        depth = np.where((t > 0) & (t < 5.0), t, 0.0).astype(
            np.float32
        )  # z of rays is 1: t is the depth
        rgb = np.broadcast_to(self.table_colour, (h, w, 3)).astype(np.float32).copy()
        part_seg, object_seg = np.zeros((h, w), np.int32), np.zeros((h, w), np.int32)
        pts, pid, oid, col = [], [], [], []
        part_labels, object_labels = {}, {}
        for oi, o in enumerate(self.objects, start=1):
            object_labels[oi] = o.object_id
            for pi, p in enumerate(o.parts):
                sid = oi * 8 + pi + 1
                part_labels[sid] = PartLabel(o.object_id, o.category, p.part)
                pts.append(p.points)
                pid.append(np.full(len(p.points), sid))
                oid.append(np.full(len(p.points), oi))
                col.append(np.tile(o.colour * (1.0 - 0.25 * pi), (len(p.points), 1)))
            if len(o.extra):
                pts.append(o.extra)
                pid.append(np.zeros(len(o.extra), int))
                oid.append(np.full(len(o.extra), oi))
                col.append(np.tile(o.colour * 0.5, (len(o.extra), 1)))
        if pts:
            P = np.concatenate(pts)
            w2c = np.linalg.inv(c2w)
            pc = P @ w2c[:3, :3].T + w2c[:3, 3]
            z = pc[:, 2]
            uu = np.round(pc[:, 0] / z * k[0, 0] + k[0, 2]).astype(int)
            vv = np.round(pc[:, 1] / z * k[1, 1] + k[1, 2]).astype(int)
            ok = (z > 0.05) & (uu >= 0) & (uu < w) & (vv >= 0) & (vv < h)
            uu, vv, z = uu[ok], vv[ok], z[ok]
            pid_a, oid_a, col_a = (
                np.concatenate(pid)[ok],
                np.concatenate(oid)[ok],
                np.concatenate(col)[ok],
            )
            flat = vv * w + uu
            order = np.lexsort((z, flat))
            flat_s = flat[order]
            first = order[np.r_[True, flat_s[1:] != flat_s[:-1]]]
            fu, fv, fz = uu[first], vv[first], z[first]
            closer = (fz < depth[fv, fu]) | (depth[fv, fu] <= 0)
            first, fu, fv, fz = first[closer], fu[closer], fv[closer], fz[closer]
            depth[fv, fu] = fz
            part_seg[fv, fu] = pid_a[first]
            object_seg[fv, fu] = oid_a[first]
            rgb[fv, fu] = col_a[first]
        rgb = np.clip(rgb + self._rng.normal(0, 4, rgb.shape), 0, 255).astype(np.uint8)
        return CameraFrame(
            name=name,
            rgb=rgb,
            depth=depth,
            part_seg=part_seg,
            object_seg=object_seg,
            intrinsics=k,
            cam2world=c2w,
            part_labels=part_labels,
            object_labels=object_labels,
        )

    def ground_truth_parts(self) -> list[dict]:
        out = []
        for o in self.objects:
            names = {p.part for p in o.parts}
            for p in o.parts:
                axis = p.endpoints[1] - p.endpoints[0]
                out.append(
                    {
                        "object_id": o.object_id,
                        "category": o.category,
                        "part": p.part,
                        "keypoint": p.keypoint.tolist(),
                        "endpoints": p.endpoints.tolist(),
                        "axis": (axis / np.linalg.norm(axis)).tolist(),
                        "linked_object_part": p.linked if p.linked in names else None,
                    }
                )
        return out

    def ground_truth_acfs(self) -> list[ObjectACFs]:
        objs: dict[str, dict] = {}
        cats: dict[str, str] = {}
        for d in self.ground_truth_parts():
            objs.setdefault(d["object_id"], {})[d["part"]] = ACF(
                d["part"], d["keypoint"], d["axis"]
            )
            cats[d["object_id"]] = d["category"]
        return [ObjectACFs(k, cats[k], v) for k, v in objs.items()]


def synthetic_env(**kwargs) -> SyntheticSceneEnv:
    """A picklable env factory for ``generate_dataset(env_factory=...)`` (small 64x48 frames)."""
    return SyntheticSceneEnv(**{"width": 64, "height": 48, **kwargs})
