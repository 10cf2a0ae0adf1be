"""The candidate points' exact squared depth against scipy's Euclidean distance transform of
the mask padded by one empty cell (the grid's outside counts as outside the region)."""

import numpy as np
from scipy import ndimage

from topocli.explore.depth import squared_depth


def test_squared_depth_equals_scipy_s_distance_transform():
    rng = np.random.default_rng(0)
    deep = 0
    for _ in range(200):
        ny, nx = (int(v) for v in rng.integers(1, 50, size=2))
        m = rng.random((ny, nx)) < rng.choice([0.5, 0.9, 0.99, 1.0])
        ref = ndimage.distance_transform_edt(np.pad(m, 1, constant_values=False))[1:-1, 1:-1]
        sq = squared_depth(m)
        assert sq.dtype == np.int64
        assert np.array_equal(np.sqrt(sq.astype(float)), ref)
        deep += int(sq.max(initial=0) > 4)
    assert deep > 20, "too few deep regions: the comparison proves little"
    assert squared_depth(np.zeros((0, 4), bool)).shape == (0, 4)
