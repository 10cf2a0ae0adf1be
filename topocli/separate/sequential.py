"""Sequential planning (section 6.4.3): candidate class pairs that satisfy Prop. 6.3.1 with no
ray twice in a word, ordered by an admissible homotopy-aware lower bound (``heuristic``), with
real costs computed lazily, one class at a time, until the cheapest pair is exact.

The thesis builds every candidate up front; with n objects there are more than (2n)!/n! words
per robot, so here both robots' words are *enumerated lazily* in increasing bound and a pair is
formed as soon as both of its classes are known. A pair that has not been formed yet involves
a word not yet enumerated, so its key is at least the enumeration frontier: when the cheapest
formed pair has exact costs and its key does not exceed that frontier bound, it is optimal
(among words with no ray twice, the candidate set of 6.4.3).

A real cost is the optimal path of the class, found by A* over (cell, word) whose heuristic is
the homotopy-aware bound of the rest of the word, ``reduce(w^-1 target)``, from each cell
(admissible; states are re-opened when improved, so optimality holds without consistency).
These searches are resumable: a pair's inexact class is searched only until the pair stops
being the cheapest, and the search's frontier (its smallest f) then replaces the class's
bound, so a class that is expensive or unreachable is not searched to the end.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np

from topocli.errors import InputError
from topocli.separate.heuristic import (
    EnumerationBudget,
    RayGeometry,
    enumerate_words,
    ray_geometry,
    vertical_travel,
    word_constraints,
)
from topocli.separate.pairs import CostOrder, PairIndex, pair_key, robot_vector
from topocli.separate.problem import LEFT, RIGHT, Problem
from topocli.separate.search import Bookmark, RobotSearch
from topocli.topology.homotopy import concat, inverse
from topocli.world.geometry import obstacle_shape


@dataclass
class ClassRecord:
    """One robot class (side, word) with its bound and, once computed, its real cost."""

    robot: int
    side: int
    word: tuple[int, ...]
    bound: float
    real: float | None = None
    bookmark: Bookmark | None = None
    expanded: int = 0
    resolved: bool = False
    lb: float = 0.0
    search: RobotSearch | None = field(default=None, repr=False)
    steps: Iterator | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.lb = max(self.lb, self.bound)


@dataclass
class PairTrial:
    """A pair popped at the head of the candidate queue (for the result and the plot); ``bounds``
    are its classes' costs at that moment (lower bounds, or real costs where ``exact``)."""

    words: tuple[tuple[int, ...], tuple[int, ...]]
    bounds: tuple[float, float]
    exact: tuple[bool, bool]
    key: tuple[float, float]


@dataclass
class SequentialOutcome:
    """What the sequential planner returns."""

    best: tuple[ClassRecord, ClassRecord] | None
    key: tuple[float, float] | None
    trials: list[PairTrial] = field(default_factory=list)
    classes_enumerated: tuple[int, int] = (0, 0)
    searches: list[tuple[int, tuple[int, ...], int, float | None]] = field(default_factory=list)
    pairs_formed: int = 0
    truncated: bool = False
    words_budget_hit: bool = False
    prefixes_expanded: int = 0


def problem_geometry(problem: Problem) -> RayGeometry:
    """Ray x's and exit heights of ``problem`` (upward rays only)."""
    d = problem.world.ray_direction
    if abs(d[0]) > 1e-12 or d[1] <= 0:
        raise InputError("the sequential planner needs upward reference rays", field="ray_direction",
                         hint="use ray_direction [0, 1] or another planner")
    shapes = [obstacle_shape(ob) for ob in problem.world.obstacles]
    ws = problem.world.workspace
    return ray_geometry(problem.rays.points, shapes, problem.edge_x, ws.ymin, ws.ymax)


