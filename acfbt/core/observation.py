"""What the cameras give perception: one ``CameraFrame`` per RGB-D camera.

Produced by ``acfbt.tasks`` (``ACFTableEnv.observe()``), consumed by estimators and the
dataset generator. Arrays are numpy; the camera frame follows the OpenCV convention
(x right, y down, z forward) so ``intrinsics`` back-projects depth directly.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class PartLabel:
    """What one id of ``CameraFrame.part_seg`` is: a part of an object."""

    object_id: str
    category: str
    part: str


@dataclass
class CameraFrame:
    """One RGB-D picture.

    rgb: (H, W, 3) uint8; depth: (H, W) float32 metres along the optical axis, 0 where
    nothing was hit; part_seg: (H, W) int32 part-instance ids (0 = no ACF part, see
    ``part_labels``); object_seg: (H, W) int32 object-instance ids (0 = background, see
    ``object_labels``); intrinsics: 3x3 K; cam2world: 4x4 pose of the OpenCV camera frame.
    """

    name: str
    rgb: np.ndarray
    depth: np.ndarray
    part_seg: np.ndarray
    object_seg: np.ndarray
    intrinsics: np.ndarray
    cam2world: np.ndarray
    part_labels: dict[int, PartLabel] = field(default_factory=dict)
    object_labels: dict[int, str] = field(default_factory=dict)
    robot_mask: np.ndarray | None = None
    """(H, W) bool: pixels of the robot itself (a model-based self-filter's output)."""

    @property
    def shape(self) -> tuple[int, int]:
        return self.depth.shape[:2]

    def points_camera(self) -> np.ndarray:
        """(H, W, 3) back-projected points in the camera frame (zeros where depth is 0)."""
        h, w = self.depth.shape
        fx, fy = self.intrinsics[0, 0], self.intrinsics[1, 1]
        cx, cy = self.intrinsics[0, 2], self.intrinsics[1, 2]
        u, v = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
        z = self.depth.astype(np.float32)
        return np.stack([(u - cx) / fx * z, (v - cy) / fy * z, z], axis=-1)

    def points_world(self) -> np.ndarray:
        """(H, W, 3) back-projected points in the world frame."""
        p = self.points_camera()
        r, t = self.cam2world[:3, :3], self.cam2world[:3, 3]
        return (p @ r.T + t).astype(np.float32)

    def seen_points(self) -> np.ndarray:
        """(N, 3) world points of the pixels with depth, without the robot's own (its
        self-filter's ``robot_mask``)."""
        valid = self.depth > 0
        if self.robot_mask is not None:
            valid &= ~self.robot_mask
        return self.points_world()[valid]


Observation = dict[str, CameraFrame]
"""Both RGB-D cameras' frames by camera name."""
