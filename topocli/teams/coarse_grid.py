"""The coarse grid of a team's workspace (thesis Fig. 6.20) and the class search on it.

In the team's frame the workspace is cut by the lines through every owned object's reference
point in the four directions (+x, -x, +y, -y): columns between consecutive x's, rows between
consecutive y's. Cells are 4-connected. The reference ray of object i points +y (the frame's
up, away from the baskets), so a path's class changes only on a horizontal move across the
column boundary ``x = zeta_i.x`` in a row above ``zeta_i.y``; every other cell boundary (the
grey lines of Fig. 6.20) changes nothing. A path's H-signature is kept as one integer, eight
bits per object (the component plus 128), so adding a crossing is one addition.

The cable runs through one point per cell: of a 5 x 5 lattice strictly inside the cell, the one
farthest from every object disk (any interior point gives the same class: two horizontally
adjacent cells share their row, so the segment between their points crosses the boundary inside
that row). A cell whose best point is within an object's radius plus the clearance, and a move
whose segment passes that close to an object, is blocked.

The search is the project engine's algorithm (A* over (cell, signature), classes popped in
increasing cost, each cell expanded at most k times, the same argument for the pruning), written
again here because ``topocli.search.engine`` takes a uniform grid with one cost per direction,
while coarse cells have sizes of their own. ``class_search`` here is the Python reference; the
planner runs its compiled twin ``fast_search.class_search_compiled`` (tests compare them), and
the cell points and move clearances come from ``fast_grid``.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field

import numpy as np

from topocli.teams.fast_grid import FRACTIONS, cell_points, segments_clear

BITS = 8
OFFSET = 1 << (BITS - 1)
MASK = (1 << BITS) - 1


def encode(h: np.ndarray | list[int]) -> int:
    """The integer code of an H vector (components in -128..127)."""
    code = 0
    for i, v in enumerate(h):
        code |= (int(v) + OFFSET) << (BITS * i)
    return code


def decode(code: int, n: int) -> tuple[int, ...]:
    """The H vector of a code."""
    return tuple(((code >> (BITS * i)) & MASK) - OFFSET for i in range(n))


@dataclass
class CoarseGrid:
    """Cells ``(col, row)`` as index ``row * nc + col`` over column edges ``xs`` and row edges
    ``ys`` (frame coordinates). The moves are CSR arrays: the moves of cell v are
    ``indptr[v]:indptr[v + 1]`` into ``nbr`` (neighbour) and ``cost``; the rays move e crosses
    are ``lptr[e]:lptr[e + 1]`` into ``lray`` (ray index) and ``lsign`` (+1 rightwards, -1
    leftwards)."""

    xs: np.ndarray
    ys: np.ndarray
    refs: np.ndarray
    blocked: np.ndarray
    points: np.ndarray
    indptr: np.ndarray
    nbr: np.ndarray
    cost: np.ndarray
    lptr: np.ndarray
    lray: np.ndarray
    lsign: np.ndarray
    _step: list | None = field(default=None, repr=False, compare=False)

    @property
    def step(self) -> list[list[tuple[int, float, int]]]:
        """Per cell, its moves ``(neighbour, cost, code delta)`` (the Python reference's form,
        built on first use)."""
        if self._step is None:
            nbr, cost, lptr, lray, lsign = (a.tolist() for a in (self.nbr, self.cost, self.lptr, self.lray, self.lsign))
            self._step = [[(nbr[e], cost[e], sum(lsign[j] << (BITS * lray[j]) for j in range(lptr[e], lptr[e + 1])))
                           for e in range(int(self.indptr[v]), int(self.indptr[v + 1]))]
                          for v in range(len(self.indptr) - 1)]
        return self._step

    def move(self, a: int, b: int) -> int:
        """Index of the move from cell a to cell b."""
        lo, hi = int(self.indptr[a]), int(self.indptr[a + 1])
        return lo + int(np.flatnonzero(self.nbr[lo:hi] == b)[0])

    @property
    def nc(self) -> int:
        return len(self.xs) - 1

    @property
    def nr(self) -> int:
        return len(self.ys) - 1

    def centre(self, v: int) -> tuple[float, float]:
        """The cable's point in cell v (see the module docstring)."""
        p = self.points[v]  # type: ignore[index]
        return (float(p[0]), float(p[1]))

    def centres(self, cells: list[int]) -> np.ndarray:
        return self.points[np.asarray(cells, dtype=int)].reshape(-1, 2)  # type: ignore[index]

    def cell_at(self, col: int, row: int) -> int:
        return row * self.nc + col

    @property
    def start(self) -> int:
        """s: the bottom cell holding the middle of the workspace's bottom edge."""
        mid = 0.5 * (self.xs[0] + self.xs[-1])
        col = int(np.clip(np.searchsorted(self.xs, mid, side="right") - 1, 0, self.nc - 1))
        return self.cell_at(col, 0)

    @property
    def goals(self) -> tuple[int, int]:
        """g_l, g_r: the bottom corner cells."""
        return self.cell_at(0, 0), self.cell_at(self.nc - 1, 0)

    def code_zero(self) -> int:
        return encode([0] * len(self.refs))


