"""Success evaluators, stated the way the paper judges each action.

Each is a small stateful tracker updated once per control step and queried any time for
(success, reason, metrics).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

LIFT_HEIGHT = 0.10
HOLD_SECONDS = 1.0
POUR_RATIO = 0.7
POUR_MIN_FRACTION = 0.3
STIR_DISTANCE = 0.02
STIR_MIN_TRAVEL = 0.04


@dataclass
class GraspTracker:
    """Grasp success: lifted at least 10 cm above its rest height and held 1 s without dropping."""

    rest_z: float
    max_lift: float = 0.0
    held_since: float | None = None
    longest_hold: float = 0.0
    succeeded: bool = False
    dropped: bool = False

    def update(self, t: float, z: float, grasped: bool) -> None:
        lift = z - self.rest_z
        self.max_lift = max(self.max_lift, lift)
        if lift >= LIFT_HEIGHT and grasped:
            self.held_since = t if self.held_since is None else self.held_since
            self.longest_hold = max(self.longest_hold, t - self.held_since)
            if t - self.held_since >= HOLD_SECONDS - 1e-6:
                self.succeeded = True
        else:
            if self.held_since is not None and not grasped and not self.succeeded:
                self.dropped = True
            self.held_since = None

    def result(self, name: str) -> tuple[bool, str, dict]:
        metrics = {
            "max_lift_m": round(self.max_lift, 4),
            "longest_hold_s": round(self.longest_hold, 3),
        }
        if self.succeeded:
            return (
                True,
                f"{name} lifted {self.max_lift:.3f} m and held {HOLD_SECONDS:.1f} s",
                metrics,
            )
        if self.dropped:
            return (
                False,
                f"{name} was dropped after {self.longest_hold:.2f} s (lifted {self.max_lift:.3f} m)",
                metrics,
            )
        if self.max_lift < LIFT_HEIGHT:
            return (
                False,
                f"{name} not lifted {LIFT_HEIGHT:.2f} m (max lift {self.max_lift:.3f} m)",
                metrics,
            )
        return (
            False,
            f"{name} lifted but held only {self.longest_hold:.2f} s of {HOLD_SECONDS:.1f} s",
            metrics,
        )


def pour_result(
    source: str,
    receiver: str,
    initial: int,
    in_source: int,
    in_receiver: int,
    initial_in_receiver: int = 0,
) -> tuple[bool, str, dict]:
    """Pour success: particles received / particles lost by the pourer > 0.7 (paper), with at
    least 30 % of the pourer's liquid poured (an untouched pourer is no pour)."""
    lost = initial - in_source
    received = in_receiver - initial_in_receiver
    ratio = received / lost if lost > 0 else 0.0
    metrics = {"initial": initial, "lost": lost, "received": received, "ratio": round(ratio, 4)}
    if lost < POUR_MIN_FRACTION * initial:
        return False, f"{source} poured only {lost} of {initial} particles", metrics
    if ratio <= POUR_RATIO:
        return (
            False,
            f"{receiver} received {received} of {lost} particles poured from {source} (ratio {ratio:.2f} <= {POUR_RATIO})",
            metrics,
        )
    return (
        True,
        f"{receiver} received {received} of {lost} particles poured from {source} (ratio {ratio:.2f})",
        metrics,
    )


@dataclass
class StirTracker:
    """Stir success: the scoop keypoint came within 2 cm of the receiver's container keypoint,
    and it travelled at least 4 cm inside the receiver's cavity (a stirring motion)."""

    min_distance: float = np.inf
    travel_inside: float = 0.0
    last_inside: np.ndarray | None = field(default=None)

    def update(self, scoop: np.ndarray, container_keypoint: np.ndarray, inside: bool) -> None:
        self.min_distance = min(
            self.min_distance, float(np.linalg.norm(scoop - container_keypoint))
        )
        if inside:
            if self.last_inside is not None:
                self.travel_inside += float(np.linalg.norm(scoop - self.last_inside))
            self.last_inside = np.array(scoop)
        else:
            self.last_inside = None

    def result(self, spoon: str, receiver: str) -> tuple[bool, str, dict]:
        metrics = {
            "min_distance_m": round(self.min_distance, 4),
            "travel_inside_m": round(self.travel_inside, 4),
        }
        if self.min_distance >= STIR_DISTANCE:
            d = "never" if not np.isfinite(self.min_distance) else f"{self.min_distance:.3f} m"
            return (
                False,
                f"{spoon}'s scoop came no closer than {d} to {receiver}'s keypoint (need < {STIR_DISTANCE} m)",
                metrics,
            )
        if self.travel_inside < STIR_MIN_TRAVEL:
            return (
                False,
                f"{spoon} stirred only {self.travel_inside:.3f} m inside {receiver} (need {STIR_MIN_TRAVEL} m)",
                metrics,
            )
        return (
            True,
            f"{spoon} reached {self.min_distance:.3f} m from {receiver}'s keypoint and stirred {self.travel_inside:.3f} m",
            metrics,
        )
