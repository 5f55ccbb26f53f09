"""Tree commands of the ``acfbt`` CLI: run, validate, render, schema, skills.

Every command handles user mistakes itself (one located message per error, exit 2), so
the behaviour is the same under ``acfbt.cli.main`` and typer's test runner.
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import typer
from rich.console import Console

from acfbt.clock import process_age_s
from acfbt.errors import UserError
from acfbt.trees.episode import EpisodeFactory, default_factory

EPISODE_FACTORY: EpisodeFactory | None = None
"""Override of ``make_episode`` (tests set it); None uses ``acfbt.run.episode_factory``."""

VIDEO_EVERY = 5
"""Ticks between video frames."""


def _factory() -> EpisodeFactory:
    return EPISODE_FACTORY if EPISODE_FACTORY is not None else default_factory()


@contextmanager
def _user_errors() -> Iterator[None]:
    """Print a user's mistake on stderr (no traceback) and exit with its code."""
    from acfbt.core.registry import RegistryError

    try:
        yield
    except UserError as exc:
        _err(str(exc))
        raise typer.Exit(exc.exit_code) from None
    except RegistryError as exc:
        _err(f"error: {exc}")
        raise typer.Exit(2) from None


def _err(text: str) -> None:
    print(text, file=sys.stderr)


def run_command(
    tree: Path = typer.Argument(..., help="the YAML tree file"),
    seed: int = typer.Option(0, "--seed", help="episode seed"),
    perception: str | None = typer.Option(
        None, "--perception", help="estimator name (overrides the file)"
    ),
    video: Path | None = typer.Option(None, "--video", help="write an mp4 of the episode"),
    draw_acfs: bool = typer.Option(
        False, "--draw-acfs", help="draw the perceived ACFs as axes in the video"
    ),
    video_fps: int = typer.Option(
        20, "--video-fps", help="video frames per simulated second, played at that rate"
    ),
    video_size: str | None = typer.Option(
        None, "--video-size", help="WIDTHxHEIGHT of the video frames (default the camera's)"
    ),
    trace: Path | None = typer.Option(None, "--trace", help="write the JSON Lines trace"),
    report: Path | None = typer.Option(
        None,
        "--report",
        help="write an HTML run report (tree, timeline, blackboard, video in step); the trace "
        "goes beside it unless --trace says where",
    ),
    max_sim_time: float | None = typer.Option(
        None,
        "--max-sim-time",
        help="simulated seconds before giving up (default: the task's max_sim_time)",
    ),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object with the outcome"),
) -> None:
    """Run a tree on its task; exit 0 when the task evaluator says success, 1 otherwise."""
    from acfbt.trees.executor import run_tree
    from acfbt.trees.loader import known_estimators, load_tree
    from acfbt.trees.spec import PerceptionSpec

    with _user_errors():
        spec = load_tree(tree)
        if spec.task is None:
            raise UserError(f"{tree}: the tree has no 'task:' to run on")
        perception_spec = spec.perception
        if perception is not None:
            known = known_estimators()
            if known is not None and perception not in known:
                from acfbt.core.located import suggest

                raise UserError(f"unknown estimator {perception!r}{suggest(perception, known)}")
            perception_spec = PerceptionSpec(name=perception)
        if max_sim_time is None:
            max_sim_time = spec.task.max_sim_time()
        if max_sim_time <= 0:
            raise UserError("--max-sim-time must be > 0")
        if video_fps <= 0:
            raise UserError(f"--video-fps must be > 0, got {video_fps}")
        size = _video_size(video_size)
        if report is not None:
            if report.suffix.lower() not in (".html", ".htm"):
                raise UserError(f"{report}: the report is an HTML file (end it in .html)")
            if trace is None:
                trace = report.with_suffix(".trace.jsonl")
        episode = _factory()(spec.task, perception_spec, seed)
    try:
        callbacks: list[Callable[[Any], None]] = []
        writer = None
        if video is not None:
            from acfbt.trees.video import VideoRecorder

            writer = VideoRecorder(
                video, episode, every=VIDEO_EVERY, fps=video_fps, acfs=draw_acfs, size=size
            )
            callbacks.append(writer.on_tick)
        live = _live_display() if (sys.stdout.isatty() and not as_json) else None
        if live is not None:
            callbacks.append(live.update)
        on_tick = (lambda info: [cb(info) for cb in callbacks]) if callbacks else None
        try:
            if live is not None:
                live.start()
            startup_s = process_age_s()  # the command's start to its first tick
            result = run_tree(spec, episode, max_sim_time, seed=seed, trace=trace, on_tick=on_tick)
        finally:
            if live is not None:
                live.stop()
            if writer is not None:
                writer.close()
    finally:
        episode.close()
    if report is not None:
        from acfbt.trees.run_report import write_run_report

        with _user_errors():
            write_run_report(spec, trace, report, video=video)
    out = result.to_json()
    out["startup_s"] = round(startup_s, 3)
    if result.error is None:
        del out["error"]
    if as_json:
        print(json.dumps(out))
    else:
        verdict = "success" if result.task_success else "failure"
        print(
            f"{spec.name}: tree {result.status}, task {verdict} ({result.reason}); "
            f"{result.sim_time:.2f} s simulated, {result.ticks} ticks, {result.wall_time:.2f} s wall"
            f" after {startup_s:.1f} s of start-up"
        )
        if result.error:
            print(f"error: {result.error}", file=sys.stderr)
    if report is not None:
        print(f"report: {report}", file=sys.stderr if as_json else sys.stdout)
    raise typer.Exit(0 if result.task_success else 1)