def build_coarse_grid(rect: tuple[float, float, float, float], refs: np.ndarray, disks: np.ndarray,
                      radii: np.ndarray, clearance: float) -> CoarseGrid:
    """The coarse grid of ``rect`` (frame coordinates) for the owned reference points ``refs``.

    Parameters
    ----------
    rect
        The workspace (xmin, ymin, xmax, ymax) in the team's frame.
    refs
        Reference points of the objects the team owns (m x 2); they cut the grid and carry rays.
    disks, radii
        Every object disk near the workspace (cells and moves too close to one are blocked).
    clearance
        Extra distance the cable keeps from a disk, m.
    """
    x0, y0, x1, y1 = rect
    refs = np.asarray(refs, dtype=float).reshape(-1, 2)
    xs = np.unique(np.concatenate([[x0, x1], refs[:, 0][(refs[:, 0] > x0) & (refs[:, 0] < x1)]]))
    ys = np.unique(np.concatenate([[y0, y1], refs[:, 1][(refs[:, 1] > y0) & (refs[:, 1] < y1)]]))
    nc, nr = len(xs) - 1, len(ys) - 1
    cx, cy = 0.5 * (xs[:-1] + xs[1:]), 0.5 * (ys[:-1] + ys[1:])
    CX, CY = np.meshgrid(cx, cy)  # [row, col]
    cent = np.stack([CX.ravel(), CY.ravel()], axis=1)
    disks = np.asarray(disks, dtype=float).reshape(-1, 2)
    reach = np.asarray(radii, dtype=float) + clearance
    if len(disks):
        W, H = np.meshgrid(np.diff(xs), np.diff(ys))
        px, py, best_gap = cell_points(cent[:, 0].copy(), cent[:, 1].copy(), W.ravel().copy(), H.ravel().copy(),
                                       disks, reach, FRACTIONS)
        cent = np.stack([px, py], axis=1)
        blocked = best_gap < 0
    else:
        blocked = np.zeros(len(cent), dtype=bool)
    V = np.arange(nc * nr, dtype=np.int64).reshape(nr, nc)
    # Moves: right (c -> c+1) then up (r -> r+1), row-major; each is added both ways below.
    src = np.concatenate([V[:, :-1].ravel(), V[:-1, :].ravel()])
    dst = np.concatenate([V[:, 1:].ravel(), V[1:, :].ravel()])
    # A right move across column boundary k in row r crosses the ray of every ref on x = xs[k]
    # with zeta_i.y <= ys[r] (the row lies above zeta_i): letters (undirected move, ray).
    k_of = np.searchsorted(xs, refs[:, 0])
    on = np.flatnonzero((k_of > 0) & (k_of < nc) & (xs[np.minimum(k_of, nc)] == refs[:, 0]))
    r0 = np.searchsorted(ys[:nr], refs[on, 1], side="left")
    n_rows = nr - r0
    ray_of = np.repeat(on, n_rows)
    rows = np.repeat(r0, n_rows) + (np.arange(n_rows.sum()) - np.repeat(np.cumsum(n_rows) - n_rows, n_rows))
    und = rows * (nc - 1) + (k_of[ray_of] - 1)
    by = np.lexsort((ray_of, und))
    und, ray_of = und[by], ray_of[by]
    ok = ~(blocked[src] | blocked[dst])
    if len(disks) and len(src):
        ok &= segments_clear(cent[src], cent[dst], disks, reach)
    keep = np.flatnonzero(ok)
    d_src = np.concatenate([src[keep], dst[keep]])
    d_dst = np.concatenate([dst[keep], src[keep]])
    d_und = np.concatenate([keep, keep])
    d_sign = np.concatenate([np.ones(len(keep), np.int64), -np.ones(len(keep), np.int64)])
    order = np.argsort(d_src, kind="stable")
    d_src, d_dst, d_und, d_sign = d_src[order], d_dst[order], d_und[order], d_sign[order]
    indptr = np.concatenate([[0], np.cumsum(np.bincount(d_src, minlength=nc * nr))]).astype(np.int64)
    cost = np.hypot(*(cent[d_dst] - cent[d_src]).T) if len(d_src) else np.zeros(0)
    count = np.bincount(und, minlength=len(src))[d_und] if len(src) else np.zeros(0, np.int64)
    first = np.searchsorted(und, d_und)
    gather = np.repeat(first, count) + (np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count))
    return CoarseGrid(xs=xs, ys=ys, refs=refs, blocked=blocked, points=cent, indptr=indptr,
                      nbr=d_dst.astype(np.int64), cost=cost.astype(np.float64),
                      lptr=np.concatenate([[0], np.cumsum(count)]).astype(np.int64),
                      lray=ray_of[gather].astype(np.int64), lsign=np.repeat(d_sign, count).astype(np.int64))


