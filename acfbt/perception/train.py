"""Training ACFNet (paper: Adam, lr 1e-3, weight decay 1e-3).

Seeded; a rich progress bar shows each loss term; validation after every epoch; the best
(lowest validation loss) weights are kept at ``out`` with the network config (so the
estimator can rebuild the net); the full state of the last epoch (model, optimiser, epoch,
history) is kept beside it at ``<out stem>.last.pt`` for ``--resume``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import torch
from torch.utils.data import DataLoader, Subset

from acfbt.errors import UserError
from acfbt.perception.dataset import ACFDataset
from acfbt.perception.dense import NUM_CLASSES
from acfbt.perception.losses import LossWeights, acf_loss, class_balance_weights
from acfbt.perception.network import ACFNet, NetworkConfig, count_parameters
from acfbt.perception.storage import MANIFEST


@dataclass
class TrainConfig:
    epochs: int = 30
    batch_size: int = 4
    lr: float = 1e-3
    weight_decay: float = 1e-3
    seed: int = 0
    val_fraction: float = 0.1
    max_steps_per_epoch: int | None = None
    lr_schedule: str = "cosine"
    balance_classes: bool = True
    min_lr_fraction: float = 0.05


LR_SCHEDULES = ("cosine", "constant")


def pixel_class_counts(dataset, max_items: int = 200) -> np.ndarray:
    """Pixels per class (background first) over up to ``max_items`` evenly spaced items."""
    n = len(dataset)
    counts = np.zeros(NUM_CLASSES, dtype=np.int64)
    for i in np.linspace(0, n - 1, min(n, max_items)).round().astype(int):
        counts += np.bincount(dataset[int(i)]["cls"].numpy().ravel(), minlength=NUM_CLASSES)
    return counts


def learning_rate(cfg: TrainConfig, step: int, total_steps: int) -> float:
    """Adam's rate at global ``step``: constant, or cosine-annealed from ``lr`` to
    ``min_lr_fraction * lr`` over the run (a function of the step, so resuming continues it)."""
    if cfg.lr_schedule == "constant" or total_steps <= 1:
        return cfg.lr
    t = min(step / (total_steps - 1), 1.0)
    low = cfg.min_lr_fraction * cfg.lr
    return low + 0.5 * (cfg.lr - low) * (1.0 + math.cos(math.pi * t))


def last_state_path(out: Path) -> Path:
    """Where the resumable last-epoch state of checkpoint ``out`` lives."""
    out = Path(out)
    return out.with_name(out.stem + ".last.pt")


def _test_only(dataset: ACFDataset) -> ACFDataset:
    """``dataset``, refused when it holds views of the test-only YCB split: no YCB mesh or
    image of one is used in training or model selection."""
    if any(r.get("split") == "ycb" for r in dataset.records):
        raise UserError(
            f"{dataset.dir}: the YCB split is for testing only (acfbt perception evaluate "
            "--split ycb); train on the procedural splits"
        )
    return dataset


def _datasets(data: Path, net: NetworkConfig, cfg: TrainConfig):
    data = Path(data)
    if (data / "train" / MANIFEST).is_file():
        train = _test_only(ACFDataset(data, "train", net))
        if (data / "val" / MANIFEST).is_file():
            return train, _test_only(ACFDataset(data, "val", net))
    else:
        train = _test_only(ACFDataset(data, None, net))
    n = len(train)
    if n < 2:
        return train, train
    order = np.random.default_rng(cfg.seed).permutation(n)
    k = max(1, int(round(cfg.val_fraction * n)))
    return Subset(train, sorted(order[k:].tolist())), Subset(train, sorted(order[:k].tolist()))


@torch.no_grad()
def evaluate_loss(model: ACFNet, loader: DataLoader, weights: LossWeights) -> dict[str, float]:
    """Mean loss terms over ``loader``."""
    model.eval()
    sums: dict[str, float] = {}
    n = 0
    for batch in loader:
        terms = acf_loss(model(batch["image"]), batch, weights).items()
        for k, v in terms.items():
            sums[k] = sums.get(k, 0.0) + v
        n += 1
    return {k: v / max(n, 1) for k, v in sums.items()}


def train(
    data: Path,
    out: Path,
    variant: str = "endpoints",
    config: TrainConfig | None = None,
    network: NetworkConfig | None = None,
    weights: LossWeights | None = None,
    resume: bool = False,
    progress: bool = True,
    num_threads: int = 2,
    init: Path | None = None,
) -> dict:
    """Train on ``data`` (``data/train`` [+ ``data/val``], or a split dir); returns the history.
    ``init``: start from that checkpoint's weights and network config (fine-tuning) with a
    fresh optimiser and schedule."""
    if init is not None and resume:
        raise UserError(
            "--init starts a new run from a checkpoint's weights; --resume continues one"
        )
    cfg = config or TrainConfig()
    weights = weights or LossWeights()
    torch.set_num_threads(num_threads)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    state = None
    if resume:
        last = last_state_path(out)
        if not last.is_file():
            raise UserError(
                f"cannot resume: no last-epoch state at {last} (train without --resume first)"
            )
        state = torch.load(last, map_location="cpu", weights_only=True)
        net_cfg = NetworkConfig(**state["config"])
    elif init is not None:
        if not Path(init).is_file():
            raise UserError(f"--init {init}: no such checkpoint")
        initial = torch.load(init, map_location="cpu", weights_only=True)
        net_cfg = NetworkConfig(**initial["config"])
    else:
        net_cfg = (
            NetworkConfig(**network.to_dict())
            if network is not None
            else NetworkConfig(variant=variant)
        )
    torch.manual_seed(cfg.seed)
    model = ACFNet(net_cfg)
    if init is not None:
        model.load_state_dict(initial["model"])
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    start, best, history = 0, math.inf, []
    if state is not None:
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["optimizer"])
        start, best, history = (
            int(state["epoch"]) + 1,
            float(state["best_val"]),
            list(state["history"]),
        )
        torch.set_rng_state(state["torch_rng"])
    train_set, val_set = _datasets(data, net_cfg, cfg)
    if cfg.balance_classes and weights.seg_class_weights is None:
        weights = replace(
            weights, seg_class_weights=class_balance_weights(pixel_class_counts(train_set))
        )
    gen = torch.Generator().manual_seed(cfg.seed + start)
    loader = DataLoader(
        train_set,
        batch_size=cfg.batch_size,
        shuffle=True,
        generator=gen,
        drop_last=len(train_set) > cfg.batch_size,
    )
    val_loader = DataLoader(val_set, batch_size=cfg.batch_size)
    steps = (
        len(loader)
        if cfg.max_steps_per_epoch is None
        else min(len(loader), cfg.max_steps_per_epoch)
    )
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("{task.fields[terms]}"),
        disable=not progress,
    )
    with bar:
        task = bar.add_task("train", total=(cfg.epochs - start) * steps, terms="")
        for epoch in range(start, cfg.epochs):
            model.train()
            sums: dict[str, float] = {}
            for step, batch in enumerate(loader):
                if step >= steps:
                    break
                for group in opt.param_groups:
                    group["lr"] = learning_rate(cfg, epoch * steps + step, cfg.epochs * steps)
                loss = acf_loss(model(batch["image"]), batch, weights)
                opt.zero_grad()
                loss.total.backward()
                opt.step()
                for k, v in loss.items().items():
                    sums[k] = sums.get(k, 0.0) + v
                terms = " ".join(f"{k} {v:.4f}" for k, v in loss.items().items())
                bar.update(
                    task, advance=1, description=f"epoch {epoch + 1}/{cfg.epochs}", terms=terms
                )
            val = evaluate_loss(model, val_loader, weights)
            record = {
                "epoch": epoch,
                "train": {k: v / max(steps, 1) for k, v in sums.items()},
                "val": val,
            }
            history.append(record)
            if val["total"] < best:
                best = val["total"]
                torch.save(
                    {
                        "config": net_cfg.to_dict(),
                        "model": model.state_dict(),
                        "epoch": epoch,
                        "val_loss": best,
                        "train_config": asdict(cfg),
                        "loss_weights": asdict(weights),
                        "parameters": count_parameters(model),
                    },
                    out,
                )
            torch.save(
                {
                    "config": net_cfg.to_dict(),
                    "model": model.state_dict(),
                    "optimizer": opt.state_dict(),
                    "epoch": epoch,
                    "best_val": best,
                    "history": history,
                    "torch_rng": torch.get_rng_state(),
                },
                last_state_path(out),
            )
            if progress:
                bar.console.log(
                    f"epoch {epoch + 1}: train {record['train'].get('total', float('nan')):.4f} "
                    f"val {val['total']:.4f} (best {best:.4f})"
                )
    return {"history": history, "best_val": best, "checkpoint": str(out)}