def _video_size(text: str | None) -> tuple[int, int] | None:
    """``WIDTHxHEIGHT`` as (width, height); a UserError naming the flag otherwise."""
    if text is None:
        return None
    m = re.fullmatch(r"(\d+)x(\d+)", text.strip())
    if m is None or not (16 <= int(m.group(1)) <= 4096 and 16 <= int(m.group(2)) <= 4096):
        raise UserError(
            f"--video-size must be WIDTHxHEIGHT (16-4096 each), such as 640x480; got {text!r}"
        )
    return int(m.group(1)), int(m.group(2))


def report_run_command(
    trace: Path = typer.Argument(..., help="a run's JSON Lines trace (acfbt run --trace)"),
    output: Path = typer.Option(..., "-o", "--output", help="the HTML file to write"),
    video: Path | None = typer.Option(None, "--video", help="the run's video (acfbt run --video)"),
    tree: Path | None = typer.Option(
        None, "--tree", help="the tree file (default: the one the trace names)"
    ),
) -> None:
    """Write the HTML run report of an existing trace (and its video)."""
    from acfbt.trees.loader import load_tree
    from acfbt.trees.run_report import tree_of_trace, write_run_report

    with _user_errors():
        spec = load_tree(tree if tree is not None else tree_of_trace(trace))
        write_run_report(spec, trace, output, video=video)
    print(f"wrote {output}")


class _LiveDisplay:
    """A one-line rich status: simulated time, tick, active node and its status."""

    def __init__(self) -> None:
        from rich.live import Live

        self.console = Console()
        self.live = Live(console=self.console, refresh_per_second=8, transient=False)

    def start(self) -> None:
        self.live.start()

    def stop(self) -> None:
        self.live.stop()

    def update(self, info: Any) -> None:
        from rich.text import Text

        colour = {"SUCCESS": "green", "FAILURE": "red", "RUNNING": "yellow"}.get(
            info.status, "white"
        )
        text = Text(f"t={info.sim_time:7.2f}s tick {info.tick:5d}  ")
        text.append(info.active, style="bold")
        text.append(f"  {info.status}", style=colour)
        if info.feedback:
            text.append(f"  {info.feedback}", style="dim")
        self.live.update(text)


def _live_display() -> _LiveDisplay:
    return _LiveDisplay()


