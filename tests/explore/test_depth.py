"""The view's compiled parts against plain references: the candidate points' exact squared
depth against scipy's Euclidean distance transform of the mask padded by one empty cell (the
grid's outside counts as outside the region), each goal's nearest frontier cell against the
offsets tried one by one."""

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


def test_each_cell_s_nearest_hit_is_the_first_offset_that_hits():
    from topocli.explore.space import _disk_offsets, _nearest_hit

    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(20):
        mask = rng.random((30, 40)) < rng.choice([0.01, 0.05, 0.2])
        rows, cols = (a.astype(np.int64) for a in np.nonzero(rng.random(mask.shape) < 0.3))
        offsets = _disk_offsets(float(rng.uniform(1.0, 5.0)))
        want = np.full(len(rows), -1, np.int64)
        for i, (r, c) in enumerate(zip(rows.tolist(), cols.tolist())):
            for dr, dc in offsets:
                if 0 <= r + dr < 30 and 0 <= c + dc < 40 and mask[r + dr, c + dc]:
                    want[i] = (r + dr) * 40 + c + dc
                    break
        got = _nearest_hit(rows, cols, mask, np.asarray(offsets, dtype=np.int64))
        assert np.array_equal(got, want)
        hits += int((want >= 0).sum())
    assert hits > 100, "too few hits: the comparison proves little"
