"""Reference points and their parallel rays, and exact segment/ray crossings (eq. 2.2.5).

Ray j starts at reference point zeta_j and points along the unit direction d. A point p is
on the *left* of the ray's line when d x (p - zeta_j) > 0. Points exactly on the line are
counted as left (a half-open rule, as in point-in-polygon tests), so a path that touches a
ray and turns back crosses nothing, and every count stays exact. Crossing left to right is
letter ``+(j+1)``, right to left ``-(j+1)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from topocli.topology.exact import cross_sign, lateral_key, lateral_sort_keys


@dataclass(frozen=True)
class RaySet:
    """Parallel reference rays from ``points`` (n x 2) along ``direction`` (unit vector)."""

    points: np.ndarray
    direction: tuple[float, float] = (0.0, 1.0)
    _lateral_order: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float).reshape(-1, 2)
        object.__setattr__(self, "points", pts)
        dx, dy = self.direction
        # Exact order of the rays' lines across the direction (d x zeta, ascending).
        exact = [lateral_key(dx, dy, x, y) for x, y in pts.tolist()]
        if len(set(exact)) != len(exact):
            raise ValueError("two reference rays lie on one line (they would overlap); "
                             "move a reference point or change ray_direction")
        keys = lateral_sort_keys(exact)
        object.__setattr__(self, "_lateral_order", np.array(sorted(range(len(pts)),
                                                                   key=keys.__getitem__), dtype=int))

    @property
    def n(self) -> int:
        return len(self.points)

    def sides(self, xy: np.ndarray) -> np.ndarray:
        """Side of every point against every ray's line: +1 left (or on it), -1 right.

        Returns an (m, n) int8 array for m points.
        """
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        dx, dy = self.direction
        zx, zy = self.points[:, 0][None, :], self.points[:, 1][None, :]
        s = cross_sign(dx, dy, 0.0, 0.0, xy[:, 0:1], xy[:, 1:2], zx, zy)  # d x (p - zeta)
        return np.where(s >= 0, 1, -1).astype(np.int8)

    def segment_letters(self, p: Sequence[float], q: Sequence[float]) -> tuple[int, ...]:
        """Letters of the rays the segment p -> q crosses, in order along the segment."""
        letters = self.edge_letters(np.asarray([p], float), np.asarray([q], float))
        return letters.get(0, ())

    def edge_crossings(self, P: np.ndarray, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every ray crossing of many segments P[i] -> Q[i] at once (vectorised over segments).

        Returns
        -------
        (segment, letter)
            Two int arrays, one entry per crossing, sorted by segment and, within a segment,
            in order along it.
        """
        P = np.asarray(P, dtype=float).reshape(-1, 2)
        Q = np.asarray(Q, dtype=float).reshape(-1, 2)
        empty = np.zeros(0, dtype=np.int64)
        if self.n == 0 or len(P) == 0:
            return empty, empty
        rank = np.empty(self.n, dtype=np.int64)
        rank[self._lateral_order] = np.arange(self.n)
        dx, dy = self.direction
        # Float pre-filter: only segments whose lateral extent (d x p .. d x q) comes near a
        # ray's line can cross it; the exact test below decides for those. The slack is far
        # above float rounding of the lateral coordinates, so no crossing is missed.
        lat_p, lat_q = dx * P[:, 1] - dy * P[:, 0], dx * Q[:, 1] - dy * Q[:, 0]
        lo, hi = np.minimum(lat_p, lat_q), np.maximum(lat_p, lat_q)
        slack = 1e-9 * (np.abs(P).max() + np.abs(Q).max() + np.abs(self.points).max() + 1e-300)
        zeta_lat = dx * self.points[:, 1] - dy * self.points[:, 0]
        # Candidate (segment, ray) pairs: the rays whose line lies in the segment's lateral
        # range (a contiguous run of the sorted lines, found by two binary searches).
        by_lat = np.argsort(zeta_lat, kind="stable")
        lines = zeta_lat[by_lat]
        first = np.searchsorted(lines, lo - slack, side="left")
        count = np.searchsorted(lines, hi + slack, side="right") - first
        keep = np.nonzero(count > 0)[0]
        if len(keep) == 0:
            return empty, empty
        count = count[keep]
        seg = np.repeat(keep, count)
        run_start = np.repeat(np.cumsum(count) - count, count)
        ray = by_lat[np.repeat(first[keep], count) + np.arange(len(seg)) - run_start]
        zx, zy = self.points[ray, 0], self.points[ray, 1]
        lp = cross_sign(dx, dy, 0.0, 0.0, P[seg, 0], P[seg, 1], zx, zy) >= 0
        lq = cross_sign(dx, dy, 0.0, 0.0, Q[seg, 0], Q[seg, 1], zx, zy) >= 0
        differ = np.nonzero(lp != lq)[0]
        seg, ray, going_right = seg[differ], ray[differ], lp[differ]  # left to right: d x (q - p) < 0
        # The segment meets the ray's line at zeta + s d with s of the sign of
        # (p - zeta) x (q - zeta) times that of d x (q - p); s > 0 is a ray crossing.
        zx, zy = self.points[ray, 0], self.points[ray, 1]
        o = cross_sign(P[seg, 0], P[seg, 1], zx, zy, Q[seg, 0], Q[seg, 1], zx, zy)
        if np.any(o == 0):
            j = int(ray[np.nonzero(o == 0)[0][0]])
            raise ValueError(f"a segment passes through reference point {j + 1} "
                             f"({self.points[j, 0]:.6g}, {self.points[j, 1]:.6g}); such a path is inside an obstacle")
        hit = np.where(going_right, o < 0, o > 0)
        seg, ray, right = seg[hit].astype(np.int64), ray[hit], going_right[hit]
        letter = np.where(right, ray + 1, -(ray + 1)).astype(np.int64)
        rk = rank[ray]
        # Parallel lines are met in the order of their lateral coordinate d x zeta; a segment
        # crosses them all one way, and a left-to-right crossing (positive letter) moves that
        # coordinate down, so positive letters come in decreasing rank.
        order = np.lexsort((np.where(letter > 0, -rk, rk), seg))
        return seg[order], letter[order]

    def edge_letters(self, P: np.ndarray, Q: np.ndarray) -> dict[int, tuple[int, ...]]:
        """Letters of many segments P[i] -> Q[i] at once: segment index -> its letters in order
        along the segment; segments that cross no ray are absent."""
        return group_letters(*self.edge_crossings(P, Q))

    def polyline_letters(self, points: np.ndarray) -> list[int]:
        """Unreduced letters of a polyline, in order."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) < 2:
            return []
        # The crossings come sorted by segment and, within one, in order along it.
        return self.edge_crossings(pts[:-1], pts[1:])[1].tolist()

    def on_ray(self, xy: np.ndarray) -> np.ndarray:
        """Boolean (m, n): point i lies exactly on ray j (on its line, at or beyond zeta_j)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        dx, dy = self.direction
        hit = np.zeros((len(xy), self.n), dtype=bool)
        if len(xy) == 0 or self.n == 0:
            return hit
        lat = dx * xy[:, 1] - dy * xy[:, 0]
        zeta_lat = dx * self.points[:, 1] - dy * self.points[:, 0]
        slack = 1e-9 * (np.abs(xy).max() + np.abs(self.points).max() + 1e-300)
        for j in range(self.n):
            zx, zy = self.points[j]
            near = np.nonzero(np.abs(lat - zeta_lat[j]) <= slack)[0]  # float pre-filter
            if len(near) == 0:
                continue
            line = cross_sign(dx, dy, 0.0, 0.0, xy[near, 0], xy[near, 1], zx, zy) == 0
            ahead = (xy[near, 0] - zx) * dx + (xy[near, 1] - zy) * dy >= 0
            hit[near[line & ahead], j] = True
        return hit


def group_letters(seg: np.ndarray, letter: np.ndarray) -> dict[int, tuple[int, ...]]:
    """``{segment: letters}`` from crossings sorted by segment (see ``RaySet.edge_crossings``)."""
    if len(seg) == 0:
        return {}
    starts = np.flatnonzero(np.r_[True, seg[1:] != seg[:-1]])
    ends = np.r_[starts[1:], len(seg)]
    single = ends - starts == 1
    out = dict(zip(seg[starts[single]].tolist(), zip(letter[starts[single]].tolist())))
    for a, b in zip(starts[~single].tolist(), ends[~single].tolist()):
        out[int(seg[a])] = tuple(letter[a:b].tolist())
    return out
