"""A* over the augmented graph (vertex, signature): the cheapest path of each class, in cost order.

A state is ``word_id * n_cells + vertex`` (one int), where ``word_id`` interns the reduced
h-word (``WordTrie``) or the H vector (``VectorTable``). Popping goal states of new classes
yields each class's optimal path in increasing cost.

Pruning (``prune=True``): at any vertex, once K states (K distinct signatures) have been
expanded, a further state there cannot lead to one of the K cheapest classes: for any
continuation u from v, the K cheaper prefixes give K distinct classes that cost no more.
So every vertex is expanded at most K times. The argument needs every class to count, so
it is off when classes are excluded, a target class is asked for, or letters may not repeat.

The loop below is hand-written and flat on purpose: it is the hot loop of the whole tool
(no library offers A* over a lazily-built product graph), and every attribute lookup hoisted
out of it is measurable.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from topocli.search.graph import GridGraph
from topocli.topology.homotopy import VectorTable, WordTrie


@dataclass
class FoundClass:
    """The optimal path of one class reaching a goal vertex."""

    cost: float
    signature_id: int
    goal: int
    vertices: list[int]


@dataclass
class SearchStats:
    """Counters of one search."""

    expanded: int = 0
    pushed: int = 0
    pruned: int = 0
    truncated: bool = False
    exhausted: bool = False
    max_cost_reached: bool = False


@dataclass
class ClassSearch:
    """Everything one search needs; iterate it to get classes as they are found."""

    graph: GridGraph
    start: int
    goals: Sequence[int]
    k: int | None = 1
    invariant: str = "homotopy"
    max_cost: float = math.inf
    no_repeat: bool = False
    max_states: int | None = None
    target: int | None = None
    exclude: frozenset[int] = frozenset()
    heuristic: str = "exact"
    prune: bool = True
    start_letters: tuple[int, ...] = ()
    goal_letters: dict[int, tuple[int, ...]] = field(default_factory=dict)
    per_goal: bool = False
    progress: Callable[[int], None] | None = None
    engine: str = "auto"  # "python", "compiled" (numba) or "auto": compiled where it applies
    table: WordTrie | VectorTable = field(init=False)
    stats: SearchStats = field(init=False, default_factory=SearchStats)

    def __post_init__(self) -> None:
        n = self.graph.rays.n
        if self.invariant not in ("homotopy", "homology"):
            raise ValueError(f"unknown invariant {self.invariant!r}")
        self.table = WordTrie(n) if self.invariant == "homotopy" else VectorTable(n)

    def heuristic_values(self) -> np.ndarray:
        """Admissible, consistent estimate of the cost to the nearest goal, per cell."""
        g = self.graph
        if self.heuristic == "none":
            return np.zeros(g.n_cells)
        if self.heuristic == "euclid":
            xy = g.coords(np.arange(g.n_cells))
            gx = g.coords(np.asarray(self.goals))
            d = np.full(g.n_cells, np.inf)
            for p in gx:
                d = np.minimum(d, np.hypot(xy[:, 0] - p[0], xy[:, 1] - p[1]))
            return d
        if self._use_compiled():
            from topocli.search import fast

            return fast.grid_distances(np.asarray(g.mask, dtype=np.int64), np.asarray(g.offsets(), dtype=np.int64),
                                       np.asarray(g.step_costs(), dtype=np.float64),
                                       np.asarray(self.goals, dtype=np.int64))
        return plain_distances(g, self.goals)

    def __iter__(self) -> Iterator[FoundClass]:
        return self._run_compiled() if self._use_compiled() else self._run()

    def _use_compiled(self) -> bool:
        applies = self.k is not None and not self.per_goal
        if self.engine == "python" or not applies:
            if self.engine == "compiled" and not applies:
                raise ValueError("the compiled engine does searches with a finite k, one class per goal")
            return False
        try:
            import numba  # noqa: F401
        except ImportError:
            if self.engine == "compiled":
                raise
            return False
        return True

    def _run_compiled(self) -> Iterator[FoundClass]:
        from topocli.search import fast

        g_graph = self.graph
        N = g_graph.n_cells
        let_idx, let_ptr, let_vals = fast.flat_letters(g_graph.letters, N * 8)
        tail_idx, tail_ptr, tail_vals = fast.flat_letters(
            {v: tuple(t) for v, t in self.goal_letters.items() if t}, N)
        is_goal = np.zeros(N, dtype=np.bool_)
        is_goal[np.asarray(self.goals, dtype=np.int64)] = True
        k = int(self.k)
        prune = bool(self.prune and not self.exclude and self.target is None and not self.no_repeat)
        table = self.table
        homology = self.invariant == "homology"
        letters_of = (lambda w: vector_letters(table.vector(w))) if homology else table.word
        target = np.asarray(letters_of(self.target) if self.target is not None else (), dtype=np.int64)
        excl_ptr, excl_vals = fast.flat_words([letters_of(w) for w in sorted(self.exclude)])
        h = np.asarray(self.heuristic_values(), dtype=np.float64)
        vecs, cost, goal, word, path_ptr, path_vals, st, parent, last = fast.search_classes(
            np.asarray(g_graph.mask, dtype=np.int64), np.asarray(g_graph.offsets(), dtype=np.int64),
            np.asarray(g_graph.step_costs(), dtype=np.float64), let_idx, let_ptr, let_vals, h,
            np.int64(self.start), np.asarray(self.start_letters, dtype=np.int64), is_goal, tail_idx,
            tail_ptr, tail_vals, np.int64(g_graph.rays.n), np.int64(k), prune, bool(self.no_repeat),
            np.int64(self.max_states if self.max_states is not None else np.iinfo(np.int64).max),
            float(self.max_cost), 1e-9 * g_graph.occupancy.resolution, target, self.target is not None,
            excl_ptr, excl_vals, homology)
        stats = self.stats
        stats.expanded, stats.pushed, stats.pruned = int(st[0]), int(st[1]), int(st[2])
        stats.truncated, stats.exhausted, stats.max_cost_reached = bool(st[3]), bool(st[4]), bool(st[5])
        vals = np.asarray(path_vals, dtype=np.int64)
        ptr = np.asarray(path_ptr, dtype=np.int64)
        parent_a, last_a = np.asarray(parent), np.asarray(last)
        for i in range(len(cost)):
            if homology:
                wid = table.intern_vector(tuple(int(a) for a in vecs[i]))
            else:
                wid = table.intern(fast.word_of(int(word[i]), parent_a, last_a))
            yield FoundClass(cost=float(cost[i]), signature_id=wid, goal=int(goal[i]),
                             vertices=vals[ptr[i]:ptr[i + 1]].tolist())

    def _run(self) -> Iterator[FoundClass]:  # noqa: C901 - the hot loop, kept flat on purpose
        g_graph = self.graph
        N = g_graph.n_cells
        table = self.table
        append = table.append
        repeat = table.repeat
        mask = g_graph.mask
        crosses = g_graph.crosses
        letters = g_graph.letters
        offs = g_graph.offsets()
        costs = g_graph.step_costs()
        dirs_of = [tuple((d * 1, offs[d], costs[d]) for d in range(8) if m >> d & 1) for m in range(256)]
        h = self.heuristic_values().tolist()
        is_goal = bytearray(N)
        for v in self.goals:
            is_goal[v] = 1
        k = self.k
        prune = (self.prune and k is not None and not self.exclude and self.target is None
                 and not self.no_repeat)
        visits = bytearray(N) if prune and k <= 255 else ([0] * N if prune else None)
        no_repeat = self.no_repeat
        bound = self.max_cost
        # Improvements smaller than float noise are not improvements: with a consistent heuristic
        # a popped state is then never re-opened, which the per-vertex visit count relies on.
        eps = 1e-9 * g_graph.occupancy.resolution
        max_states = self.max_states if self.max_states is not None else math.inf
        stats = self.stats
        progress = self.progress
        w0 = table.extend(0, self.start_letters)
        if no_repeat and repeat[w0]:
            stats.exhausted = True
            return
        key0 = w0 * N + self.start
        g: dict[int, float] = {key0: 0.0}
        parent: dict[int, int] = {key0: -1}
        heap: list[tuple[float, float, int]] = [(h[self.start], -0.0, key0)]
        heappop, heappush = heapq.heappop, heapq.heappush
        seen_classes: set = set()
        n_found = 0
        expanded = 0
        pushed = 1
        pruned = 0
        # States whose f equals the current minimum go on a LIFO stack instead of the heap: with
        # a consistent heuristic their g is already optimal, and with the exact-distance
        # heuristic most moves keep f unchanged, so this skips most heap operations.
        stack: list[tuple[float, float, int]] = []
        pop_stack = stack.append.__self__.pop
        push_stack = stack.append
        while True:
            if stack:
                f, ng, key = pop_stack()
            elif heap:
                f, ng, key = heappop(heap)
            else:
                break
            f_flat = f + eps
            gk = -ng
            if gk > g[key]:
                continue
            v = key % N
            if prune:
                c = visits[v]
                if c >= k:
                    pruned += 1
                    continue
                visits[v] = c + 1
            if f > bound:
                stats.max_cost_reached = True
                break
            if expanded >= max_states:
                stats.truncated = True
                break
            expanded += 1
            if progress is not None and not expanded & 0xFFFF:
                progress(expanded)
            w = key // N
            if is_goal[v]:
                tail = self.goal_letters.get(v)
                wf = table.extend(w, tail) if tail else w
                cls = (v, wf) if self.per_goal else wf
                if cls not in seen_classes and not (no_repeat and repeat[wf]):
                    seen_classes.add(cls)
                    if wf not in self.exclude and (self.target is None or wf == self.target):
                        path = []
                        kk = key
                        while kk != -1:
                            path.append(kk % N)
                            kk = parent[kk]
                        path.reverse()
                        n_found += 1
                        stats.expanded, stats.pushed, stats.pruned = expanded, pushed, pruned
                        yield FoundClass(cost=gk, signature_id=wf, goal=v, vertices=path)
                        if self.target is not None or (k is not None and n_found >= k):
                            return
            crossing = crosses[v]
            for d, off, c in dirs_of[mask[v]]:
                u = v + off
                w2 = w
                if crossing:
                    lt = letters.get(v * 8 + d)
                    if lt is not None:
                        for x in lt:
                            w2 = append(w2, x)
                        if no_repeat and repeat[w2]:
                            continue
                g2 = gk + c
                f2 = g2 + h[u]
                if f2 > bound:
                    continue
                k2 = w2 * N + u
                old = g.get(k2)
                if old is None or g2 < old - eps:
                    g[k2] = g2
                    parent[k2] = key
                    if f2 <= f_flat:
                        push_stack((f2, -g2, k2))
                    else:
                        heappush(heap, (f2, -g2, k2))
                    pushed += 1
        if not (stats.truncated or stats.max_cost_reached):
            stats.exhausted = True
        stats.expanded, stats.pushed, stats.pruned = expanded, pushed, pruned


def vector_letters(vector: Sequence[int]) -> tuple[int, ...]:
    """Some word whose H-signature is ``vector`` (|H_j| copies of the letter of ray j)."""
    return tuple(((j + 1) if a > 0 else -(j + 1)) for j, a in enumerate(vector) for _ in range(abs(int(a))))


def plain_distances(graph: GridGraph, sources: Sequence[int]) -> np.ndarray:
    """Shortest-path distance from every cell to the nearest of ``sources`` (inf if unreachable),
    on the plain (unaugmented) graph, with scipy's Dijkstra."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    src, dst, cost = graph.edges()
    n = graph.n_cells
    m = csr_matrix((cost, (src, dst)), shape=(n, n))
    d = dijkstra(m, directed=True, indices=np.asarray(sources, dtype=np.int64), min_only=True)
    return np.asarray(d, dtype=float)
