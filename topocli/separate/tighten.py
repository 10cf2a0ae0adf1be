"""Pulling the final cable tight: a short curve in its homotopy class between the robots' final
positions, from the (loose) curve ``-tau1 . C . tau2``.

Two signature-preserving steps, repeated: greedy shortcuts (replace a stretch by a straight
segment when the segment misses every object and has the stretch's reduced word) and vertex
relaxation (slide a vertex towards the midpoint of its neighbours under the same two tests).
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
            sweeps: int = 60) -> np.ndarray:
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
        Rounds of shortcutting and of vertex relaxation.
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

    for _ in range(sweeps):
        moved = False
        for i in range(1, len(pts) - 1):
            a, b, c = pts[i - 1], pts[i], pts[i + 1]
            old = reduce_word((*rays.segment_letters(a, b), *rays.segment_letters(b, c)))
            target = (a + c) / 2.0
            for alpha in (1.0, 0.5, 0.25, 0.1):
                nb = b + alpha * (target - b)
                if np.allclose(nb, b):
                    break
                if free(np.array([a, nb]), np.array([nb, c])).all():
                    try:
                        new = reduce_word((*rays.segment_letters(a, nb), *rays.segment_letters(nb, c)))
                    except ValueError:
                        continue
                    if new == old:
                        pts[i] = nb
                        moved = True
                        break
        if not moved:
            break
    return _dedupe(pts)