def validate_command(
    trees: list[Path] = typer.Argument(..., help="YAML tree files (or task files)"),
    as_json: bool = typer.Option(
        False, "--json", help='print {"files": [...], "errors": [{file, line, col, message}]}'
    ),
) -> None:
    """Validate tree files and task files: "OK file" per valid file, every located error
    otherwise."""
    from acfbt.tasks.taskfile import is_task_file, validate_task_file
    from acfbt.trees.loader import validate_file

    found = []
    with _user_errors():
        for path in trees:
            errors = validate_task_file(path) if is_task_file(path) else validate_file(path)
            found += errors
            if not as_json:
                for e in errors:
                    _err(str(e))
                if not errors:
                    print(f"OK {path}")
    if as_json:
        print(
            json.dumps(
                {
                    "files": [str(p) for p in trees],
                    "errors": [
                        {"file": e.file, "line": e.line, "col": e.col, "message": e.message}
                        for e in found
                    ],
                }
            )
        )
    if found:
        raise typer.Exit(2)


def render_command(
    tree: Path = typer.Argument(..., help="the YAML tree file"),
    output: Path | None = typer.Option(
        None, "-o", "--output", help="FILE.svg, FILE.png or FILE.dot"
    ),
    ascii_: bool = typer.Option(False, "--ascii", help="print py_trees' ascii tree"),
    trace: Path | None = typer.Option(
        None,
        "--trace",
        help="colour nodes by the status a run ended them with (failures red, with reasons)",
    ),
) -> None:
    """Draw a tree (graphviz dot), optionally coloured by a run's trace."""
    from acfbt.trees.loader import load_tree
    from acfbt.trees.render import (
        ascii_statuses,
        ascii_tree,
        check_trace_matches,
        legend,
        shown_statuses,
        to_dot,
        write_graph,
    )

    with _user_errors():
        spec = load_tree(tree)
        statuses = None
        if trace is not None:
            from acfbt.trees.trace import read_trace

            try:
                records = read_trace(str(trace))
                check_trace_matches(spec, records, str(trace))
                statuses = shown_statuses(records)
            except (OSError, ValueError, KeyError, TypeError) as exc:
                raise UserError(f"{trace}: not a readable trace: {exc}") from None
        if ascii_:
            print(ascii_tree(spec) if statuses is None else ascii_statuses(spec, statuses))
            if statuses is not None:
                print(legend(colours=False))
            return
        dot = to_dot(spec, statuses)
        if output is None:
            print(dot)
            if statuses is not None:
                print(legend(), file=sys.stderr)  # stdout stays DOT for a pipe into dot
            return
        write_graph(dot, output)
        print(f"wrote {output}")
        if statuses is not None:
            print(legend())


def schema_command() -> None:
    """Print the JSON Schema of the tree format (built-in nodes and every registered skill)."""
    from acfbt.trees.schema import tree_schema

    with _user_errors():
        print(json.dumps(tree_schema(), indent=2))


def skills_command(as_json: bool = typer.Option(False, "--json", help="print a JSON list")) -> None:
    """List the registered skills, and apart from them the conditions, with summary, source
    and parameters (``--json``: one list, each row's ``kind`` "skill" or "condition")."""
    from acfbt.trees.schema import skill_rows

    with _user_errors():
        groups = {"skill": skill_rows(), "condition": skill_rows(conditions=True)}
    if as_json:
        print(json.dumps([{"kind": k, **r} for k, rows in groups.items() for r in rows], indent=2))
        return
    from rich.table import Table

    console = Console()
    for kind, rows in groups.items():
        table = Table(kind, "summary", "source", "parameters", title=f"{kind}s")
        for row in rows:
            props = row["params"].get("properties", {})
            required = set(row["params"].get("required", []))
            params = ", ".join(f"{k}{'' if k in required else '?'}" for k in props)
            table.add_row(row["name"], row["summary"], row["source"], params)
        console.print(table)


def register(app: typer.Typer) -> None:
    """Add the tree commands to the ``acfbt`` app."""
    app.command("run")(run_command)
    app.command("validate")(validate_command)
    app.command("render")(render_command)
    app.command("report-run")(report_run_command)
    app.command("schema")(schema_command)
    app.command("skills")(skills_command)
