"""ACF sidecar files: the ground-truth Affordance Coordinate Frames of an object built from a
mesh file, with its units, placement, mass and collision settings.

A sidecar sits beside its mesh (``jug.obj`` + ``jug.acf.yaml``). Every mistake comes back as
a located error ``FILE:LINE:COL: message`` (all of them at once, with a hint), never as a
traceback. The format::

    units: m                 # m | cm | mm: the units of the mesh file's coordinates
    category: mug            # bottle | bowl | mug | spoon | spatula | hammer
    transform:               # optional: mesh frame -> object frame, applied before all else
      rotate_deg: [0, 0, 0]  # extrinsic x, then y, then z rotation, degrees (default none)
      translate: [0, 0, 0]   # after the rotation, in the mesh's units; default: centre
                             # the xy bounds on the origin and rest the lowest point on z = 0
    mass: 0.35               # kg; the density follows from the collision hulls' volume
    friction: 1.0            # optional (default 1.0): used when the scene sets no material
    collision:               # optional: coacd settings (acfbt.tasks.objects.decompose)
      threshold: 0.05        # concavity; lower keeps thin walls and cavities open, slower
      max_convex_hull: -1    # -1: no limit
    parts:                   # object frame (after the transform), metres
      container:             # one entry per part of the category, no other
        keypoint: [0, 0, 0.05]
        axis: [[0, 0, 0.0], [0, 0, 0.1]]    # endpoints e1 -> e2, distinct
        faces: rest          # which mesh faces are this part (see below)
        cavity: {floor_z: 0.008, rim_z: 0.1, radius_bottom: 0.035, radius_top: 0.035}
        # optional in cavity: aspect: 0.7 (an elliptical frustum: y radius / x radius)
      handle:
        keypoint: [0.076, 0, 0.055]
        axis: [[0.082, 0, 0.055], [0.04, 0, 0.055]]
        faces: {box: [[0.041, -0.02, 0.0], [0.1, 0.02, 0.1]]}
    linked: {handle: container, container: handle}   # optional; default: the paper's pairs

Part conventions (DESIGN.md): container keypoint at the centre of the container geometry,
axis bottom -> top; handle keypoint on the handle, axis from its outer side toward the
container; stir axis tail -> head; scoop keypoint at the concave surface's centre, axis its
upward normal. Which parts a category has follows the paper's Object-Part table
(``acfbt.core.vocabulary.OBJECT_PARTS``); the sidecar must name exactly those.

``faces`` selects the mesh faces of a part (for part colours and segmentation masks):
``{box: [[x0, y0, z0], [x1, y1, z1]]}`` takes the faces whose centroid lies in that
object-frame box; ``[[first, last], ...]`` takes index ranges, inclusive, 0-based, in the
order trimesh loads the file (file order for OBJ, STL, PLY); ``rest`` takes every face no
other part took (at most one part). Two parts may not claim the same face; faces nobody
claims render as ``body``.

``cavity`` (containers only) is the liquid volume in the object frame: particles are
spawned and counted in it: a frustum about the object's z axis, round, or with
``aspect`` (0-1, default 1) an ellipse whose y radius is that share of its x radius (put an
oval body's long side on x). ``cavity: closed`` says the container holds no liquid.

Checking the sidecar against its mesh (face ranges, selections that take nothing, the
resting height, keypoints far from the mesh) happens in ``acfbt.tasks.objects.mesh``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acfbt.core.located import TreeError, TreeValidationError, suggest
from acfbt.core.vocabulary import LINKED_PART, OBJECT_PARTS, Category, PartClass
from acfbt.core.yamlnodes import YamlLoadError, YNode, parse_yaml
from acfbt.tasks.objects.decompose import CollisionParams

UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
"""Metres per mesh unit."""

TOP_KEYS = (
    "units",
    "category",
    "transform",
    "mass",
    "friction",
    "collision",
    "parts",
    "linked",
)

REQUIRED_KEYS = {
    "units": "m, cm or mm",
    "category": "the object category",
    "mass": "kg",
    "parts": "the ACF of each part",
}
TRANSFORM_KEYS = ("rotate_deg", "translate")
PART_KEYS = ("keypoint", "axis", "faces", "cavity")
CAVITY_KEYS = ("floor_z", "rim_z", "radius_bottom", "radius_top")
CAVITY_OPTIONAL = ("aspect",)
PART_CLASSES = tuple(p.value for p in PartClass)
CATEGORIES = tuple(c.value for c in Category)
MAX_SIDECAR_BYTES = 1_000_000


@dataclass(frozen=True)
class FaceSelection:
    """Which faces of the mesh belong to a part: an object-frame ``box``, index ``ranges``,
    or the ``rest``. ``node`` locates the selection for errors found against the mesh."""

    kind: str  # "box" | "ranges" | "rest"
    box: tuple[np.ndarray, np.ndarray] | None = None
    ranges: tuple[tuple[int, int], ...] = ()
    range_nodes: tuple[YNode, ...] = field(default=(), compare=False, repr=False)
    node: YNode | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class CavitySpec:
    """A container's liquid volume in the object frame (metres)."""

    floor_z: float
    rim_z: float
    radius_bottom: float
    radius_top: float
    aspect: float = 1.0
    """y radius / x radius (1: round)."""


