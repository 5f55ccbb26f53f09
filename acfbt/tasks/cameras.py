"""The two RGB-D cameras on the two sides of the table (as in the paper) and a third,
human-view camera for videos. Pictures are taken only when a skill asks to observe."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from mani_skill.sensors.camera import CameraConfig
from mani_skill.utils import sapien_utils

RGBD_CAMERAS = ("left", "right")
HUMAN_CAMERA = "human"

# OpenGL camera frame (x right, y up, z backward) -> OpenCV (x right, y down, z forward)
GL_TO_CV = np.diag([1.0, -1.0, -1.0, 1.0])


@dataclass(frozen=True)
class CameraRig:
    width: int = 320
    height: int = 240
    fov: float = np.deg2rad(58.0)
    target: tuple[float, float, float] = (-0.03, 0.0, 0.0)
    left_eye: tuple[float, float, float] = (0.22, 0.40, 0.45)
    right_eye: tuple[float, float, float] = (0.22, -0.40, 0.45)
    human_eye: tuple[float, float, float] = (0.55, 0.35, 0.55)
    human_size: tuple[int, int] = (480, 360)

    def sensor_configs(self, jitter: np.ndarray | None = None) -> list[CameraConfig]:
        """CameraConfigs for the two RGB-D cameras; ``jitter`` (2, 3) shifts their eyes."""
        jitter = np.zeros((2, 3)) if jitter is None else jitter
        configs = []
        for i, (name, eye) in enumerate(zip(RGBD_CAMERAS, (self.left_eye, self.right_eye))):
            pose = sapien_utils.look_at(eye=np.asarray(eye) + jitter[i], target=self.target)
            configs.append(
                CameraConfig(
                    name, pose, self.width, self.height, self.fov, 0.05, 3.0, shader_pack="default"
                )
            )
        return configs

    def human_config(self) -> CameraConfig:
        pose = sapien_utils.look_at(eye=self.human_eye, target=(-0.05, 0.0, 0.10))
        return CameraConfig(
            HUMAN_CAMERA, pose, self.human_size[0], self.human_size[1], np.deg2rad(60), 0.05, 5.0
        )
