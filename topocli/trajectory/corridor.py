"""Convex free regions grown around a guide path (the `guided` method's corridor).

The guide polyline is cut into pieces; for each piece and each obstacle the half-plane that
separates the piece from the obstacle with the largest margin is chosen (a supporting line of
the obstacle pushed out by the robot radius). A piece's region is the intersection of those
half-planes with the workspace shrunk by the radius: convex and obstacle-free, and it contains
the piece. Consecutive regions share the guide point where their pieces meet, so any curve
whose segment j lies in region j and which joins consecutive segments is homotopic to the guide
(rel endpoints): segment j, the guide piece j and the straight links between the two junction
points all lie in the convex, obstacle-free region j.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.trajectory.obstacles import ConvexObstacle
from topocli.trajectory.qp import Region
from topocli.world.model import Workspace


@dataclass(frozen=True)
class Corridor:
    """Pieces of the densified guide (index ranges, sharing end points) and their regions."""

    points: np.ndarray
    pieces: list[tuple[int, int]]
    regions: list[Region]
    margins: list[float]

    def piece_lengths(self) -> np.ndarray:
        """Arc length of each piece."""
        seg = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        csum = np.concatenate([[0.0], np.cumsum(seg)])
        return np.array([csum[b] - csum[a] for a, b in self.pieces])


def densify(points: np.ndarray, step: float) -> np.ndarray:
    """Insert points along a polyline so that consecutive points are at most ``step`` apart."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    out = [pts[:1]]
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        out.append(a + (np.arange(1, n + 1) / n)[:, None] * (b - a))  # per point a + t (b - a), as one array
    return np.concatenate(out)


class _Separator:
    """Max-margin separating directions between point sets and each obstacle.

    Candidate directions are an angle grid plus every face normal, or, with ``face_normals``,
    only each obstacle's own face normals (the regions are then cells of eq. 3.1.1's form).
    """

    def __init__(self, obstacles: list[ConvexObstacle], n_angles: int = 720,
                 face_normals: list[np.ndarray] | None = None) -> None:
        if face_normals is None:
            ang = np.linspace(0.0, 2 * np.pi, n_angles, endpoint=False)
            dirs = [np.column_stack([np.cos(ang), np.sin(ang)])] + [ob.outward_normals() for ob in obstacles]
            self.U = np.vstack(dirs)
            self.allowed = np.ones((len(obstacles), len(self.U)), dtype=bool)
        else:
            self.U = np.vstack(face_normals)
            owner = np.concatenate([np.full(len(f), i) for i, f in enumerate(face_normals)])
            self.allowed = owner[None, :] == np.arange(len(obstacles))[:, None]
        # region side of obstacle i for direction u: u . q >= h_i(u) + delta
        self.H = np.vstack([ob.support(self.U) for ob in obstacles]) if obstacles else np.zeros((0, len(self.U)))

    def margins(self, smin: np.ndarray) -> np.ndarray:
        """(n_obstacles, K) margins for per-direction minima ``smin`` of ``u . s`` over the piece."""
        return np.where(self.allowed, smin[None, :] - self.H, -np.inf)


@dataclass(frozen=True)
class GuideCut:
    """The densified guide, its separator and the fewest pieces the greedy cut needs."""

    points: np.ndarray
    sep: "_Separator"
    pieces: list[tuple[int, int]]


def cut_guide(guide: np.ndarray, obstacles: list[ConvexObstacle], delta: float, step: float, eps: float,
              face_normals: list[np.ndarray] | None = None) -> GuideCut:
    """Cut the guide into the fewest pieces each separable from every obstacle (greedy, optimal
    for this guide) with a margin ``delta + eps``.

    Parameters
    ----------
    guide
        Guide polyline (m, 2), from start to goal, clear of the obstacles by more than ``delta``.
    obstacles
        Convex obstacles.
    delta
        Robot radius (plus padding).
    step
        Densification step of the guide.
    eps
        Extra margin required beyond ``delta`` for a piece to be accepted.
    face_normals
        Restrict each obstacle's separating lines to its own faces (one array per obstacle).

    Returns
    -------
    GuideCut
    """
    pts = densify(guide, step)
    sep = _Separator(obstacles, face_normals=face_normals)
    return GuideCut(points=pts, sep=sep, pieces=_greedy_pieces(pts, sep, delta + eps))


def build_corridor(cut: GuideCut, obstacles: list[ConvexObstacle], workspace: Workspace, delta: float,
                   segments: int | None) -> Corridor:
    """Grow a convex obstacle-free region around each piece of a cut guide.

    Parameters
    ----------
    cut
        The guide cut by :func:`cut_guide`.
    obstacles
        Convex obstacles.
    workspace
        Workspace box (shrunk by ``delta`` in the regions).
    delta
        Robot radius (plus padding).
    segments
        Number of pieces wanted (the longest pieces are halved); ``None`` keeps the fewest. Must be
        at least ``len(cut.pieces)``, else ``ValueError``.

    Returns
    -------
    Corridor
    """
    pts, sep, pieces = cut.points, cut.sep, cut.pieces
    if segments is not None:
        if segments < len(pieces):
            raise ValueError(f"needs at least {len(pieces)} segments")
        pieces = _split_to(pts, pieces, segments)
    regions, margins = [], []
    for a, b in pieces:
        reg, mg = _region(pts[a:b + 1], sep, obstacles, workspace, delta)
        regions.append(reg)
        margins.append(mg)
    return Corridor(points=pts, pieces=pieces, regions=regions, margins=margins)


