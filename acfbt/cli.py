"""The ``acfbt`` command line. Each part of the package contributes its own commands."""

from __future__ import annotations

import json
import sys

import typer
from rich.console import Console
from rich.table import Table

from acfbt.errors import UserError

app = typer.Typer(help="acfbt: affordance coordinate frames and behaviour trees for manipulation.", no_args_is_help=True, add_completion=False)
console = Console()


@app.command("tasks")
def tasks_command(as_json: bool = typer.Option(False, "--json", help="print a JSON list")) -> None:
    """List the registered ACF task ids with a one-line summary."""
    from acfbt.tasks.registry import task_summaries

    rows = task_summaries()
    if as_json:
        print(json.dumps([{"id": k, "summary": v} for k, v in rows.items()], indent=2))
        return
    table = Table("id", "summary")
    for k, v in rows.items():
        table.add_row(k, v)
    console.print(table)


def _register_subcommands() -> None:
    """Attach the commands of other packages (kept in their own modules)."""
    from acfbt.bench import bench_app

    app.add_typer(bench_app, name="bench")
    for module in ("acfbt.trees.cli", "acfbt.perception.cli", "acfbt.skills.cli"):
        try:
            mod = __import__(module, fromlist=["register"])
        except ModuleNotFoundError as exc:
            if exc.name == module:
                continue
            raise
        mod.register(app)


def main() -> None:
    """Console-script entry: user mistakes print one line and exit 2, never a traceback."""
    _register_subcommands()
    try:
        app(standalone_mode=False)
    except UserError as exc:
        Console(stderr=True).print(f"[red]error:[/red] {exc}", highlight=False)
        sys.exit(exc.exit_code)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        Console(stderr=True).print("aborted")
        sys.exit(130)
    except Exception as exc:  # click usage errors
        import click

        if isinstance(exc, click.exceptions.ClickException):
            exc.show()
            sys.exit(exc.exit_code)
        raise
