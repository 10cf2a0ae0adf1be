"""The holes of an occupancy grid: the obstacles that topology needs, as polygons.

A robot on the grid moves between free cells without cutting corners, so free space is
4-connected and blocked space 8-connected. Of the free space only the component ``F``
that holds the start matters: the holes are the bounded 8-connected components of the
complement of ``F`` (blocked cells together with any free pockets the robot cannot
reach). A component that touches the map border is the outer wall, not a hole; so is a
wall ring drawn around the start on a free background (it joins the background, which
is not in ``F`` and reaches the border), and it gets no reference point.

Each bounded component is simply connected (its complement is ``F`` plus components
adjacent to ``F``, a connected set), so its polygon needs no interior ring: the exterior
ring of its cells is the exact region, apart from diagonal pinches, where the ring is
that of the component's largest 4-connected piece (the rest stays blocked in the raster).

Everything is array work (run-based labelling, ``topocli.world.labelling``, with
``scipy.ndimage.label``'s numbering but not its 0.7 s import; one vectorized edge table for all
rings); the only Python loop walks the ring edges once (it is a permutation cycle walk,
which numpy cannot express, and costs about a microsecond per boundary edge).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from topocli.world.labelling import bounding_boxes, label
from topocli.world.model import PolygonObstacle

Point = tuple[float, float]


@dataclass(frozen=True)
class Holes:
    """What ``grid_holes`` found.

    Attributes
    ----------
    holes
        One polygon per hole, ids ``H1``, ``H2``, ... in order of its lowest (row, col) cell.
    n_small
        Bounded components skipped for having fewer blocked cells than the minimum area.
    component
        How the free component was chosen: ``"start"``, ``"largest"`` or ``"none"`` (no
        free cell at all).
    note
        One sentence for the world's notes saying which free component defined the holes.
    reachable
        The cells of that free component (``reachable[row, col]``), all False when none.
    """

    holes: list[PolygonObstacle]
    n_small: int
    component: str
    note: str
    reachable: np.ndarray


def _free_component(free_labels: np.ndarray, n_free: int, origin: Point, res: float,
                    start: Point | None) -> tuple[int, str, str]:
    """Label of the free component holding ``start`` (else the largest): (label, how, note)."""
    if n_free == 0:
        return 0, "none", "no free cell: the map has no holes"
    h, w = free_labels.shape
    if start is not None and all(math.isfinite(c) for c in start):
        col = math.floor((start[0] - origin[0]) / res)
        row = math.floor((start[1] - origin[1]) / res)
        if 0 <= row < h and 0 <= col < w and free_labels[row, col] > 0:
            return int(free_labels[row, col]), "start", (
                f"holes: taken around the free component that holds the start ({start[0]:g}, {start[1]:g})")
        why = "outside the map" if not (0 <= row < h and 0 <= col < w) else "in a blocked cell"
        fallback = f"the start ({start[0]:g}, {start[1]:g}) is {why}; "
    else:
        fallback = ""
    sizes = np.bincount(free_labels.ravel(), minlength=n_free + 1)
    sizes[0] = 0
    lab = int(np.argmax(sizes))
    return lab, "largest", (f"holes: {fallback}taken around the largest free component "
                            f"({int(sizes[lab])} of {int(np.count_nonzero(free_labels))} free cells)")


def grid_holes(blocked: np.ndarray, origin: Point, res: float, min_area: float,
               start: Point | None = None) -> Holes:
    """Obstacle polygons for the holes of an occupancy grid.

    Parameters
    ----------
    blocked
        Boolean array, ``blocked[row, col]``, row 0 at the bottom (y = origin y).
    origin
        World coordinates of the lower-left corner of cell (0, 0).
    res
        Cell size in metres.
    min_area
        Components with fewer blocked cells than ``min_area / res**2`` are skipped.
    start
        A point of the free space the robot starts in; default (or when it is not in a free
        cell): the largest free component.

    Returns
    -------
    Holes
        ``points`` of each hole is the exterior ring of its cells (of its largest 4-connected
        piece when parts meet only at corners), counter-clockwise from its lowest-leftmost
        vertex, without collinear vertices; ``ref_point`` is the centre of the component's
        blocked cell nearest the centroid of its blocked cells, among those inside the ring.
    """
    blocked = np.ascontiguousarray(blocked, dtype=bool)
    h, w = blocked.shape
    free_labels, n_free = label(~blocked, 4)
    f_label, how, note = _free_component(free_labels, n_free, origin, res, start)
    reachable = free_labels == f_label if f_label else np.zeros_like(blocked)
    comp, n = label(~reachable, 8)
    if n == 0:
        return Holes([], 0, how, note, reachable)
    border = np.zeros(n + 1, dtype=bool)
    for edge in (comp[0], comp[-1], comp[:, 0], comp[:, -1]):
        border[edge] = True
    n_blocked = np.bincount(comp[blocked], minlength=n + 1)
    bounded = ~border
    bounded[0] = False
    big = bounded & (n_blocked >= min_area / (res * res) - 1e-9) & (n_blocked > 0)
    n_small = int(np.count_nonzero(bounded & ~big))
    if not big.any():
        return Holes([], n_small, how, note, reachable)

    # The largest 4-connected piece of each hole (by blocked cells; the first on ties).
    keep = big[comp]
    pieces, n_pieces = label(keep, 4)
    piece_blocked = np.bincount(pieces[blocked], minlength=n_pieces + 1)
    piece_comp = np.zeros(n_pieces + 1, dtype=np.int64)
    piece_comp[pieces.ravel()] = comp.ravel()
    ids = np.arange(1, n_pieces + 1)
    order = np.lexsort((ids, -piece_blocked[1:], piece_comp[1:]))
    first = np.ones(order.size, dtype=bool)
    first[1:] = piece_comp[1:][order][1:] != piece_comp[1:][order][:-1]
    chosen = np.zeros(n_pieces + 1, dtype=bool)
    chosen[ids[order[first]]] = True
    # Filling the chosen pieces (adding the cells that are not 4-connected to the border
    # around them) removes pinch vertices: every ring vertex then has one out-edge.
    if n_pieces == int(np.count_nonzero(big)):
        # Every hole is one piece, and all it encloses belongs to it: nothing to fill.
        filled = keep
    else:
        piece_mask = chosen[pieces]
        gaps, n_gaps = label(~piece_mask, 4)
        open_gap = np.zeros(n_gaps + 1, dtype=bool)
        for edge in (gaps[0], gaps[-1], gaps[:, 0], gaps[:, -1]):
            open_gap[edge] = True
        filled = piece_mask | ~open_gap[gaps]
    region = np.where(filled, comp, 0)

    hole_labels = np.flatnonzero(big)
    rings = _rings(region, hole_labels)
    refs = _ref_points(comp, blocked, filled, hole_labels)
    x0, y0 = origin
    holes = []
    for k, (xs, ys) in enumerate(rings):
        pts = list(zip((x0 + xs * res).tolist(), (y0 + ys * res).tolist()))
        rx, ry = refs[k]
        # Built without re-validation: every value here is a finite float made above.
        holes.append(PolygonObstacle.model_construct(id=f"H{k + 1}", points=pts, holes=[], kind=None,
                                                     ref_point=(x0 + rx * res, y0 + ry * res)))
    return Holes(holes, n_small, how, note, reachable)


def _ref_points(comp: np.ndarray, blocked: np.ndarray, inside: np.ndarray,
                labels: np.ndarray) -> list[Point]:
    """Per label: centre (cell units) of its blocked cell inside its ring nearest the centroid
    of all its blocked cells (the first in scan order on ties)."""
    # Offsets to each component's bounding box: the centroid is computed in box coordinates,
    # as the per-component code did, so that reference points stay where they were.
    size = int(comp.max(initial=0)) + 1
    r_off, c_off = bounding_boxes(comp, size - 1)
    wanted = np.zeros(size, dtype=bool)
    wanted[labels] = True
    flat = np.flatnonzero(blocked & wanted[comp])
    r, c = np.divmod(flat, comp.shape[1])
    lab = comp.ravel()[flat]
    cy = (r - r_off[lab]) + 0.5
    cx = (c - c_off[lab]) + 0.5
    count = np.maximum(np.bincount(lab, minlength=size), 1).astype(float)
    my = np.bincount(lab, weights=cy, minlength=size) / count
    mx = np.bincount(lab, weights=cx, minlength=size) / count
    sel = inside.ravel()[flat]
    r, c, lab, cx, cy = r[sel], c[sel], lab[sel], cx[sel], cy[sel]
    d2 = (cx - mx[lab]) ** 2 + (cy - my[lab]) ** 2
    order = np.lexsort((d2, lab))  # stable: scan order among equal distances
    first = np.ones(order.size, dtype=bool)
    first[1:] = lab[order][1:] != lab[order][:-1]
    best = dict(zip(lab[order[first]].tolist(),
                    zip((c[order[first]] + 0.5).tolist(), (r[order[first]] + 0.5).tolist())))
    return [best[k] for k in labels.tolist()]


def _rings(region: np.ndarray, labels: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The exterior ring (vertex x, y arrays in cell units, counter-clockwise, open, from the
    lowest-leftmost vertex, collinear vertices dropped) of each labelled region.

    Each region must be simply connected with no pinch vertex, and no two regions may share
    a vertex, so that every boundary vertex has exactly one outgoing edge.
    """
    h, w = region.shape
    f = np.zeros((h + 2, w + 2), dtype=region.dtype)
    f[1:-1, 1:-1] = region
    core = f[1:-1, 1:-1]
    stride = w + 1  # vertex (x, y) -> y * stride + x, x in 0..w, y in 0..h
    starts, ends, owner = [], [], []
    # Edges with the region on their left: bottom (x, y) -> (x + 1, y); right
    # (x + 1, y) -> (x + 1, y + 1); top (x + 1, y + 1) -> (x, y + 1); left (x, y + 1) -> (x, y).
    for nb, (sx, sy, ex, ey) in (
        (f[:-2, 1:-1], (0, 0, 1, 0)),
        (f[1:-1, 2:], (1, 0, 1, 1)),
        (f[2:, 1:-1], (1, 1, 0, 1)),
        (f[1:-1, :-2], (0, 1, 0, 0)),
    ):
        r, c = np.nonzero((core > 0) & (nb != core))
        starts.append((r + sy) * stride + c + sx)
        ends.append((r + ey) * stride + c + ex)
        owner.append(core[r, c])
    start = np.concatenate(starts)
    end = np.concatenate(ends)
    own = np.concatenate(owner)
    out_edge = np.full((h + 1) * stride, -1, dtype=np.int64)
    out_edge[start] = np.arange(start.size)
    nxt = out_edge[end].tolist()
    # Each region's first edge: the one leaving its lowest, then leftmost, vertex.
    by = np.lexsort((start, own))
    first = np.ones(by.size, dtype=bool)
    first[1:] = own[by][1:] != own[by][:-1]
    first_edge = {int(own[e]): int(e) for e in by[first]}
    # Walk every ring once, one after the other, into a single edge order.
    order: list[int] = []
    bounds = [0]
    for lab in labels.tolist():
        e0 = first_edge[lab]
        order.append(e0)
        e = nxt[e0]
        while e != e0:
            order.append(e)
            e = nxt[e]
        bounds.append(len(order))
    verts = start[np.asarray(order, dtype=np.int64)]
    xs, ys = verts % stride, verts // stride
    b = np.asarray(bounds)
    lengths = np.diff(b)
    ring_start = np.repeat(b[:-1], lengths)
    pos = np.arange(verts.size) - ring_start
    prev = ring_start + (pos - 1) % np.repeat(lengths, lengths)
    succ = ring_start + (pos + 1) % np.repeat(lengths, lengths)
    # Keep a vertex where the direction changes (drop collinear ones).
    corner = ((xs - xs[prev]) != (xs[succ] - xs)) | ((ys - ys[prev]) != (ys[succ] - ys))
    kept = np.concatenate(([0], np.cumsum(corner)))[b]
    xs, ys = xs[corner], ys[corner]
    return [(xs[kept[k]:kept[k + 1]], ys[kept[k]:kept[k + 1]]) for k in range(len(labels))]
