"""The ``acfbt`` command line. Each part of the package contributes its own commands."""

from __future__ import annotations

import dataclasses
import json
import sys

import typer
from rich.console import Console
from rich.table import Table

from acfbt.errors import UserError

app = typer.Typer(
    help="acfbt: affordance coordinate frames and behaviour trees for manipulation.",
    no_args_is_help=True,
    add_completion=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)
console = Console()


def _print_version(value: bool) -> None:
    if value:
        from acfbt import __version__

        print(f"acfbt {__version__}")
        raise typer.Exit(0)


@app.callback()
def _options(
    version: bool = typer.Option(
        False,
        "--version",
        help="print acfbt's version and exit",
        callback=_print_version,
        is_eager=True,
    ),
) -> None:
    """acfbt: affordance coordinate frames and behaviour trees for manipulation."""


@app.command("tasks")
def tasks_command(as_json: bool = typer.Option(False, "--json", help="print a JSON list")) -> None:
    """List every task (built-in and plugin) with its source, objects and goal in words
    (task files are read; the simulator is not started)."""
    from acfbt.tasks.registry import REGISTRY, get_task, task_ids

    rows = []
    for task_id in task_ids():
        try:
            task = get_task(task_id)
        except Exception as exc:  # a broken plugin is listed with its reason
            rows.append({"id": task_id, "source": "broken plugin", "error": str(exc)})
            continue
        rows.append(
            {
                "id": task_id,
                "source": task.source,
                "file": task.file,
                "description": task.description,
                "objects": task.objects_in_words(),
                "goal": task.goal.words(),
                "max_sim_time": task.max_sim_time,
                "physics": dataclasses.asdict(task.physics),
            }
        )
    for name, why in REGISTRY.broken.items():
        if not any(r["id"] == name for r in rows):
            rows.append({"id": name, "source": "broken plugin", "error": why})
    if as_json:
        print(json.dumps(rows, indent=2))
        return
    table = Table("id", "source", "objects", "goal")
    for r in rows:
        table.add_row(r["id"], r["source"], r.get("objects", r.get("error", "")), r.get("goal", ""))
    console.print(table)


COMMAND_MODULES: dict[str, tuple[str, ...]] = {
    "acfbt.trees.cli": ("run", "validate", "render", "report-run", "schema", "skills"),
    "acfbt.run.cli": ("eval", "report"),
    "acfbt.run.assets": ("assets",),
    "acfbt.perception.cli": ("perception",),
    "acfbt.datasets.cli": ("dataset",),
    "acfbt.skills.cli": ("new",),
}
"""The modules that contribute commands, with the commands each registers (a test keeps
this true)."""


def _register_subcommands(argv: list[str]) -> None:
    """Attach the commands of other packages (kept in their own modules): only the module
    of the command ``argv`` names, so a command imports no other command's code (``acfbt
    validate`` starts in half a second); every module for help, a listing or an unknown
    name."""
    name = argv[0] if argv and not argv[0].startswith("-") else None
    if name == "tasks":  # this module's own command
        return
    modules = [m for m, names in COMMAND_MODULES.items() if name in names]
    if name == "bench" or not modules:
        from acfbt.bench import bench

        app.command(
            "bench", help="Run benchmarks (all, or the named ones) and print measured figures."
        )(bench)
    if name == "bench":
        return
    for module in modules or COMMAND_MODULES:
        try:
            mod = __import__(module, fromlist=["register"])
        except ModuleNotFoundError as exc:
            if exc.name == module:
                continue
            raise
        mod.register(app)


def _click_errors() -> tuple[type[BaseException], ...]:
    """Usage-error classes of the click typer runs on (typer >= 0.20 vendors its own)."""
    classes: list[type[BaseException]] = []
    try:
        from typer.exceptions import TyperException

        classes.append(TyperException)
    except ImportError:
        pass
    import click

    classes.append(click.exceptions.ClickException)
    return tuple(classes)


def main() -> None:
    """Console-script entry: user mistakes print one line and exit 2, never a traceback."""
    from acfbt.threads import single_threaded_blas

    single_threaded_blas()  # first: the skill registry below already loads numpy
    import click
    from rich.markup import escape

    from acfbt.core.registry import RegistryError

    err = Console(stderr=True)
    usage_errors = _click_errors()
    try:
        _register_subcommands(sys.argv[1:])
        rc = app(prog_name="acfbt", standalone_mode=False)
    except (UserError, RegistryError) as exc:
        err.print(f"[red]error:[/red] {escape(str(exc))}", highlight=False, soft_wrap=True)
        sys.exit(getattr(exc, "exit_code", 2))
    except (typer.Exit, click.exceptions.Exit) as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, click.exceptions.Abort, KeyboardInterrupt):
        err.print("aborted")
        sys.exit(130)
    except usage_errors as exc:  # usage errors (exit 2) and other click errors
        show = getattr(exc, "show", None)
        if callable(show):
            show()
        else:
            err.print(f"error: {escape(str(exc))}", highlight=False)
        sys.exit(getattr(exc, "exit_code", 2))
    # with standalone_mode=False a command's typer.Exit code is returned, not raised
    sys.exit(rc if isinstance(rc, int) else 0)
