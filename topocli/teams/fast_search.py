"""The coarse-grid class search (``coarse_grid.class_search``) compiled with numba: the same A*
over (cell, H vector), the same heap order (f, -g, insertion), the same per-cell expansion limit
k and the same improvement tolerance, so it returns the same classes (tests compare the two).

Why not ``topocli.search.engine.AugmentedSearch``: the engine walks a uniform ``GridGraph`` whose
moves cost one value per direction (the grid's resolution), while a coarse cell's moves cost the
distance between the cable points of two cells of their own sizes; the engine's public API takes
no per-edge costs. So the loop is written again here, over the grid's CSR moves and their ray
letters.

Signatures: the H vector of the path so far is carried as two 64-bit linear hashes
``sum_i H_i R_i`` (wrapping arithmetic, fixed seeded R), updated by one addition per crossed ray.
Two different vectors share both hashes with probability about 2^-128 per pair; every found
class's H vector is recomputed exactly from the rays its moves cross, so a class reported is always
right (a collision could only hide a class).
"""

from __future__ import annotations

import heapq

import numpy as np
from numba import njit, types
from numba.typed import Dict

from topocli.teams.coarse_grid import CoarseGrid, PathClass

_KEY = types.UniTuple(types.int64, 3)
_SEED = 20261216


@njit(cache=True)
def _search(indptr, nbr, cost, lptr, lray, lsign, r1, r2, hv, start, goal, k, n_rays):  # pragma: no cover - compiled
    n_cells = len(indptr) - 1
    index = Dict.empty(key_type=_KEY, value_type=types.int64)
    cells = [start]
    h1s = [np.int64(0)]
    h2s = [np.int64(0)]
    best = [0.0]
    parent = [-1]
    via = [-1]  # the move into each state
    done = [False]
    index[(np.int64(start), np.int64(0), np.int64(0))] = 0
    expanded_at = np.zeros(n_cells, dtype=np.int64)
    heap = [(hv[start], -0.0, np.int64(0), np.int64(0))]
    counter = 1
    found = []
    found_g = []
    expanded = 0
    while len(heap) > 0 and len(found) < k:
        f, neg_g, _, sid = heapq.heappop(heap)
        if done[sid]:
            continue
        v = cells[sid]
        if expanded_at[v] >= k:
            continue
        g = -neg_g
        done[sid] = True
        expanded_at[v] += 1
        expanded += 1
        if v == goal:
            found.append(sid)
            found_g.append(g)
            continue
        a, b = h1s[sid], h2s[sid]
        for e in range(indptr[v], indptr[v + 1]):
            w = nbr[e]
            n1, n2 = a, b
            for j in range(lptr[e], lptr[e + 1]):
                n1 += lsign[j] * r1[lray[j]]
                n2 += lsign[j] * r2[lray[j]]
            key = (np.int64(w), n1, n2)
            ng = g + cost[e]
            if key in index:
                t = index[key]
                if done[t] or ng >= best[t] - 1e-12:
                    continue
                best[t] = ng
                parent[t] = sid
                via[t] = e
            else:
                t = len(cells)
                index[key] = t
                cells.append(w)
                h1s.append(n1)
                h2s.append(n2)
                best.append(ng)
                parent.append(sid)
                via.append(e)
                done.append(False)
            heapq.heappush(heap, (ng + hv[w], -ng, np.int64(counter), np.int64(t)))
            counter += 1
    # Each found path: its cells (flat, goal first) and its H vector and crossings from the rays
    # of the moves it took.
    n_found = len(found)
    H = np.zeros((n_found, n_rays), dtype=np.int64)
    C = np.zeros((n_found, n_rays), dtype=np.int64)
    flat = []
    ptr = np.zeros(n_found + 1, dtype=np.int64)
    for q in range(n_found):
        sid = found[q]
        while sid >= 0:
            flat.append(cells[sid])
            e = via[sid]
            if e >= 0:
                for j in range(lptr[e], lptr[e + 1]):
                    H[q, lray[j]] += lsign[j]
                    C[q, lray[j]] += 1
            sid = parent[sid]
        ptr[q + 1] = len(flat)
    return np.array(found_g, dtype=np.float64), np.array(flat, dtype=np.int64), ptr, H, C, expanded


def class_search_compiled(grid: CoarseGrid, start: int, goal: int, k: int) -> tuple[list[PathClass], int]:
    """``coarse_grid.class_search`` compiled (same arguments, same result).

    Returns
    -------
    (classes, expanded)
    """
    if grid.blocked[start] or grid.blocked[goal]:
        return [], 0
    indptr, nbr, cost, lptr, lray, lsign = grid.indptr, grid.nbr, grid.cost, grid.lptr, grid.lray, grid.lsign
    rng = np.random.default_rng(_SEED)
    r1 = rng.integers(-(2 ** 63), 2 ** 63 - 1, size=max(len(grid.refs), 1), dtype=np.int64)
    r2 = rng.integers(-(2 ** 63), 2 ** 63 - 1, size=max(len(grid.refs), 1), dtype=np.int64)
    gx, gy = grid.centre(goal)
    hv = np.hypot(grid.points[:, 0] - gx, grid.points[:, 1] - gy)  # type: ignore[index]
    found_g, flat, ptr, H, C, expanded = _search(indptr, nbr, cost, lptr, lray, lsign, r1, r2, hv, int(start), int(goal),
                                                 int(k), len(grid.refs))
    out = []
    for q, g in enumerate(found_g.tolist()):
        cells = flat[ptr[q]:ptr[q + 1]][::-1].tolist()
        out.append(PathClass(cost=g, h=tuple(H[q].tolist()), cells=cells, crossings=tuple(C[q].tolist())))
    return out, int(expanded)