@dataclass
class PathClass:
    """The cheapest path of one class found: cost, H vector, cells from s to the goal."""

    cost: float
    h: tuple[int, ...]
    cells: list[int]
    crossings: tuple[int, ...] = ()  # times the path crosses each ray, either way


def move_letters(grid: CoarseGrid, moves: list[int]) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The H vector of a path made of ``moves`` (indices into the grid's CSR moves) and how often
    it crosses each ray (either way)."""
    n = len(grid.refs)
    e = np.asarray(moves, dtype=np.int64)
    lo, cnt = grid.lptr[e], grid.lptr[e + 1] - grid.lptr[e]
    idx = np.repeat(lo, cnt) + (np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt))
    h = np.bincount(grid.lray[idx], weights=grid.lsign[idx], minlength=n)
    count = np.bincount(grid.lray[idx], minlength=n)
    return tuple(int(v) for v in np.rint(h)), tuple(int(v) for v in count)


def path_letters(grid: CoarseGrid, cells: list[int]) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """``move_letters`` of the path through ``cells``."""
    return move_letters(grid, [grid.move(a, b) for a, b in zip(cells[:-1], cells[1:])])


def class_search(grid: CoarseGrid, start: int, goal: int, k: int) -> tuple[list[PathClass], int]:
    """The k cheapest classes of paths from ``start`` to ``goal`` in increasing cost.

    A* over (cell, H code) with the straight-line distance from the cell's point to the goal's
    as heuristic (consistent: moves cost the distance between the points); heap ties by (f, -g,
    insertion order), so the result is deterministic; each cell is expanded at most k times.

    Returns
    -------
    (classes, expanded)
    """
    if grid.blocked[start] or grid.blocked[goal]:
        return [], 0
    gx, gy = grid.centre(goal)
    nc = grid.nc
    hv = np.hypot(grid.points[:, 0] - gx, grid.points[:, 1] - gy).tolist()  # type: ignore[index]

    def h(v: int) -> float:
        return hv[v]

    zero = grid.code_zero()
    best: dict[tuple[int, int], float] = {(start, zero): 0.0}
    parent: dict[tuple[int, int], tuple[int, int] | None] = {(start, zero): None}
    expanded_at = np.zeros(nc * grid.nr, dtype=np.int64)
    done: set[tuple[int, int]] = set()
    heap = [(h(start), 0.0, 0, start, zero)]
    counter = 1
    found: list[PathClass] = []
    expanded = 0
    n = len(grid.refs)
    while heap and len(found) < k:
        f, neg_g, _, v, code = heapq.heappop(heap)
        key = (v, code)
        if key in done:
            continue
        g = -neg_g
        if expanded_at[v] >= k:
            continue
        done.add(key)
        expanded_at[v] += 1
        expanded += 1
        if v == goal:
            cells = []
            node: tuple[int, int] | None = key
            while node is not None:
                cells.append(node[0])
                node = parent[node]
            cells.reverse()
            found.append(PathClass(cost=g, h=decode(code, n), cells=cells, crossings=path_letters(grid, cells)[1]))
            continue
        for w, cost, d in grid.step[v]:
            nkey = (w, code + d)
            ng = g + cost
            if nkey in done or ng >= best.get(nkey, np.inf) - 1e-12:
                continue
            best[nkey] = ng
            parent[nkey] = key
            heapq.heappush(heap, (ng + h(w), -ng, counter, w, code + d))
            counter += 1
    return found, expanded
