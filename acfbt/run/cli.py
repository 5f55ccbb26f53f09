"""``acfbt eval``: batch-evaluate trees (or the paper's suite) over seeded trials.

::

    acfbt eval [TREE...] [--suite paper|ycb] [--trials N] [--seed S] [--perception NAME]
               [--workers K] [--backend local|ray] [--ray-address ADDR]
               [--out results.jsonl] [--resume] [--json] [--videos-of-failures DIR]
               [--report eval.html]
               [--max-sim-time S]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer
from rich.console import Console

from acfbt.errors import UserError
from acfbt.run.results import TrialRecord
from acfbt.run.suite import Row
from acfbt.run.trial import DEFAULT_PROVIDER_FN, DEFAULT_TRIAL_FN
from acfbt.seeds import REPORT_SEED


def _check_perception(name: str | None) -> None:
    if name is None:
        return
    from acfbt.trees import loader

    known = loader.known_estimators()
    if known is not None and name not in known:
        from acfbt.core.located import suggest

        raise UserError(f"unknown estimator {name!r}{suggest(name, known)}")


class _Progress:
    """One rich progress bar per row with its running success rate, on stderr."""

    def __init__(self, rows: list[Row], enabled: bool) -> None:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

        self.console = Console(stderr=True)
        self.progress = Progress(
            "[progress.description]{task.description}",
            BarColumn(),
            MofNCompleteColumn(),
            "{task.fields[rate]}",
            TimeRemainingColumn(),
            console=self.console,
            disable=not (enabled and self.console.is_terminal),
        )
        self.tasks = {}
        self.counts: dict[str, list[int]] = {}
        for row in rows:
            self.tasks[row.name] = self.progress.add_task(row.name, total=row.trials, rate="")
            self.counts[row.name] = [0, 0]

    def __enter__(self) -> _Progress:
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def add(self, record: TrialRecord) -> None:
        if record.row not in self.tasks:
            return
        c = self.counts[record.row]
        c[0] += 1
        c[1] += int(record.task_success)
        self.progress.update(
            self.tasks[record.row], advance=1, rate=f"{c[1]}/{c[0]} ok ({100 * c[1] / c[0]:.1f} %)"
        )

    def add_many(self, records: list[TrialRecord]) -> None:
        for r in records:
            self.add(r)


def eval_command(
    trees: list[Path] = typer.Argument(None, help="YAML tree files to evaluate"),
    suite: str | None = typer.Option(
        None,
        "--suite",
        help="a predefined suite: 'paper' (the paper's success-rate table) or 'ycb' (its "
        "rows with YCB objects, 100 trials each)",
    ),
    trials: int | None = typer.Option(
        None, "--trials", help="trials per row (default: the suite's counts for --suite, else 10)"
    ),
    seed: int | None = typer.Option(
        None,
        "--seed",
        help="trial i of a row uses seed S+i (default: the report seeds, "
        f"{REPORT_SEED}, with --suite; else development seed 0)",
    ),
    perception: str | None = typer.Option(
        None, "--perception", help="estimator name for every row (overrides the trees)"
    ),
    workers: int = typer.Option(1, "--workers", help="parallel workers"),
    backend: str = typer.Option("local", "--backend", help="local (processes) or ray"),
    ray_address: str | None = typer.Option(
        None, "--ray-address", help="an existing Ray cluster (default: start Ray locally)"
    ),
    out: Path | None = typer.Option(
        None, "--out", help="results file (JSON Lines), appended as each trial finishes"
    ),
    resume: bool = typer.Option(False, "--resume", help="run only the trials missing from --out"),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object with the table"),
    html_report: Path | None = typer.Option(
        None,
        "--report",
        help="write the evaluation as an HTML page (table, failure reasons, every trial)",
    ),
    videos_of_failures: Path | None = typer.Option(
        None, "--videos-of-failures", help="keep an mp4 of every failed trial in DIR"
    ),
    max_sim_time: float | None = typer.Option(
        None,
        "--max-sim-time",
        help="simulated seconds per episode before giving up (default: each task's max_sim_time)",
    ),
    trial_fn: str = typer.Option(DEFAULT_TRIAL_FN, "--trial-fn", hidden=True),
    provider_fn: str = typer.Option(DEFAULT_PROVIDER_FN, "--provider-fn", hidden=True),
) -> None:
    """Run many seeded trials of trees and print success rates with 95 % Wilson intervals."""
    from acfbt.run import report
    from acfbt.run.backends import check_backend
    from acfbt.run.runner import evaluate
    from acfbt.run.stats import summarize
    from acfbt.run.suite import plan_trials, suite_rows
    from acfbt.trees.cli import _user_errors

    with _user_errors():
        check_backend(backend)
        if trials is not None and trials < 1:
            raise UserError(f"--trials must be >= 1, got {trials}")
        if workers < 1:
            raise UserError(f"--workers must be >= 1, got {workers}")
        _check_perception(perception)
        if seed is None:
            seed = REPORT_SEED if suite is not None else 0
        rows = suite_rows(suite, list(trees or []), trials, perception)
        plan = plan_trials(rows, seed, max_sim_time, videos_of_failures)
        progress = _Progress(rows, enabled=True)
        try:
            with progress:
                records = evaluate(
                    plan,
                    workers=workers,
                    backend=backend,
                    ray_address=ray_address,
                    out=out,
                    resume=resume,
                    trial_fn=trial_fn,
                    provider_fn=provider_fn,
                    on_record=progress.add,
                    on_resumed=progress.add_many,
                )
        except KeyboardInterrupt:
            where = f"; finished trials are in {out}: rerun with --resume" if out else ""
            print(f"interrupted{where}", file=sys.stderr)
            raise typer.Exit(130) from None
    stats = summarize(rows, records, seed)
    if html_report is not None:
        from acfbt.run.eval_report import write_eval_report

        planned = {t.key for t in plan}
        write_eval_report(
            stats, [r for r in records if r.key in planned], html_report,
            perception=perception, seed=seed,
        )  # fmt: skip
        print(f"report: {html_report}", file=sys.stderr)
    if as_json:
        print(json.dumps(report.to_json(stats, perception, seed)))
    else:
        report.print_table(stats, perception, seed)
        errors = sum(1 for r in records if r.status == "ERROR")
        if errors:
            print(
                f"{errors} trial(s) ended in an error (see {out or 'the records'})", file=sys.stderr
            )
        crashes = sum(1 for r in records if r.crashed)
        if crashes:
            again = " (--resume runs them again)" if out else ""
            print(
                f"{crashes} trial(s) crashed: their worker died; kept out of the rates{again}",
                file=sys.stderr,
            )


def report_command(
    results: list[Path] = typer.Argument(..., help="results files (JSON Lines) of acfbt eval"),
    out: Path = typer.Option(..., "-o", "--out", help="the page to write (Markdown)"),
    accuracy: list[Path] = typer.Option(
        [], "--accuracy", help="an `acfbt perception evaluate --json` output (repeatable)"
    ),
    chart: Path | None = typer.Option(
        None, "--chart", help="the success-rate PNG (default: OUT's folder/OUT's stem/)"
    ),
    bench: list[Path] = typer.Option(
        [], "--bench", help="an `acfbt bench ... --json` output: its figures (repeatable)"
    ),
) -> None:
    """Write the results page from trial records: a table per perception with Wilson
    intervals, failure classes, commits, seeds and machine, a chart, perception accuracy,
    the speed figures of benchmark runs.

    Problems in the inputs (a missing file, a malformed line) are reported with their file
    and line, and the page is still written from every complete record (exit 2); a torn
    last line from a killed run is only a warning."""
    from acfbt.run.page import write_page

    err = Console(stderr=True)
    inputs = write_page(results, out, accuracy, chart, bench)
    for message in inputs.warnings:
        err.print(f"warning: {message}", highlight=False, soft_wrap=True)
    for message in inputs.errors:
        err.print(f"[red]error:[/red] {message}", highlight=False, soft_wrap=True)
    kept = sum(len(r.records) for r in inputs.rows)
    print(f"wrote {out} from {kept} records")
    if inputs.errors:
        raise typer.Exit(2)


def register(app: typer.Typer) -> None:
    """Add ``eval`` and ``report`` to the ``acfbt`` app."""
    app.command("eval")(eval_command)
    app.command("report")(report_command)
