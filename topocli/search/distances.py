"""Shortest-path distances on the plain (unaugmented) grid graph: the searches' heuristic."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from topocli.search.graph import GridGraph


def plain_distances(graph: GridGraph, sources: Sequence[int]) -> np.ndarray:
    """Shortest-path distance from every cell to the nearest of ``sources`` (inf if unreachable),
    with scipy's Dijkstra (the compiled engine's ``fast.grid_distances`` gives the same values)."""
    # scipy.sparse.csgraph costs about 0.5 s CPU to import: only the Python engine's heuristic
    # needs it (the compiled engine uses fast.grid_distances), so it is imported here.
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    src, dst, cost = graph.edges()
    n = graph.n_cells
    m = csr_matrix((cost, (src, dst)), shape=(n, n))
    d = dijkstra(m, directed=True, indices=np.asarray(sources, dtype=np.int64), min_only=True)
    return np.asarray(d, dtype=float)
