"""The results page: ``acfbt report`` writes ``docs/results.md`` from trial records.

The page states what acfbt achieves now and how to reproduce it, and nothing else: one table
per perception (successes/trials, rate, Wilson 95 % interval, mean, median and 95th-percentile
wall time, the paper's figure, crashed trials apart), the failure classes per row
(:mod:`~acfbt.run.taxonomy`), the commits and seeds the records came from, the
machine, a PNG chart of the rates with their intervals, and the perception accuracy from
``acfbt perception evaluate --json`` files. Everything on it is computed from its inputs, in a
fixed order, so the same records give the same page byte for byte.
"""

from __future__ import annotations

import json
import shlex
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path, PurePosixPath
from typing import Any

from acfbt.run.results import TrialRecord, in_library, keep_latest, scan_results, shown_tree
from acfbt.run.stats import RowStats, row_stats
from acfbt.run.suite import PAPER_SUITE, YCB_SUITE
from acfbt.run.suite import Row as SuiteRow
from acfbt.run.taxonomy import failure_class
from acfbt.seeds import describe

PERCEPTION_ORDER = ("oracle", "acfnet")
"""Perceptions in the order their tables appear (others follow, alphabetically)."""

METRICS = {"10deg_2cm": "10°\\|2cm", "15deg_2cm": "15°\\|2cm", "10deg_5cm": "10°\\|5cm",
           "15deg_5cm": "15°\\|5cm"}  # fmt: skip
"""The paper's thresholds: ``acfbt perception evaluate --json`` keys, their column heads."""


@dataclass
class Row:
    """One row of a table: the records of one task row under one perception."""

    name: str
    perception: str
    records: list[TrialRecord] = field(default_factory=list)
    paper_rate: float | None = None

    @property
    def trials(self) -> list[TrialRecord]:
        """The records that are trials (crashes are not)."""
        return [r for r in self.records if not r.crashed]

    @property
    def stats(self) -> RowStats:
        """The row's statistics, as ``acfbt eval`` computes them."""
        tree = Path(self.records[0].tree) if self.records else Path(self.name)
        row = SuiteRow(self.name, tree, len(self.records), self.perception, None, self.paper_rate)
        return row_stats(row, self.records)


@dataclass
class Inputs:
    """What the page is built from, and what was wrong with it."""

    rows: list[Row]
    accuracy: list[tuple[str, dict[str, Any]]]
    errors: list[str]
    warnings: list[str]
    files: list[tuple[str, int]]
    measured: list[str] = field(default_factory=list)
    """The ``acfbt eval`` command that reproduces each results file's records."""
    bench: list[tuple[str, dict[str, Any]]] = field(default_factory=list)
    """``acfbt bench ... --json`` outputs: (file, data)."""


PAPER_ROWS = {Path(f).stem: (name, rate, i) for i, (name, f, rate, _) in enumerate(PAPER_SUITE)}
"""Library tree file stem -> (paper row name, paper rate in %, paper order)."""
YCB = "YCB "
"""The prefix of a YCB row's name on the page: its table is the YCB one."""
YCB_ROWS = {
    Path(f).stem: (YCB + name, rate, len(PAPER_SUITE) + 1 + i)
    for i, (name, f, rate, _) in enumerate(YCB_SUITE)
}
"""Library tree file stem of the YCB suite -> (page row name, paper rate in %, order)."""


def _row_name(record: TrialRecord) -> tuple[str, float | None, int]:
    """(row name, paper rate, order): a library tree of the paper's table by its row there
    (wherever the checkout that ran it lay), any other tree by its own row name."""
    tree = Path(record.tree)
    paper = (PAPER_ROWS.get(tree.stem) or YCB_ROWS.get(tree.stem)) if in_library(tree) else None
    if paper is not None:
        return paper[0], paper[1] / 100.0, paper[2]
    return record.row or tree.stem, None, len(PAPER_SUITE)


