"""Time-parameterise a joint path with TOPP-RA, sampled at the env's control period.

A path is a polyline of joint waypoints (what a planner returns). It is first cleaned
(consecutive duplicates removed) and densified (no segment longer than ``max_segment``
rad) so that the cubic spline TOPP-RA times stays close to the planner's collision-checked
polyline, then timed under joint velocity and acceleration limits with zero velocity at
both ends, and sampled every ``dt`` seconds. TOPP-RA enforces its constraints at its grid
points only; the samples are checked afterwards and, if a sample exceeds a limit, the whole
trajectory is slowed down uniformly until none does, so the limits hold at every sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Franka Emika Panda joint limits: the datasheet (and panda_v2.urdf) values.
PANDA_MAX_VEL = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
PANDA_MAX_ACC = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])

VELOCITY_SCALING = 1.0
"""The fraction of ``PANDA_MAX_VEL`` motions are timed at unless a tree says otherwise."""
ACCELERATION_SCALING = 0.25
"""The fraction of ``PANDA_MAX_ACC`` motions are timed at unless a tree says otherwise: a
conservative quarter (a tree's ``motion: {acceleration_scaling: ...}`` raises it)."""

PANDA_VEL_LIMITS = PANDA_MAX_VEL * VELOCITY_SCALING
PANDA_ACC_LIMITS = PANDA_MAX_ACC * ACCELERATION_SCALING

DUPLICATE_TOLERANCE = 1e-6
"""Waypoints closer than this (joint-space norm, rad) to the previous one are dropped."""


LIMIT_MARGIN = 1e-3
"""Relative safety margin applied when a trajectory is slowed down to meet the limits."""


TINY_MOTION = 1e-3
"""Paths moving no joint more than this (rad) are timed as one straight rest-to-rest move."""


class TimingError(RuntimeError):
    """A path could not be time-parameterised (bad input or TOPP-RA failure)."""


@dataclass(frozen=True)
class Trajectory:
    """A timed joint trajectory sampled every ``dt`` seconds.

    ``positions``, ``velocities``, ``accelerations``: (T, dof); ``times``: (T,), starting at
    0 and ending at ``duration`` (the last sample is the path's end, at rest).
    """

    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    times: np.ndarray
    duration: float
    dt: float

    def __len__(self) -> int:
        return int(self.positions.shape[0])

    @property
    def dof(self) -> int:
        return int(self.positions.shape[1])

    @property
    def start(self) -> np.ndarray:
        return self.positions[0]

    @property
    def end(self) -> np.ndarray:
        return self.positions[-1]

    @classmethod
    def stationary(cls, q: np.ndarray, dt: float) -> Trajectory:
        """A one-sample trajectory that stays at ``q``."""
        q = np.asarray(q, dtype=np.float64).reshape(1, -1)
        zeros = np.zeros_like(q)
        return cls(q.copy(), zeros, zeros.copy(), np.zeros(1), 0.0, float(dt))


def _check_limits(name: str, limits, dof: int) -> np.ndarray:
    array = np.asarray(limits, dtype=np.float64).reshape(-1)
    if array.shape != (dof,):
        raise TimingError(f"{name} must have one value per joint ({dof}), got shape {array.shape}")
    if not np.all(np.isfinite(array)) or np.any(array <= 0):
        raise TimingError(f"{name} must be finite and positive, got {array.tolist()}")
    return array


def clean_path(path, max_segment: float | None = None) -> np.ndarray:
    """Drop consecutive duplicate waypoints; optionally split segments longer than
    ``max_segment`` (max-abs joint difference, rad) with evenly spaced linear waypoints."""
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[0] < 1 or path.shape[1] < 1:
        raise TimingError(f"path must be an (N, dof) array with N >= 1, got shape {path.shape}")
    if not np.all(np.isfinite(path)):
        raise TimingError("path contains non-finite values")
    keep = [path[0]]
    for q in path[1:]:
        if np.linalg.norm(q - keep[-1]) > DUPLICATE_TOLERANCE:
            keep.append(q)
    if len(keep) > 1 and np.linalg.norm(path[-1] - keep[-1]) > 0:
        keep[-1] = path[-1]  # the path must end exactly where it was asked to
    cleaned = np.asarray(keep)
    if max_segment is None or len(cleaned) < 2:
        return cleaned
    out = [cleaned[0]]
    for a, b in zip(cleaned[:-1], cleaned[1:], strict=True):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / max_segment)))
        for k in range(1, n + 1):
            out.append(a + (b - a) * (k / n))
    return np.asarray(out)


