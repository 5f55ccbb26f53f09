"""``acfbt new skill NAME`` and ``acfbt new condition NAME``: scaffold a plugin package."""

from __future__ import annotations

from pathlib import Path

import typer

new_app = typer.Typer(help="Write a plugin package for a new skill or condition.")


def _new(kind: str, name: str, out: Path | None) -> None:
    from acfbt.skills.scaffold import write_plugin

    folder = write_plugin(kind, name, out)
    print(f"wrote {folder}/ (the {kind} in acfbt_{name}/, a tree {name}.yaml, tests/)")
    print(f"next: pip install -e {folder} && acfbt skills && python -m pytest {folder}/tests")


@new_app.command("skill")
def new_skill(
    name: str = typer.Argument(..., help="the skill's node name, such as wipe_table"),
    out: Path = typer.Option(None, "--out", help="folder to write (default ./acfbt-NAME)"),
) -> None:
    """A plugin package with a working skill template, a tree using it and a test."""
    _new("skill", name, out)


@new_app.command("condition")
def new_condition(
    name: str = typer.Argument(..., help="the condition's node name, such as cup_full"),
    out: Path = typer.Option(None, "--out", help="folder to write (default ./acfbt-NAME)"),
) -> None:
    """A plugin package with a working condition template, a tree using it and a test."""
    _new("condition", name, out)


def register(app: typer.Typer) -> None:
    """Add ``acfbt new`` to the ``acfbt`` app."""
    app.add_typer(new_app, name="new")
