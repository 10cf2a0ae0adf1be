"""Grid graphs with each edge's crossing letters precomputed once (vectorised).

Vertices are the grid's cells (index ``row * nx + col``, row 0 at the bottom); a cell is a
usable vertex when it is free. Edges are implicit: ``mask[v]`` has bit ``d`` set when the move
in direction ``d`` (see ``DIRECTIONS``) is allowed. The letters of an edge that crosses rays
are in ``letters[v * 8 + d]`` (built on first use from the flat arrays ``letter_idx``,
``letter_ptr``, ``letter_vals`` that the compiled engine reads, which the build writes
directly); ``crosses[v]`` says whether any edge out of v does, so the search looks letters up
only there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from topocli.topology.exact import cross_sign, lateral_key
from topocli.topology.rays import RaySet
from topocli.world.geometry import point_inside, reference_points
from topocli.world.grid import Occupancy

# (d_col, d_row) for the 8 moves; the first four are the 4-connected ones.
DIRECTIONS: tuple[tuple[int, int], ...] = ((1, 0), (0, 1), (-1, 0), (0, -1),
                                           (1, 1), (-1, 1), (-1, -1), (1, -1))
OPPOSITE = (2, 3, 0, 1, 6, 7, 4, 5)


@dataclass
class RefPointMove:
    """A reference point moved off a ray that a graph vertex would lie on."""

    obstacle: str
    old: tuple[float, float]
    new: tuple[float, float]


@dataclass
class GridGraph:
    """A grid graph over free cells with the rays' crossing letters on its edges."""

    occupancy: Occupancy
    connectivity: int
    rays: RaySet
    mask_array: np.ndarray
    letter_idx: np.ndarray        # per v * 8 + d: the edge's entry in letter_ptr, or -1
    letter_ptr: np.ndarray        # entry i's letters are letter_vals[letter_ptr[i]:letter_ptr[i + 1]]
    letter_vals: np.ndarray
    crosses: bytearray
    moves: list[RefPointMove] = field(default_factory=list)
    _moves: list | None = field(default=None, init=False, repr=False, compare=False)
    _mask: list | None = field(default=None, init=False, repr=False, compare=False)
    _letters: dict | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def letters(self) -> dict[int, tuple[int, ...]]:
        """``{v * 8 + d: letters}`` of every edge that crosses rays (what the Python loops
        index; built on first use from the flat arrays, which the compiled engine reads)."""
        if self._letters is None:
            keys = np.flatnonzero(self.letter_idx >= 0)
            ent = self.letter_idx[keys]
            order = np.argsort(ent, kind="stable")
            keys, ent = keys[order], ent[order]
            ptr, vals = self.letter_ptr.tolist(), self.letter_vals.tolist()
            self._letters = {k: tuple(vals[ptr[i]:ptr[i + 1]]) for k, i in zip(keys.tolist(), ent.tolist())}
        return self._letters

    @property
    def mask(self) -> list[int]:
        """``mask_array`` as a list (what the Python loops index; built on first use, since the
        compiled engine reads only the array)."""
        if self._mask is None:
            self._mask = self.mask_array.tolist()
        return self._mask

    @property
    def nx(self) -> int:
        return self.occupancy.shape[1]

    @property
    def ny(self) -> int:
        return self.occupancy.shape[0]

    @property
    def n_cells(self) -> int:
        return self.nx * self.ny

    @property
    def free(self) -> np.ndarray:
        return ~self.occupancy.blocked.ravel()

    def offsets(self) -> list[int]:
        """Vertex-index offset of each direction."""
        return [dc + dr * self.nx for dc, dr in DIRECTIONS]

    def step_costs(self) -> list[float]:
        r = self.occupancy.resolution
        return [r if i < 4 else r * math.sqrt(2.0) for i in range(8)]

    def coords(self, v: int | np.ndarray) -> np.ndarray:
        """Centre of cell(s) v."""
        v = np.asarray(v)
        col, row = v % self.nx, v // self.nx
        x0, y0 = self.occupancy.origin
        r = self.occupancy.resolution
        return np.stack([x0 + (col + 0.5) * r, y0 + (row + 0.5) * r], axis=-1)

    def vertex_at(self, p: tuple[float, float]) -> int | None:
        """The free cell containing p, or None (outside the grid or blocked)."""
        cell = self.occupancy.cell_of(p)
        if cell is None or self.occupancy.blocked[cell]:
            return None
        return cell[0] * self.nx + cell[1]

    def move_table(self) -> list[tuple[tuple[int, int, float], ...]]:
        """Per move mask (0..255), the allowed moves ``(direction, offset, cost)``: the one moves
        table of every search over this graph."""
        if self._moves is None:
            offs, costs = self.offsets(), self.step_costs()
            self._moves = [tuple((d, offs[d], costs[d]) for d in range(8) if m >> d & 1) for m in range(256)]
        return self._moves

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """The graph as flat arrays for compiled code: ``(mask, offsets, step costs, letter index
        per v * 8 + d or -1, letter ptr, letter values)``."""
        return (self.mask_array, np.asarray(self.offsets(), dtype=np.int64),
                np.asarray(self.step_costs(), dtype=np.float64), self.letter_idx, self.letter_ptr,
                self.letter_vals)

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """All directed edges as arrays (src, dst, cost), for scipy's shortest paths."""
        mask = self.mask_array
        offs, costs = self.offsets(), self.step_costs()
        src, dst, cost = [], [], []
        for d in range(8):
            vs = np.nonzero(mask >> d & 1)[0]
            src.append(vs)
            dst.append(vs + offs[d])
            cost.append(np.full(len(vs), costs[d]))
        return np.concatenate(src), np.concatenate(dst), np.concatenate(cost)