def load_inputs(
    results: Sequence[str | Path],
    accuracy: Sequence[str | Path] = (),
    bench: Sequence[str | Path] = (),
) -> Inputs:
    """Read every results and accuracy file, keeping what parsed. Of several records of one
    (row, perception, seed) the last read wins (a crash that ``--resume`` ran again), except
    that a crash never hides an outcome; two outcomes of one trial are warned about."""
    errors: list[str] = []
    warns: list[str] = []
    latest: dict[tuple[str, str, int], TrialRecord] = {}
    meta: dict[tuple[str, str], tuple[float | None, int]] = {}
    files = []
    measured: list[str] = []
    for path in results:
        records, errs, torn = scan_results(path)
        errors += errs
        warns += torn
        files.append((str(path), len(records) if Path(path).exists() else -1))
        measured += eval_commands(str(path), records)
        for r in records:
            name, paper, order = _row_name(r)
            key = (name, r.perception, r.seed)
            if keep_latest(latest, key, r):
                warns.append(
                    f"{path}: {name} ({r.perception}) seed {r.seed} has a second outcome; "
                    "the later one is used"
                )
            meta[(name, r.perception)] = (paper, order)
    grouped: dict[tuple[str, str], Row] = {}
    for (name, perception, _), record in sorted(latest.items(), key=lambda kv: kv[0][2]):
        row = grouped.setdefault(
            (name, perception), Row(name, perception, paper_rate=meta[(name, perception)][0])
        )
        row.records.append(record)
    rows = sorted(grouped.values(), key=lambda r: (meta[(r.name, r.perception)][1], r.name))
    acc = []
    for path in accuracy:
        try:
            data = json.loads(Path(path).read_text(encoding="utf-8"))
            _check_accuracy(data)
        except FileNotFoundError:
            errors.append(f"{path}: no such accuracy file")
            continue
        except (OSError, ValueError) as exc:
            line = getattr(exc, "lineno", None)
            errors.append(f"{path}:{line or 1}: {exc}")
            continue
        acc.append((Path(path).stem, data))
    benches = []
    for path in bench:
        try:
            data = json.loads(Path(path).read_text(encoding="utf-8"))
            if not (isinstance(data, dict) and {"machine", "date"} <= set(data)):
                raise ValueError("not the output of `acfbt bench ... --json`")
        except FileNotFoundError:
            errors.append(f"{path}: no such benchmark file")
            continue
        except (OSError, ValueError) as exc:
            errors.append(f"{path}:{getattr(exc, 'lineno', None) or 1}: {exc}")
            continue
        benches.append((str(path), data))
    return Inputs(rows, acc, errors, warns, files, measured, benches)


def _check_accuracy(data: Any) -> None:
    """Refuse what is not the output of ``acfbt perception evaluate --json``."""
    what = "not the output of `acfbt perception evaluate --json`"
    if not isinstance(data, dict) or not isinstance(data.get("map"), dict):
        raise ValueError(f"{what}: no 'map' of part classes")
    for part, values in data["map"].items():
        if not isinstance(values, dict) or not all(
            v is None or isinstance(v, (int, float)) for v in values.values()
        ):
            raise ValueError(f"{what}: 'map.{part}' is not a table of numbers")
    det = data.get("detection_ap", {})
    if not isinstance(det, dict) or not all(
        v is None or isinstance(v, (int, float)) for v in det.values()
    ):
        raise ValueError(f"{what}: 'detection_ap' is not a table of numbers")
    for key in ("latency_ms", "images"):
        if data.get(key) is not None and not isinstance(data[key], (int, float)):
            raise ValueError(f"{what}: '{key}' is not a number")
    named = data.get("named", {})
    if not isinstance(named, dict) or not all(
        isinstance(rows, dict)
        and all(
            isinstance(row, dict) and all(isinstance(n, int) for n in row.values())
            for row in rows.values()
        )
        for rows in named.values()
    ):
        raise ValueError(f"{what}: 'named' is not a table of counts")


