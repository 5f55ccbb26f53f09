"""take_pictures: a job's pictures are asked for and collected on the ticking thread in two
short calls, with the render running in between, and converted in the worker."""

from __future__ import annotations

import threading

from acfbt.skills import background
from acfbt.skills.cameras import take_pictures


class RecordingEnv:
    """An env with the renderer split, recording which thread made each call."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, threading.Thread, tuple]] = []

    def capture(self, cameras):
        self.calls.append(("capture", threading.current_thread(), cameras))

    def pictures(self, cameras):
        self.calls.append(("pictures", threading.current_thread(), cameras))
        return {name: f"{name} textures" for name in cameras}

    def frames(self, pictures):
        self.calls.append(("frames", threading.current_thread(), tuple(pictures)))
        return {name: f"{name} frame" for name in pictures}


class ObserveOnlyEnv:
    """An env with only ``observe`` (a plugin's, say)."""

    def __init__(self) -> None:
        self.threads: list[threading.Thread] = []

    def observe(self, cameras):
        self.threads.append(threading.current_thread())
        return {name: f"{name} frame" for name in cameras}


def _in_job(fn):
    job = background.submit(fn, "test: pictures")
    pauses = 0
    while not job.done():
        background.wait(0.02)  # the executor's pause: serves one call per pause
        pauses += 1
    return job.result(), pauses


def test_the_renderer_is_asked_and_read_on_the_ticking_thread_and_frames_made_in_the_worker():
    env, ticking = RecordingEnv(), threading.current_thread()
    frames, _ = _in_job(lambda: take_pictures(env, ["left", "right", "left"]))
    assert frames == {"left": "left frame", "right": "right frame"}
    assert [(call, thread is ticking, cameras) for call, thread, cameras in env.calls] == [
        ("capture", True, ("left",)),  # one camera at a time, each once
        ("pictures", True, ("left",)),
        ("capture", True, ("right",)),
        ("pictures", True, ("right",)),
        ("frames", False, ("left", "right")),
    ]


def test_outside_a_job_everything_runs_here():
    env, here = RecordingEnv(), threading.current_thread()
    assert take_pictures(env, ["left"]) == {"left": "left frame"}
    assert all(thread is here for _, thread, _ in env.calls)


def test_an_env_without_the_split_is_asked_to_observe_on_the_ticking_thread():
    env = ObserveOnlyEnv()
    frames, _ = _in_job(lambda: take_pictures(env, ["right"]))
    assert frames == {"right": "right frame"}
    assert env.threads == [threading.current_thread()]
