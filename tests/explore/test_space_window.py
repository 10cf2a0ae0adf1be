"""The view's dilations run only over the window that can change: the bounding box of the set
(``dilate``) or of the unblocked cells (``clear_of``) plus the kernel's reach. On random small
regions of a large grid they give what scipy's whole-grid dilation gives."""

import numpy as np
import pytest
from scipy import ndimage

from topocli.explore.space import clear_of, dilate, kernel


def regions(shape, seed: int):
    """Sparse sets: a few random rectangles with specks, near the middle and at the edges."""
    rng = np.random.default_rng(seed)
    for _ in range(4):
        m = np.zeros(shape, dtype=bool)
        for _ in range(3):
            r0, c0 = rng.integers(-5, shape[0] - 2), rng.integers(-5, shape[1] - 2)
            h, w = rng.integers(1, 25, size=2)
            m[max(r0, 0):r0 + h, max(c0, 0):c0 + w] = True
        m &= rng.random(shape) > 0.05
        yield m


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_windowed_dilation_and_clearance_equal_the_whole_grid_s(seed):
    for r in (1.5, 3.2, 4.0):
        st = kernel(r)
        k = int(np.ceil(r)) + 1
        for m in regions((80, 110), seed):
            assert np.array_equal(dilate(m, st), ndimage.binary_dilation(m, structure=st))
            blocked = ~m     # the free region is small: almost every cell is blocked
            whole = ~ndimage.binary_dilation(np.pad(blocked, k, constant_values=True), structure=st)[k:-k, k:-k]
            got = clear_of(blocked, r)
            assert np.array_equal(got, whole)
            assert got.any() or not whole.any()
    assert not clear_of(np.ones((6, 9), dtype=bool), 2.0).any()