def time_parameterize(
    path,
    vel_limits=PANDA_VEL_LIMITS,
    acc_limits=PANDA_ACC_LIMITS,
    dt: float = 0.05,
    speed_scale: float = 1.0,
    *,
    max_segment: float | None = 0.25,
    grid_points: int = 100,
    fallback: bool = True,
) -> Trajectory:
    """Time ``path`` ((N, dof) joint waypoints) under the given limits and sample it every
    ``dt`` seconds.

    ``speed_scale`` (> 0) multiplies both the velocity and the acceleration limits.
    ``max_segment``: densify the polyline to at most this many rad per joint per segment
    (None: no densifying); ``grid_points``: TOPP-RA grid size besides the waypoints (an
    explicit grid is 2-10x faster than toppra's own proposal).
    ``fallback``: when TOPP-RA fails (it is badly conditioned on tiny or cusped paths),
    time the polyline segment by segment, stopping at every waypoint (always feasible,
    slower); with ``fallback=False`` the failure raises ``TimingError``.
    A path whose waypoints are all the same gives a one-sample trajectory at rest.
    Raises ``TimingError`` on bad input or when TOPP-RA finds no parameterisation.
    """
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    if not (np.isfinite(dt) and dt > 0):
        raise TimingError(f"dt must be a positive number of seconds, got {dt}")
    if not (np.isfinite(speed_scale) and speed_scale > 0):
        raise TimingError(f"speed_scale must be > 0, got {speed_scale}")
    waypoints = clean_path(path, max_segment=max_segment)
    dof = waypoints.shape[1]
    vmax = _check_limits("vel_limits", vel_limits, dof) * speed_scale
    amax = _check_limits("acc_limits", acc_limits, dof) * speed_scale
    if len(waypoints) == 1:
        return Trajectory.stationary(waypoints[0], dt)
    if np.max(np.abs(waypoints - waypoints[0])) < TINY_MOTION:
        # TOPP-RA is badly conditioned on (near) zero-length paths: a straight
        # rest-to-rest move is exact enough at this scale.
        return straight_line_trajectory(waypoints[0], waypoints[-1], vmax, amax, dt)

    # Path parameter: normalised cumulative chord length (keeps the spline even on
    # unevenly spaced waypoints).
    chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(waypoints, axis=0), axis=1))])
    ss = chord / chord[-1]
    toppra.setup_logging("WARNING")
    try:
        spline = toppra.SplineInterpolator(ss, waypoints)
        instance = algo.TOPPRA(
            [
                constraint.JointVelocityConstraint(vmax),
                constraint.JointAccelerationConstraint(amax),
            ],
            spline,
            gridpoints=np.unique(
                np.concatenate([ss, np.linspace(0.0, 1.0, max(grid_points, 3 * len(ss)))])
            ),
            parametrizer="ParametrizeConstAccel",
        )
        jnt_traj = instance.compute_trajectory(0.0, 0.0)
    except Exception as exc:  # toppra raises assorted errors on degenerate input
        if fallback:
            return stop_at_waypoints_trajectory(clean_path(path), vmax, amax, dt)
        raise TimingError(f"TOPP-RA failed on a {len(waypoints)}-waypoint path: {exc}") from exc
    if jnt_traj is None:
        if fallback:
            return stop_at_waypoints_trajectory(clean_path(path), vmax, amax, dt)
        raise TimingError(
            f"TOPP-RA found no feasible parameterisation of a {len(waypoints)}-waypoint path"
        )
    duration = float(jnt_traj.duration)
    if not (np.isfinite(duration) and duration > 0):
        raise TimingError(f"TOPP-RA returned an invalid duration {duration}")

    def sample(total: float, stretch: float):
        n = int(np.ceil(total / dt - 1e-9)) + 1
        times = np.minimum(np.arange(n) * dt, total)
        base_t = np.minimum(times / stretch, duration)
        q = np.asarray(jnt_traj(base_t))
        qd = np.asarray(jnt_traj(base_t, 1)) / stretch
        qdd = np.asarray(jnt_traj(base_t, 2)) / stretch**2
        return times, q, qd, qdd

    # TOPP-RA's constraints hold at its grid points only: slow the whole trajectory down
    # uniformly until no dt sample exceeds a limit.
    stretch = 1.0
    for _ in range(10):
        times, q, qd, qdd = sample(duration * stretch, stretch)
        ratio = max(np.max(np.abs(qd) / vmax), np.sqrt(np.max(np.abs(qdd) / amax)))
        if ratio <= 1.0:
            break
        stretch *= ratio * (1.0 + LIMIT_MARGIN)
    # Exact end points, at rest.
    q[0], q[-1] = waypoints[0], waypoints[-1]
    qd[0] = qd[-1] = 0.0
    qdd[-1] = 0.0
    return Trajectory(q, qd, qdd, times, float(times[-1]), float(dt))


