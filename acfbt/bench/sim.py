"""Simulation benchmark: physics steps per second with and without particles, render
milliseconds per frame per camera, and the time to reset a cluttered scene."""

from __future__ import annotations

import time

import numpy as np

from acfbt.tasks.registry import make_env


def _steps_per_second(env, steps: int) -> float:
    u = env.unwrapped
    q = u.agent.robot.get_qpos()[0].numpy()
    action = np.concatenate([q[:7], [1.0]])
    env.step(action)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(action)
    return steps / (time.perf_counter() - start)


def bench_sim(steps: int = 100, frames: int = 10, resets: int = 5, seed: int = 0) -> dict:
    """Measured figures of the simulated world (control step = 10 physics steps at 200 Hz)."""
    out: dict[str, float] = {}
    env = make_env("ACF-GraspMug-v1")
    env.reset(seed=seed)
    sps0 = _steps_per_second(env, steps)
    out["control_steps_per_s_0_particles"] = sps0
    out["physics_steps_per_s_0_particles"] = (
        sps0 * env.unwrapped.sim_freq / env.unwrapped.control_freq
    )
    u = env.unwrapped
    u.observe()  # the first picture builds the renderer's pipelines
    start = time.perf_counter()
    for _ in range(frames):
        u.observe(cameras=("left",))
    out["render_ms_per_frame_per_camera"] = 1000 * (time.perf_counter() - start) / frames
    out["render_resolution"] = f"{u.rig.width}x{u.rig.height}"
    u.render_human()
    start = time.perf_counter()
    for _ in range(frames):
        u.render_human()
    out["human_render_ms_per_frame"] = 1000 * (time.perf_counter() - start) / frames
    env.close()

    env = make_env("ACF-Pour-v1", num_particles=100)
    env.reset(seed=seed)
    sps100 = _steps_per_second(env, steps)
    out["control_steps_per_s_100_particles"] = sps100
    out["physics_steps_per_s_100_particles"] = (
        sps100 * env.unwrapped.sim_freq / env.unwrapped.control_freq
    )
    out["particle_slowdown_ratio"] = sps0 / sps100
    env.close()

    env = make_env("ACF-DrinkServe-v1", clutter="cluttered")
    env.reset(seed=seed)
    start = time.perf_counter()
    for i in range(resets):
        env.reset(seed=seed + 1 + i)
    out["cluttered_reset_ms"] = 1000 * (time.perf_counter() - start) / resets
    env.close()
    return out
