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
    split: str = typer.Option("train", "--split", help="train|val|test|novel|ycb"),
    seed: int = typer.Option(
        0, "--seed", help="base seed; scene i uses a seed derived from (seed, i)"
    ),
    clutter: str = typer.Option("mixed", "--clutter", help="uncluttered|cluttered|mixed"),
    workers: int = typer.Option(1, "--workers", help="parallel simulator processes"),
    num_objects: int = typer.Option(
        None, "--num-objects", help="objects per scene (env default if omitted)"
    ),
    objects: str = typer.Option(
        "procedural",
        "--objects",
        help="procedural (ACF-Scene-v1's families) or ycb (the YCB objects' scans in their "
        "own colours, the scenes of ACF-YCB-Scene-v1: for --split ycb, testing only)",
    ),
    appearance: str = typer.Option(
        None,
        "--appearance",
        help="plain (the scene's own colours, the lights' intensity varied) or randomized "
        "(materials drawn apart from category, table looks, light colours and directions, "
        "camera jitter); default: randomized for train and val, plain for the test splits",
    ),
    shapes: str = typer.Option(
        "paper",
        "--shapes",
        help="paper (the families' shapes, as the tasks use them) or rich (most objects from "
        "wider variants: thin utensils, round handles, tapered, curved and box bodies)",
    ),
    task: str = typer.Option(
        None,
        "--task",
        help="render this task's scenes (a task id or a task file; mesh objects included) "
        "instead of ACF-Scene-v1's; --num-objects then sets its distractors",
    ),
) -> None:
    """Render scenes from ACF-Scene-v1 (or a task's) into OUT/SPLIT (resumes an interrupted run)."""
    from acfbt.datasets.generate import OBJECTS, TaskScenes, generate_dataset, ycb_scenes
    from acfbt.errors import UserError

    if objects not in OBJECTS:
        console.print(f"[red]unknown --objects {objects!r}; expected {' or '.join(OBJECTS)}[/red]")
        raise typer.Exit(2)
    if objects == "ycb" and task is not None:
        console.print("[red]--objects ycb renders ACF-YCB-Scene-v1; --task names another[/red]")
        raise typer.Exit(2)
    if (objects == "ycb") != (split == "ycb"):
        console.print(
            "[red]--split ycb holds the YCB scenes and only them: use --objects ycb with it[/red]"
        )
        raise typer.Exit(2)
    factory = ycb_scenes() if objects == "ycb" else None
    if task is not None:
        from acfbt.core.located import TreeValidationError
        from acfbt.tasks.registry import get_task
        from acfbt.tasks.taskfile import load_task_file

        try:
            definition = load_task_file(task) if Path(task).is_file() else get_task(task)
        except (TreeValidationError, UserError) as exc:
            console.print(f"[red]{exc}[/red]")
            raise typer.Exit(2) from None
        factory = TaskScenes(definition)
    d = generate_dataset(
        out,
        scenes=scenes,
        split=split,
        seed=seed,
        clutter=clutter,
        workers=workers,
        num_objects=num_objects,
        env_factory=factory,
        appearance=appearance,
        shapes=shapes,
    )
    console.print(f"dataset split written to {d}")


def register(app: typer.Typer) -> None:
    """Attach the ``dataset`` sub-app to the main CLI."""
    app.add_typer(dataset_app, name="dataset")