def allowed_moves(free: np.ndarray, connectivity: int, cut_corners: bool = False) -> np.ndarray:
    """Bit mask of allowed moves per cell; diagonals need both side cells free unless
    ``cut_corners`` (free cells already keep a margin from every obstacle, as the explorer's
    planning cells do)."""
    full = np.zeros(free.shape, dtype=np.int64)
    # Only the bounding box of the free cells can hold a move (every cell outside it is blocked,
    # as the padding is): the explorer's free region is a small part of a large map.
    rows, cols = np.flatnonzero(free.any(axis=1)), np.flatnonzero(free.any(axis=0))
    if len(rows) == 0:
        return full.ravel()
    box = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    free = free[box]
    ny, nx = free.shape
    pad = np.zeros((ny + 2, nx + 2), dtype=bool)
    pad[1:-1, 1:-1] = free

    def at(dc: int, dr: int) -> np.ndarray:
        return pad[1 + dr:1 + dr + ny, 1 + dc:1 + dc + nx]

    mask = full[box]
    for d, (dc, dr) in enumerate(DIRECTIONS[:connectivity]):
        ok = free & at(dc, dr)
        if d >= 4 and not cut_corners:
            ok &= at(dc, 0) & at(0, dr)
        mask |= ok.astype(np.int64) << d
    return full.ravel()


