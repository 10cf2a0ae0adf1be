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
#: Grids from this many cells first try ``wave_distances`` (smaller ones take milliseconds in
#: the Python Dijkstra, and their mazes need many rounds per cell).
WAVE_CELLS = 20_000
#: ``wave_distances`` gives up after free cells / this many rounds (a round costs about as much
#: numpy overhead as the Python Dijkstra spends on 100 cells), so that a maze costs at most
#: about twice the Dijkstra; open maps need a few hundred rounds (325 on a 300 x 300 map).
WAVE_CELLS_PER_ROUND = 128


def plain_distances(graph: GridGraph, sources: Sequence[int]) -> np.ndarray:
    """Shortest-path distance from every cell to the nearest of ``sources`` (inf if unreachable).

    Grids of at least ``WAVE_CELLS``: ``wave_distances`` (numpy rounds) unless it needs more
    rounds than its budget; then, or on smaller grids, a heapq Dijkstra here; on grids beyond
    ``PYTHON_DIJKSTRA_CELLS``: scipy's. All (and the compiled engine's
    ``fast.grid_distances``) give the same floats: each is, per cell, the least over paths of the
    path's costs summed from the source in float, which the relaxations reach in any pop order.
    """
    scipy_loaded = "scipy.sparse.csgraph" in sys.modules
    labels = None
    if graph.n_cells >= WAVE_CELLS and not scipy_loaded:
        labels, done = wave_distances(graph, sources, int(graph.free.sum()) // WAVE_CELLS_PER_ROUND)
        if done:
            return labels
    if graph.n_cells <= PYTHON_DIJKSTRA_CELLS and not scipy_loaded:
        return python_distances(graph, sources, labels)
    # Lazy: scipy.sparse.csgraph is imported only for a large grid in the Python engine (the
    # compiled engine uses fast.grid_distances).
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    src, dst, cost = graph.edges()
    n = graph.n_cells
    m = csr_matrix((cost, (src, dst)), shape=(n, n))
    d = dijkstra(m, directed=True, indices=np.asarray(sources, dtype=np.int64), min_only=True)
    return np.asarray(d, dtype=float)


def wave_distances(graph: GridGraph, sources: Sequence[int], max_rounds: int) -> tuple[np.ndarray, bool]:
    """``plain_distances`` by label correcting in numpy rounds: each round relaxes every move out
    of the cells whose label the previous round lowered, all at once.

    The labels reach the same fixed point as Dijkstra's (per cell, the least over paths of the
    path's costs summed in float from the source: float addition is monotone), in as many rounds
    as the longest chain of improvements, so the cost is per round, not per cell: a few hundred
    rounds on an open map, many more in a maze.

    Returns
    -------
    (labels, done)
        With ``done`` the distances; else (after ``max_rounds``) upper bounds, each the cost of
        a real path, from which ``python_distances`` continues.
    """
    mask = graph.mask_array
    offs = np.asarray(graph.offsets(), dtype=np.int64)
    costs = np.asarray(graph.step_costs(), dtype=np.float64)
    dist = np.full(graph.n_cells, np.inf)
    front = np.unique(np.asarray(sources, dtype=np.int64))
    dist[front] = 0.0
    for _ in range(max_rounds + 1):
        if len(front) == 0:
            return dist, True
        moves, labels = mask[front], dist[front]
        cells, values = [], []
        for d in range(8):
            sel = (moves >> d & 1).astype(bool)
            u = front[sel] + offs[d]
            nd = labels[sel] + costs[d]
            better = nd < dist[u]
            cells.append(u[better])
            values.append(nd[better])
        u, nd = np.concatenate(cells), np.concatenate(values)
        order = np.lexsort((nd, u))  # per cell its least new label first
        u, nd = u[order], nd[order]
        first = np.ones(len(u), dtype=bool)
        np.not_equal(u[1:], u[:-1], out=first[1:])
        front = u[first]
        dist[front] = nd[first]
    return dist, False


def python_distances(graph: GridGraph, sources: Sequence[int], labels: np.ndarray | None = None) -> np.ndarray:
    """``plain_distances`` by a heapq Dijkstra over the graph's moves table (same floats).

    ``labels`` (from ``wave_distances``): upper bounds to continue from, each a real path's
    cost; every finite one goes on the heap, and the loop corrects them to the same floats."""
    moves = [tuple((off, cost) for _, off, cost in m) for m in graph.move_table()]
    mask = graph.mask
    if labels is None:
        dist = [math.inf] * graph.n_cells
        heap = []
        for s in sources:
            dist[int(s)] = 0.0
            heap.append((0.0, int(s)))
    else:
        dist = labels.tolist()
        finite = np.flatnonzero(np.isfinite(labels))
        heap = list(zip(labels[finite].tolist(), finite.tolist()))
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