def straight_line_trajectory(q0, q1, vmax, amax, dt: float) -> Trajectory:
    """Rest-to-rest trapezoidal (or triangular) velocity profile on the straight joint-space
    line from ``q0`` to ``q1``, time-optimal under per-joint limits ``vmax`` / ``amax``."""
    q0, q1 = np.asarray(q0, dtype=np.float64), np.asarray(q1, dtype=np.float64)
    d = q1 - q0
    moving = np.abs(d) > 0
    if not np.any(moving):
        return Trajectory.stationary(q0, dt)
    # path parameter s in [0, 1]: joint velocity = d * s', acceleration = d * s''
    sd_max = float(np.min(np.asarray(vmax)[moving] / np.abs(d[moving])))
    sdd_max = float(np.min(np.asarray(amax)[moving] / np.abs(d[moving])))
    t_acc = sd_max / sdd_max
    if sdd_max * t_acc**2 >= 1.0:  # triangular: never reaches sd_max
        t_acc = float(np.sqrt(1.0 / sdd_max))
        sd_peak, t_flat = sdd_max * t_acc, 0.0
    else:
        sd_peak = sd_max
        t_flat = (1.0 - sdd_max * t_acc**2) / sd_max
    total = 2 * t_acc + t_flat
    n = int(np.ceil(total / dt - 1e-9)) + 1
    t = np.minimum(np.arange(n) * dt, total)
    s = np.empty(n)
    sd = np.empty(n)
    sdd = np.empty(n)
    for i, ti in enumerate(t):
        if ti < t_acc:
            s[i], sd[i], sdd[i] = 0.5 * sdd_max * ti**2, sdd_max * ti, sdd_max
        elif ti < t_acc + t_flat:
            s[i] = 0.5 * sdd_max * t_acc**2 + sd_peak * (ti - t_acc)
            sd[i], sdd[i] = sd_peak, 0.0
        else:
            r = total - ti
            s[i], sd[i], sdd[i] = 1.0 - 0.5 * sdd_max * r**2, sdd_max * r, -sdd_max
    s[-1], sd[-1], sdd[-1] = 1.0, 0.0, 0.0
    q = q0 + s[:, None] * d
    q[-1] = q1
    return Trajectory(q, sd[:, None] * d, sdd[:, None] * d, t, float(t[-1]), float(dt))


def stop_at_waypoints_trajectory(waypoints, vmax, amax, dt: float) -> Trajectory:
    """Each polyline segment as a rest-to-rest straight move, concatenated (the fallback
    when TOPP-RA fails: exact polyline, limits respected, at rest at every waypoint)."""
    waypoints = np.asarray(waypoints, dtype=np.float64)
    parts = [
        straight_line_trajectory(a, b, vmax, amax, dt)
        for a, b in zip(waypoints[:-1], waypoints[1:], strict=True)
    ]
    q = [parts[0].positions]
    qd = [parts[0].velocities]
    qdd = [parts[0].accelerations]
    for p in parts[1:]:  # drop each segment's first sample (== the previous segment's last)
        q.append(p.positions[1:])
        qd.append(p.velocities[1:])
        qdd.append(p.accelerations[1:])
    q, qd, qdd = np.concatenate(q), np.concatenate(qd), np.concatenate(qdd)
    times = np.arange(len(q)) * dt
    # each segment's last step may be shorter than dt; the samples are still dt apart
    # in the stream, which only makes the motion slower at the joins.
    return Trajectory(q, qd, qdd, times, float(times[-1]), float(dt))
