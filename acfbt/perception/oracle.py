"""The ``oracle`` estimator: the simulator's ground-truth ACFs, optionally with noise.

Noise model (deterministic per ``seed``; successive calls draw successive noise):
keypoint += N(0, s^2 I3) with s = keypoint_noise_m / sqrt(3), so the RMS keypoint error is
``keypoint_noise_m``; the axis is rotated by an angle ~ N(0, axis_noise_deg^2) about a
uniformly random direction perpendicular to it, so the RMS angular error is ``axis_noise_deg``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from acfbt.core.acf import ACF, ObjectACFs
from acfbt.core.observation import CameraFrame
from acfbt.perception.estimators import register_estimator


def rotate_about(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues rotation of ``v`` about unit ``axis`` by ``angle`` radians."""
    return (
        v * np.cos(angle)
        + np.cross(axis, v) * np.sin(angle)
        + axis * np.dot(axis, v) * (1 - np.cos(angle))
    )


def perturb_acf(
    acf: ACF, rng: np.random.Generator, keypoint_noise_m: float, axis_noise_deg: float
) -> ACF:
    """One noisy copy of ``acf`` under the module's noise model."""
    kp = (
        acf.keypoint + rng.normal(0.0, keypoint_noise_m / np.sqrt(3.0), 3)
        if keypoint_noise_m > 0
        else acf.keypoint
    )
    axis = acf.axis
    if axis_noise_deg > 0:
        r = rng.normal(size=3)
        perp = r - np.dot(r, axis) * axis
        perp /= max(np.linalg.norm(perp), 1e-12)
        axis = rotate_about(axis, perp, np.radians(rng.normal(0.0, axis_noise_deg)))
    return replace(acf, keypoint=np.asarray(kp, float), axis=axis / np.linalg.norm(axis))


@register_estimator("oracle")
class OracleEstimator:
    """Ground truth from ``env.ground_truth_acfs()`` (world frame), perturbed by the noise model."""

    def __init__(
        self, keypoint_noise_m: float = 0.0, axis_noise_deg: float = 0.0, seed: int = 0
    ) -> None:
        if keypoint_noise_m < 0 or axis_noise_deg < 0:
            raise ValueError("oracle noise magnitudes must be >= 0")
        self.keypoint_noise_m, self.axis_noise_deg = float(keypoint_noise_m), float(axis_noise_deg)
        self.rng = np.random.default_rng(seed)

    def estimate(
        self, observation: dict[str, CameraFrame] | None = None, env: Any = None
    ) -> list[ObjectACFs]:
        if env is None:
            raise ValueError(
                "the oracle estimator needs the env (estimate(observation, env=env)) for ground truth"
            )
        source = env if hasattr(env, "ground_truth_acfs") else getattr(env, "unwrapped", env)
        if not hasattr(source, "ground_truth_acfs"):
            raise ValueError(
                f"env {type(env).__name__} has no ground_truth_acfs(); the oracle cannot run on it"
            )
        truth = source.ground_truth_acfs()
        if self.keypoint_noise_m == 0 and self.axis_noise_deg == 0:
            return list(truth)
        return [
            replace(
                o,
                parts={
                    k: perturb_acf(a, self.rng, self.keypoint_noise_m, self.axis_noise_deg)
                    for k, a in o.parts.items()
                },
            )
            for o in truth
        ]