def clear_ref_points(world_points: np.ndarray, world, vertices: np.ndarray, direction,
                     resolution: float) -> tuple[np.ndarray, list[RefPointMove]]:
    """Move reference points so that no vertex lies on a ray and no two rays share a line.

    Candidates are tried across the ray direction at irrational-looking fractions of a cell,
    alternating sides, and must stay inside their obstacle. Used by the graph build (grid
    vertices) and by `signature` (a polyline's vertices).

    Parameters
    ----------
    world_points
        (n, 2) reference points, one per obstacle of ``world`` (not modified).
    world
        The World whose obstacles the moved points must stay inside.
    vertices
        (m, 2) points no ray may pass through.
    direction
        The rays' direction.
    resolution
        Length scale of the moves (a grid cell).

    Returns
    -------
    (points, moves)
        The moved points and one ``RefPointMove`` per moved point.

    Raises
    ------
    ValueError
        A point cannot be moved off the vertices within its obstacle.
    """
    points = world_points.copy()
    moves: list[RefPointMove] = []
    dx, dy = float(direction[0]), float(direction[1])
    lateral = np.array([dy, -dx])
    lat = dx * vertices[:, 1] - dy * vertices[:, 0]
    lat_sorted = np.sort(lat)
    slack = 1e-9 * (float(np.abs(vertices).max(initial=0.0)) + float(np.abs(points).max(initial=0.0)) + 1.0)
    # The points whose line no vertex comes near (the float pre-filter of ``_any_vertex_on_ray``,
    # for every point at once): no vertex lies on their ray as they are.
    lat_z = dx * points[:, 1] - dy * points[:, 0]
    clear = (np.searchsorted(lat_sorted, lat_z - slack, side="left")
             == np.searchsorted(lat_sorted, lat_z + slack, side="right"))
    order: np.ndarray | None = None
    used_lines: set[tuple[int, int]] = set()
    for j in range(len(points)):
        original = (float(points[j][0]), float(points[j][1]))
        line = lateral_key(dx, dy, original[0], original[1])
        if clear[j] and line not in used_lines:
            used_lines.add(line)
            continue
        if order is None:
            order = np.argsort(lat, kind="stable")
            lat_sorted = lat[order]
        for k in range(200):
            cand = np.array(original)
            if k:
                step = resolution * (0.1 + 0.0618 * k) * (1 if k % 2 else -1) / 2.0
                cand = cand + step * lateral
                if not point_inside(world.obstacles[j], (float(cand[0]), float(cand[1]))):
                    continue
            line = lateral_key(dx, dy, float(cand[0]), float(cand[1]))
            if line in used_lines:
                continue
            if not _any_vertex_on_ray(cand, (dx, dy), vertices, order, lat_sorted, slack):
                points[j] = cand
                used_lines.add(line)
                break
        else:
            raise ValueError(f"could not move the reference point of {world.obstacles[j].id!r} "
                             "off the grid's vertices; set its ref_point")
        if (float(points[j][0]), float(points[j][1])) != original:
            moves.append(RefPointMove(world.obstacles[j].id, original,
                                      (float(points[j][0]), float(points[j][1]))))
    return points, moves


def _any_vertex_on_ray(z: np.ndarray, d: tuple[float, float], xy: np.ndarray, order: np.ndarray,
                       lat_sorted: np.ndarray, slack: float) -> bool:
    """Whether some vertex lies exactly on the ray from z along d; stops at the first one."""
    lat_z = d[0] * z[1] - d[1] * z[0]
    lo = np.searchsorted(lat_sorted, lat_z - slack, side="left")
    hi = np.searchsorted(lat_sorted, lat_z + slack, side="right")
    cand = order[lo:hi]
    # Only vertices ahead of z along d can be on the ray (a vertex is never at z itself).
    cand = cand[(xy[cand, 0] - z[0]) * d[0] + (xy[cand, 1] - z[1]) * d[1] >= 0]
    # The first chunk is a single vertex: on a lattice either the line misses every vertex or
    # hits a whole column of them, so one exact test usually settles it.
    bounds = [0, 1] + list(range(65, len(cand) + 64, 64))
    for a, b in zip(bounds, bounds[1:]):
        c = cand[a:b]
        if len(c) == 0:
            break
        if np.any(cross_sign(d[0], d[1], 0.0, 0.0, xy[c, 0], xy[c, 1], z[0], z[1]) == 0):
            return True
    return False


