"""``acfbt bench pour``: spill and pour ratio against the pour's tilt and return speeds,
and what ending the hold when the flow stops saves.

Plays the library's ``pour.yaml`` (``ACF-Pour-v1``, oracle perception: the curve is about
the motion, not about seeing) on fixed development seeds once per setting of
``robust_pour``'s ``tilt_speed``, ``return_speed``, ``flow_stop_s`` and ``transport_speed``, and reports per
setting the successes, the mean pour ratio (received / poured), the particles that left
the pourer but missed the receiver, and the simulated seconds of the pour's tilt, hold and
return. The settings are the points of the curve (:data:`SETTINGS`); the last is the
shipped default.
"""

from __future__ import annotations

import tempfile
from collections import defaultdict
from pathlib import Path
from typing import Any

from acfbt.bench.phases import phase_of
from acfbt.bench.tasks import LIBRARY

SEEDS = tuple(range(10))
"""Development seeds (0-4999 are for tuning)."""

SLOW = {"tilt_speed": 0.12, "return_speed": 0.3, "flow_stop_s": 0.0, "transport_speed": 0.5}
"""The pour's former defaults: a slow tilt, a fixed 3 s hold."""

SETTINGS: tuple[dict[str, float], ...] = (
    *({**SLOW, "tilt_speed": v} for v in (0.12, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0)),
    {**SLOW, "tilt_speed": 0.45, "return_speed": 0.6},
    {**SLOW, "tilt_speed": 0.45, "flow_stop_s": 0.5},
    {"tilt_speed": 1.0, "return_speed": 1.0, "flow_stop_s": 0.5, "transport_speed": 1.0},
    {"tilt_speed": 0.45, "return_speed": 0.6, "flow_stop_s": 0.5, "transport_speed": 1.0},
)
"""The points of the curve: tilt speeds with the former return, hold and transport; then,
at tilt 0.45, a faster return, the flow-stop hold; the drink serve's pours (the fastest
tilt and return, at the joint limits); and the shipped defaults, the last."""

POUR_PHASES = ("tilt", "hold", "return")
"""The pour's phases timed (the transport before them does not depend on these speeds)."""


def _tree(setting: dict[str, float], folder: Path) -> Path:
    """``pour.yaml`` with ``setting`` passed to its ``robust_pour`` call."""
    text = (LIBRARY / "pour.yaml").read_text()
    text = text.replace("include: [common.yaml]", "include: [acfbt:common.yaml]")
    call = 'with: {receiver: "{receiver}"}'
    if call not in text:
        raise RuntimeError(f"pour.yaml no longer calls robust_pour with {call}")
    extra = ", ".join(f"{k}: {v}" for k, v in setting.items())
    text = text.replace(call, f'with: {{receiver: "{{receiver}}", {extra}}}')
    path = folder / ("pour_" + "_".join(f"{v:g}" for v in setting.values()) + ".yaml")
    path.write_text(text)
    return path


def bench_pour_speed(
    seeds: tuple[int, ...] = SEEDS, settings: tuple[dict[str, float], ...] = SETTINGS
) -> dict[str, Any]:
    """One row of figures per setting (see the module doc)."""
    from acfbt.run.episode_factory import EpisodePool
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import load_tree
    from acfbt.trees.spec import PerceptionSpec

    rows = []
    pool = EpisodePool()
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for setting in settings:
                spec = load_tree(_tree(setting, Path(tmp)))
                successes, ratios, missed, phases = 0, [], [], defaultdict(float)
                for seed in seeds:
                    episode = pool.get(spec.task, PerceptionSpec("oracle"), seed)
                    clock = {"t": 0.0}

                    def on_tick(info, clock=clock, phases=phases) -> None:
                        key = phase_of(info.active, info.feedback)
                        for name in POUR_PHASES:
                            if key.startswith(f"pour: {name}"):
                                phases[name] += info.sim_time - clock["t"]
                        clock["t"] = info.sim_time

                    result = run_tree(spec, episode, seed=seed, on_tick=on_tick)
                    successes += bool(result.task_success)
                    for goal in result.goal or []:
                        if goal["predicate"] == "poured" and goal["value"]["lost"] > 0:
                            ratios.append(goal["value"]["ratio"])
                            missed.append(goal["value"]["lost"] - goal["value"]["received"])
                n = len(seeds)
                rows.append(
                    {
                        **setting,
                        "successes": f"{successes}/{n}",
                        "ratio_mean": round(sum(ratios) / len(ratios), 3) if ratios else None,
                        "missed_mean": round(sum(missed) / len(missed), 2) if missed else None,
                        **{f"{k}_sim_s": round(phases[k] / n, 2) for k in POUR_PHASES},
                    }
                )
    finally:
        pool.close()
    return {"task": "ACF-Pour-v1", "perception": "oracle", "seeds": list(seeds), "curve": rows}
