"""The paper's training losses, each averaged over the TRUE part mask with f_vote (Eq. 1).

Predictions are ``ACFNet`` outputs (per-class channels, physical units); targets are the
batched ``DenseTargets`` (``ACFDataset`` items). At each pixel the channel of the TRUE
class is scored. Every term is exactly 0 when prediction equals ground truth.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
import torch.nn.functional as F


@dataclass
class LossWeights:
    """Weights of the summed loss (paper: plain sum; metre-scale terms up-weighted here)."""

    seg: float = 1.0
    keypoint: float = 10.0
    endpoint: float = 10.0
    axis: float = 10.0
    direction: float = 1.0
    vector: float = 1.0
    paf: float = 1.0
    seg_class_weights: tuple[float, ...] | None = None  # background first; None: unweighted


def class_balance_weights(pixel_counts, max_weight: float = 50.0) -> tuple[float, ...]:
    """Cross-entropy weights sqrt(f_background / f_class), clipped to [1, ``max_weight``].

    Part pixels are about 1.4 % of a view of the table (a spoon's stir part 0.06 %); plain
    cross-entropy first learns to call everything background. The paper's Mask R-CNN
    scores parts inside proposals and never meets this imbalance; a dense network must
    re-weight."""
    counts = torch.as_tensor(pixel_counts, dtype=torch.float64).clamp_min(1.0)
    freq = counts / counts.sum()
    w = (freq[0] / freq).sqrt().clamp(1.0, max_weight)
    return tuple(float(x) for x in w)


def f_vote(loss: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Eq. 1: sum_i loss(i) M*_i / sum_i M*_i (0 when the mask is empty)."""
    m = mask.to(loss.dtype)
    return (loss * m).sum() / m.sum().clamp_min(1.0)


def select_class(field: torch.Tensor, cls: torch.Tensor) -> torch.Tensor:
    """(B,K,D,H,W) per-class field -> (B,D,H,W) at each pixel's class ``cls`` (B,H,W; 1..K)."""
    idx = (cls.clamp_min(1) - 1).long()[:, None, None].expand(-1, 1, field.shape[2], -1, -1)
    return field.gather(1, idx).squeeze(1)


def keypoint_loss(pred: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Eq. 2, L_keypoint = f_vote(sum_k |t_i^k - t_i^k*|); offsets (B,3,H,W)."""
    return f_vote((pred - target).abs().sum(1), mask)


def endpoint_loss(p1, p2, t1, t2, mask) -> torch.Tensor:
    """L_endpoint: L_keypoint summed over both axis endpoints."""
    return keypoint_loss(p1, t1, mask) + keypoint_loss(p2, t2, mask)


def axis_loss(p1, p2, t1, t2, n, mask) -> torch.Tensor:
    """Eq. 3, L_axis = f_vote(||(t_i,m - t*_i,m) x n*||_2), summed over m = 1, 2 (voter distance to the true axis)."""
    d1 = torch.linalg.cross(p1 - t1, n, dim=1).norm(dim=1)
    d2 = torch.linalg.cross(p2 - t2, n, dim=1).norm(dim=1)
    return f_vote(d1 + d2, mask)


def direction_loss(p1, p2, n, mask, eps: float = 1e-8) -> torch.Tensor:
    """Eq. 4, L_direction = f_vote(1 - (t_i,2 - t_i,1) . n*), the connection normalised."""
    d = p2 - p1
    d = d / d.norm(dim=1, keepdim=True).clamp_min(eps)
    return f_vote(1.0 - (d * n).sum(1), mask)


def vector_loss(pred_axis, n, mask, eps: float = 1e-8) -> torch.Tensor:
    """ACF-Vector: f_vote(1 - cos(n_i, n*))."""
    cos = (pred_axis * n).sum(1) / pred_axis.norm(dim=1).clamp_min(eps)
    return f_vote(1.0 - cos, mask)


def paf_loss(pred, target, mask) -> torch.Tensor:
    """Eq. 5, L_paf = f_vote(||p_i - p*||); 2D vectors (B,2,H,W)."""
    return f_vote((pred - target).norm(dim=1), mask)


def segmentation_loss(
    logits: torch.Tensor, cls: torch.Tensor, class_weights: tuple[float, ...] | None = None
) -> torch.Tensor:
    """Pixel-wise cross-entropy of the part segmentation (all pixels; optionally class-weighted)."""
    weight = None
    if class_weights is not None:
        weight = torch.as_tensor(class_weights, dtype=logits.dtype, device=logits.device)
    return F.cross_entropy(logits, cls.long(), weight=weight)


@dataclass
class LossTerms:
    total: torch.Tensor
    terms: dict[str, torch.Tensor] = field(default_factory=dict)

    def items(self) -> dict[str, float]:
        return {
            "total": float(self.total.detach()),
            **{k: float(v.detach()) for k, v in self.terms.items()},
        }


def acf_loss(
    out: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], weights: LossWeights | None = None
) -> LossTerms:
    """The weighted sum of all terms for the variant ``out`` represents."""
    w = weights or LossWeights()
    cls, mask = batch["cls"], batch["mask"]
    n = batch["axis"]
    terms: dict[str, torch.Tensor] = {
        "seg": segmentation_loss(out["seg"], cls, w.seg_class_weights),
        "keypoint": keypoint_loss(select_class(out["keypoint"], cls), batch["keypoint"], mask),
    }
    if "axis" in out:
        terms["vector"] = vector_loss(select_class(out["axis"], cls), n, mask)
    else:
        p1, p2 = select_class(out["endpoint1"], cls), select_class(out["endpoint2"], cls)
        t1, t2 = batch["endpoint1"], batch["endpoint2"]
        terms["endpoint"] = endpoint_loss(p1, p2, t1, t2, mask)
        terms["axis"] = axis_loss(p1, p2, t1, t2, n, mask)
        terms["direction"] = direction_loss(p1, p2, n, mask)
    terms["paf"] = paf_loss(select_class(out["paf"], cls), batch["paf"], batch["paf_mask"])
    total = sum(getattr(w, k) * v for k, v in terms.items())
    return LossTerms(total=total, terms=terms)