def eval_commands(path: str, records: list[TrialRecord]) -> list[str]:
    """The ``acfbt eval`` commands (one per perception) that produce ``records`` again into
    ``path``: the trees (as :func:`shown_tree` names them), the trial count and the first
    seed of each."""
    by_perception: dict[str, dict[str, list[int]]] = {}
    order: dict[str, int] = {}
    for r in records:
        tree = Path(r.tree)
        shown = shown_tree(tree)
        by_perception.setdefault(r.perception, {}).setdefault(shown, []).append(r.seed)
        order.setdefault(shown, _row_name(r)[2])
    out = []
    for perception in sorted(by_perception):
        trees = by_perception[perception]
        names = sorted(trees, key=lambda t: (order[t], t))
        counts = {len(set(trees[t])) for t in names}
        firsts = {min(trees[t]) for t in names}
        trials = f"--trials {counts.pop()}" if len(counts) == 1 else "--trials N"
        seed = f"--seed {firsts.pop()}" if len(firsts) == 1 else "--seed S"
        out.append(
            " ".join(["acfbt eval", *names, trials, seed, "--perception", perception, "--workers 2",
                      "--out", path, "--resume"])
        )  # fmt: skip
    return out


def _pct(x: float | None, digits: int = 1) -> str:
    return "-" if x is None else f"{100 * x:.{digits}f} %"


def _short(commit: str | None) -> str:
    if not commit:
        return "unknown"
    sha, _, dirty = commit.partition("-")
    return f"`{sha[:7]}`" + (" (uncommitted changes)" if dirty else "")


def _perceptions(rows: list[Row]) -> list[str]:
    names = {r.perception for r in rows}
    known = [p for p in PERCEPTION_ORDER if p in names]
    return known + sorted(names - set(known))


