"""ACFNet: a compact single-stage fully-convolutional encoder-decoder on RGB-D.

A small UNet (the paper's Mask R-CNN backbone replaced by a dense single-stage net, so it
runs on CPU) whose heads predict per pixel: part segmentation (background + 4 classes),
per-class 3D offsets seed -> keypoint (Eq. 2), seed -> both axis endpoints (L_endpoint,
L_axis, L_direction) or a unit axis (ACF-Vector), and a per-class 2D part-affinity vector
(L_paf). Input: 4 channels, normalised RGB and depth in metres (paper: depth as 4th channel).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import cv2
import numpy as np
import torch
from torch import nn

from acfbt.core.observation import CameraFrame
from acfbt.perception.dense import NUM_CLASSES, PART_CLASSES, VARIANTS, DensePrediction, SeedGrid

RGB_MEAN = (0.485, 0.456, 0.406)
RGB_STD = (0.229, 0.224, 0.225)


@dataclass
class NetworkConfig:
    """Everything needed to rebuild the network (stored in checkpoints)."""

    variant: str = "endpoints"
    base_channels: int = 16
    input_width: int = 160
    input_height: int = 120
    offset_scale_m: float = 0.1
    depth_mean_m: float = 1.0
    depth_std_m: float = 0.5

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise ValueError(
                f"unknown ACFNet variant {self.variant!r}; expected one of: {', '.join(VARIANTS)}"
            )

    @property
    def input_size(self) -> tuple[int, int]:
        return (self.input_width, self.input_height)

    def to_dict(self) -> dict:
        return asdict(self)


def network_input(frame: CameraFrame, grid: SeedGrid, config: NetworkConfig) -> np.ndarray:
    """(4, h, w) float32: RGB normalised with ImageNet statistics, depth (m) standardised; 0 where invalid."""
    h, w = grid.shape
    rgb = frame.rgb
    if rgb.shape[:2] != (h, w):
        rgb = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA)
    x = (rgb.astype(np.float32) / 255.0 - np.array(RGB_MEAN, np.float32)) / np.array(
        RGB_STD, np.float32
    )
    depth = grid.sample(frame.depth).astype(np.float32)
    d = np.where(grid.valid, (depth - config.depth_mean_m) / config.depth_std_m, 0.0).astype(
        np.float32
    )
    return np.concatenate([x.transpose(2, 0, 1), d[None]], axis=0)


def _block(cin: int, cout: int) -> nn.Sequential:
    groups = 4 if cout % 4 == 0 else 1
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, padding=1, bias=False),
        nn.GroupNorm(groups, cout),
        nn.ReLU(inplace=True),
        nn.Conv2d(cout, cout, 3, padding=1, bias=False),
        nn.GroupNorm(groups, cout),
        nn.ReLU(inplace=True),
    )


class ACFNet(nn.Module):
    """UNet (4 scales) with dense ACF heads. ``forward`` returns physical-unit tensors:

    seg (B,5,H,W) logits; keypoint, endpoint1, endpoint2 or axis (B,4,3,H,W) metres / unit;
    paf (B,4,2,H,W).
    """

    def __init__(self, config: NetworkConfig | None = None) -> None:
        super().__init__()
        self.config = config or NetworkConfig()
        c = self.config.base_channels
        self.enc = nn.ModuleList(
            [_block(4, c), _block(c, 2 * c), _block(2 * c, 4 * c), _block(4 * c, 8 * c)]
        )
        self.dec = nn.ModuleList(
            [_block(12 * c, 4 * c), _block(6 * c, 2 * c), _block(3 * c, 2 * c)]
        )
        k = len(PART_CLASSES)
        self.vector = self.config.variant == "vector"
        geo = k * 3 * (2 if self.vector else 3)
        self.seg_head = nn.Conv2d(2 * c, NUM_CLASSES, 1)
        self.geo_head = nn.Sequential(
            nn.Conv2d(2 * c, 2 * c, 3, padding=1), nn.ReLU(inplace=True), nn.Conv2d(2 * c, geo, 1)
        )
        self.paf_head = nn.Conv2d(2 * c, k * 2, 1)

    def forward(self, x: torch.Tensor) -> dict[str, torch.Tensor]:
        b, _, h, w = x.shape
        skips = []
        for i, enc in enumerate(self.enc):
            x = enc(x if i == 0 else nn.functional.max_pool2d(x, 2, ceil_mode=True))
            skips.append(x)
        for dec, skip in zip(self.dec, reversed(skips[:-1]), strict=True):
            x = nn.functional.interpolate(
                x, size=skip.shape[-2:], mode="bilinear", align_corners=False
            )
            x = dec(torch.cat([x, skip], dim=1))
        k = len(PART_CLASSES)
        geo = self.geo_head(x).view(b, -1, k, 3, h, w)
        out = {"seg": self.seg_head(x), "keypoint": geo[:, 0] * self.config.offset_scale_m}
        if self.vector:
            out["axis"] = geo[:, 1]
        else:
            out["endpoint1"] = geo[:, 1] * self.config.offset_scale_m
            out["endpoint2"] = geo[:, 2] * self.config.offset_scale_m
        out["paf"] = self.paf_head(x).view(b, k, 2, h, w)
        return out


def to_prediction(out: dict[str, torch.Tensor], index: int = 0) -> DensePrediction:
    """One image's ``DensePrediction`` (numpy) from a batched ``ACFNet`` output."""

    def get(key: str) -> np.ndarray | None:
        return out[key][index].detach().cpu().numpy() if key in out else None

    axis = get("axis")
    if axis is not None:
        axis = axis / np.maximum(np.linalg.norm(axis, axis=1, keepdims=True), 1e-9)
    return DensePrediction(
        seg_prob=torch.softmax(out["seg"][index], dim=0).detach().cpu().numpy(),
        keypoint=get("keypoint"),
        endpoint1=get("endpoint1"),
        endpoint2=get("endpoint2"),
        axis=axis,
        paf=get("paf"),
    )


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())