@dataclass
class PartSpec:
    """One part's ACF in the object frame: keypoint, axis endpoints e1 -> e2, its faces and
    (containers) its cavity; ``node`` is the part's entry in the sidecar."""

    name: str
    keypoint: np.ndarray
    endpoints: tuple[np.ndarray, np.ndarray]
    faces: FaceSelection
    cavity: CavitySpec | None = None
    node: YNode | None = field(default=None, repr=False)


@dataclass
class Sidecar:
    """A parsed, checked sidecar; ``root`` keeps the positions for later errors."""

    file: str
    units: str
    category: str
    rotate_deg: np.ndarray
    translate: np.ndarray | None
    mass: float
    friction: float
    parts: dict[str, PartSpec]
    linked: dict[str, str]
    collision: CollisionParams
    root: YNode = field(repr=False)

    @property
    def metres_per_unit(self) -> float:
        return UNITS[self.units]

    def node(self, *keys: str) -> YNode:
        """The node at ``keys`` (falling back to the deepest one that exists), for errors."""
        node = self.root
        for key in keys:
            if not node.is_map or key not in node.value:
                return node
            node = node.value[key]
        return node


def read_sidecar(path: str | Path) -> tuple[Sidecar | None, list[TreeError]]:
    """Parse and check a sidecar file: the sidecar (``None`` when it has errors) and every
    located error."""
    display = str(path)
    try:
        size = Path(path).stat().st_size
        if size > MAX_SIDECAR_BYTES:
            return None, [TreeError(display, 1, 1, f"sidecar too large: {size} bytes")]
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return None, [TreeError(display, 1, 1, "sidecar file not found")]
    except (OSError, UnicodeDecodeError) as exc:
        return None, [TreeError(display, 1, 1, f"cannot read sidecar file: {exc}")]
    try:
        root = parse_yaml(text, display)
    except YamlLoadError as exc:
        return None, list(exc.errors)
    parser = _Parser()
    sidecar = parser.sidecar(root, display)
    return (sidecar if not parser.errors else None), sorted(set(parser.errors))


def load_sidecar(path: str | Path) -> Sidecar:
    """The checked sidecar; ``TreeValidationError`` (a ``UserError``) with every error."""
    sidecar, errors = read_sidecar(path)
    if errors or sidecar is None:
        raise TreeValidationError(errors)
    return sidecar