def regions_around(point_sets: list[np.ndarray], obstacles: list[ConvexObstacle], workspace: Workspace,
                   delta: float, face_normals: list[np.ndarray] | None = None) -> list[Region] | None:
    """Max-margin regions around given point sets (e.g. each segment's control points).

    Used to re-grow a corridor around a trajectory: a region that contains a segment's control
    points contains the segment (convex hull), so the old trajectory stays feasible and the class
    is kept (the argument of the module docstring, with the old trajectory as the guide).

    Returns
    -------
    list of Region or None
        None when some point set is not separated from an obstacle by at least ``delta``.
    """
    sep = _Separator(obstacles, face_normals=face_normals)
    out = []
    for pts in point_sets:
        reg, margin = _region(np.asarray(pts, float).reshape(-1, 2), sep, obstacles, workspace, delta)
        if obstacles and margin < -1e-9:
            return None
        out.append(reg)
    return out


def _greedy_pieces(pts: np.ndarray, sep: _Separator, need: float) -> list[tuple[int, int]]:
    # Greedy is optimal for cutting a sequence into the fewest intervals with a hereditary property.
    # A piece a..b is separable when, for every obstacle, some allowed direction has margin
    # min_(a..b) u.s - h >= need. The running minimum only decreases, so once b fails every
    # longer piece fails: the running minima are accumulated in doubling windows and the first
    # failing b is found by bisection inside the window where it lies (the same pieces as
    # extending one point at a time, with a margin test per bisection step, not per point).
    proj = pts @ sep.U.T  # (M, K)
    pieces: list[tuple[int, int]] = []
    M = len(pts)
    n_obs = sep.H.shape[0]

    def fails(smin: np.ndarray) -> bool:
        return bool(n_obs) and not np.all(sep.margins(smin).max(axis=1) >= need)

    a = 0
    while a < M - 1:
        start, width, carry = a, 32, None
        while True:
            hi = min(M, start + width)
            block = proj[start:hi] if carry is None else np.vstack([carry[None], proj[start:hi]])
            run = np.minimum.accumulate(block, axis=0)[(0 if carry is None else 1):]  # minima of a..start+i
            if fails(run[-1]):
                lo, up = 0, len(run) - 1  # run[up] fails
                while lo < up:
                    mid = (lo + up) // 2
                    if fails(run[mid]):
                        up = mid
                    else:
                        lo = mid + 1
                b = start + lo - 1
                break
            if hi == M:
                b = M - 1
                break
            carry, start, width = run[-1], hi, 2 * width
        if b <= a:
            raise ValueError(f"the guide path passes within {need:.3g} of an obstacle near "
                             f"({pts[a][0]:.3g}, {pts[a][1]:.3g})")
        pieces.append((a, b))
        a = b
    return pieces


class GuideTooShort(ValueError):
    """A guide path with too few vertices for the number of segments asked for."""


def _split_to(pts: np.ndarray, pieces: list[tuple[int, int]], n: int) -> list[tuple[int, int]]:
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    csum = np.concatenate([[0.0], np.cumsum(seg)])
    pieces = list(pieces)
    while len(pieces) < n:
        lengths = [csum[b] - csum[a] if b - a >= 2 else -1.0 for a, b in pieces]
        i = int(np.argmax(lengths))
        if lengths[i] < 0:
            raise GuideTooShort(f"its {len(pts)} vertices give at most {len(pts) - 1} pieces")
        a, b = pieces[i]
        mid_len = 0.5 * (csum[a] + csum[b])
        m = int(np.clip(np.searchsorted(csum, mid_len), a + 1, b - 1))
        pieces[i:i + 1] = [(a, m), (m, b)]
    return pieces


def _region(piece: np.ndarray, sep: _Separator, obstacles: list[ConvexObstacle], ws: Workspace,
            delta: float) -> tuple[Region, float]:
    smin = (piece @ sep.U.T).min(axis=0)
    rows, rhs = [], []
    worst = np.inf
    if obstacles:
        mg = sep.margins(smin)
        best = mg.argmax(axis=1)
        for i, k in enumerate(best):
            u = sep.U[k]
            rows.append(-u)  # u . q >= h(u) + delta  <=>  -u . q <= -(h + delta)
            rhs.append(-(sep.H[i, k] + delta))
            worst = min(worst, float(mg[i, k]))
    for u, bound in (((-1.0, 0.0), -(ws.xmin + delta)), ((1.0, 0.0), ws.xmax - delta),
                     ((0.0, -1.0), -(ws.ymin + delta)), ((0.0, 1.0), ws.ymax - delta)):
        rows.append(np.asarray(u))
        rhs.append(bound)
    return Region(A=np.asarray(rows, float), b=np.asarray(rhs, float)), worst
