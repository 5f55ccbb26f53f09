"""Episode video: ``episode.frame()`` every few ticks, the active node overlaid, mp4 via imageio."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from acfbt.trees.episode import Episode

FPS = 10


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


class VideoRecorder:
    """Collects overlaid frames during a run; ``close()`` writes them (nothing without frames)."""

    def __init__(self, path: str | Path, episode: Episode, every: int = 5, fps: int = FPS) -> None:
        self.path = Path(path)
        self.episode = episode
        self.every = max(1, every)
        self.fps = fps
        self._writer: Any = None
        self.frames = 0

    def on_tick(self, info: Any) -> None:
        if info.tick % self.every:
            return
        frame = self.episode.frame()
        if frame is None:
            return
        image = _even(overlay(frame, [f"t={info.sim_time:.2f}s", f"{info.active}: {info.status}"]))
        if self._writer is None:
            import imageio.v2 as imageio

            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = imageio.get_writer(
                str(self.path), fps=self.fps, codec="libx264", macro_block_size=1
            )
        self._writer.append_data(image)
        self.frames += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def _even(image: np.ndarray) -> np.ndarray:
    """Pad to even height and width (H.264 with yuv420p needs them)."""
    h, w = image.shape[:2]
    if h % 2 or w % 2:
        image = np.pad(image, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
    return image