def build_grid_graph(world, occupancy: Occupancy, connectivity: int = 8, cut_corners: bool = False) -> GridGraph:
    """The grid graph of ``occupancy`` with the world's rays and every edge's letters.

    Reference points that would put a vertex on a ray (or two rays on one line) are moved
    inside their obstacle, across the ray direction, and the moves are reported. With
    ``cut_corners`` a diagonal move needs only its two end cells free (for free cells that
    keep a margin of more than 0.71 cell from every obstacle, as the explorer's do, so the
    move between their centres keeps it too).
    """
    free = ~occupancy.blocked
    ny, nx = free.shape
    mask = allowed_moves(free, connectivity, cut_corners)
    x0, y0 = occupancy.origin
    r = occupancy.resolution
    free_idx = np.nonzero(free.ravel())[0]
    vertex_xy = np.stack([x0 + (free_idx % nx + 0.5) * r, y0 + (free_idx // nx + 0.5) * r], axis=1)
    points, moves = clear_ref_points(reference_points(world), world, vertex_xy,
                                      world.ray_direction, r)
    rays = RaySet(points, world.ray_direction)
    # Letters of the four "forward" directions (0, 1, 4, 5), all at once, mirrored for the others,
    # of the edges out of the cells near a ray's line (see ``_near_a_ray``): no other edge can
    # cross one, and the exact test of ``edge_crossings`` decides for these.
    offs = np.asarray([dc + dr * nx for dc, dr in DIRECTIONS], dtype=np.int64)
    near_v = free_idx[_near_a_ray(vertex_xy, rays, r)]   # ascending, as free_idx is
    near_m = mask[near_v]
    src = [near_v[(near_m >> d & 1) != 0] for d in (0, 1, 4, 5)]
    dirs = np.concatenate([np.full(len(s), d, dtype=np.int64) for s, d in zip(src, (0, 1, 4, 5))])
    src_all = np.concatenate(src).astype(np.int64)
    dst_all = src_all + offs[dirs]

    def centre(v: np.ndarray) -> np.ndarray:
        return np.stack([x0 + (v % nx + 0.5) * r, y0 + (v // nx + 0.5) * r], axis=1)

    seg, letter = rays.edge_crossings(centre(src_all), centre(dst_all))
    idx, ptr, vals = _flat_letters(seg, letter, src_all * 8 + dirs,
                                   dst_all * 8 + np.asarray(OPPOSITE, dtype=np.int64)[dirs], nx * ny * 8)
    crossing = np.zeros(nx * ny, dtype=np.uint8)
    crossing[src_all[seg]] = 1
    crossing[dst_all[seg]] = 1
    crosses = bytearray(crossing.tobytes())
    return GridGraph(occupancy=occupancy, connectivity=connectivity, rays=rays, mask_array=mask,
                     letter_idx=idx, letter_ptr=ptr, letter_vals=vals, crosses=crosses, moves=moves)


def _flat_letters(seg: np.ndarray, letter: np.ndarray, key_a: np.ndarray, key_b: np.ndarray,
                  n_keys: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every edge's letters as flat arrays ``(idx, ptr, vals)``: the crossings ``(seg, letter)``
    of segments (sorted by segment, in order along each) are the letters of edge ``key_a[seg]``
    and, reversed and inverted, of its reverse edge ``key_b[seg]``. Entries: the forward edges
    in segment order, then their reverses."""
    idx = np.full(n_keys, -1, dtype=np.int64)
    if len(seg) == 0:
        return idx, np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64)
    starts = np.flatnonzero(np.r_[True, seg[1:] != seg[:-1]])
    ends = np.r_[starts[1:], len(seg)]
    g = len(starts)
    idx[key_a[seg[starts]]] = np.arange(g, dtype=np.int64)
    idx[key_b[seg[starts]]] = g + np.arange(g, dtype=np.int64)
    ptr = np.zeros(2 * g + 1, dtype=np.int64)
    np.cumsum(np.r_[ends - starts, ends - starts], out=ptr[1:])
    # The reverse of crossing i of the run [s, e) sits at s + e - 1 - i.
    run = np.repeat(np.arange(g), ends - starts)
    back = np.empty(len(seg), dtype=np.int64)
    back[starts[run] + ends[run] - 1 - np.arange(len(seg))] = -letter
    vals = np.concatenate([letter.astype(np.int64), back])
    return idx, ptr, vals


def _near_a_ray(xy: np.ndarray, rays: RaySet, resolution: float) -> np.ndarray:
    """Whether each cell centre ``xy`` is near enough to a ray's line for an edge out of it to
    cross the line: an edge moves the lateral coordinate ``d x p`` by at most
    ``resolution * (|dx| + |dy|)``; the margin adds a tenth of a cell, far above float rounding."""
    if rays.n == 0 or len(xy) == 0:
        return np.zeros(len(xy), dtype=bool)
    dx, dy = rays.direction
    lat = dx * xy[:, 1] - dy * xy[:, 0]
    lines = np.sort(dx * rays.points[:, 1] - dy * rays.points[:, 0])
    reach = resolution * (abs(dx) + abs(dy) + 0.1)
    i = np.clip(np.searchsorted(lines, lat), 1, len(lines)) - 1
    nearest = np.minimum(np.abs(lat - lines[i]), np.abs(lat - lines[np.minimum(i + 1, len(lines) - 1)]))
    return nearest <= reach
