"""The two seed ranges: development seeds to debug on, report seeds for published figures.

Development seeds (0-4999) are free to open, trace, film and fix. Report seeds (from
100000; 100000-100099 for a 100-trial row) are what the results page is measured on, at the
final code, and nobody opens a single report-seed episode to fix it: a rate measured on the
seeds it was tuned on is a training-set number. ``acfbt eval --suite paper`` runs on the
report seeds unless ``--seed`` says otherwise.
"""

from __future__ import annotations

DEVELOPMENT_SEEDS = range(0, 5000)
"""Seeds for debugging and tuning: scenario tests, ``acfbt run``, development evaluations."""

REPORT_SEED = 100_000
"""The first report seed; trial ``i`` of a row runs seed ``REPORT_SEED + i``."""

REPORT_SEEDS = range(REPORT_SEED, REPORT_SEED + 100_000)
"""Held-out seeds the published table is measured on (never opened to fix an episode)."""


def seed_range(seed: int) -> str:
    """``"development"``, ``"report"`` or ``"other"``: which range ``seed`` belongs to."""
    if seed in DEVELOPMENT_SEEDS:
        return "development"
    if seed in REPORT_SEEDS:
        return "report"
    return "other"


def describe(seeds: list[int]) -> str:
    """``"100000-100099 (report)"``: the span of ``seeds`` in each range they fall in, with
    their count where the span has gaps; ``"7 (development); 100000-100003 (report)"``."""
    if not seeds:
        return "none"
    groups: dict[str, set[int]] = {}
    for s in seeds:
        groups.setdefault(seed_range(s), set()).add(s)
    parts = []
    for name, group in sorted(groups.items(), key=lambda kv: min(kv[1])):
        lo, hi = min(group), max(group)
        span = str(lo) if lo == hi else f"{lo}-{hi}"
        if len(group) != hi - lo + 1:
            span += f", {len(group)} seeds"
        parts.append(f"{span} ({name})")
    return "; ".join(parts)
