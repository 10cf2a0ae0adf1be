"""Connected-component labelling of a boolean raster, in numpy (``scipy.ndimage.label``'s
numbering, without its import).

Why not scipy: importing ``scipy.ndimage`` costs about 0.7 s CPU (scipy 1.17 rewrites the
docstring of every ndimage function at import), more than loading, labelling and tracing a
300 x 300 map together. Here a component is a set of row runs: runs of consecutive rows that
overlap (share a column for 4-connectivity, a column or a corner for 8) are joined by a
vectorised union-find (hooking to the smaller run index, then pointer jumping), so the Python
loop runs once per hooking round (a few), never per cell.
"""

from __future__ import annotations

import numpy as np


def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row runs of True cells in scan order: (row, first column, one past the last column)."""
    h, w = mask.shape
    pad = np.zeros((h, w + 2), dtype=np.int8)
    pad[:, 1:-1] = mask
    diff = np.diff(pad, axis=1)
    rs, cs = np.nonzero(diff == 1)
    _, ce = np.nonzero(diff == -1)
    return rs, cs, ce  # np.nonzero is in scan order, and each row's starts and ends pair up


def _union(n: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Root (smallest member) of every node 0..n-1 of the graph with edges a[i] -- b[i]."""
    parent = np.arange(n, dtype=np.int64)
    while True:
        pa, pb = parent[a], parent[b]
        differ = pa != pb
        if not differ.any():
            return parent
        pa, pb = pa[differ], pb[differ]
        np.minimum.at(parent, np.maximum(pa, pb), np.minimum(pa, pb))
        while True:  # pointer jumping: every node straight to its root
            up = parent[parent]
            if np.array_equal(up, parent):
                break
            parent = up
        a, b = a[differ], b[differ]


def label(mask: np.ndarray, connectivity: int = 4) -> tuple[np.ndarray, int]:
    """Label the connected components of the True cells of ``mask``.

    Parameters
    ----------
    mask
        2-D boolean array.
    connectivity
        4 (cells sharing an edge) or 8 (sharing an edge or a corner).

    Returns
    -------
    (labels, n)
        ``labels`` int32, 0 on False cells and 1..n on the components, numbered in the order
        of each component's first cell in row-major scan order, as ``scipy.ndimage.label``
        numbers them with the cross (4) or full 3 x 3 (8) structure.
    """
    mask = np.asarray(mask, dtype=bool)
    h, w = mask.shape
    labels = np.zeros((h, w), dtype=np.int32)
    rs, cs, ce = _runs(mask)
    if rs.size == 0:
        return labels, 0
    # Runs of row r + 1 meet the runs of row r whose [start, end) overlaps theirs (widened by
    # one column each way for 8-connectivity): a contiguous range of row r's runs, found with
    # two binary searches over keys row * (w + 2) + column (runs are sorted by both).
    grow = 1 if connectivity == 8 else 0
    stride = w + 2
    start_key = rs * stride + cs
    end_key = rs * stride + ce
    below = rs - 1
    lo = np.searchsorted(end_key, below * stride + cs - grow, side="right")  # end > start - grow
    hi = np.searchsorted(start_key, below * stride + ce + grow, side="left")  # start < end + grow
    hi = np.maximum(hi, lo)
    count = hi - lo
    upper = np.repeat(np.arange(rs.size), count)
    run_start = np.repeat(np.cumsum(count) - count, count)
    lower = np.repeat(lo, count) + np.arange(upper.size) - run_start
    root = _union(rs.size, upper, lower)
    roots, number = np.unique(root, return_inverse=True)  # roots ascend: scan order of first runs
    run_label = (number + 1).astype(np.int32)
    lengths = ce - cs
    flat = np.repeat(rs * w + cs, lengths) + (np.arange(int(lengths.sum())) - np.repeat(np.cumsum(lengths) - lengths, lengths))
    labels.ravel()[flat] = np.repeat(run_label, lengths)
    return labels, int(roots.size)


def bounding_boxes(labels: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """First row and first column of each label 1..n's bounding box (index 0: label 0, unused),
    as ``scipy.ndimage.find_objects`` gives them in its slices' starts."""
    rows = np.full(n + 1, labels.shape[0], dtype=np.int64)
    cols = np.full(n + 1, labels.shape[1], dtype=np.int64)
    r, c = np.nonzero(labels)
    lab = labels[r, c]
    np.minimum.at(rows, lab, r)
    np.minimum.at(cols, lab, c)
    rows[0] = cols[0] = 0
    return rows, cols
