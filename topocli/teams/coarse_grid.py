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
while coarse cells have sizes of their own.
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
    ``ys`` (frame coordinates); ``step[v]`` lists ``(neighbour, cost, code delta)``."""

    xs: np.ndarray
    ys: np.ndarray
    refs: np.ndarray
    blocked: np.ndarray
    step: list[list[tuple[int, float, int]]] = field(default_factory=list)
    #: ``rays[v][j]``: the rays (index, +1 rightwards / -1 leftwards) move ``step[v][j]`` crosses.
    rays: list[list[tuple[tuple[int, int], ...]]] = field(default_factory=list)

    @property
    def nc(self) -> int:
        return len(self.xs) - 1

    @property
    def nr(self) -> int:
        return len(self.ys) - 1

    points: np.ndarray | None = None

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
    grid = CoarseGrid(xs=xs, ys=ys, refs=refs, blocked=blocked, step=[[] for _ in range(nc * nr)], points=cent)
    # Which refs sit on each column boundary (index into xs), for the crossing letters.
    on_line: dict[int, list[int]] = {}
    for i, (zx, _) in enumerate(refs):
        k = int(np.searchsorted(xs, zx))
        if k < len(xs) and xs[k] == zx:
            on_line.setdefault(k, []).append(i)
    # Moves: right (c -> c+1) and up (r -> r+1), each added both ways.
    src, dst, delta, crossed = [], [], [], []
    for r in range(nr):
        for c in range(nc):
            v = r * nc + c
            if c + 1 < nc:
                # the rows above zeta_i: the move crosses its ray
                rays = tuple(i for i in on_line.get(c + 1, ()) if refs[i, 1] <= ys[r])
                src.append(v), dst.append(v + 1), delta.append(sum(1 << (BITS * i) for i in rays))
                crossed.append(rays)
            if r + 1 < nr:
                src.append(v), dst.append(v + nc), delta.append(0), crossed.append(())
    src_a, dst_a = np.asarray(src, dtype=int), np.asarray(dst, dtype=int)
    if len(src_a) == 0:
        return grid
    ok = ~(blocked[src_a] | blocked[dst_a])
    if len(disks):
        ok &= segments_clear(cent[src_a], cent[dst_a], disks, reach)
    cost = np.hypot(*(cent[dst_a] - cent[src_a]).T)
    grid.rays = [[] for _ in range(nc * nr)]
    for a, b, w, d, rays, good in zip(src_a.tolist(), dst_a.tolist(), cost.tolist(), delta, crossed, ok.tolist()):
        if good:
            grid.step[a].append((b, w, d))
            grid.step[b].append((a, w, -d))
            grid.rays[a].append(tuple((i, 1) for i in rays))
            grid.rays[b].append(tuple((i, -1) for i in rays))
    return grid


@dataclass
class PathClass:
    """The cheapest path of one class found: cost, H vector, cells from s to the goal."""

    cost: float
    h: tuple[int, ...]
    cells: list[int]
    crossings: tuple[int, ...] = ()  # times the path crosses each ray, either way


def path_letters(grid: CoarseGrid, cells: list[int]) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The H vector of the path through ``cells`` and how often it crosses each ray (either
    way), from the rays of its moves."""
    n = len(grid.refs)
    h, count = [0] * n, [0] * n
    for a, b in zip(cells[:-1], cells[1:]):
        j = next(j for j, (w, _, _) in enumerate(grid.step[a]) if w == b)
        for i, sgn in grid.rays[a][j]:
            h[i] += sgn
            count[i] += 1
    return tuple(h), tuple(count)


def _crossings(grid: CoarseGrid, cells: list[int]) -> tuple[int, ...]:
    """How often the path through ``cells`` crosses each ray, in either direction."""
    return path_letters(grid, cells)[1]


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
            found.append(PathClass(cost=g, h=decode(code, n), cells=cells, crossings=_crossings(grid, cells)))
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
