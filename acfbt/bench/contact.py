"""``acfbt bench contact``: what the particles' PhysX contact offset costs and changes in a
drink serve, measured against ManiSkill's default (0.02 m) in the same run.

Most of a drink serve's wall time is physics (``acfbt bench episode``'s ``physics_wall_s``),
and most of that is particle contacts: PhysX pairs two shapes once they are nearer than
the sum of their contact offsets, so at 0.02 m every 9 mm particle pairs with everything
within about 4 cm of it. The task option ``particle_contact_offset`` shrinks that. Per offset
the benchmark runs ``acfbt bench episode``'s episodes (the same tree, perception and seeds)
and prints their outcome beside their cost; ``physics_ratio`` and ``wall_ratio`` are the
offset's physics and episode wall time over the default's. A smaller offset is only worth
having where the outcome (successes, pour ratio, simulated time) stays what it was.
"""

from __future__ import annotations

from typing import Any

from acfbt.bench.episode import PERCEPTION, SEEDS, TREE, bench_episode

DEFAULT_OFFSET = 0.02
"""ManiSkill's scene contact offset, which the particles keep unless told otherwise."""
OFFSETS = (0.005,)
"""The smaller offsets measured against the default."""
KEPT = ("successes", "sim_time_mean_s", "pour_ratio_mean", "ik_solves_p50")
COST = ("wall_time_mean_s", "physics_wall_s", "floor_wall_s", "floor_ratio")


def bench_contact(
    offsets: tuple[float, ...] = OFFSETS,
    seeds: tuple[int, ...] = SEEDS,
    tree: str = TREE,
    perception: str = PERCEPTION,
) -> dict[str, Any]:
    """Per contact offset (the default first): the episodes' outcome and cost (see module doc)."""
    rows: list[dict[str, Any]] = []
    for offset in (DEFAULT_OFFSET, *offsets):
        options = {} if offset == DEFAULT_OFFSET else {"particle_contact_offset": offset}
        figures = bench_episode(seeds, tree, perception, options=options, startup=False)
        rows.append({"particle_contact_offset": offset, **{k: figures[k] for k in (*KEPT, *COST)}})
    reference = rows[0]
    for row in rows:
        row["physics_ratio"] = round(row["physics_wall_s"] / reference["physics_wall_s"], 3)
        row["wall_ratio"] = round(row["wall_time_mean_s"] / reference["wall_time_mean_s"], 3)
    return {"tree": tree, "perception": perception, "seeds": list(seeds), "offsets": rows}