def class_searcher(problem: Problem, geo: RayGeometry, robot: int, target: tuple[int, ...], side: int,
                   max_states: int | None = None, resumable: bool = False) -> RobotSearch:
    """A* for the optimal path of ``robot`` to goal edge ``side`` whose word is ``target``, guided by
    the homotopy-aware bound of the rest of the word from each cell (not started yet)."""
    g_ = problem.graph
    xy = g_.coords(list(range(g_.n_cells)))
    xs, ys = xy[:, 0].tolist(), xy[:, 1].tolist()
    # Cells between the same two ray lines share the dips of the first piece of the bound.
    order = sorted(range(problem.n), key=geo.x.__getitem__)
    sorted_x = [geo.x[j] for j in order]
    interval = np.searchsorted(np.asarray(sorted_x), xy[:, 0]).tolist()
    sides_of_interval = []
    for i in range(problem.n + 1):
        rep = (sorted_x[i - 1] if i > 0 else -math.inf, sorted_x[i] if i < problem.n else math.inf)
        sides_of_interval.append(tuple(geo.x[j] < rep[1] and geo.x[j] <= rep[0] for j in range(problem.n)))
    cache: dict[tuple[int, int], tuple[float, float, tuple]] = {}
    search = RobotSearch(problem, robot, max_states=max_states, target=target, target_side=side,
                         resumable=resumable)
    table = search.table

    def hval(u: int, w: int) -> float:
        iv = interval[u]
        t = cache.get((w, iv))
        if t is None:
            rest = concat(inverse(table.word(w)), target)
            t = cache[(w, iv)] = word_constraints(geo, sides_of_interval[iv], rest, side)
        fx, ch, cons = t
        return math.hypot(abs(xs[u] - fx) + ch, vertical_travel(cons, ys[u]))

    search.set_word_heuristic(hval)
    return search


def class_search(problem: Problem, geo: RayGeometry, robot: int, target: tuple[int, ...], side: int,
                 max_states: int | None = None) -> tuple[Bookmark | None, int, bool]:
    """Optimal path of ``robot`` to goal edge ``side`` whose word is ``target`` (grid cost only).

    Returns ``(bookmark or None, states expanded, truncated)``.
    """
    search = class_searcher(problem, geo, robot, target, side, max_states)
    found = next(iter(search), None)
    return found, search.stats.expanded, search.stats.truncated


DEFAULT_MAX_WORDS = 100_000


