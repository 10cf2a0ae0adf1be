"""Planning in the joint state space (section 6.4.1): A* over (cell of robot 1, cell of robot 2,
cable word), one robot moving per step (the graph Cartesian product G x G), edge cost the
moving robot's step length, so a path's cost is the sum of the two robots' path lengths.

The cable's word is kept reduced and interned; a move of robot 1 along an edge with letters
``L`` prepends ``L^-1`` to it, a move of robot 2 appends ``L`` (Prop. 6.3.2). A state is a goal
when the robots are on opposite goal edges and the cable closed by the boundary arc satisfies
Prop. 6.3.1. Heuristic: ``heuristic="thesis"`` is the x-distance bound of 6.4.1,
``min((u1x - xl) + (xr - u2x), (u2x - xl) + (xr - u1x))``; the default ``"grid"`` replaces each
x-distance by the robot's exact obstacle-aware grid distance to that edge, which dominates it
and is still admissible and consistent.

Partial-order reduction (``reduce_order=True``, the default): the two robots' moves commute
(prepending and appending to a reduced word commute, and costs add), so every joint path can
be reordered, at the same cost and to the same final state, into one where robot 1 moves until
it stands on a goal edge and only then robot 2 moves. Restricting the joint graph to such
paths (a phase bit in the state, switched at zero cost on a goal edge) keeps the search
complete and optimal while removing the interleavings; ``reduce_order=False`` searches the
full product graph, as the thesis did.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field
from typing import Literal

from topocli.separate.conditions import separates
from topocli.separate.problem import LEFT, RIGHT, Problem
from topocli.search.engine import SearchStats, trace_back
from topocli.topology.homotopy import TwoSidedWords, hurewicz, inverse, reduce_word


@dataclass
class JointOutcome:
    """Result of the joint search: cost (with stubs), both cell paths and the final cable word."""

    cost: float | None
    paths: tuple[list[int], list[int]] | None
    cable_word: tuple[int, ...] | None
    stats: SearchStats = field(default_factory=SearchStats)
    words: int = 0
    cell_counts: list[int] | None = field(default=None, repr=False)


def plan_joint(problem: Problem, max_states: int | None = 3_000_000,
               heuristic: Literal["grid", "thesis"] = "grid",
               reduce_order: bool = True) -> JointOutcome:  # noqa: C901 - hot loop
    """Run the joint-state-space A* (complete and optimal for the sum of path lengths).

    Parameters
    ----------
    problem
        The separation problem.
    max_states
        Expansion budget (the result is marked truncated when hit).
    heuristic
        ``grid`` (exact per-robot grid distances) or ``thesis`` (x-distances, section 6.4.1).
    reduce_order
        Search only paths in which robot 1 finishes first (see the module docstring).
    """
    g_ = problem.graph
    N = g_.n_cells
    mask, letters = g_.mask, g_.letters
    dirs_of = g_.move_table()
    if heuristic == "grid":
        dl1, dr1 = problem.dist[0][LEFT].tolist(), problem.dist[0][RIGHT].tolist()
        dl2, dr2 = problem.dist[1][LEFT].tolist(), problem.dist[1][RIGHT].tolist()
    else:
        xs = g_.coords(list(range(N)))[:, 0]
        xl, xr = problem.edge_x.get(LEFT, -math.inf), problem.edge_x.get(RIGHT, math.inf)
        dl1 = dl2 = [max(0.0, x - xl) for x in xs.tolist()]
        dr1 = dr2 = [max(0.0, xr - x) for x in xs.tolist()]
    side_of = problem.side_of
    kinds, enclose, n = problem.kinds, problem.enclose, problem.n
    words = TwoSidedWords()
    inv_letters = {k: inverse(v) for k, v in letters.items()}
    w0 = words.intern(reduce_word((*inverse(problem.stub_letters[0]), *problem.cable_word,
                                   *problem.stub_letters[1])))
    NN = N * N
    s1, s2 = problem.start_v
    inf = math.inf

    def hval(u1: int, u2: int) -> float:
        return min(dl1[u1] + dr2[u2], dr1[u1] + dl2[u2])

    # key = 2 * (w * N^2 + u1 * N + u2) + phase; phase 1 = robot 1 has finished (reduce_order only)
    key0 = 2 * (w0 * NN + s1 * N + s2)
    g: dict[int, float] = {key0: 0.0}
    parent: dict[int, int] = {key0: -1}
    heap = [(hval(s1, s2), key0)]
    heappop, heappush = heapq.heappop, heapq.heappush
    goal_cache: dict[tuple[int, int, int], bool] = {}
    counts = [0] * N
    max_states_ = max_states if max_states is not None else inf
    expanded = pushed = 0
    found = -1
    truncated = exhausted = False
    while heap:
        f, key = heappop(heap)
        gk = g[key]
        skey, phase = divmod(key, 2)
        w, rest = divmod(skey, NN)
        u1, u2 = divmod(rest, N)
        if gk + hval(u1, u2) < f:
            continue
        if expanded >= max_states_:
            truncated = True
            break
        expanded += 1
        counts[u1] += 1
        counts[u2] += 1
        a, b = side_of[u1], side_of[u2]
        if reduce_order and phase == 0:
            if a:  # robot 1 may stop here; robot 2 moves from now on
                k2 = key + 1
                old = g.get(k2)
                if old is None or gk < old:
                    g[k2] = gk
                    parent[k2] = key
                    heappush(heap, (f, k2))
                    pushed += 1
        elif a and b and a != b:
            ck = (w, problem.down_key[u1], problem.down_key[u2] * 4 + a)
            ok = goal_cache.get(ck)
            if ok is None:
                H = hurewicz(words.words[w], n)
                arc = problem.arc_H(u1, u2)
                ok = goal_cache[ck] = separates([x + y for x, y in zip(H, arc)], kinds, enclose) is not None
            if ok:
                found = key
                break
        base2 = 2 * (w * NN + u1 * N)
        moves1 = dirs_of[mask[u1]] if (phase == 0 or not reduce_order) else ()
        moves2 = dirs_of[mask[u2]] if (phase == 1 or not reduce_order) else ()
        for d, off, c in moves1:  # robot 1 moves: prepend the edge's inverse
            v = u1 + off
            hv = min(dl1[v] + dr2[u2], dr1[v] + dl2[u2])
            if hv == inf:
                continue
            lt = inv_letters.get(u1 * 8 + d)
            w2 = words.prepend(w, lt) if lt is not None else w
            k2 = 2 * (w2 * NN + v * N + u2)
            g2 = gk + c
            old = g.get(k2)
            if old is None or g2 < old:
                g[k2] = g2
                parent[k2] = key
                heappush(heap, (g2 + hv, k2))
                pushed += 1
        for d, off, c in moves2:  # robot 2 moves: append the edge's letters
            v = u2 + off
            hv = min(dl1[u1] + dr2[v], dr1[u1] + dl2[v])
            if hv == inf:
                continue
            lt = letters.get(u2 * 8 + d)
            k2 = (2 * (words.append(w, lt) * NN + u1 * N + v) if lt is not None else base2 + 2 * v) + phase
            g2 = gk + c
            old = g.get(k2)
            if old is None or g2 < old:
                g[k2] = g2
                parent[k2] = key
                heappush(heap, (g2 + hv, k2))
                pushed += 1
    else:
        exhausted = True
    out = JointOutcome(cost=None, paths=None, cable_word=None, words=len(words.words), cell_counts=counts,
                       stats=SearchStats(expanded=expanded, pushed=pushed, truncated=truncated,
                                         exhausted=exhausted, found=int(found >= 0)))
    if found < 0:
        return out
    rests = [(kk // 2) % NN for kk in trace_back(parent, found)]
    p1 = [r // N for r in rests]
    p2 = [r % N for r in rests]
    out.cost = g[found] + problem.stub_cost[0] + problem.stub_cost[1]
    out.paths = (_dedupe(p1), _dedupe(p2))
    out.cable_word = words.words[found // 2 // NN]
    return out


def _dedupe(path: list[int]) -> list[int]:
    out = [path[0]]
    for v in path[1:]:
        if v != out[-1]:
            out.append(v)
    return out
