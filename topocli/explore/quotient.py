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


@njit(cache=True)
def _bfs_forest(labels, roots):
    """Breadth-first forest over the cells with ``labels > 0`` (8-connected), one tree per root
    cell (row-major index). Returns (order, pred) over cell indices; pred -1 at roots and
    outside the forest."""
    ny, nx = labels.shape
    pred = np.full(ny * nx, -1, np.int64)
    seen = np.zeros(ny * nx, np.bool_)
    order = np.empty(ny * nx, np.int64)
    head = 0
    tail = 0
    for r in roots:
        if not seen[r]:
            seen[r] = True
            order[tail] = r
            tail += 1
    while head < tail:
        v = order[head]
        head += 1
        row, col = v // nx, v % nx
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if dr == 0 and dc == 0:
                    continue
                r2, c2 = row + dr, col + dc
                if r2 < 0 or r2 >= ny or c2 < 0 or c2 >= nx:
                    continue
                u = r2 * nx + c2
                if seen[u] or labels[r2, c2] == 0:
                    continue
                seen[u] = True
                pred[u] = v
                order[tail] = u
                tail += 1
    return order[:tail], pred


def _may_cross(rays: RaySet, P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Segments whose extent across the ray direction holds some ray's line (a float
    pre-filter with a margin far above rounding; the exact test is ``edge_letters``)."""
    dx, dy = rays.direction
    lat_p, lat_q = dx * P[:, 1] - dy * P[:, 0], dx * Q[:, 1] - dy * Q[:, 0]
    lo, hi = np.minimum(lat_p, lat_q), np.maximum(lat_p, lat_q)
    lines = np.sort(dx * rays.points[:, 1] - dy * rays.points[:, 0])
    slack = 1e-9 * (float(np.abs(P).max(initial=0.0)) + float(np.abs(rays.points).max(initial=0.0)) + 1.0)
    return np.searchsorted(lines, hi + slack, side="right") > np.searchsorted(lines, lo - slack, side="left")


@njit(cache=True)
def _mark_paths(pred, starts):
    """Nodes on the tree paths from ``starts`` (cell indices, -1 skipped) up to their roots:
    the only tree edges whose crossings a tail can use."""
    on = np.zeros(pred.shape[0], np.bool_)
    for s in starts:
        u = s
        while u >= 0 and not on[u]:
            on[u] = True
            u = pred[u]
    return on


@njit(cache=True)
def _sum_tails(tails, u_cells, anc, pred, node_ptr, node_letters):
    """Subtract, for every goal i, the letters of the crossing tree edges on the path from its
    u cell up to the root (the tree runs root -> u; the piece runs u -> root)."""
    for i in range(u_cells.shape[0]):
        u = u_cells[i]
        if u < 0:
            continue
        w = anc[u]
        while w >= 0:
            for k in range(node_ptr[w], node_ptr[w + 1]):
                x = node_letters[k]
                if x > 0:
                    tails[i, x - 1] -= 1
                else:
                    tails[i, -x - 1] += 1
            p = pred[w]
            w = anc[p] if p >= 0 else -1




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
    cand = view.candidate[1:view.n_comps + 1]
    order, pred = _bfs_forest(view.comp_labels, cand[:, 0] * nx + cand[:, 1])
    gr, gc = goal_vertices // nx, goal_vertices % nx
    f_cells = view.goal_frontier[goal_vertices]
    fr, fc = f_cells // nx, f_cells % nx
    # u: an unknown cell of the goal's component beside its frontier cell f.
    comp = view.goal_comp[gr, gc]
    ny = view.state.shape[0]
    u_cells = np.full(len(goal_vertices), -1, np.int64)
    for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1)):
        r2, c2 = np.clip(fr + dr, 0, ny - 1), np.clip(fc + dc, 0, nx - 1)
        ok = (u_cells < 0) & (view.comp_labels[r2, c2] == comp)
        u_cells[ok] = r2[ok] * nx + c2[ok]
    # Exact crossings only where a tail can use them: the tree edges on the paths from the u
    # cells to the roots that may cross a ray's line, and the short straight pieces v -> f and
    # f -> u (through known free cells: f is the frontier cell nearest v, u beside it).
    kids = np.flatnonzero(_mark_paths(pred, u_cells) & (pred >= 0))
    kids = kids[_may_cross(rays, view.xy(pred[kids]), view.xy(kids))] if len(kids) else kids
    m, g = len(kids), len(goal_vertices)
    P = np.concatenate([pred[kids], goal_vertices, f_cells])
    Q = np.concatenate([kids, f_cells, u_cells])
    may = np.ones(len(P), dtype=bool)
    may[m:] = _may_cross(rays, view.xy(P[m:]), view.xy(Q[m:]))
    sel = np.flatnonzero(may)
    seg, letter = rays.edge_crossings(view.xy(P[sel]), view.xy(Q[sel]))
    seg = sel[seg]
    tree = seg < m
    # Letters of the tree edge into each crossing node, as CSR over cell indices (in the order
    # along the edge pred -> node).
    nodes = kids[seg[tree]]
    crosses = np.zeros(pred.shape[0], np.bool_)
    crosses[nodes] = True
    counts = np.bincount(nodes, minlength=pred.shape[0])
    node_ptr = np.zeros(pred.shape[0] + 1, np.int64)
    np.cumsum(counts, out=node_ptr[1:])
    node_letters = letter[tree][np.argsort(nodes, kind="stable")]
    # The straight pieces: v -> f and f -> u add their letters to the goal's row.
    rows = (seg[~tree] - m) % g
    lt = letter[~tree]
    np.add.at(tails, (rows, np.abs(lt) - 1), np.where(lt > 0, 1, -1))
    anc = _crossing_ancestor(order, pred, crosses)
    _sum_tails(tails, u_cells, anc, pred, node_ptr, node_letters)
    return tails
