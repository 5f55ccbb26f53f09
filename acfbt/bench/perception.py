"""Perception benchmark: ACF network milliseconds per 320x240 RGB-D frame on this CPU."""

from __future__ import annotations

import time

from acfbt.perception.acfnet import DEFAULT_CHECKPOINT


def bench_perception(frames: int = 10, seed: int = 0) -> dict:
    """Per-frame latency of the shipped acfnet (network + voting + clustering), per camera,
    and of a whole two-camera estimate with fusion."""
    if not DEFAULT_CHECKPOINT.is_file():
        return {"skipped": f"no shipped checkpoint at {DEFAULT_CHECKPOINT}"}
    from acfbt.perception.estimators import make_estimator
    from acfbt.tasks.registry import make_env

    env = make_env("ACF-Scene-v1", clutter="cluttered")
    env.reset(seed=seed)
    estimator = make_estimator("acfnet")
    observation = env.unwrapped.observe()
    estimator.estimate({"left": observation["left"]})  # warm-up
    start = time.perf_counter()
    for _ in range(frames):
        estimator.estimate({"left": observation["left"]})
    per_frame = (time.perf_counter() - start) / frames * 1000
    start = time.perf_counter()
    for _ in range(frames):
        detections = estimator.estimate(observation)
    both = (time.perf_counter() - start) / frames * 1000
    env.close()
    h, w = observation["left"].depth.shape
    return {
        "resolution": f"{w}x{h}",
        "ms_per_frame": round(per_frame, 1),
        "ms_per_two_camera_estimate": round(both, 1),
        "objects_detected": len(detections),
        "target_ms_per_frame": 200,
        "ratio_to_target": round(per_frame / 200, 3),
    }
