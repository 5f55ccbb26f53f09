"""The results table (rich) and its JSON form."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.table import Table

from acfbt.run.stats import RowStats

TOP_REASONS = 3
WIDE = 160


def to_json(stats: list[RowStats], perception: str | None, seed: int) -> dict[str, Any]:
    """``{"rows": [...], "perception": ..., "seed": S}``, rates as fractions in [0, 1]."""
    return {"rows": [s.to_json() for s in stats], "perception": perception, "seed": seed}


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.2f}"


def table(stats: list[RowStats], perception: str | None = None, seed: int = 0) -> Table:
    title = f"success rates (seeds from {seed}"
    title += f", perception {perception})" if perception else ")"
    t = Table(title=title)
    t.add_column("task", style="bold", no_wrap=True)
    t.add_column("trials", justify="right")
    t.add_column("successes", justify="right")
    t.add_column("rate %", justify="right")
    t.add_column("95 % CI", justify="right")
    t.add_column("paper %", justify="right")
    t.add_column("sim s", justify="right")
    t.add_column("wall s", justify="right")
    t.add_column("failure reasons", overflow="fold")
    for s in stats:
        trials = str(s.trials) if s.trials == s.planned else f"{s.trials}/{s.planned}"
        if s.crashes:
            trials += f" (+{s.crashes} crashed)"
        reasons = sorted(s.failures.items(), key=lambda kv: (-kv[1], kv[0]))
        shown = [f"{n}x {r}" for r, n in reasons[:TOP_REASONS]]
        if len(reasons) > TOP_REASONS:
            rest = sum(n for _, n in reasons[TOP_REASONS:])
            shown.append(f"{rest}x other ({len(reasons) - TOP_REASONS} reasons)")
        t.add_row(
            s.name,
            trials,
            str(s.successes),
            _pct(s.rate),
            f"[{_pct(s.ci95[0])}, {_pct(s.ci95[1])}]",
            _pct(s.paper_rate),
            f"{s.mean_sim_time:.2f}",
            f"{s.mean_wall_time:.2f}",
            "\n".join(shown),
        )
    return t


def print_table(
    stats: list[RowStats],
    perception: str | None = None,
    seed: int = 0,
    console: Console | None = None,
) -> None:
    if console is None:
        console = Console()
        if not console.is_terminal:  # a file or pipe: do not squeeze the table into 80 columns
            console = Console(width=WIDE)
    console.print(table(stats, perception, seed))
