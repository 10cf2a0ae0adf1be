"""What the planners see at a planning cycle: the free space a robot fits in, the goal cells
next to the unknown region, and the unknown region's components with their candidate points.

A robot centre may stand on a cell only when no known obstacle *and no unknown cell* is
within the planning radius of it (unknown cells may hide obstacles), so a path through
such cells never touches a true obstacle. The planning radius is the robot's radius plus
0.75 of a cell: a point on a move between two cell centres is within 0.71 cells of one of
them, so the whole move keeps the robot's radius of clearance.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numba import njit
from scipy import ndimage

from topocli.explore.depth import squared_depth
from topocli.explore.occupancy import FREE, OBSTACLE, UNKNOWN
from topocli.world.grid import inflate

EIGHT = np.ones((3, 3), dtype=bool)


def planning_radius(robot_radius: float, resolution: float) -> float:
    """Inflation radius (m) that keeps ``robot_radius`` of clearance on moves between centres."""
    return robot_radius + 0.75 * resolution


def dilate(mask: np.ndarray, structure: np.ndarray) -> np.ndarray:
    """Binary dilation by a symmetric structure whose rows are centred intervals (a disk-like
    kernel), as one 1-D maximum filter per distinct row width plus shifted ORs: the same
    result as ``scipy.ndimage.binary_dilation`` (a test checks it), several times faster on
    the map sizes here, where it runs a few times per planning cycle."""
    k = structure.shape[0] // 2
    out = np.zeros(mask.shape, dtype=bool)
    box = _box(mask, k)
    if box is None:
        return out
    # The dilation lies within k cells of the set's bounding box: work in that window only.
    out[box] = _dilate_window(mask[box], structure)
    return out


def _dilate_window(mask: np.ndarray, structure: np.ndarray) -> np.ndarray:
    """``dilate`` of the whole of ``mask`` (outside it counts as empty)."""
    k = structure.shape[0] // 2
    out = np.zeros(mask.shape, dtype=bool)
    src = mask.astype(np.uint8)
    rows_by_width: dict[int, list[int]] = {}
    for dr in range(-k, k + 1):
        width = int(structure[dr + k].sum())
        if width:
            rows_by_width.setdefault(width, []).append(dr)
    ny = mask.shape[0]
    for width, drs in rows_by_width.items():
        h = ndimage.maximum_filter1d(src, size=width, axis=1, mode="constant", cval=0).astype(bool)
        for dr in drs:
            if dr >= 0:
                out[dr:] |= h[:ny - dr] if dr else h
            else:
                out[:dr] |= h[-dr:]
    return out


def kernel(radius_cells: float) -> np.ndarray:
    """The structuring element of ``topocli.world.grid.inflate`` (cells within the radius of a
    blocked cell's square), read off by inflating one cell."""
    k = int(np.ceil(radius_cells + 0.5)) + 1
    one = np.zeros((2 * k + 1, 2 * k + 1), dtype=bool)
    one[k, k] = True
    return inflate(one, radius_cells)


def clear_of(blocked: np.ndarray, radius_cells: float) -> np.ndarray:
    """Cells farther than ``radius_cells`` from every blocked cell and from the outside of the
    grid (the workspace's edge is a wall)."""
    k = int(np.ceil(radius_cells)) + 1
    if radius_cells <= 0:
        return ~blocked
    structure = kernel(radius_cells)
    h = structure.shape[0] // 2
    out = np.zeros(blocked.shape, dtype=bool)
    box = _box(~blocked, 0)
    if box is None:
        return out
    # Only cells in the bounding box of the unblocked ones can be clear; each depends on the
    # cells within h of it, so the dilation runs over that box plus h (clipped to the padded grid).
    padded = np.pad(blocked, k, constant_values=True)
    r0, r1, c0, c1 = box[0].start + k, box[0].stop + k, box[1].start + k, box[1].stop + k
    a, c = max(r0 - h, 0), max(c0 - h, 0)
    window = padded[a:min(r1 + h, padded.shape[0]), c:min(c1 + h, padded.shape[1])]
    out[r0 - k:r1 - k, c0 - k:c1 - k] = ~dilate(window, structure)[r0 - a:r1 - a, c0 - c:c1 - c]
    return out


def traversable(state: np.ndarray, radius_cells: float) -> np.ndarray:
    """Cells a robot centre may occupy: known, and farther than the radius from anything
    obstacle or unknown."""
    return clear_of((state == OBSTACLE) | (state == UNKNOWN), radius_cells)


@dataclass
class View:
    """The planners' picture of one planning cycle (arrays are ``[row, col]``, row 0 at the
    bottom; vertex index ``row * nx + col``)."""

    state: np.ndarray
    free: np.ndarray               # traversable cells
    goal_comp: np.ndarray          # unknown component id of each goal cell, -1 elsewhere
    goal_frontier: np.ndarray      # per vertex: the goal's nearest frontier cell, -1 elsewhere
    comp_labels: np.ndarray        # unknown components (0 = not a target unknown cell)
    n_comps: int
    touches_border: np.ndarray     # per component id (index 0 unused)
    target: np.ndarray             # the unknown cells that may be goals (not dropped)
    origin: tuple[float, float]
    resolution: float
    filtered: bool = False         # crumbs (small unknown components) were left out of the goals
    reach: np.ndarray | None = None  # the free cells the robots can reach (None: not restricted)
    _candidate: np.ndarray | None = None

    @property
    def candidate(self) -> np.ndarray:
        """Per component id: (row, col) of its candidate point, the cell deepest inside it
        (padded from its edge, 4.3.1); index 0 unused."""
        if self._candidate is None:
            n, nx = self.n_comps, self.nx
            cand = np.zeros((n + 1, 2), dtype=np.int64)
            if n:
                # Squared depth from the region's edge (the grid's outside counts as edge), exact
                # integers: the same order and ties as the Euclidean distance (as float64, still
                # exact: numpy's maximum.at is several times slower on int64 with few labels).
                depth = squared_depth(self.target)
                flat = self.comp_labels.ravel()
                cells = np.flatnonzero(flat)
                lab, dep = flat[cells], depth.ravel()[cells].astype(np.float64)
                # Per-component maximum by ufunc.at over the labelled cells (the same values as
                # ndimage.maximum over the labels, about 15 times faster on Willow).
                deepest = np.full(n + 1, -np.inf)
                np.maximum.at(deepest, lab, dep)
                # The deepest cell of each component, the lowest index among equals (cells ascend).
                top = cells[dep == deepest[lab]]
                _, first = np.unique(flat[top], return_index=True)
                best = top[first]
                cand[1:, 0], cand[1:, 1] = best // nx, best % nx
            self._candidate = cand
        return self._candidate

    @property
    def nx(self) -> int:
        return self.state.shape[1]

    @property
    def goals(self) -> np.ndarray:
        return self.goal_comp >= 0

    def xy(self, v: np.ndarray | int) -> np.ndarray:
        """Centre of vertex/vertices v."""
        v = np.asarray(v)
        col, row = v % self.nx, v // self.nx
        return np.stack([self.origin[0] + (col + 0.5) * self.resolution,
                         self.origin[1] + (row + 0.5) * self.resolution], axis=-1)

    def cell(self, p) -> tuple[int, int]:
        return (int(np.floor((p[1] - self.origin[1]) / self.resolution)),
                int(np.floor((p[0] - self.origin[0]) / self.resolution)))


def build_view(state: np.ndarray, dropped: np.ndarray, radius_cells: float, origin, resolution: float,
               min_unknown_cells: int = 1, robots: list[tuple[int, int]] | None = None,
               space: tuple[np.ndarray, np.ndarray | None] | None = None) -> View:
    """The planning picture of ``state``; ``dropped`` unknown cells are no goals (they are kept
    out of the free space all the same), nor, while larger ones have goals, unknown components
    of fewer than ``min_unknown_cells`` cells (crumbs between laser beams).

    Goal cells are free cells within ``radius_cells + 1.5`` cells of a frontier cell (a known
    free cell next to a target unknown cell): the robot there sees into the unknown beside it.
    A goal belongs to the component beside its nearest frontier cell (the highest label when
    several meet there). With ``robots`` (the cells the robots stand in) goals are only the
    cells the robots can reach through the free space, and the crumbs stay goals while no
    larger component has a goal they can reach: a crumb may be what closes the passage to a
    larger unknown area (the Willow study, README), and must then be looked at.

    ``space`` is ``(view.free, view.reach)`` of an earlier view of the same ``state`` and
    ``robots`` (they do not depend on ``dropped``), reused instead of recomputed.
    """
    if space is not None:
        free, reach = space
    else:
        free, reach = _movable(state, radius_cells, robots)
    view = _view(state, dropped, free, reach, radius_cells, origin, resolution, min_unknown_cells)
    if min_unknown_cells > 1 and reach is not None and not view.goals.any() and view.filtered:
        view = _view(state, dropped, free, reach, radius_cells, origin, resolution, 1)
    return view


def _movable(state: np.ndarray, radius_cells: float, robots: list[tuple[int, int]] | None
             ) -> tuple[np.ndarray, np.ndarray | None]:
    """The traversable cells and, with ``robots``, those of them the robots can reach."""
    free = traversable(state, radius_cells)
    reach = None
    if robots is not None:
        # The planning graph's moves: 8 neighbours (a diagonal may cut a corner, see findpaths).
        movable = _with(free, robots)
        reach = np.zeros(free.shape, dtype=bool)
        box = _box(movable, 0)
        if box is not None:
            # Components of the few movable cells, labelled within their bounding box only.
            lab, _ = ndimage.label(movable[box], structure=EIGHT)
            r0, c0 = box[0].start, box[1].start
            ids = sorted({int(lab[r - r0, c - c0]) for r, c in robots if lab[r - r0, c - c0] > 0})
            reach[box] = np.isin(lab, ids) & free[box]
    return free, reach


def _box(mask: np.ndarray, margin: int) -> tuple[slice, slice] | None:
    """The bounding box of ``mask``'s cells plus ``margin`` cells (clipped to the grid), or None."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if len(rows) == 0:
        return None
    return (slice(max(rows[0] - margin, 0), rows[-1] + margin + 1),
            slice(max(cols[0] - margin, 0), cols[-1] + margin + 1))


def _with(free: np.ndarray, cells: list[tuple[int, int]]) -> np.ndarray:
    out = free.copy()
    for c in cells:
        out[c] = True
    return out


def _view(state: np.ndarray, dropped: np.ndarray, free: np.ndarray, reach: np.ndarray | None,
          radius_cells: float, origin, resolution: float, min_unknown_cells: int) -> View:
    target = (state == UNKNOWN) & ~dropped
    labels, n = ndimage.label(target, structure=EIGHT)
    filtered = False
    if n and min_unknown_cells > 1:
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        big = sizes >= min_unknown_cells
        big[0] = False
        if big.any() and not big[1:].all():
            target &= big[labels]
            labels, n = ndimage.label(target, structure=EIGHT)
            filtered = True
    ny, nx = state.shape
    border = np.zeros(n + 1, dtype=bool)
    for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
        border[edge] = True
    border[0] = False
    goal_comp = np.full(state.shape, -1, dtype=np.int64)
    goal_frontier = np.full(ny * nx, -1, dtype=np.int64)
    if n:
        # Frontier cells: known free cells next to a target unknown cell (so the unknown inside
        # a solid obstacle, walled in by obstacle cells, is never a goal).
        # The highest label around each cell, needed at the known free cells only: computed
        # over their bounding box plus one cell (the rest stays 0).
        beside = np.zeros(labels.shape, dtype=labels.dtype)
        box = _box(state == FREE, 1)
        if box is not None:
            beside[box] = ndimage.maximum_filter(labels[box], size=3, mode="constant", cval=0)
        frontier = (state == FREE) & (beside > 0)
        offsets = _disk_offsets(radius_cells + 1.5)
        near = (free if reach is None else reach) & dilate(frontier, _disk(offsets))
        rows, cols = np.nonzero(near)
        offs = np.asarray(offsets, dtype=np.int64).reshape(-1, 2)
        f = _nearest_hit(rows.astype(np.int64), cols.astype(np.int64), frontier, offs)
        goal_comp[rows, cols] = beside.ravel()[f]
        goal_frontier[rows * nx + cols] = f
    return View(state=state, free=free, goal_comp=goal_comp, goal_frontier=goal_frontier,
                comp_labels=labels, n_comps=n, touches_border=border, target=target,
                origin=tuple(origin), resolution=resolution, filtered=filtered, reach=reach)


@njit(cache=True)
def _nearest_hit(rows, cols, mask, offsets):
    """Per cell (rows[i], cols[i]): the index ``r * nx + c`` of the first cell of ``mask`` at
    ``offsets`` (in their order, nearest first), or -1."""
    ny, nx = mask.shape
    out = np.full(rows.shape[0], -1, np.int64)
    for i in range(rows.shape[0]):
        for k in range(offsets.shape[0]):
            r2, c2 = rows[i] + offsets[k, 0], cols[i] + offsets[k, 1]
            if 0 <= r2 < ny and 0 <= c2 < nx and mask[r2, c2]:
                out[i] = r2 * nx + c2
                break
    return out


@lru_cache(maxsize=16)
def _disk_offsets(reach: float) -> list[tuple[int, int]]:
    """(dr, dc) with dr^2 + dc^2 <= reach^2, nearest first (ties in row-major order)."""
    k = int(np.floor(reach))
    offs = [(dr, dc) for dr in range(-k, k + 1) for dc in range(-k, k + 1) if dr * dr + dc * dc <= reach * reach]
    return sorted(offs, key=lambda o: (o[0] ** 2 + o[1] ** 2, o))


def _disk(offsets: list[tuple[int, int]]) -> np.ndarray:
    k = max(max(abs(a), abs(b)) for a, b in offsets)
    out = np.zeros((2 * k + 1, 2 * k + 1), dtype=bool)
    for dr, dc in offsets:
        out[dr + k, dc + k] = True
    return out
