"""Angles between directions, in degrees: what metrics, conditions and goals compare."""

from __future__ import annotations

import numpy as np

UP = np.array([0.0, 0.0, 1.0])


def angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Angle between two directions (any length), degrees."""
    c = float(np.dot(a, b) / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-12))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def lean_deg(axis: np.ndarray) -> float:
    """How far a direction leans from world up, degrees."""
    return angle_deg(axis, UP)
