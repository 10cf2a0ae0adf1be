"""A homotopy-aware admissible lower bound on a robot's cost to a goal edge in a given class
(the idea of Appendix A: visit the reference rays in the order of the word).

Any path whose reduced word is ``x1 ... xm`` crosses the rays of ``x1``, ..., ``xm`` in that
order (the letters of a reduced word survive, in order, from the path's crossing sequence).
With upward rays the crossing of ray k is at ``x = zeta_k,x`` and above the object:
``y >= T_k``, where ``T_k`` is where the ray leaves its object. So from ``q`` the path passes
points ``p_1, ..., p_m`` with those x-coordinates and ends on the goal edge ``x = X_s``; its
length is at least the polyline's, and by Minkowski's inequality at least
``sqrt(Hx^2 + V^2)`` with the exact horizontal travel
``Hx = |q_x - zeta_1,x| + sum |zeta_i,x - zeta_i+1,x| + |zeta_m,x - X_s|`` and the least vertical
travel ``V = max(0, max_i T_i - q_y)``. Obstacles are ignored, so the bound is admissible for
any graph whose edge costs are Euclidean lengths, and it grows when letters are appended,
which lets words be enumerated in increasing bound (``enumerate_words``).

Algorithms A.1.1/A.1.2 of the thesis add half-circle terms around disks; on 8-connected grids
they can exceed the true cost (e.g. case (e) when the start is far below the object), so this
module uses the bound above instead (polygons enter only through ``T_k``).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RayGeometry:
    """x of each ray; ``top[k]``/``bottom[k]``: where the upward ray / the downward half-line
    from the ray's origin leave its object; the goal-edge x's."""

    x: tuple[float, ...]
    top: tuple[float, ...]
    bottom: tuple[float, ...]
    edge_x: dict[int, float]


def ray_geometry(ref_points: np.ndarray, shapes: Sequence, edge_x: dict[int, float], ymin: float,
                 ymax: float) -> RayGeometry:
    """Measure ``T_k`` and ``B_k`` for upward rays from ``ref_points`` through shapely ``shapes``.

    Parameters
    ----------
    ref_points
        (n, 2) ray origins (inside their objects).
    shapes
        The objects as shapely geometries (disks may be inscribed polygons: the bound only
        gets weaker).
    edge_x
        x of the goal cells on each side.
    ymin, ymax
        Bottom and top of the workspace.
    """
    import shapely

    tops, bottoms = [], []
    for (x, y), s in zip(np.asarray(ref_points, float), shapes):
        line = shapely.LineString([(x, ymin - 1.0), (x, ymax + 1.0)])
        inter = line.intersection(s)
        parts = getattr(inter, "geoms", [inter])
        top, bottom = y, y
        origin = shapely.Point(x, y)
        for part in parts:
            if not part.is_empty and part.distance(origin) <= 1e-12:
                ys = [c[1] for c in part.coords]
                top, bottom = max(top, max(ys)), min(bottom, min(ys))
        tops.append(float(top))
        bottoms.append(float(bottom))
    return RayGeometry(x=tuple(float(p[0]) for p in np.asarray(ref_points, float)), top=tuple(tops),
                       bottom=tuple(bottoms), edge_x=dict(edge_x))


def word_bound(geo: RayGeometry, q: tuple[float, float], word: Sequence[int], side: int,
               complete: bool = True) -> float:
    """Lower bound on the length of any path from ``q`` with reduced word ``word`` that ends on
    goal edge ``side`` (``complete``) or that merely starts with ``word`` (``complete=False``:
    the path up to its last surviving crossing, a bound for every extension of the word).

    Besides the crossings (x fixed, ``y >= T_k``), the path must pass *below* object j
    (``y <= B_j`` on line j) between two consecutive events where its side of line j differs:
    between surviving crossings the letters of ray j cancel in pairs, so an odd number of
    line-j crossings needs one below the ray's origin. The least vertical travel through this
    sequence of half-line constraints is that of the lazy strategy (move only when forced).
    """
    xs, top, bottom = geo.x, geo.top, geo.bottom
    n = len(xs)
    x, y = q
    right = [x > xj for xj in xs]
    hx = 0.0
    v = 0.0

    def dip(nxt: list[bool]) -> None:
        nonlocal y, v
        low = math.inf
        for j in range(n):
            if right[j] != nxt[j] and bottom[j] < low:
                low = bottom[j]
        if y > low:
            v += y - low
            y = low

    for letter in word:
        k = abs(letter) - 1
        xk = xs[k]
        nxt = [xk > xj for xj in xs]
        nxt[k] = letter < 0  # -: the crossing goes right to left
        dip(nxt)
        hx += abs(x - xk)
        x = xk
        if y < top[k]:
            v += top[k] - y
            y = top[k]
        nxt[k] = letter > 0
        right = nxt
    if complete:
        xe = geo.edge_x[side]
        dip([xe > xj for xj in xs])
        hx += abs(x - xe)
    return math.hypot(hx, v)


@dataclass(frozen=True)
class WordTail:
    """Precomputed pieces of a weaker, point-separable form of the bound for a fixed word:
    ``sqrt((|qx - first_x| + chain)^2 + max(0, top - qy)^2)`` (crossings only, no dips)."""

    first_x: float
    chain: float
    top: float


def word_tail(geo: RayGeometry, word: Sequence[int], side: int) -> WordTail:
    """``WordTail`` of ``word`` ending on ``side``."""
    if not word:
        return WordTail(first_x=geo.edge_x[side], chain=0.0, top=-math.inf)
    xs = [geo.x[abs(a) - 1] for a in word]
    chain = sum(abs(a - b) for a, b in zip(xs, xs[1:])) + abs(xs[-1] - geo.edge_x[side])
    return WordTail(first_x=xs[0], chain=chain, top=max(geo.top[abs(a) - 1] for a in word))


def enumerate_words(geo: RayGeometry, q: tuple[float, float], sides: Sequence[int], n: int,
                    floor: dict[int, float] | None = None) -> Iterator[tuple[float, int, tuple[int, ...]]]:
    """All words with no ray twice (the rule of 6.4.3), ending on any of ``sides``, in
    nondecreasing lower bound ``max(word_bound, floor[side])``.

    Yields ``(bound, side, word)``. Best-first over the tree of prefixes: an open node's bound
    (``complete=False``) is at most that of each extension and of its own completion, so
    complete words come out in order.
    """
    floor = floor or {}
    heap: list[tuple[float, int, int, tuple[int, ...]]] = []
    for s in sides:
        heapq.heappush(heap, (floor.get(s, 0.0), 0, s, ()))
    while heap:
        b, is_complete, s, w = heapq.heappop(heap)
        if is_complete:
            yield b, s, w
            continue
        heapq.heappush(heap, (max(b, word_bound(geo, q, w, s), floor.get(s, 0.0)), 1, s, w))
        used = {abs(a) for a in w}
        for k in range(1, n + 1):
            if k in used:
                continue
            for letter in (k, -k):
                w2 = (*w, letter)
                heapq.heappush(heap, (max(b, word_bound(geo, q, w2, s, complete=False)), 0, s, w2))
