"""Episode video in real time: ``episode.frame()`` as the simulation steps, the time, the
running node (and the perceived ACFs) overlaid, mp4 via imageio."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from acfbt.trees.episode import Episode

FPS = 20
"""Frames per simulated second of a video, played at that rate: real time."""


def overlay(frame: np.ndarray, lines: list[str]) -> np.ndarray:
    """A copy of ``frame`` with ``lines`` of text in its top-left corner."""
    import cv2

    out = np.ascontiguousarray(frame[..., :3], dtype=np.uint8).copy()
    scale = max(0.35, out.shape[0] / 900)
    for i, text in enumerate(lines):
        y = int(18 * scale / 0.5) * (i + 1)
        cv2.putText(out, text, (6, y), cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(
            out, text, (6, y), cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1, cv2.LINE_AA
        )
    return out


PART_COLOURS = {
    "container": (60, 120, 255),
    "handle": (60, 220, 60),
    "stir": (255, 70, 70),
    "scoop": (200, 80, 220),
}
AXIS_LENGTH_M = 0.06


def draw_acfs(
    frame: np.ndarray, objects, intrinsics: np.ndarray, cam2world: np.ndarray
) -> np.ndarray:
    """A copy of ``frame`` with each ACF drawn: a dot at its keypoint and an arrow along its
    axis (``AXIS_LENGTH_M`` long), projected with the camera's K and OpenCV pose."""
    import cv2

    out = np.ascontiguousarray(frame[..., :3], dtype=np.uint8).copy()
    world2cam = np.linalg.inv(cam2world)
    h, w = out.shape[:2]

    def project(p):
        c = world2cam[:3, :3] @ p + world2cam[:3, 3]
        if c[2] <= 1e-3:
            return None
        uv = intrinsics @ (c / c[2])
        return int(round(uv[0])), int(round(uv[1]))

    for obj in objects:
        for part, acf in obj.parts.items():
            a, b = project(acf.keypoint), project(acf.keypoint + AXIS_LENGTH_M * acf.axis)
            if a is None or b is None or not (0 <= a[0] < w and 0 <= a[1] < h):
                continue
            colour = PART_COLOURS.get(getattr(part, "value", str(part)), (255, 255, 255))
            cv2.arrowedLine(out, a, b, colour, 2, cv2.LINE_AA, tipLength=0.25)
            cv2.circle(out, a, 3, colour, -1, cv2.LINE_AA)
    return out


class VideoRecorder:
    """Collects overlaid frames during a run; ``close()`` writes them (nothing without frames)
    and their timing beside the video.

    ``fps``: frames per simulated second, played at that rate: real time (the default, 20).
    Frames are taken as the simulation steps (the robot session's step listeners), so the
    liquid can be followed; an episode without a robot session (a fake) gets one frame
    every ``every`` ticks instead. ``size``: (width, height) of the written frames (the
    human camera's own size by default). ``acfs``: draw the perceived ACFs as axes.
    Rendering reads the simulator's state and changes nothing in it.
    """

    def __init__(
        self,
        path: str | Path,
        episode: Episode,
        every: int = 5,
        fps: int = FPS,
        acfs: bool = False,
        size: tuple[int, int] | None = None,
    ) -> None:
        if fps <= 0:
            raise ValueError(f"video fps must be > 0, got {fps}")
        self.acfs = acfs
        self.path = Path(path)
        self.episode = episode
        self.every = max(1, every)
        self.fps = fps
        self.size = size
        self._writer: Any = None
        self.frames = 0
        self.sim_times: list[float] = []
        """The simulated time of each frame (written beside the video by ``close``)."""
        self._info: Any = None
        self._next = 0.0
        robot = getattr(episode.context, "robot", None)
        self._listeners = getattr(robot, "step_listeners", None)
        if self._listeners is not None:
            self._listeners.append(self._on_step)

    def on_tick(self, info: Any) -> None:
        self._info = info  # what the overlay says runs
        waiting = getattr(info, "waiting", False)  # the same picture as the last tick's
        if self._listeners is None and not waiting and info.tick % self.every == 0:
            self._capture(info.sim_time)

    def _on_step(self) -> None:
        t = self.episode.sim_time()
        if t + 1e-9 >= self._next:
            self._capture(t)
            self._next = t + 1.0 / self.fps

    def _capture(self, sim_time: float) -> None:
        frame = self.episode.frame()
        if frame is None:
            return
        camera = getattr(self.episode, "frame_camera", None)
        if self.acfs and camera is not None:
            frame = draw_acfs(frame, self.episode.context.world.objects(), *camera())
        if self.size is not None:
            import cv2

            frame = cv2.resize(
                np.ascontiguousarray(frame[..., :3]), self.size, interpolation=cv2.INTER_AREA
            )
        info = self._info
        running = f"{info.active}: {info.status}" if info is not None else "starting"
        image = _even(overlay(frame, [f"t={sim_time:.2f}s", running]))
        if self._writer is None:
            import imageio.v2 as imageio

            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = imageio.get_writer(
                str(self.path), fps=self.fps, codec="libx264", macro_block_size=1
            )
        self._writer.append_data(image)
        self.frames += 1
        self.sim_times.append(round(float(sim_time), 6))

    def close(self) -> None:
        if self._listeners is not None and self._on_step in self._listeners:
            self._listeners.remove(self._on_step)
        if self._writer is not None:
            self._writer.close()
            self._writer = None
            timing = {"fps": self.fps, "sim_time": self.sim_times}
            timing_path(self.path).write_text(json.dumps(timing), encoding="utf-8")


def timing_path(video: str | Path) -> Path:
    """Where a video's frame timing is written: ``VIDEO.json`` beside it (``fps`` and the
    simulated time of each frame), so a run report can keep the video in step."""
    video = Path(video)
    return video.with_name(video.name + ".json")


def _even(image: np.ndarray) -> np.ndarray:
    """Pad to even height and width (H.264 with yuv420p needs them)."""
    h, w = image.shape[:2]
    if h % 2 or w % 2:
        image = np.pad(image, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
    return image
