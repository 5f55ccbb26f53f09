"""``acfbt eval ... --report out/eval.html``: the evaluation as one self-contained page.

The success table with Wilson 95 % intervals; per row, a bar chart of its failure reasons
(by the results page's classes, ``acfbt.run.taxonomy``);
every trial a row (seed, outcome, reason, simulated and wall time) linking to its run
report and video where ``--videos-of-failures`` kept them (paths relative to the page).
No scripts, no network access.
"""

from __future__ import annotations

import html
import os
from collections.abc import Iterable
from pathlib import Path

from acfbt.run.results import TrialRecord
from acfbt.run.stats import RowStats
from acfbt.run.taxonomy import failure_class

STYLE = """
body{font:13px/1.4 Helvetica,Arial,sans-serif;margin:16px;color:#222}
table{border-collapse:collapse;margin:6px 0 18px}td,th{border-bottom:1px solid #e4e4e4;padding:3px 8px;text-align:left}
td.n{text-align:right}.ok{color:#17692b}.bad{color:#b3261e}.crash{color:#8a6d00}
h2{font-size:15px;margin:18px 0 4px}
"""


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.1f}"


def _chart(failures: dict[str, int], width: int = 520) -> str:
    """A horizontal bar chart (inline SVG) of failure reasons, commonest first."""
    if not failures:
        return "<p>no failures</p>"
    items = sorted(failures.items(), key=lambda kv: (-kv[1], kv[0]))
    most = max(n for _, n in items)
    row, label = 16, 300
    bars = []
    for i, (reason, n) in enumerate(items):
        y = i * row
        w = max(2, int((width - label - 40) * n / most))
        short = reason if len(reason) <= 60 else reason[:59] + "…"
        bars.append(
            f'<text x="0" y="{y + 11}" font-size="10"><title>{_e(reason)}</title>{_e(short)}</text>'
            f'<rect x="{label}" y="{y + 2}" width="{w}" height="{row - 5}" fill="#f08a8a"/>'
            f'<text x="{label + w + 4}" y="{y + 11}" font-size="10">{n}</text>'
        )
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{row * len(items)}">'
        + "".join(bars)
        + "</svg>"
    )


def _link(path: str | None, page: Path, text: str) -> str:
    if not path:
        return ""
    rel = os.path.relpath(Path(path).resolve(), page.resolve().parent)
    return f'<a href="{_e(rel)}">{_e(text)}</a>'


def write_eval_report(
    stats: list[RowStats],
    records: Iterable[TrialRecord],
    out: Path,
    *,
    perception: str | None = None,
    seed: int = 0,
) -> Path:
    """Write the evaluation page of ``stats`` (one per row) and their ``records``."""
    records = sorted(records, key=lambda r: (r.row, r.perception, r.seed))
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>acfbt evaluation</title><style>{STYLE}</style></head><body>",
        "<h1>Evaluation</h1>",
        f"<p>seeds from {seed}" + (f", perception {_e(perception)}" if perception else "") + "</p>",
        "<table><tr><th>row</th><th>trials</th><th>successes</th><th>rate %</th>"
        "<th>Wilson 95 %</th><th>paper %</th><th>mean sim s</th><th>mean wall s</th></tr>",
    ]
    for s in stats:
        trials = f"{s.trials}" + (f" (+{s.crashes} crashed)" if s.crashes else "")
        parts.append(
            f"<tr><td>{_e(s.name)}</td><td class='n'>{trials}</td><td class='n'>{s.successes}</td>"
            f"<td class='n'>{_pct(s.rate)}</td><td class='n'>{_pct(s.ci95[0])}-{_pct(s.ci95[1])}</td>"
            f"<td class='n'>{_pct(s.paper_rate)}</td><td class='n'>{s.mean_sim_time:.2f}</td>"
            f"<td class='n'>{s.mean_wall_time:.2f}</td></tr>"
        )
    parts.append("</table>")
    for s in stats:
        classes: dict[str, int] = {}
        for reason, n in s.failures.items():  # the results page's failure classes
            key = failure_class(reason)
            classes[key] = classes.get(key, 0) + n
        parts.append(f"<h2>{_e(s.name)}: failure reasons</h2>{_chart(classes)}")
    parts.append(
        "<h2>Trials</h2><table><tr><th>row</th><th>perception</th><th>seed</th><th>outcome</th>"
        "<th>reason</th><th>sim s</th><th>wall s</th><th>run</th></tr>"
    )
    for r in records:
        outcome, cls = (
            ("CRASH", "crash")
            if r.crashed
            else ("success", "ok")
            if r.task_success
            else ("failure", "bad")
        )
        why = r.failure_reason or r.reason or ""
        links = " ".join(
            x for x in (_link(r.report, out, "report"), _link(r.video, out, "video")) if x
        )
        parts.append(
            f"<tr><td>{_e(r.row)}</td><td>{_e(r.perception)}</td><td class='n'>{r.seed}</td>"
            f"<td class='{cls}'>{outcome}</td><td>{_e(why)}</td><td class='n'>{r.sim_time:.2f}</td>"
            f"<td class='n'>{r.wall_time:.2f}</td><td>{links}</td></tr>"
        )
    parts.append("</table></body></html>\n")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("".join(parts), encoding="utf-8")
    return out
