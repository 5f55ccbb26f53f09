"""CLI: ``acfbt dataset generate``."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console

dataset_app = typer.Typer(help="Generate ACF training / evaluation datasets.", no_args_is_help=True)
console = Console()


@dataset_app.command("generate")
def generate_command(
    out: Path = typer.Option(..., "--out", help="dataset root; samples go to OUT/SPLIT/"),
    scenes: int = typer.Option(
        ..., "--scenes", help="number of scenes (each gives one sample per camera)"
    ),
    split: str = typer.Option("train", "--split", help="train|val|test|novel"),
    seed: int = typer.Option(
        0, "--seed", help="base seed; scene i uses a seed derived from (seed, i)"
    ),
    clutter: str = typer.Option("mixed", "--clutter", help="uncluttered|cluttered|mixed"),
    workers: int = typer.Option(1, "--workers", help="parallel simulator processes"),
    num_objects: int = typer.Option(
        None, "--num-objects", help="objects per scene (env default if omitted)"
    ),
) -> None:
    """Render scenes from ACF-Scene-v1 into OUT/SPLIT (resumes an interrupted run)."""
    from acfbt.datasets.generate import generate_dataset

    d = generate_dataset(
        out,
        scenes=scenes,
        split=split,
        seed=seed,
        clutter=clutter,
        workers=workers,
        num_objects=num_objects,
    )
    console.print(f"dataset split written to {d}")


def register(app: typer.Typer) -> None:
    """Attach the ``dataset`` sub-app to the main CLI."""
    app.add_typer(dataset_app, name="dataset")
