"""Pulling the final cable tight: a short curve in its homotopy class between the robots' final
positions, from the (loose) curve ``-tau1 . C . tau2``.

Signature-preserving steps, repeated (an elastic band): greedy shortcuts (replace a stretch by a
straight segment when the segment misses every object and has the stretch's reduced word),
subdivision, and vertex relaxation (slide every other vertex at once towards the midpoint of its
neighbours under the same two tests). The result approaches the shortest curve of the class
(taut around the objects' boundaries) but is not proven shortest.
Equal words of curves with equal ends are homotopic in the plane minus the reference points,
and so in the free space (each object is contractible), so the class never changes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from topocli.topology.homotopy import reduce_word
from topocli.topology.rays import RaySet


def _dedupe(points: np.ndarray) -> np.ndarray:
    keep = [0]
    for i in range(1, len(points)):
        if not np.array_equal(points[i], points[keep[-1]]):
            keep.append(i)
    return points[keep]


def tighten(points: np.ndarray, rays: RaySet, shapes: Sequence, window: int = 300, passes: int = 12,
            sweeps: int = 50, rounds: int = 3) -> np.ndarray:
    """Shorten a polyline within its homotopy class (end points fixed).

    Parameters
    ----------
    points
        (m, 2) polyline avoiding every shape.
    rays
        Reference rays (for the words).
    shapes
        Shapely geometries the curve must not cross.
    window
        How many vertices ahead a shortcut may reach.
    passes, sweeps
        Passes of shortcutting and sweeps of vertex relaxation per round.
    rounds
        Rounds of subdivision, relaxation and shortcutting.
    """
    import shapely

    pts = _dedupe(np.asarray(points, dtype=float).reshape(-1, 2))
    if len(pts) < 3:
        return pts
    blocked = shapely.union_all(list(shapes)) if len(shapes) else shapely.GeometryCollection()
    shapely.prepare(blocked)

    def free(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
        segs = shapely.linestrings(np.stack([P, Q], axis=1))
        return ~shapely.intersects(blocked, segs)

    pts = _shortcut(pts, rays, free, window, passes)
    step = max(float(np.max(np.ptp(pts, axis=0))) / 150.0, 1e-9)
    for _ in range(rounds):
        pts = _subdivide(pts, step)
        pts = _relax(pts, rays, free, sweeps, 0.01 * step)
        pts = _shortcut(pts, rays, free, window, passes)
    return _dedupe(pts)


def _shortcut(pts: np.ndarray, rays: RaySet, free, window: int, passes: int) -> np.ndarray:
    """Greedy shortcuts: from each kept vertex jump to the farthest one reachable by a free
    straight segment with the same reduced word as the stretch it replaces."""
    for _ in range(passes):
        seg_letters = rays.edge_letters(pts[:-1], pts[1:])
        out = [0]
        i = 0
        while i < len(pts) - 1:
            hi = min(len(pts), i + 1 + window)
            cand = np.arange(i + 2, hi)
            best = i + 1
            if len(cand):
                ok = free(np.repeat(pts[i:i + 1], len(cand), axis=0), pts[cand])
                if ok.any():
                    ok_idx = np.nonzero(ok)[0]
                    found = rays.edge_letters(np.repeat(pts[i:i + 1], len(ok_idx), axis=0), pts[cand[ok_idx]])
                    direct = {int(ok_idx[t]): w for t, w in found.items()}
                    stack: list[int] = []
                    for x in seg_letters.get(i, ()):
                        stack = list(reduce_word((*stack, x)))
                    sub_words = []
                    for j in range(i + 1, hi - 1):
                        for x in seg_letters.get(j, ()):
                            if stack and stack[-1] == -x:
                                stack.pop()
                            else:
                                stack.append(x)
                        sub_words.append(tuple(stack))
                    for idx in range(len(cand) - 1, -1, -1):
                        if ok[idx] and direct.get(idx, ()) == sub_words[idx]:
                            best = int(cand[idx])
                            break
            out.append(best)
            i = best
        if len(out) == len(pts):
            break
        pts = pts[out]
    return pts


def _sweeps_no_point(A: np.ndarray, B: np.ndarray, C: np.ndarray, NB: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Whether moving B to NB (a point of the segment from B to the midpoint of AC) sweeps no
    reference point: none lies in the closed triangle ABC outside the open triangle A NB C.
    Then A-NB-C is homotopic to A-B-C (the loop between them bounds a region free of
    reference points and, its edges missing every object, of objects). Float tests; the final
    curve's word is re-checked exactly by the verifier."""
    if len(points) == 0:
        return np.ones(len(A), dtype=bool)
    P = np.asarray(points)[None, :, :]

    def orient(u, v):
        return (v[:, None, 0] - u[:, None, 0]) * (P[..., 1] - u[:, None, 1]) - \
               (v[:, None, 1] - u[:, None, 1]) * (P[..., 0] - u[:, None, 0])

    def inside(a, b, c, strict):
        o1, o2, o3 = orient(a, b), orient(b, c), orient(c, a)
        if strict:
            return ((o1 > 0) & (o2 > 0) & (o3 > 0)) | ((o1 < 0) & (o2 < 0) & (o3 < 0))
        return ((o1 >= 0) & (o2 >= 0) & (o3 >= 0)) | ((o1 <= 0) & (o2 <= 0) & (o3 <= 0))

    swept = inside(A, B, C, False) & ~inside(A, NB, C, True)
    return ~swept.any(axis=1)


def _relax(pts: np.ndarray, rays: RaySet, free, sweeps: int, tol: float) -> np.ndarray:
    """Slide interior vertices towards their neighbours' midpoint (odd and even vertices in turn,
    all of one parity at once), keeping both new segments free and sweeping no reference point."""
    pts = pts.copy()
    alphas = (1.0, 0.5, 0.25, 0.1, 0.03)
    for _ in range(sweeps):
        moved = 0.0
        for parity in (1, 2):
            idx = np.arange(parity, len(pts) - 1, 2)
            if len(idx) == 0:
                continue
            A, B, C = pts[idx - 1], pts[idx], pts[idx + 1]
            todo = np.ones(len(idx), dtype=bool)
            for alpha in alphas:
                if not todo.any():
                    break
                sel = np.nonzero(todo)[0]
                NB = B[sel] + alpha * ((A[sel] + C[sel]) / 2.0 - B[sel])
                ok = free(A[sel], NB) & free(NB, C[sel])
                if not ok.any():
                    continue
                good = sel[ok]
                keep = _sweeps_no_point(A[good], B[good], C[good], NB[ok], rays.points)
                if keep.any():
                    acc = good[keep]
                    new_pos = NB[ok][keep]
                    moved = max(moved, float(np.max(np.hypot(*(new_pos - B[acc]).T))))
                    pts[idx[acc]] = new_pos
                    todo[acc] = False
        if moved < tol:
            break
    return pts


def _subdivide(pts: np.ndarray, step: float) -> np.ndarray:
    """Insert points so that no segment is longer than ``step`` (the geometry is unchanged)."""
    out = [pts[0]]
    for a, b in zip(pts[:-1], pts[1:]):
        k = int(np.ceil(np.hypot(*(b - a)) / step))
        for t in range(1, k):
            out.append(a + (b - a) * (t / k))
        out.append(b)
    return np.asarray(out)
