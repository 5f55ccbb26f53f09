"""CLI: ``acfbt perception train|evaluate``."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from acfbt.errors import UserError

perception_app = typer.Typer(help="Train and evaluate the ACF network.", no_args_is_help=True)
console = Console()


@perception_app.command("train")
def train_command(
    data: Path = typer.Option(
        ..., "--data", help="dataset root (DATA/train, DATA/val) or one split dir"
    ),
    out: Path = typer.Option(
        ..., "--out", help="best checkpoint path (.pt); last-epoch state goes beside it"
    ),
    variant: str = typer.Option("endpoints", "--variant", help="endpoints|vector"),
    epochs: int = typer.Option(30, "--epochs"),
    batch_size: int = typer.Option(4, "--batch-size"),
    lr: float = typer.Option(1e-3, "--lr"),
    weight_decay: float = typer.Option(1e-3, "--weight-decay"),
    resume: bool = typer.Option(
        False, "--resume", help="continue from the last-epoch state beside --out"
    ),
    seed: int = typer.Option(0, "--seed"),
    width: int = typer.Option(160, "--width", help="network input width (frames are resized)"),
    height: int = typer.Option(120, "--height", help="network input height"),
    base_channels: int = typer.Option(16, "--base-channels", help="channels of the first layer"),
    steps_per_epoch: int = typer.Option(
        None, "--steps-per-epoch", help="cap the steps of an epoch (validate more often)"
    ),
    lr_schedule: str = typer.Option(
        "cosine", "--lr-schedule", help="cosine (annealed to 5 % of --lr) | constant"
    ),
    threads: int = typer.Option(2, "--threads", min=1, help="torch CPU threads"),
    init: Path = typer.Option(
        None,
        "--init",
        help="start from this checkpoint's weights and network (fine-tuning; a fresh "
        "optimiser and schedule; --variant and the size options are then the checkpoint's)",
    ),
) -> None:
    """Train ACFNet (Adam, seeded, validation each epoch, best checkpoint kept)."""
    from acfbt.perception.dense import VARIANTS
    from acfbt.perception.train import LR_SCHEDULES, TrainConfig, train

    if lr_schedule not in LR_SCHEDULES:
        raise UserError(
            f"unknown --lr-schedule {lr_schedule!r}; expected one of: {', '.join(LR_SCHEDULES)}"
        )
    if variant not in VARIANTS:
        raise UserError(f"unknown --variant {variant!r}; expected one of: {', '.join(VARIANTS)}")
    from acfbt.perception.network import NetworkConfig

    result = train(
        data,
        out,
        variant=variant,
        resume=resume,
        init=init,
        num_threads=threads,
        network=NetworkConfig(
            variant=variant, base_channels=base_channels, input_width=width, input_height=height
        ),
        config=TrainConfig(
            epochs=epochs,
            batch_size=batch_size,
            lr=lr,
            weight_decay=weight_decay,
            seed=seed,
            max_steps_per_epoch=steps_per_epoch,
            lr_schedule=lr_schedule,
        ),
    )
    console.print(
        f"best validation loss {result['best_val']:.4f}; checkpoint {result['checkpoint']}"
    )


@perception_app.command("evaluate")
def evaluate_command(
    data: Path = typer.Option(..., "--data", help="dataset root (uses DATA/test) or one split dir"),
    checkpoint: Path = typer.Option(
        None, "--checkpoint", help="ACFNet checkpoint (default: the shipped one)"
    ),
    split: str = typer.Option(
        None, "--split", help="split subdirectory (default: test if present)"
    ),
    as_json: bool = typer.Option(False, "--json", help="print the report as JSON"),
    plot: Path = typer.Option(None, "--plot", help="write AP-vs-threshold curves to this PNG"),
    limit: int = typer.Option(None, "--limit", help="evaluate at most this many views"),
    categories: str = typer.Option(
        "height",
        "--categories",
        help="how containers get their category: height (keypoint height, the paper "
        "families' proportions) or shape (height over seen width, and a linked handle)",
    ),
    handles: str = typer.Option(
        "network",
        "--handles",
        help="where mugs' handles come from: network (its handle part) or depth (the "
        "depth points standing out of the mug's body, where some do)",
    ),
    utensils: str = typer.Option(
        "network",
        "--utensils",
        help="where stirs and scoops come from: network (its parts) or depth (the blob of "
        "depth points a lying utensil makes, where they make one)",
    ),
) -> None:
    """Per-part mAP at 10°|2cm, 15°|2cm, 10°|5cm, 15°|5cm, mug detection AP, latency."""
    from acfbt.perception.estimators import (
        HANDLE_RULES,
        UTENSIL_RULES,
        check_category_rule,
        check_choice,
    )

    check_category_rule(categories, "--categories")
    check_choice(handles, HANDLE_RULES, "--handles")
    check_choice(utensils, UTENSIL_RULES, "--utensils")
    import torch

    from acfbt.perception.acfnet import FramePredictor, load_model
    from acfbt.perception.evaluate import evaluate_dataset, plot_accuracy
    from acfbt.perception.inference import DecodeConfig

    torch.set_num_threads(2)
    predictor = FramePredictor(
        load_model(checkpoint),
        decode=DecodeConfig(categories=categories, handles=handles, utensils=utensils),
    )
    report, acc = evaluate_dataset(data, predictor.predict, split=split, limit=limit)
    if plot is not None:
        plot_accuracy(acc, plot)
    if as_json:
        print(json.dumps(report, indent=2))
        return
    table = Table("part", *report["map"]["mean"].keys())
    for part, row in report["map"].items():
        table.add_row(part, *("-" if v is None else f"{v:.3f}" for v in row.values()))
    console.print(table)
    det = report["detection_ap"]
    console.print(
        f"mug detection AP: uncluttered {det['mug_uncluttered']}, cluttered {det['mug_cluttered']}"
    )
    console.print(f"latency {report['latency_ms']:.1f} ms/frame over {report['images']} images")


def register(app: typer.Typer) -> None:
    """Attach the ``perception`` sub-app to the main CLI."""
    app.add_typer(perception_app, name="perception")
