import torch

from acfbt.perception.losses import (
    LossWeights,
    acf_loss,
    axis_loss,
    direction_loss,
    endpoint_loss,
    f_vote,
    keypoint_loss,
    paf_loss,
    segmentation_loss,
    vector_loss,
)


def _targets(seed=0, b=2, h=6, w=5):
    g = torch.Generator().manual_seed(seed)
    n = torch.nn.functional.normalize(torch.randn(b, 3, h, w, generator=g), dim=1)
    t1 = torch.randn(b, 3, h, w, generator=g) * 0.05
    t2 = t1 + n * 0.1
    p = torch.nn.functional.normalize(torch.randn(b, 2, h, w, generator=g), dim=1)
    mask = torch.rand(b, h, w, generator=g) > 0.3
    return n, t1, t2, p, mask


def test_f_vote_averages_over_the_mask_only():
    loss = torch.tensor([[1.0, 5.0], [3.0, 100.0]])
    mask = torch.tensor([[True, False], [True, False]])
    assert f_vote(loss, mask).item() == 2.0
    assert f_vote(loss, torch.zeros_like(mask)).item() == 0.0


def test_every_loss_is_zero_at_ground_truth():
    n, t1, t2, p, mask = _targets()
    assert keypoint_loss(t1, t1, mask).item() == 0.0
    assert endpoint_loss(t1, t2, t1, t2, mask).item() == 0.0
    assert axis_loss(t1, t2, t1, t2, n, mask).item() == 0.0
    assert abs(direction_loss(t1, t2, n, mask).item()) < 1e-6
    assert abs(vector_loss(n, n, mask).item()) < 1e-6
    assert paf_loss(p, p, mask).item() == 0.0


def test_losses_grow_with_error():
    n, t1, t2, p, mask = _targets()
    g = torch.Generator().manual_seed(1)
    noise = torch.randn(t1.shape, generator=g)
    prev = [0.0] * 6
    for scale in (0.01, 0.03, 0.1):
        e = noise * scale
        vals = [
            keypoint_loss(t1 + e, t1, mask).item(),
            endpoint_loss(t1 + e, t2 - e, t1, t2, mask).item(),
            axis_loss(t1 + e, t2 - e, t1, t2, n, mask).item(),
            direction_loss(t1 + e, t2 - e, n, mask).item(),
            vector_loss(n + 3 * e, n, mask).item(),
            paf_loss(p + e[:, :2], p, mask).item(),
        ]
        assert all(v > q for v, q in zip(vals, prev, strict=True)), (scale, vals, prev)
        prev = vals


def test_axis_loss_ignores_motion_along_the_axis():
    n, t1, t2, _, mask = _targets()
    assert axis_loss(t1 + 0.05 * n, t2 - 0.02 * n, t1, t2, n, mask).item() < 1e-6
    assert direction_loss(t2, t1, n, mask).item() > 1.9  # reversed axis costs ~2


def test_segmentation_loss_falls_as_logits_become_certain():
    cls = torch.tensor([[[0, 1], [2, 4]]])
    onehot = torch.nn.functional.one_hot(cls, 5).permute(0, 3, 1, 2).float()
    losses = [segmentation_loss(onehot * s, cls).item() for s in (1, 5, 20, 60)]
    assert losses == sorted(losses, reverse=True) and losses[-1] < 1e-6


def test_acf_loss_total_is_seg_only_at_ground_truth_for_both_variants():
    b, h, w = 1, 4, 4
    n, t1, t2, p, mask = _targets(b=b, h=h, w=w)
    cls = torch.randint(1, 5, (b, h, w), generator=torch.Generator().manual_seed(3))
    kp = t1 * 0.5
    batch = {
        "cls": cls,
        "mask": mask,
        "keypoint": kp,
        "endpoint1": t1,
        "endpoint2": t2,
        "axis": n,
        "paf": p,
        "paf_mask": mask,
    }

    def per_class(x):  # the target in every class channel
        return x[:, None].expand(-1, 4, -1, -1, -1).clone()

    seg = torch.nn.functional.one_hot(cls, 5).permute(0, 3, 1, 2).float() * 100
    out = {
        "seg": seg,
        "keypoint": per_class(kp),
        "endpoint1": per_class(t1),
        "endpoint2": per_class(t2),
        "paf": per_class(p),
    }
    terms = acf_loss(out, batch, LossWeights()).items()
    assert terms["total"] < 1e-5 and set(terms) == {
        "total",
        "seg",
        "keypoint",
        "endpoint",
        "axis",
        "direction",
        "paf",
    }
    vec = {"seg": seg, "keypoint": per_class(kp), "axis": per_class(n), "paf": per_class(p)}
    assert acf_loss(vec, batch).items()["total"] < 1e-5