def plan_sequential(problem: Problem, order: CostOrder = "sum", max_states: int | None = 500_000,
                    max_pairs: int = 200_000, progress: Callable[[str], None] | None = None,
                    max_words: int | None = DEFAULT_MAX_WORDS) -> SequentialOutcome:
    """Run the sequential planner (lazy version of Algorithm 1 of section 6.4.3).

    Parameters
    ----------
    problem
        The separation problem (upward rays; the boundary arc then crosses no ray).
    order
        ``sum`` or ``max`` (sorted lexicographic) pair order.
    max_states
        Expansion budget of each class search.
    max_pairs
        Budget of candidate pairs formed.
    max_words
        Budget of word prefixes the two enumerations expand together (None: unbounded). The
        number of words with no ray twice grows like (2n)!/n!, and the bound that orders them
        ignores obstacles, so where the rays are close together compared with the paths' real
        costs (small worlds with many objects) nearly every word has a bound below the optimum
        and must be enumerated before optimality is proved. The budget ends such a run
        ``truncated`` (with the cheapest pair of exact costs found so far, if any).
    progress
        Optional callback for log lines.
    """
    if len(problem.down_vectors) != 1 or any(any(v) for v in problem.bottom_H.values()):
        raise InputError("the sequential planner needs a boundary arc that crosses no ray",
                         field="ray_direction", hint="use upward rays or another planner")
    geo = problem_geometry(problem)
    budget = EnumerationBudget(limit=max_words if max_words is not None else math.inf)
    streams = []
    floors = []
    for k in range(2):
        v = problem.start_v[k]
        fl = {s: float(problem.dist[k][s][v]) + problem.stub_cost[k] for s in (LEFT, RIGHT)
              if math.isfinite(problem.dist[k][s][v])}
        floors.append(fl)
        streams.append(enumerate_words(geo, problem.starts[k], sorted(fl), problem.n, fl, budget))
    heads: list[tuple[float, int, tuple[int, ...]] | None] = [next(st, None) for st in streams]
    first = [h[0] if h is not None else math.inf for h in heads]
    index = PairIndex(problem)
    pq: list = []
    out = SequentialOutcome(best=None, key=None)
    counter = 0
    n_enum = [0, 0]
    records: dict[tuple[int, int, tuple[int, ...]], ClassRecord] = {}

    def frontier_key() -> tuple[float, float]:
        f1 = heads[0][0] if heads[0] is not None else math.inf
        f2 = heads[1][0] if heads[1] is not None else math.inf
        if order == "sum":
            return (round(min(f1 + first[1], first[0] + f2), 9), -math.inf)
        return (round(min(f1, f2), 9), -math.inf)

    def cost_of(r: ClassRecord) -> float:
        return r.real if r.real is not None else r.lb

    step = 2.0 * problem.graph.occupancy.resolution

    def advance(r: ClassRecord, limit: float) -> None:
        """Run r's class search until it finds its path or its frontier passes ``limit`` (total cost)."""
        stub = problem.stub_cost[r.robot]
        if r.search is None:
            r.search = class_searcher(problem, geo, r.robot, r.word, r.side, max_states, resumable=True)
            r.steps = iter(r.search)
        r.search.bound.value = max(limit, r.lb + step) - stub
        item = next(r.steps, StopIteration)  # type: ignore[arg-type]
        r.expanded = r.search.stats.expanded
        if item is None:
            r.lb = max(r.lb, r.search.frontier + stub)
            return
        r.resolved = True
        if isinstance(item, Bookmark):
            item.cost += stub
            r.real, r.bookmark = item.cost, item
        else:
            r.real = math.inf
            out.truncated |= r.search.stats.truncated
        out.searches.append((r.robot, r.word, r.expanded, r.real))
        if progress:
            progress(f"robot {r.robot + 1} class {r.word}: {r.real} ({r.expanded} states)")

    def push(r1: ClassRecord, r2: ClassRecord) -> None:
        nonlocal counter
        c1, c2 = cost_of(r1), cost_of(r2)
        if not (math.isfinite(c1) and math.isfinite(c2)):
            return
        counter += 1
        heapq.heappush(pq, (pair_key(c1, c2, order), r1.resolved and r2.resolved, counter, r1, r2))

    while True:
        fk = frontier_key()
        if pq and pq[0][0] <= fk:
            key, _, _, r1, r2 = heapq.heappop(pq)
            c1, c2 = cost_of(r1), cost_of(r2)
            if not (math.isfinite(c1) and math.isfinite(c2)):
                continue
            if pair_key(c1, c2, order) != key:  # a class of it was resolved meanwhile
                push(r1, r2)
                continue
            out.trials.append(PairTrial(words=(r1.word, r2.word), bounds=(c1, c2),
                                        exact=(r1.resolved, r2.resolved), key=key))
            if r1.resolved and r2.resolved:
                out.best, out.key = (r1, r2), key
                break
            # Advance the inexact classes only until this pair stops being the cheapest.
            rival = min(pq[0][0] if pq else (math.inf, math.inf), frontier_key())
            for r, other in ((r1, r2), (r2, r1)):
                if not r.resolved:
                    limit = rival[0] - (cost_of(other) if order == "sum" else 0.0)
                    advance(r, limit)
            push(r1, r2)
            continue
        # Enumerate the next word of the robot that limits the frontier.
        f1 = heads[0][0] if heads[0] is not None else math.inf
        f2 = heads[1][0] if heads[1] is not None else math.inf
        if not (math.isfinite(f1) or math.isfinite(f2)):
            break
        if order == "sum":
            k = 0 if f1 + first[1] <= first[0] + f2 else 1
        else:
            k = 0 if f1 <= f2 else 1
        b, side, word = heads[k]  # type: ignore[misc]
        heads[k] = next(streams[k], None)
        if budget.hit:  # a stream that ran out of budget is not exhausted: optimality is unproven
            out.truncated = out.words_budget_hit = True
            exact = [e for e in pq if e[1] and math.isfinite(e[0][0])]
            if exact:
                e = min(exact, key=lambda e: (e[0], e[2]))
                out.best, out.key = (e[3], e[4]), e[0]
            break
        n_enum[k] += 1
        rec = records.setdefault((k, side, word), ClassRecord(robot=k, side=side, word=word, bound=b))
        share = robot_vector(problem, k, word, 0)
        for mate in index.add(k, side, share, rec):
            pair = (rec, mate) if k == 0 else (mate, rec)
            push(*pair)
            out.pairs_formed += 1
        if out.pairs_formed > max_pairs:
            out.truncated = True
            break
    out.classes_enumerated = (n_enum[0], n_enum[1])
    out.prefixes_expanded = budget.expanded
    for r in records.values():  # class searches started but not finished
        if r.search is not None and not r.resolved:
            out.searches.append((r.robot, r.word, r.expanded, None))
    return out