class _Parser:
    """Reads the YAML nodes, collecting every error instead of stopping at the first."""

    def __init__(self) -> None:
        self.errors: list[TreeError] = []

    def fail(self, node: YNode, message: str) -> None:
        self.errors.append(node.error(message))

    # --- scalars and vectors -------------------------------------------------------------

    def number(self, node: YNode, what: str) -> float | None:
        value = node.value
        if isinstance(value, str):  # YAML 1.1 reads "1e-3" as a string
            try:
                value = float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(node, f"{what} must be a number, got {node.plain()!r}")
            return None
        if not math.isfinite(value):
            self.fail(node, f"{what} must be finite, got {value!r}")
            return None
        return float(value)

    def positive(self, node: YNode, what: str) -> float | None:
        value = self.number(node, what)
        if value is not None and value <= 0:
            self.fail(node, f"{what} must be > 0, got {value:g}")
            return None
        return value

    def integer(self, node: YNode, what: str) -> int | None:
        if isinstance(node.value, bool) or not isinstance(node.value, int):
            self.fail(node, f"{what} must be an integer, got {node.plain()!r}")
            return None
        return int(node.value)

    def vec3(self, node: YNode, what: str) -> np.ndarray | None:
        if not node.is_list or len(node.value) != 3:
            self.fail(node, f"{what} must be a list of 3 numbers [x, y, z], got {node.plain()!r}")
            return None
        values = [self.number(n, f"{what} coordinate") for n in node.value]
        if any(v is None for v in values):
            return None
        return np.array(values, dtype=float)

    def mapping(self, node: YNode, what: str, known: tuple[str, ...]) -> bool:
        """Whether ``node`` is a mapping; each unknown key is an error with a suggestion."""
        if not node.is_map:
            self.fail(node, f"{what} must be a mapping with keys {', '.join(known)}")
            return False
        for key in node.value:
            if key not in known:
                self.fail(
                    node.key_node(key),
                    f"unknown key {key!r} in {what}{suggest(key, known)} "
                    f"(known: {', '.join(known)})",
                )
        return True

    def choice(self, node: YNode, what: str, known: tuple[str, ...]) -> str | None:
        if not isinstance(node.value, str) or node.value not in known:
            self.fail(
                node,
                f"unknown {what} {node.plain()!r}{suggest(str(node.value), known)} "
                f"(expected one of: {', '.join(known)})",
            )
            return None
        return node.value

    # --- sections ------------------------------------------------------------------------

    def sidecar(self, root: YNode, display: str) -> Sidecar | None:
        if not self.mapping(root, "an ACF sidecar", TOP_KEYS):
            return None
        top = root.value
        for key, hint in REQUIRED_KEYS.items():
            if key not in top:
                self.fail(root, f"missing key {key!r} ({hint})")
        units = self.choice(top["units"], "units", tuple(UNITS)) if "units" in top else None
        category = (
            self.choice(top["category"], "category", CATEGORIES) if "category" in top else None
        )
        rotate, translate = np.zeros(3), None
        if "transform" in top and self.mapping(top["transform"], "transform", TRANSFORM_KEYS):
            t = top["transform"].value
            if "rotate_deg" in t:
                rotate = self.vec3(t["rotate_deg"], "rotate_deg")
            if "translate" in t:
                translate = self.vec3(t["translate"], "translate")
        mass = self.positive(top["mass"], "mass (kg)") if "mass" in top else None
        friction = self.positive(top["friction"], "friction") if "friction" in top else 1.0
        collision = self.collision(top["collision"]) if "collision" in top else CollisionParams()
        parts = self.parts(top["parts"], root.key_node("parts"), category) if "parts" in top else {}
        linked = self.linked(top["linked"], parts) if "linked" in top else _default_links(parts)
        if self.errors:
            return None
        return Sidecar(
            file=display,
            units=units,
            category=category,
            rotate_deg=rotate,
            translate=translate,
            mass=mass,
            friction=friction,
            parts=parts,
            linked=linked,
            collision=collision,
            root=root,
        )

    def collision(self, node: YNode) -> CollisionParams | None:
        fields = CollisionParams.FIELDS
        if not self.mapping(node, "collision", tuple(fields)):
            return None
        values: dict[str, object] = {}
        for key, value_node in node.value.items():
            if key not in fields:
                continue
            kind, check, hint = fields[key]
            if kind is str:
                value = self.choice(value_node, key, hint)
            elif kind is int:
                value = self.integer(value_node, key)
            else:
                value = self.number(value_node, key)
            if value is None:
                continue
            if kind is not str and not check(value):
                self.fail(value_node, f"{key} must be {hint}, got {value!r}")
                continue
            values[key] = value
        return CollisionParams(**values)

    def parts(self, node: YNode, key_node: YNode, category: str | None) -> dict[str, PartSpec]:
        if not node.is_map or not node.value:
            self.fail(node, "parts must be a mapping of part class -> {keypoint, axis, faces}")
            return {}
        allowed = [p.value for p in OBJECT_PARTS[Category(category)]] if category else None
        parts: dict[str, PartSpec] = {}
        for name, part_node in node.value.items():
            key = node.key_node(name)
            if name not in PART_CLASSES:
                self.fail(
                    key,
                    f"unknown part class {name!r}{suggest(name, PART_CLASSES)} "
                    f"(part classes: {', '.join(PART_CLASSES)})",
                )
                continue
            if allowed is not None and name not in allowed:
                self.fail(
                    key,
                    f"a {category} has no {name!r} part (a {category} has: {', '.join(allowed)})",
                )
                continue
            part = self.part(name, part_node)
            if part is not None:
                parts[name] = part
        if allowed is not None:
            for name in allowed:
                if name not in node.value:
                    self.fail(
                        key_node, f"missing part {name!r} (a {category} has: {', '.join(allowed)})"
                    )
        rest = [p for p in parts.values() if p.faces.kind == "rest"]
        for extra in rest[1:]:
            self.fail(
                extra.faces.node,
                f"only one part may take the rest of the faces ({rest[0].name!r} already does)",
            )
        return parts

    def part(self, name: str, node: YNode) -> PartSpec | None:
        if not self.mapping(node, f"part {name!r}", PART_KEYS):
            return None
        entry = node.value
        for key in ("keypoint", "axis", "faces"):
            if key not in entry:
                self.fail(node, f"part {name!r} is missing {key!r}")
        keypoint = self.vec3(entry["keypoint"], "keypoint") if "keypoint" in entry else None
        endpoints = self.axis(entry["axis"]) if "axis" in entry else None
        faces = self.faces(entry["faces"]) if "faces" in entry else None
        cavity = None
        if name == PartClass.CONTAINER.value:
            if "cavity" in entry:
                cavity = self.cavity(entry["cavity"])
            else:
                self.fail(
                    node,
                    "a container needs 'cavity:' ({floor_z, rim_z, radius_bottom, "
                    "radius_top} in metres, or 'closed' if it holds no liquid)",
                )
        elif "cavity" in entry:
            self.fail(node.key_node("cavity"), f"only a container has a cavity, not a {name}")
        if keypoint is None or endpoints is None or faces is None:
            return None
        return PartSpec(name, keypoint, endpoints, faces, cavity, node)

    def axis(self, node: YNode) -> tuple[np.ndarray, np.ndarray] | None:
        if not node.is_list or len(node.value) != 2:
            self.fail(
                node,
                "axis must be two endpoints [[x, y, z], [x, y, z]] (e1 -> e2), "
                f"got {node.plain()!r}",
            )
            return None
        e1, e2 = (self.vec3(n, "axis endpoint") for n in node.value)
        if e1 is None or e2 is None:
            return None
        if np.linalg.norm(e2 - e1) < 1e-6:
            self.fail(node, "axis endpoints coincide; the axis needs two distinct points e1 -> e2")
            return None
        return e1, e2

    def faces(self, node: YNode) -> FaceSelection | None:
        hint = (
            "faces must be 'rest', {box: [[x0, y0, z0], [x1, y1, z1]]} or index ranges "
            "[[first, last], ...]"
        )
        if node.value == "rest":
            return FaceSelection("rest", node=node)
        if node.is_map:
            self.mapping(node, "faces", ("box",))
            if "box" not in node.value:
                self.fail(node, hint)
                return None
            box = node.value["box"]
            if not box.is_list or len(box.value) != 2:
                self.fail(
                    box,
                    f"box must be two corners [[x0, y0, z0], [x1, y1, z1]], got {box.plain()!r}",
                )
                return None
            low, high = (self.vec3(n, "box corner") for n in box.value)
            if low is None or high is None:
                return None
            if np.any(low >= high):
                self.fail(box, "box corners must be [low, high] with low < high in x, y and z")
                return None
            return FaceSelection("box", box=(low, high), node=node)
        if node.is_list and node.value:
            ranges, nodes = [], []
            for item in node.value:
                if not item.is_list or len(item.value) != 2:
                    self.fail(item, f"a face range is [first, last], got {item.plain()!r}")
                    continue
                first, last = (self.integer(n, "face index") for n in item.value)
                if first is None or last is None:
                    continue
                if first < 0 or last < first:
                    self.fail(item, f"a face range needs 0 <= first <= last, got {item.plain()!r}")
                    continue
                ranges.append((first, last))
                nodes.append(item)
            if len(ranges) != len(node.value):
                return None
            return FaceSelection(
                "ranges", ranges=tuple(ranges), range_nodes=tuple(nodes), node=node
            )
        self.fail(node, f"{hint}, got {node.plain()!r}")
        return None

    def cavity(self, node: YNode) -> CavitySpec | None:
        if node.value == "closed":
            return None
        if not self.mapping(node, "cavity", CAVITY_KEYS + CAVITY_OPTIONAL):
            return None
        values = {}
        for key in CAVITY_KEYS:
            if key not in node.value:
                self.fail(node, f"cavity is missing {key!r} (metres, object frame)")
                continue
            check = self.positive if key.startswith("radius") else self.number
            values[key] = check(node.value[key], f"cavity {key}")
        if any(values.get(k) is None for k in CAVITY_KEYS):
            return None
        if values["floor_z"] >= values["rim_z"]:
            self.fail(
                node.value["floor_z"],
                f"cavity floor_z ({values['floor_z']:g}) must lie "
                f"below rim_z ({values['rim_z']:g})",
            )
            return None
        if "aspect" in node.value:
            aspect = self.positive(node.value["aspect"], "cavity aspect")
            if aspect is None:
                return None
            if aspect > 1.0:
                self.fail(
                    node.value["aspect"],
                    f"cavity aspect is the y radius over the x radius, at most 1, got {aspect:g} "
                    "(turn the object so that its long side lies on x)",
                )
                return None
            values["aspect"] = aspect
        return CavitySpec(**values)

    def linked(self, node: YNode, parts: dict[str, PartSpec]) -> dict[str, str]:
        if not node.is_map:
            self.fail(node, "linked must be a mapping part -> part, e.g. {handle: container}")
            return {}
        links = {}
        for name, target in node.value.items():
            if name not in parts:
                self.fail(
                    node.key_node(name),
                    f"linked names {name!r}, which is not one of the parts{suggest(name, parts)}",
                )
                continue
            if (
                not isinstance(target.value, str)
                or target.value not in parts
                or target.value == name
            ):
                self.fail(
                    target,
                    f"linked part {target.plain()!r} must be another of the parts "
                    f"({', '.join(p for p in parts if p != name)})",
                )
                continue
            links[name] = target.value
        return links


def _default_links(parts: dict[str, PartSpec]) -> dict[str, str]:
    """The paper's part-affinity pairs among the parts present."""
    links = {}
    for name in parts:
        other = LINKED_PART[PartClass(name)].value
        if other in parts:
            links[name] = other
    return links
