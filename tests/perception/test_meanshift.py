import numpy as np
import pytest

from acfbt.perception.meanshift import dominant_mode, mean_shift


@pytest.mark.parametrize("kernel", ["gaussian", "flat"])
def test_mean_shift_recovers_planted_clusters(kernel):
    rng = np.random.default_rng(0)
    centres = np.array([[0.0, 0.0, 0.5], [0.1, 0.0, 0.6], [0.0, 0.12, 0.55]])
    sizes = [1500, 300, 25]
    pts = np.concatenate(
        [rng.normal(c, 0.005, (n, 3)) for c, n in zip(centres, sizes, strict=True)]
    )
    pts = np.concatenate([pts, rng.uniform(-0.5, 0.5, (10, 3)) + [0, 0, 1.5]])  # sparse outliers
    r = mean_shift(pts, bandwidth=0.02, kernel=kernel)
    big = r.centers[r.counts >= 20]
    assert len(big) == 3
    for c, n in zip(centres, sizes, strict=True):
        d = np.linalg.norm(big - c, axis=1)
        assert d.min() < 0.004
        assert abs(r.counts[r.counts >= 20][d.argmin()] - n) <= 3
    assert (r.labels[:1500] == r.labels[0]).all()


def test_mean_shift_is_exact_on_identical_votes_and_handles_empty():
    pts = np.repeat([[0.1, 0.2, 0.3]], 50, axis=0)
    r = mean_shift(pts)
    assert np.allclose(r.centers, [[0.1, 0.2, 0.3]], atol=1e-6) and r.counts.tolist() == [50]
    assert len(mean_shift(np.zeros((0, 3))).centers) == 0


def test_dominant_mode_ignores_outliers():
    rng = np.random.default_rng(1)
    pts = np.concatenate(
        [rng.normal([0, 0, 1], 0.003, (200, 3)), rng.normal([0.2, 0, 1], 0.003, (60, 3))]
    )
    assert np.linalg.norm(dominant_mode(pts) - [0, 0, 1]) < 0.002
