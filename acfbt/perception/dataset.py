"""``ACFDataset``: a torch ``Dataset`` over a stored split with dense training targets."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset

from acfbt.perception.dense import build_targets, seed_grid
from acfbt.perception.network import NetworkConfig, network_input
from acfbt.perception.sample import Sample
from acfbt.perception.storage import MANIFEST, DatasetError, read_manifest, read_sample


def split_directory(root: Path, split: str | None = None) -> Path:
    """``root/split`` if given, else ``root`` itself when it holds a manifest."""
    root = Path(root)
    d = root / split if split else root
    if not (d / MANIFEST).is_file():
        raise DatasetError(
            f"no dataset at {d}: {d / MANIFEST} is missing (generate one with `acfbt dataset generate`)"
        )
    return d


class ACFDataset(Dataset):
    """Samples of ``root/split`` (or ``root``): network input, seeds and dense targets.

    An item is a dict of tensors: ``image`` (4,h,w), ``points`` (3,h,w), ``valid`` (h,w),
    ``cls`` (h,w), ``mask``/``paf_mask`` (h,w), ``keypoint``/``endpoint1``/``endpoint2``/
    ``axis`` (3,h,w), ``paf`` (2,h,w), ``index``. (h, w) is the config's input size.
    """

    def __init__(
        self,
        root: Path,
        split: str | None = None,
        config: NetworkConfig | None = None,
        indices: list[int] | None = None,
    ) -> None:
        self.dir = split_directory(root, split)
        self.config = config or NetworkConfig()
        # in file order (scene, camera), not the order parallel workers finished them in: a
        # training run's batches are then the same for the same dataset
        records = sorted(read_manifest(self.dir), key=lambda r: r["file"])
        if not records:
            raise DatasetError(
                f"dataset {self.dir} is empty ({self.dir / MANIFEST} has no samples)"
            )
        self.records = [records[i] for i in indices] if indices is not None else records
        for r in self.records[:1] + self.records[-1:]:
            if not (self.dir / r["file"]).is_file():
                raise DatasetError(
                    f"dataset sample {self.dir / r['file']} listed in the manifest does not exist"
                )

    def __len__(self) -> int:
        return len(self.records)

    def path(self, index: int) -> Path:
        return self.dir / self.records[index]["file"]

    def sample(self, index: int) -> Sample:
        """The stored view (frame + camera-frame GT parts + meta)."""
        return read_sample(self.path(index))

    def __getitem__(self, index: int) -> dict[str, torch.Tensor]:
        s = self.sample(index)
        grid = seed_grid(s.frame, self.config.input_size)
        t = build_targets(s.frame, s.parts, grid)

        def chw(a: np.ndarray) -> torch.Tensor:
            return torch.from_numpy(np.ascontiguousarray(a.transpose(2, 0, 1)))

        return {
            "image": torch.from_numpy(network_input(s.frame, grid, self.config)),
            "points": chw(grid.points),
            "valid": torch.from_numpy(grid.valid),
            "cls": torch.from_numpy(t.cls),
            "mask": torch.from_numpy(t.mask),
            "keypoint": chw(t.keypoint),
            "endpoint1": chw(t.endpoint1),
            "endpoint2": chw(t.endpoint2),
            "axis": chw(t.axis),
            "paf": chw(t.paf),
            "paf_mask": torch.from_numpy(t.paf_mask),
            "index": torch.tensor(index),
        }
