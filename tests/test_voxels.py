"""acfbt.core.voxels: the same voxels, order and means as sorting the rows of cells."""

import numpy as np
import pytest

from acfbt.core.voxels import voxel_groups, voxel_means


def _by_rows(points, size):
    cells = np.floor(points / size).astype(np.int64)
    _, inverse, counts = np.unique(cells, axis=0, return_inverse=True, return_counts=True)
    return inverse.reshape(-1), counts


@pytest.mark.parametrize("dims,dtype", [(3, np.float64), (3, np.float32), (2, np.float64)])
def test_the_voxels_are_those_of_sorting_rows(dims, dtype):
    points = np.random.default_rng(3).normal(0.0, 0.2, (4000, dims)).astype(dtype)
    inverse, counts = voxel_groups(points, 0.02)
    expected_inverse, expected_counts = _by_rows(points, 0.02)
    assert np.array_equal(inverse, expected_inverse)
    assert np.array_equal(counts, expected_counts)


def test_the_means_are_those_of_summing_in_order():
    points = np.random.default_rng(4).uniform(-0.5, 0.5, (6000, 3))
    inverse, counts = _by_rows(points, 0.01)
    sums = np.zeros((len(counts), 3))
    np.add.at(sums, inverse, points)
    assert np.array_equal(voxel_means(points, 0.01), sums / counts[:, None])


def test_a_cloud_too_wide_for_one_key_sorts_the_rows():
    # a point 1e7 km away: the cells' spans overflow one int64 key
    points = np.array([[0.0, 0.0, 0.0], [0.001, 0.0, 0.0], [1e10, 1e10, 1e10]])
    inverse, counts = voxel_groups(points, 0.01)
    assert np.array_equal(inverse, [0, 0, 1])
    assert np.array_equal(counts, [2, 1])
