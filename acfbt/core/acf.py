"""The ACF data types: one keypoint plus one directed unit axis per object part.

Every part of acfbt speaks this vocabulary: tasks expose ground truth as ``ObjectACFs``,
estimators return them, skills read them.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from acfbt.core.vocabulary import Category, PartClass, parse_category, parse_part

AXIS_NORM_TOLERANCE = 1e-3
WORLD = "world"


def _vector3(name: str, value) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64).reshape(-1)
    if array.shape != (3,):
        raise ValueError(f"{name} must be a 3-vector, got shape {np.shape(value)}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    return array


def check_transform(name: str, matrix) -> np.ndarray:
    """Validate a 4x4 rigid transform (rotation orthonormal, det +1, last row 0 0 0 1)."""
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (4, 4):
        raise ValueError(f"{name} must be a 4x4 homogeneous transform, got shape {m.shape}")
    if not np.all(np.isfinite(m)):
        raise ValueError(f"{name} must be finite")
    rotation = m[:3, :3]
    if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-5):
        raise ValueError(f"{name}: the rotation block is not orthonormal")
    if np.linalg.det(rotation) < 0:
        raise ValueError(f"{name}: the rotation block is a reflection (det < 0)")
    if not np.allclose(m[3], [0, 0, 0, 1]):
        raise ValueError(f"{name}: the last row must be [0, 0, 0, 1], got {m[3].tolist()}")
    return m


@dataclass(frozen=True)
class ACF:
    """Affordance Coordinate Frame of one part: a 3D keypoint and a directed unit axis.

    ``frame`` names the coordinate frame both are expressed in ("world", or a camera name).
    """

    part: PartClass
    keypoint: np.ndarray
    axis: np.ndarray
    confidence: float = 1.0
    frame: str = WORLD

    def __post_init__(self) -> None:
        object.__setattr__(self, "part", parse_part(self.part))
        object.__setattr__(self, "keypoint", _vector3("ACF keypoint", self.keypoint))
        axis = _vector3("ACF axis", self.axis)
        norm = float(np.linalg.norm(axis))
        if abs(norm - 1.0) > AXIS_NORM_TOLERANCE:
            raise ValueError(
                f"ACF axis must be a unit vector (|axis| within {AXIS_NORM_TOLERANCE} of 1), "
                f"got |axis| = {norm:.6f}"
            )
        object.__setattr__(self, "axis", axis / norm)
        if not (np.isfinite(self.confidence) and 0.0 <= self.confidence <= 1.0):
            raise ValueError(f"ACF confidence must be in [0, 1], got {self.confidence}")
        object.__setattr__(self, "confidence", float(self.confidence))

    @classmethod
    def from_unnormalised(cls, part, keypoint, axis, **kwargs) -> ACF:
        """An ACF whose axis is normalised first (an estimator's raw output)."""
        axis = _vector3("ACF axis", axis)
        norm = np.linalg.norm(axis)
        if norm < 1e-9:
            raise ValueError("ACF axis has zero length")
        return cls(part, keypoint, axis / norm, **kwargs)

    def transformed(self, transform, frame: str) -> ACF:
        """This ACF expressed in another frame; ``transform`` maps this frame into ``frame``."""
        t = check_transform("transform", transform)
        return replace(
            self,
            keypoint=t[:3, :3] @ self.keypoint + t[:3, 3],
            axis=t[:3, :3] @ self.axis,
            frame=frame,
        )

    def to_dict(self) -> dict:
        return {
            "part": self.part.value,
            "keypoint": self.keypoint.tolist(),
            "axis": self.axis.tolist(),
            "confidence": self.confidence,
            "frame": self.frame,
        }


@dataclass(frozen=True)
class ObjectACFs:
    """One object: its id, category and the ACFs of its parts (at most one per class)."""

    object_id: str
    category: Category
    parts: dict[PartClass, ACF] = field(default_factory=dict)
    confidence: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "category", parse_category(self.category))
        parts = {parse_part(k): v for k, v in self.parts.items()}
        for key, acf in parts.items():
            if acf.part != key:
                raise ValueError(
                    f"object {self.object_id}: part {key.value} holds an ACF of {acf.part.value}"
                )
        frames = {a.frame for a in parts.values()}
        if len(frames) > 1:
            raise ValueError(
                f"object {self.object_id}: parts are in different frames {sorted(frames)}"
            )
        object.__setattr__(self, "parts", parts)

    @property
    def frame(self) -> str:
        return next(iter(self.parts.values())).frame if self.parts else WORLD

    def part(self, part: PartClass | str) -> ACF:
        """The ACF of ``part``, or a KeyError naming the parts this object has."""
        key = parse_part(part)
        if key not in self.parts:
            have = ", ".join(p.value for p in self.parts) or "none"
            raise KeyError(
                f"object {self.object_id} ({self.category.value}) has no {key.value} part; it has: {have}"
            )
        return self.parts[key]

    def has(self, part: PartClass | str) -> bool:
        return parse_part(part) in self.parts

    def transformed(self, transform, frame: str) -> ObjectACFs:
        return replace(
            self, parts={k: a.transformed(transform, frame) for k, a in self.parts.items()}
        )

    def to_dict(self) -> dict:
        return {
            "object_id": self.object_id,
            "category": self.category.value,
            "confidence": self.confidence,
            "parts": {k.value: a.to_dict() for k, a in self.parts.items()},
        }


def camera_to_world(objects: list[ObjectACFs], cam2world) -> list[ObjectACFs]:
    """Re-express camera-frame detections in the world frame (``cam2world``: 4x4)."""
    return [o.transformed(cam2world, WORLD) for o in objects]


def world_to_camera(objects: list[ObjectACFs], cam2world, camera: str) -> list[ObjectACFs]:
    """Re-express world-frame ACFs in the frame of ``camera`` (``cam2world``: 4x4)."""
    world2cam = np.linalg.inv(check_transform("cam2world", cam2world))
    return [o.transformed(world2cam, camera) for o in objects]