def _table(rows: list[Row]) -> list[str]:
    out = [
        "| task | successes / trials | rate | 95 % Wilson | mean wall s | median wall s "
        "| p95 wall s | mean sim s | paper | crashed | seeds | commit |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        st = row.stats
        n, k, (lo, hi) = st.trials, st.successes, st.ci95
        commits = sorted({_short(r.commit) for r in row.records})
        interval = f"{100 * lo:.1f}-{100 * hi:.1f} %" if n else "-"
        mean_wall = f"{st.mean_wall_time:.1f}" if st.ran else "-"
        median_wall = f"{st.median_wall_time:.1f}" if st.ran else "-"
        p95_wall = f"{st.p95_wall_time:.1f}" if st.ran else "-"
        mean_sim = f"{st.mean_sim_time:.1f}" if st.ran else "-"
        out.append(
            f"| {row.name.replace('|', '/')} | {k}/{n} | {_pct(st.rate if n else None)} "
            f"| {interval} | {mean_wall} | {median_wall} | {p95_wall} "
            f"| {mean_sim} | {_pct(row.paper_rate, 2)} "
            f"| {st.crashes} | {describe([r.seed for r in row.records])} "
            f"| {', '.join(commits)} |"
        )
    return out


def _failures(rows: list[Row]) -> list[str]:
    out = []
    for row in rows:
        classes = Counter(failure_class(r.failure_reason) for r in row.trials if not r.task_success)
        crashes = Counter(r.failure_reason or "crash" for r in row.records if r.crashed)
        if not classes and not crashes:
            continue
        items = sorted(classes.items(), key=lambda kv: (-kv[1], kv[0]))
        parts = [f"{cls} {n}" for cls, n in items]
        line = f"- **{row.name}** ({sum(classes.values())} failed): " + (
            "; ".join(parts) if parts else "none"
        )
        if crashes:
            crashed = "; ".join(f"{why} {n}" for why, n in sorted(crashes.items()))
            line += f". Crashed, not counted: {crashed}"
        out.append(line)
    return out or ["- none"]


def _machines(rows: list[Row]) -> list[str]:
    seen = Counter()
    for row in rows:
        for r in row.records:
            m = r.machine or {}
            key = (
                f"{m.get('cores', '?')} cores, {m.get('cpu', 'unknown CPU')}, "
                f"{m.get('system', 'unknown system')}"
                if m
                else "not recorded"
            )
            seen[key] += 1
    return [f"- {key} ({n} records)" for key, n in sorted(seen.items())]


def _accuracy(acc: list[tuple[str, dict[str, Any]]]) -> list[str]:
    if not acc:
        return []
    out = ["## Perception accuracy", ""]
    out.append(
        "AP of each part class at the paper's thresholds (angle | keypoint distance), from "
        "`acfbt perception evaluate --json`; mug detection AP; latency per camera view; "
        "what each object was named (the estimator's object nearest its container, or for "
        "a utensil its stir part, within 5 cm; missed: none there)."
    )
    for label, data in acc:
        out += ["", f"### {label}", ""]
        out.append("| part | " + " | ".join(METRICS.values()) + " |")
        out.append("|---|" + "---|" * len(METRICS))
        for part, values in data["map"].items():
            cells = ["-" if values.get(m) is None else f"{values[m]:.3f}" for m in METRICS]
            out.append(f"| {part} | " + " | ".join(cells) + " |")
        det = data.get("detection_ap") or {}
        dets = ", ".join(
            f"{k.replace('mug_', '')} {'-' if v is None else f'{v:.3f}'}"
            for k, v in sorted(det.items())
        )
        facts = [f"{data.get('images', '?')} views"]
        if dets:
            facts.append(f"mug detection AP: {dets}")
        if data.get("latency_ms") is not None:
            facts.append(f"latency {data['latency_ms']:.1f} ms per view")
        out += ["", "; ".join(facts) + "."]
        out += _named(data.get("named") or {})
    return out + [""]


def _named(named: dict[str, dict[str, dict[str, int]]]) -> list[str]:
    """What each ground-truth object was named in the views of each clutter level."""
    if not named:
        return []
    groups = sorted(named)
    categories = sorted({c for rows in named.values() for c in rows})
    out = ["", "| object | " + " | ".join(f"named in {g} views" for g in groups) + " |"]
    out.append("|---|" + "---|" * len(groups))
    for category in categories:
        cells = []
        for g in groups:
            row = named[g].get(category, {})
            order = sorted(row, key=lambda k: (k != category, k == "missed", -row[k], k))
            cells.append(", ".join(f"{k} {row[k]}" for k in order) or "-")
        out.append(f"| {category} | " + " | ".join(cells) + " |")
    return out


def _figure(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3g}" if abs(value) < 1000 else f"{value:.0f}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {_figure(v)}" for k, v in value.items())
    if isinstance(value, list):
        return ", ".join(_figure(v) for v in value) or "none"
    return str(value)


def _speed(bench: list[tuple[str, dict[str, Any]]]) -> list[str]:
    """One table per ``acfbt bench --json`` file: every figure it measured."""
    if not bench:
        return []
    lines = ["## Speed", ""]
    for path, data in bench:
        names = [k for k, v in data.items() if isinstance(v, dict)]
        lines += [
            f"`acfbt bench {' '.join(names)} --json > {path}` on {data['machine']}, "
            f"{data['date']}, at {_short(data.get('commit'))}:",
            "",
        ]
        for name in names:
            figures = data[name]
            curves = {k: v for k, v in figures.items() if _is_curve(v)}
            lines += [f"| {name} | value |", "|---|---|"]
            lines += [
                f"| {k} | {_figure(v)} |"
                for k, v in figures.items()
                if k not in ("per_file_ms", "bench_wall_s") and k not in curves
            ]
            lines.append("")
            for k, points in curves.items():
                keys = list(dict.fromkeys(key for point in points for key in point))
                lines += [f"{name} {k}:", ""]
                lines += ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
                lines += [
                    "| " + " | ".join(_figure(point.get(key, "")) for key in keys) + " |"
                    for point in points
                ]
                lines.append("")
    return lines


def _is_curve(value: Any) -> bool:
    """A benchmark's list of measured points (one dict of figures each)."""
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def pour_curve(bench: list[tuple[str, dict[str, Any]]]) -> list[dict[str, Any]]:
    """The points of ``acfbt bench pour``'s curve, if one of the files has them."""
    for _, data in bench:
        curve = data.get("pour", {}).get("curve") if isinstance(data.get("pour"), dict) else None
        if _is_curve(curve):
            return curve
    return []


def pour_curve_png(points: list[dict[str, Any]], path: Path) -> None:
    """Pour ratio and missed particles against tilt speed (the default return and hold),
    and the pour's simulated seconds; the other settings as labelled points."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    base = points[0]
    fixed = [k for k in ("return_speed", "flow_stop_s", "transport_speed") if k in base]
    line = sorted(
        (p for p in points if all(p.get(k) == base[k] for k in fixed)),
        key=lambda p: p["tilt_speed"],
    )
    others = [p for p in points if p not in line]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9.0, 3.4), dpi=100)
    xs = [p["tilt_speed"] for p in line]
    ax.plot(xs, [p["ratio_mean"] for p in line], "o-", label="pour ratio")
    ax.set_xlabel("tilt speed (fraction of the joint limits)")
    ax.set_ylabel("received / poured")
    ax.set_ylim(0, 1.05)
    ax2 = ax.twinx()
    ax2.plot(xs, [p["missed_mean"] for p in line], "s--", color="tab:red", label="missed")
    ax2.set_ylabel("particles missing the receiver", color="tab:red")
    ax.grid(alpha=0.3)

    def pour_s(p):
        return p["tilt_sim_s"] + p["hold_sim_s"] + p["return_sim_s"]

    bx.plot(xs, [pour_s(p) for p in line], "o-", label=", ".join(f"{k} {base[k]:g}" for k in fixed))
    for p in others:
        label = ", ".join(f"{k.replace('_speed', '')} {p[k]:g}" for k in ("tilt_speed", *fixed))
        bx.scatter([p["tilt_speed"]], [pour_s(p)], marker="x", s=60, label=label, zorder=3)
    bx.set_xlabel("tilt speed")
    bx.set_ylabel("tilt + hold + return, simulated s")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png", metadata={"Software": None})
    plt.close(fig)


def render(inputs: Inputs, command: str, chart: str | None) -> str:
    """The page's Markdown."""
    rows = inputs.rows
    seeds = [r.seed for row in rows for r in row.records]
    commits = sorted({_short(r.commit) for row in rows for r in row.records})
    lines = [
        "# Results",
        "",
        "What acfbt achieves, measured by its own commands in ManiSkill 3 / SAPIEN 3 (CPU "
        "PhysX, lavapipe rendering) with a Panda arm. The task rows are the paper's (arXiv "
        "2010.08202, its table of task success: CoppeliaSim, its own objects and perception) "
        "run on acfbt's objects.",
        "",
        f"- Seeds: {describe(seeds)}. Report seeds (100000 and up) are held out: nobody opens "
        "a report-seed episode to tune or fix it; development seeds (0-4999) are for that.",
        f"- Code: {', '.join(commits) if commits else 'none'}.",
        "- Machine:",
        *[f"  {m}" for m in _machines(rows)],
        "- Wall times are per episode, start-up excluded; a crashed trial (its worker died) "
        "is no task outcome: it is counted apart and left out of the rate.",
        "",
        "The records were measured with (the worker count changes no episode)",
        "",
        "```sh",
        *inputs.measured,
        "```",
        "",
        "and this page is written by `acfbt report` from the records it cites; regenerate it with",
        "",
        "```sh",
        command,
        "```",
        "",
    ]
    for ycb in (False, True):
        for perception in _perceptions(rows):
            mine = [r for r in rows if r.perception == perception and r.name.startswith(YCB) == ycb]
            if not mine:
                continue
            if ycb:
                mine = [replace(r, name=r.name[len(YCB) :]) for r in mine]
                lines += [
                    f"## Task success with YCB objects: {perception} perception",
                    "",
                    "The paper's tasks and trees with the YCB objects' scans (`--suite ycb`: "
                    "the `ACF-YCB-*` tasks, their distractors YCB objects too, all in their "
                    "own colours).",
                    "",
                ]
            else:
                lines += [f"## Task success: {perception} perception", ""]
            lines += _table(mine)
            lines += ["", "Failure classes per row:", ""]
            lines += _failures(mine)
            lines.append("")
    if chart:
        lines += [f"![success rates with 95 % Wilson intervals]({chart})", ""]
    lines += _accuracy(inputs.accuracy)
    lines += _speed(inputs.bench)
    if chart and pour_curve(inputs.bench):
        where = PurePosixPath(chart).with_name(POUR_CURVE_PNG).as_posix()  # beside the chart
        lines += [f"![pour ratio, missed particles and pour time against tilt speed]({where})", ""]
    lines += ["## Records", ""]
    lines += [
        f"- `{path}`: " + (f"{n} records" if n >= 0 else "missing") for path, n in inputs.files
    ]
    lines.append("")
    return "\n".join(lines)


def chart_png(rows: list[Row], path: Path) -> None:
    """Bars of each row's rate per perception, Wilson whiskers, the paper's rate as a tick."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(r.name for r in rows))
    perceptions = _perceptions(rows)
    width = 0.8 / max(1, len(perceptions) + 1)
    fig, ax = plt.subplots(figsize=(max(6.0, 1.3 * len(names)), 3.6), dpi=100)
    by = {(r.name, r.perception): r for r in rows}
    for j, perception in enumerate(perceptions):
        xs, ys, err = [], [], [[], []]
        for i, name in enumerate(names):
            row = by.get((name, perception))
            if row is None or not row.trials:
                continue
            st = row.stats
            lo, hi = st.ci95
            xs.append(i + (j - len(perceptions) / 2 + 0.5) * width)
            ys.append(100 * st.rate)
            err[0].append(100 * (st.rate - lo))
            err[1].append(100 * (hi - st.rate))
        ax.bar(xs, ys, width, yerr=err, capsize=3, label=perception)
    paper = {r.name: r.paper_rate for r in rows if r.paper_rate is not None}
    if paper:
        px = [i for i, name in enumerate(names) if name in paper]
        ax.scatter(
            px, [100 * paper[names[i]] for i in px], marker="_", s=600, color="black",
            label="paper", zorder=3,
        )  # fmt: skip
    ax.set_xticks(range(len(names)), names, rotation=20, ha="right")
    ax.set_ylabel("task success %")
    ax.set_ylim(0, 105)
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png", metadata={"Software": None})
    plt.close(fig)


def command_line(
    results: Sequence[str], accuracy: Sequence[str], out: str, bench: Sequence[str] = ()
) -> str:
    """The ``acfbt report`` command that rebuilds the page from the same files."""
    parts = ["acfbt", "report", *results]
    for a in accuracy:
        parts += ["--accuracy", a]
    for b in bench:
        parts += ["--bench", b]
    parts += ["-o", out]
    return " ".join(shlex.quote(str(p)) for p in parts)


POUR_CURVE_PNG = "pour_speed.png"
"""The pour curve's chart, beside the success chart."""


def chart_path_for(out: str | Path, chart: str | Path | None = None) -> Path:
    """Where the chart goes: ``chart``, else ``<out dir>/<out stem>/success_rates.png``."""
    out = Path(out)
    return Path(chart) if chart is not None else out.parent / out.stem / "success_rates.png"


def build_page(
    results: Sequence[str | Path],
    out: str | Path,
    accuracy: Sequence[str | Path] = (),
    chart: str | Path | None = None,
    bench: Sequence[str | Path] = (),
) -> tuple[str, Inputs]:
    """The page's text for these inputs (the chart is linked, not drawn)."""
    out = Path(out)
    inputs = load_inputs(results, accuracy, bench)
    link = None
    if any(r.trials for r in inputs.rows):
        where = chart_path_for(out, chart).resolve()
        try:
            link = where.relative_to(out.resolve().parent).as_posix()
        except ValueError:
            link = where.as_posix()
    command = command_line(
        [str(p) for p in results], [str(a) for a in accuracy], str(out), [str(b) for b in bench]
    )
    return render(inputs, command, link), inputs


def write_page(
    results: Sequence[str | Path],
    out: str | Path,
    accuracy: Sequence[str | Path] = (),
    chart: str | Path | None = None,
    bench: Sequence[str | Path] = (),
) -> Inputs:
    """Write the page and its chart from the complete records; returns the inputs with the
    problems found in them."""
    out = Path(out)
    text, inputs = build_page(results, out, accuracy, chart, bench)
    if any(r.trials for r in inputs.rows):
        chart_png(inputs.rows, chart_path_for(out, chart))
        points = pour_curve(inputs.bench)
        if points:
            pour_curve_png(points, chart_path_for(out, chart).parent / POUR_CURVE_PNG)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    return inputs
