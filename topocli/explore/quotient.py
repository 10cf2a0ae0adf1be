"""The quotient space (4.2): H of the piece of path from a goal cell to its unknown component's
candidate point, through that component.

A path found by the search ends at a goal cell v next to unknown component L; in the
quotient space (R^2 - O)/L it continues to the point q(L). Its class is that of
H(search path) + H(v -> f -> u -> c): f the frontier cell nearest v, u an unknown cell of L
beside f, c the candidate point, the last piece running inside L along a breadth-first
tree rooted at c. Two pieces into
the same L differ by a loop in L, whose H is in Q (Prop. 4.2.1): all zero for a component
that does not touch the workspace boundary, a multiple of all-ones for one that does
(outside the workspace counts as unknown, so a loop around everything lies in L).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order

from topocli.explore.space import View
from topocli.topology.rays import RaySet


@njit(cache=True)
def _crossing_ancestor(order, pred, crosses):
    """anc[u]: the node w on the tree path root -> u nearest u whose edge pred[w] -> w crosses
    a ray (-1 if none). ``order`` lists parents before children."""
    anc = np.full(pred.shape[0], -1, np.int64)
    for u in order:
        p = pred[u]
        if p < 0:
            continue
        anc[u] = u if crosses[u] else anc[p]
    return anc


def _unknown_forest(view: View) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A breadth-first forest over the target unknown cells, one tree per component rooted at
    its candidate point. Returns (cell ids of the nodes, order, predecessor) with node k the
    k-th target cell and a virtual root at index len(cells)."""
    labels = view.comp_labels
    ny, nx = labels.shape
    cells = np.flatnonzero(labels.ravel() > 0)
    node = np.full(ny * nx, -1, np.int64)
    node[cells] = np.arange(len(cells))
    rows, cols = cells // nx, cells % nx
    src, dst = [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r2, c2 = rows + dr, cols + dc
        ok = (r2 < ny) & (c2 >= 0) & (c2 < nx)
        other = np.full(len(cells), -1, np.int64)
        other[ok] = node[r2[ok] * nx + c2[ok]]
        ok = other >= 0
        src.append(np.arange(len(cells))[ok])
        dst.append(other[ok])
    root = len(cells)
    cand = view.candidate[1:view.n_comps + 1]
    cand_nodes = node[cand[:, 0] * nx + cand[:, 1]]
    src.append(np.full(len(cand_nodes), root))
    dst.append(cand_nodes)
    s, d = np.concatenate(src), np.concatenate(dst)
    graph = coo_matrix((np.ones(2 * len(s)), (np.concatenate([s, d]), np.concatenate([d, s]))),
                       shape=(root + 1, root + 1)).tocsr()
    order, pred = breadth_first_order(graph, root, directed=False, return_predecessors=True)
    pred = pred.astype(np.int64)
    pred[pred == root] = -1  # tree edges from the virtual root are not part of any path
    pred[root] = -1
    return cells, order[1:].astype(np.int64), pred


def goal_tails(view: View, rays: RaySet, goal_vertices: np.ndarray) -> np.ndarray:
    """H (one row of ``rays.n`` counts per goal vertex) of the piece v -> f -> u -> c.

    Parameters
    ----------
    view
        The planning picture (unknown components, candidate points, nearest frontier cells).
    rays
        The cycle's reference rays.
    goal_vertices
        Vertex indices (``row * nx + col``) of goal cells.
    """
    n = rays.n
    tails = np.zeros((len(goal_vertices), n), np.int64)
    if n == 0 or len(goal_vertices) == 0:
        return tails
    nx = view.nx
    cells, order, pred = _unknown_forest(view)
    node = np.full(view.state.size, -1, np.int64)
    node[cells] = np.arange(len(cells))
    child = np.arange(len(cells))
    has_parent = pred[:len(cells)] >= 0
    crosses = np.zeros(len(cells) + 1, np.bool_)
    edge_letters: dict[int, tuple[int, ...]] = {}
    if has_parent.any():
        kids = child[has_parent]
        found = rays.edge_letters(view.xy(cells[pred[kids]]), view.xy(cells[kids]))
        for i, word in found.items():
            edge_letters[int(kids[i])] = word
            crosses[kids[i]] = True
    anc = _crossing_ancestor(order, pred, crosses)
    gr, gc = goal_vertices // nx, goal_vertices % nx
    fr = view.nearest_frontier[0][gr, gc]
    fc = view.nearest_frontier[1][gr, gc]
    f_cells = fr * nx + fc
    # u: an unknown cell of the goal's component beside its frontier cell f.
    comp = view.goal_comp[gr, gc]
    ny = view.state.shape[0]
    u_cells = np.full(len(goal_vertices), -1, np.int64)
    for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1)):
        r2, c2 = np.clip(fr + dr, 0, ny - 1), np.clip(fc + dc, 0, nx - 1)
        ok = (u_cells < 0) & (view.comp_labels[r2, c2] == comp)
        u_cells[ok] = r2[ok] * nx + c2[ok]
    # v -> f -> u: short straight segments through known free cells (f is the nearest frontier
    # cell, u beside it).
    for a, b in ((goal_vertices, f_cells), (f_cells, u_cells)):
        hops = rays.edge_letters(view.xy(a), view.xy(b))
        for i, word in hops.items():
            for x in word:
                tails[i, abs(x) - 1] += 1 if x > 0 else -1
    u_nodes = node[u_cells]
    for i in np.flatnonzero(anc[u_nodes] >= 0).tolist():
        w = int(anc[u_nodes[i]])
        while w >= 0:
            # The tree path runs root -> u; the piece we need runs u -> root: subtract.
            for x in edge_letters[w]:
                tails[i, abs(x) - 1] -= 1 if x > 0 else -1
            w = int(anc[pred[w]]) if pred[w] >= 0 else -1
    return tails
