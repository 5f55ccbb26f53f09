"""Per-row statistics: success rate with a 95 % Wilson score interval, mean times, and a
histogram of failure reasons."""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field

from acfbt.run.results import TrialRecord
from acfbt.run.suite import Row

Z95 = 1.959963984540054
"""The two-sided 95 % normal quantile."""


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of ``k`` successes in ``n`` trials, clipped to [0, 1]."""
    if n <= 0:
        return (0.0, 1.0)
    if not 0 <= k <= n:
        raise ValueError(f"successes must be in [0, {n}], got {k}")
    p = k / n
    z2 = z * z
    denom = 1 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom
    lo, hi = centre - half, centre + half
    # exact ends at k = 0 and k = n (rounding would leave 1e-17 off)
    return (0.0 if k == 0 else max(0.0, lo), 1.0 if k == n else min(1.0, hi))


@dataclass
class RowStats:
    """What the table shows for one row."""

    name: str
    tree: str
    trials: int
    successes: int
    rate: float
    ci95: tuple[float, float]
    failures: dict[str, int] = field(default_factory=dict)
    paper_rate: float | None = None
    mean_sim_time: float = 0.0
    mean_wall_time: float = 0.0
    planned: int = 0
    crashes: int = 0
    median_wall_time: float = 0.0
    p95_wall_time: float = 0.0
    """The 95th percentile of the wall times (linear between ranks, as numpy's): the tail."""
    ran: int = 0
    """Trials that ran to an end (no ERROR): the times are over these."""

    def to_json(self) -> dict:
        return {
            "name": self.name,
            "tree": self.tree,
            "trials": self.trials,
            "successes": self.successes,
            "rate": self.rate,
            "ci95": [self.ci95[0], self.ci95[1]],
            "failures": dict(self.failures),
            "paper_rate": self.paper_rate,
            "mean_sim_time": self.mean_sim_time,
            "mean_wall_time": self.mean_wall_time,
            "median_wall_time": self.median_wall_time,
            "p95_wall_time": self.p95_wall_time,
            "crashes": self.crashes,
        }


def _p95(values: list[float]) -> float:
    if len(values) < 2:
        return float(values[0]) if values else 0.0
    return statistics.quantiles(values, n=20, method="inclusive")[-1]


def row_stats(row: Row, records: Iterable[TrialRecord]) -> RowStats:
    """Statistics of ``row`` over its ``records``: errors count as failed trials, crashes
    (the worker died) are no trial at all and are only counted; the times are over the
    trials that ran to an end."""
    every = list(records)
    recs = [r for r in every if not r.crashed]
    n = len(recs)
    k = sum(1 for r in recs if r.task_success)
    failures = Counter(r.failure_reason or "unknown" for r in recs if not r.task_success)
    ran = [r for r in recs if r.status != "ERROR"]
    walls = sorted(r.wall_time for r in ran)
    return RowStats(
        name=row.name,
        tree=str(row.tree),
        trials=n,
        successes=k,
        rate=k / n if n else 0.0,
        ci95=wilson(k, n),
        failures=dict(failures.most_common()),
        paper_rate=row.paper_rate,
        mean_sim_time=sum(r.sim_time for r in ran) / len(ran) if ran else 0.0,
        mean_wall_time=sum(walls) / len(walls) if walls else 0.0,
        planned=row.trials,
        crashes=len(every) - n,
        median_wall_time=statistics.median(walls) if walls else 0.0,
        p95_wall_time=_p95(walls),
        ran=len(ran),
    )


def summarize(rows: list[Row], records: Iterable[TrialRecord], seed: int) -> list[RowStats]:
    """One ``RowStats`` per row from the records of its planned trials (seed .. seed+n-1)."""
    by_key = {r.key: r for r in records}
    out = []
    for row in rows:
        recs = [
            by_key[key] for key in (row.key(seed + i) for i in range(row.trials)) if key in by_key
        ]
        out.append(row_stats(row, recs))
    return out
