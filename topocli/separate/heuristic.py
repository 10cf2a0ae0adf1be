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
which lets words be enumerated in increasing bound (``enumerate_words``). ``word_constraints``
gives the same bound in a form cheap to evaluate at many cells (the A* heuristic of a class).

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


BoundState = tuple[float, float, float, float, tuple[bool, ...]]
"""(x, y, horizontal travel, vertical travel, side of every ray line) after a prefix."""


def start_state(geo: RayGeometry, q: tuple[float, float]) -> BoundState:
    """The bound's state at the start point ``q`` (nothing travelled yet)."""
    return (q[0], q[1], 0.0, 0.0, tuple(q[0] > xj for xj in geo.x))


def _dip(geo: RayGeometry, right: tuple[bool, ...], nxt: Sequence[bool], y: float, v: float) -> tuple[float, float]:
    low = math.inf
    bottom = geo.bottom
    for j, (a, b) in enumerate(zip(right, nxt)):
        if a != b and bottom[j] < low:
            low = bottom[j]
    if y > low:
        return low, v + (y - low)
    return y, v


def step_state(geo: RayGeometry, state: BoundState, letter: int) -> BoundState:
    """The state after the path's next surviving crossing, ``letter``."""
    x, y, hx, v, right = state
    k = abs(letter) - 1
    xk = geo.x[k]
    nxt = [xk > xj for xj in geo.x]
    nxt[k] = letter < 0  # -: the crossing goes right to left, so it starts on the right
    y, v = _dip(geo, right, nxt, y, v)
    hx += abs(x - xk)
    top = geo.top[k]
    if y < top:
        v += top - y
        y = top
    nxt[k] = letter > 0
    return (xk, y, hx, v, tuple(nxt))


def state_bound(geo: RayGeometry, state: BoundState, side: int | None) -> float:
    """The bound of a state: of the path so far (``side`` None) or completed to goal edge ``side``."""
    x, y, hx, v, right = state
    if side is not None:
        xe = geo.edge_x[side]
        y, v = _dip(geo, right, [xe > xj for xj in geo.x], y, v)
        hx += abs(x - xe)
    return math.hypot(hx, v)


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
    st = start_state(geo, q)
    for letter in word:
        st = step_state(geo, st, letter)
    return state_bound(geo, st, side if complete else None)


Constraints = tuple[tuple[bool, float], ...]
"""Vertical constraints in order: ``(True, T)`` is ``y >= T``, ``(False, B)`` is ``y <= B``."""


def word_constraints(geo: RayGeometry, right: Sequence[bool], word: Sequence[int],
                     side: int) -> tuple[float, float, Constraints]:
    """The bound of ``word`` (ending on ``side``) for every start point whose sides of the ray
    lines are ``right``: ``(first_x, chain, constraints)`` with
    ``bound(q) = hypot(|q_x - first_x| + chain, lazy vertical travel of q_y through constraints)``.
    """
    xs, top = geo.x, geo.top
    cons: list[tuple[bool, float]] = []
    cur = list(right)

    def dips(nxt: Sequence[bool]) -> None:
        low = math.inf
        for j, (a, b) in enumerate(zip(cur, nxt)):
            if a != b and geo.bottom[j] < low:
                low = geo.bottom[j]
        if low < math.inf:
            cons.append((False, low))

    first_x = None
    chain = 0.0
    x = None
    for letter in word:
        k = abs(letter) - 1
        nxt = [xs[k] > xj for xj in xs]
        nxt[k] = letter < 0
        dips(nxt)
        if first_x is None:
            first_x = xs[k]
        else:
            chain += abs(x - xs[k])  # type: ignore[operator]
        x = xs[k]
        cons.append((True, top[k]))
        nxt[k] = letter > 0
        cur = nxt
    xe = geo.edge_x[side]
    dips([xe > xj for xj in xs])
    if first_x is None:
        first_x = xe
    else:
        chain += abs(x - xe)  # type: ignore[operator]
    return first_x, chain, tuple(cons)


def vertical_travel(cons: Constraints, y: float) -> float:
    """Least vertical travel from height ``y`` through ``cons`` (the lazy strategy is optimal)."""
    v = 0.0
    for lower, val in cons:
        if lower:
            if y < val:
                v += val - y
                y = val
        elif y > val:
            v += y - val
            y = val
    return v


@dataclass
class EnumerationBudget:
    """Prefixes expanded so far by ``enumerate_words`` (shared by the streams of both robots),
    and how many may be: each expansion keeps one small record per child, so this bounds the
    enumeration's memory (about 2 KiB per expansion with 11 objects) as well as its time."""

    limit: float = math.inf
    expanded: int = 0

    @property
    def hit(self) -> bool:
        return self.expanded >= self.limit


def enumerate_words(geo: RayGeometry, q: tuple[float, float], sides: Sequence[int], n: int,
                    floor: dict[int, float] | None = None,
                    budget: EnumerationBudget | None = None) -> Iterator[tuple[float, int, tuple[int, ...]]]:
    """All words with no ray twice (the rule of 6.4.3), ending on any of ``sides``, in
    nondecreasing lower bound ``max(word_bound, floor[side])``.

    Yields ``(bound, side, word)``. Best-first over the tree of prefixes: an open node's bound
    (``complete=False``) is at most that of each extension and of its own completion, so
    complete words come out in order, ties broken by ``(complete, side, word)``. Bounds are
    updated incrementally along the tree. An expanded prefix's children are kept sorted beside
    it and enter the heap one at a time (the next one when its predecessor is popped), so the
    heap holds about two entries per expansion instead of 2n, and a child's state is computed
    only when it is popped. The stream ends early when ``budget`` is used up (``budget.hit``).
    """
    floor = floor or {}
    budget = budget if budget is not None else EnumerationBudget()
    heap: list = []
    s0 = start_state(geo, q)
    # Entries: (bound, complete, side, word, state or None, parent state, siblings, index).
    for s in sides:
        heapq.heappush(heap, (floor.get(s, 0.0), 0, s, (), s0, None, None, 0))
    while heap:
        b, is_complete, s, w, st, parent, sibs, i = heapq.heappop(heap)
        if is_complete:
            yield b, s, w
            continue
        if sibs is not None:
            st = step_state(geo, parent, w[-1])
            if i + 1 < len(sibs):
                nb, nw = sibs[i + 1]
                heapq.heappush(heap, (nb, 0, s, nw, None, parent, sibs, i + 1))
        if budget.hit:
            return
        budget.expanded += 1
        heapq.heappush(heap, (max(b, state_bound(geo, st, s)), 1, s, w, None, None, None, 0))
        used = {abs(a) for a in w}
        children = []
        for k in range(1, n + 1):
            if k in used:
                continue
            for letter in (k, -k):
                children.append((max(b, state_bound(geo, step_state(geo, st, letter), None)), (*w, letter)))
        if children:
            children.sort()
            heapq.heappush(heap, (children[0][0], 0, s, children[0][1], None, st, children, 0))
