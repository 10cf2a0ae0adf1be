"""Shortest-path distances on the plain (unaugmented) grid graph: the searches' heuristic."""

from __future__ import annotations

import heapq
import math
import sys
from collections.abc import Sequence

import numpy as np

from topocli.search.graph import GridGraph

#: Grids up to this many cells get the Python Dijkstra unless scipy's csgraph is loaded already:
#: importing scipy.sparse.csgraph costs about 0.6 s CPU (scipy clones numpy's namespace at
#: import), the Python loop about 4 microseconds per cell (0.37 s on a 300 x 300 map).
PYTHON_DIJKSTRA_CELLS = 100_000


def plain_distances(graph: GridGraph, sources: Sequence[int]) -> np.ndarray:
    """Shortest-path distance from every cell to the nearest of ``sources`` (inf if unreachable).

    Small grids: a heapq Dijkstra here; larger ones: scipy's. Both (and the compiled engine's
    ``fast.grid_distances``) give the same floats: each is, per cell, the least over paths of the
    path's costs summed from the source in float, which the relaxations reach in any pop order.
    """
    if graph.n_cells <= PYTHON_DIJKSTRA_CELLS and "scipy.sparse.csgraph" not in sys.modules:
        return python_distances(graph, sources)
    # Lazy: scipy.sparse.csgraph is imported only for a large grid in the Python engine (the
    # compiled engine uses fast.grid_distances).
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    src, dst, cost = graph.edges()
    n = graph.n_cells
    m = csr_matrix((cost, (src, dst)), shape=(n, n))
    d = dijkstra(m, directed=True, indices=np.asarray(sources, dtype=np.int64), min_only=True)
    return np.asarray(d, dtype=float)


def python_distances(graph: GridGraph, sources: Sequence[int]) -> np.ndarray:
    """``plain_distances`` by a heapq Dijkstra over the graph's moves table (same floats)."""
    dist = [math.inf] * graph.n_cells
    moves = [tuple((off, cost) for _, off, cost in m) for m in graph.move_table()]
    mask = graph.mask
    heap = []
    for s in sources:
        dist[int(s)] = 0.0
        heap.append((0.0, int(s)))
    heapq.heapify(heap)
    pop, push = heapq.heappop, heapq.heappush
    while heap:  # the plain Dijkstra loop, flat on purpose: it is the heuristic's whole cost
        d, v = pop(heap)
        if d > dist[v]:
            continue
        for off, cost in moves[mask[v]]:
            u = v + off
            nd = d + cost
            if nd < dist[u]:
                dist[u] = nd
                push(heap, (nd, u))
    return np.asarray(dist, dtype=float)
