"""Pictures from the RGB-D cameras for a skill's background job, in slices of the tick.

A render keeps the interpreter for its whole C++ call, so it cannot run in the worker
thread without stalling the tick; done on the ticking thread in one piece it stalls that
tick (about 50 ms a camera, 75 ms with the conversion). Lavapipe, though, renders in its
own threads once asked: :func:`take_pictures` asks on the ticking thread (under a
millisecond), lets the render run while the job sleeps, collects the finished textures in
a second short call, and converts them in the worker.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from acfbt.core.observation import CameraFrame
from acfbt.skills import background

RENDER_LEAD_S = 0.05
"""Wall seconds between asking for one camera's picture and collecting it: about one
render (320x240, lavapipe, two cores), so collecting seldom waits. Cameras are rendered
one at a time: two asked for together take over 100 ms before either can be collected."""


def take_pictures(env: Any, cameras: Sequence[str]) -> dict[str, CameraFrame]:
    """Frames of ``cameras`` as the scene is now. Inside a job the renderer calls run on the
    ticking thread (:func:`acfbt.skills.background.on_main`), two short ones per camera;
    outside one, here. An env without the split (``capture``/``pictures``/``frames``) is
    asked to ``observe``."""
    names = tuple(dict.fromkeys(cameras))
    if not hasattr(env, "capture"):
        return background.on_main(lambda: env.observe(names))
    pictures: dict = {}
    for name in names:
        background.on_main(lambda name=name: env.capture((name,)))
        if background.in_job():
            time.sleep(RENDER_LEAD_S)
        pictures.update(background.on_main(lambda name=name: env.pictures((name,))))
    return env.frames(pictures)
