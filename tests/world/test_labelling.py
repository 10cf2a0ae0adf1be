"""The numpy labelling gives scipy.ndimage.label's labels and numbering (holes depend on both)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from topocli.world.labelling import bounding_boxes, label

STRUCTURE = {4: None, 8: np.ones((3, 3), dtype=bool)}


@pytest.mark.parametrize("connectivity", [4, 8])
def test_labels_equal_scipy_on_random_rasters(connectivity):
    rng = np.random.default_rng(7)
    for _ in range(400):
        h, w = rng.integers(1, 30, 2)
        mask = rng.random((h, w)) < rng.random()
        ours, n = label(mask, connectivity)
        ref, n_ref = ndimage.label(mask, structure=STRUCTURE[connectivity])
        assert n == n_ref
        np.testing.assert_array_equal(ours, ref)
        if n:
            rows, cols = bounding_boxes(ours, n)
            slices = ndimage.find_objects(ref)
            assert rows[1:].tolist() == [s[0].start for s in slices]
            assert cols[1:].tolist() == [s[1].start for s in slices]


def test_diagonal_neighbours_join_only_under_8_connectivity():
    mask = np.array([[1, 0], [0, 1]], dtype=bool)
    assert label(mask, 4)[1] == 2
    assert label(mask, 8)[1] == 1


def test_a_serpentine_is_one_component():
    # the longest chain of runs: every row run joins the next one only at one end
    mask = np.zeros((99, 40), dtype=bool)
    mask[::2] = True
    mask[1::4, -1] = True
    mask[3::4, 0] = True
    labels, n = label(mask, 4)
    assert n == 1 and labels[mask].min() == 1


def test_empty_and_full():
    assert label(np.zeros((3, 4), dtype=bool))[1] == 0
    labels, n = label(np.ones((3, 4), dtype=bool))
    assert n == 1 and (labels == 1).all()
