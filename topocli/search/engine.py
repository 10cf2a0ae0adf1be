"""The one augmented-graph A*: states (vertex, signature), classes popped in increasing cost.

Every search of the tool runs here: ``classes`` (the K cheapest classes to one goal), the
decoupled and sequential planners of ``separate`` (one class per goal edge and boundary piece,
a live bound, resumable class searches) and ``explore`` (a start signature, goals grouped by
unknown region). The variations are parameters of :class:`AugmentedSearch`; the algorithm,
the state encoding and the tie-breaking are written once, in the Python reference
(``_run_python``) and in the compiled kernel (``topocli.search.fast``; numba, ahead of time or JIT,
see ``topocli.search.kernel``) that tests check equal.

State encoding and order
    A state is ``signature_id * n_cells + vertex`` (one int); the signature is the reduced
    h-word (``WordTrie``) or the H vector (``VectorTable``) of the path so far, starting at
    ``start_letters``. The open list is a heap of ``(f, -g, key)``: lowest f first, then the
    deepest state, then the lowest key. States whose f equals the popped f (within
    ``eps = 1e-9 * resolution``) go on a LIFO stack instead (with a consistent heuristic their
    g is already optimal), which skips most heap operations. Improvements smaller than eps are
    not improvements. The stack is off with a ``word_heuristic`` (not consistent).

Classes (``class_key``)
    ``"signature"``: one class per signature over all goals (``classes``); ``"goal"``: one per
    (goal vertex, signature); ``"group"``: one per (``goal_groups[i]`` of goal i, signature),
    where for a group with ``group_modulo_ones[group]`` True the H vector is compared modulo
    the all-ones vector (canonical key ``H - H[0] * ones``, thesis Prop. 4.2.1; homology only).
    A goal state's signature is first extended by ``goal_letters[vertex]`` (the segment from
    the goal cell's centre to the true goal).

Bounds
    ``bound`` is a float (fixed) or a :class:`Bound` whose ``.value`` the caller may change while
    the search runs (another thread, or another process through shared memory: the compiled
    engine re-reads it every 1,024 expansions). A popped state with f > bound ends the search
    (``stats.max_cost_reached``, also set when a state was not pushed for the bound, so
    ``exhausted`` means no class exists beyond those found), or, with ``resumable=True``, is put back and ``None`` is
    yielded (``s.frontier`` = that f, a lower bound on every later class): iterating again
    continues, typically after the caller raised the bound. Without ``resumable``, states with
    f > bound are not even pushed.

Pruning (``prune=True``)
    Once K states (K distinct signatures) have been expanded at a vertex, a further one cannot
    lead to one of the K cheapest classes (the K cheaper prefixes with the same continuation
    give K distinct classes that cost no more), so each vertex is expanded at most K times. The
    argument needs every class to count and a consistent heuristic: pruning is off with
    ``k=None``, ``exclude``, ``target``, ``no_repeat``, a ``word_heuristic`` or any
    modulo-ones group.

Options beyond the shared contract
    ``heuristic`` may be an array (per-cell admissible, consistent lower bound) besides
    ``"exact"`` (grid distance to the nearest goal), ``"euclid"`` and ``"none"``;
    ``word_heuristic(vertex, signature_id) -> float`` raises it per state (admissible, need not
    be consistent; Python engine only); ``count_cells`` keeps ``s.cell_counts`` (expansions per
    cell, for plots). ``goal_letters`` may be a :class:`FlatLetters` (flat arrays, shared by
    many searches over the same goals). ``target`` and ``exclude`` are signatures (h-word or H vector tuples) or
    ids in ``s.table``. ``engine``: ``"python"``, ``"compiled"`` or ``"auto"`` (compiled when
    the kernel can load, ahead-of-time compiled or numba's JIT, and no ``word_heuristic`` is
    given, except for a small search, pruned or ``no_repeat``, with the JIT: see ``SMALL_SEARCH``).

Examples
--------
>>> from topocli.world.model import World
>>> from topocli.search.classes import build_graph
>>> w = World.model_validate({"workspace": {"xmin": 0, "ymin": 0, "xmax": 4, "ymax": 4},
...     "grid": {"resolution": 1.0},
...     "obstacles": [{"type": "disk", "center": [2.0, 2.0], "radius": 0.4}]})
>>> g = build_graph(w, None, None, 0.0)
>>> s = AugmentedSearch(g, g.vertex_at((0.5, 0.5)), [g.vertex_at((3.5, 3.5))], k=2, engine="python")
>>> [(round(c.cost, 3), c.signature) for c in s]
[(6.0, (1,)), (6.0, ())]
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from topocli.search.distances import plain_distances
from topocli.search.graph import GridGraph
from topocli.topology.homotopy import VectorTable, WordTrie

CLASS_KEYS = ("signature", "goal", "group")
# The compiled engine returns to Python every 16,384 expansions, every 1,024 with a live bound
# (which it re-reads then; a call costs about as much as a few dozen expansions).
_CHUNK, _CHUNK_LIVE = 0x3FFF, 0x3FF
_PROGRESS = 0xFFFF  # progress callback every 65,536 expansions


@dataclass
class Bound:
    """A mutable cost bound (``multiprocessing.RawValue('d')`` has the same interface)."""

    value: float = math.inf


@dataclass
class FoundClass:
    """The optimal path of one class.

    ``cost`` is the grid cost from the start cell; ``signature_id`` the raw signature's id in
    ``s.table``; ``goal`` the goal vertex reached; ``vertices`` the cells from start to goal;
    ``group`` the goal's group (``class_key="group"``, else None); ``signature`` the class's
    signature as a tuple (h-word, or H vector normalised modulo ones where its group says so).
    """

    cost: float
    signature_id: int
    goal: int
    vertices: list[int]
    group: int | None = None
    signature: tuple[int, ...] = ()


@dataclass
class SearchStats:
    """Counters of one search."""

    expanded: int = 0
    pushed: int = 0
    pruned: int = 0
    truncated: bool = False
    exhausted: bool = False
    max_cost_reached: bool = False
    found: int = 0


def trace_back(parent: Mapping[int, int], key: int) -> list[int]:
    """The state keys from the root to ``key`` through ``parent`` (root's parent is -1)."""
    out = []
    while key != -1:
        out.append(key)
        key = parent[key]
    out.reverse()
    return out


def vector_letters(vector: Sequence[int]) -> tuple[int, ...]:
    """Some word whose H-signature is ``vector`` (|H_j| copies of the letter of ray j)."""
    return tuple(((j + 1) if a > 0 else -(j + 1)) for j, a in enumerate(vector) for _ in range(abs(int(a))))


@dataclass(frozen=True)
class FlatLetters:
    """Letters per vertex as flat arrays, the layout the compiled engine reads: vertex v has
    ``vals[ptr[idx[v]]:ptr[idx[v] + 1]]`` (``idx[v] == -1``: none). Given as ``goal_letters`` it
    saves building and flattening a dict per search when many searches share the goals."""

    idx: np.ndarray
    ptr: np.ndarray
    vals: np.ndarray

    @classmethod
    def from_vectors(cls, vertices: np.ndarray, vectors: np.ndarray, n_cells: int) -> "FlatLetters":
        """The letters ``vector_letters(vectors[i])`` of each ``vertices[i]`` (rows of zeros are
        left out), built with array operations."""
        vectors = np.asarray(vectors, dtype=np.int64).reshape(len(vertices), -1)
        rows, cols = np.nonzero(vectors)
        counts = np.abs(vectors[rows, cols])
        vals = np.repeat(np.where(vectors[rows, cols] > 0, cols + 1, -(cols + 1)), counts).astype(np.int64)
        used = np.flatnonzero(vectors.any(axis=1))
        per_row = np.bincount(rows, weights=counts, minlength=len(vertices)).astype(np.int64)[used]
        ptr = np.zeros(len(used) + 1, dtype=np.int64)
        np.cumsum(per_row, out=ptr[1:])
        idx = np.full(n_cells, -1, dtype=np.int64)
        idx[np.asarray(vertices, dtype=np.int64)[used]] = np.arange(len(used), dtype=np.int64)
        return cls(idx=idx, ptr=ptr, vals=vals)

    def as_dict(self) -> dict[int, tuple[int, ...]]:
        """``{vertex: letters}`` (vertices with no letters left out)."""
        verts = np.flatnonzero(self.idx >= 0)
        rows = self.idx[verts]
        vals = self.vals.tolist()
        ptr = self.ptr.tolist()
        return {int(v): tuple(vals[ptr[r]:ptr[r + 1]]) for v, r in zip(verts.tolist(), rows.tolist())
                if ptr[r + 1] > ptr[r]}


#: ``engine="auto"`` with numba's JIT as the compiled kernel runs a search that can expand at most
#: this many states in Python (a pruned search: k x cells; a ``no_repeat`` one: cells x the
#: signatures that cross no ray twice, see ``AugmentedSearch.expansion_bound``): about 100,000
#: expansions per second in Python, against about 1.5 s CPU of importing numba and loading the
#: cached kernels (measured on the 2-core benchmark machine, benchmarks/latency.py). With the
#: AOT-compiled kernel (``search.kernel``) loading costs about 0.01 s CPU, less than the Python
#: engine's heuristic alone on any grid measured, so every search runs compiled. The engines give
#: identical results.
SMALL_SEARCH = 300_000


def no_repeat_signatures(invariant: str, n: int) -> int:
    """How many signatures cross none of ``n`` rays twice: 3^n H vectors (each component -1, 0
    or 1), or ``sum_m n!/(n - m)! 2^m`` reduced words (m distinct rays, each crossed one way)."""
    if invariant == "homology":
        return 3 ** n
    return sum(math.perm(n, m) * 2 ** m for m in range(n + 1))


def compiled_available() -> bool:
    """Whether the compiled engine can run: its AOT module is built and current, or numba is
    importable (``topocli.search.kernel``)."""
    from topocli.search import kernel

    return kernel.available()


class AugmentedSearch:
    """A* over (vertex, signature); iterate it for :class:`FoundClass` in increasing cost.

    Parameters
    ----------
    graph
        Grid graph with ray letters on its edges.
    start
        Start vertex.
    goals
        Goal vertices.
    invariant
        ``"homotopy"`` (reduced h-words) or ``"homology"`` (H vectors).
    k
        Stop after this many classes (None: until the bound, budget or graph is exhausted).
    start_letters, goal_letters
        Letters before the start cell, and per goal vertex after it (a mapping, or
        :class:`FlatLetters` shared by many searches).
    class_key, goal_groups, group_modulo_ones
        What makes a class (see the module docstring).
    bound
        Fixed float or live :class:`Bound` on f.
    max_states
        Expansion budget (``stats.truncated`` when hit).
    no_repeat
        Only signatures with no ray twice (words) or no |H_j| > 1 (vectors).
    exclude, target
        Classes to skip / the only class to report (then stop).
    prune, heuristic, word_heuristic, count_cells, resumable, engine, progress
        See the module docstring; ``progress(expanded)`` is called every 65,536 expansions.
    """

    def __init__(self, graph: GridGraph, start: int, goals: Sequence[int], *, invariant: str = "homotopy",
                 k: int | None = None, start_letters: Sequence[int] = (),
                 goal_letters: Mapping[int, Sequence[int]] | FlatLetters | None = None,
                 class_key: str = "signature",
                 goal_groups: Sequence[int] | None = None, group_modulo_ones: Sequence[bool] | None = None,
                 bound: float | Bound = math.inf, max_states: int | None = None, no_repeat: bool = False,
                 exclude: frozenset = frozenset(), target=None, prune: bool = True,
                 heuristic: str | Sequence[float] | np.ndarray = "exact", engine: str = "auto",
                 progress: Callable[[int], None] | None = None, resumable: bool = False,
                 word_heuristic: Callable[[int, int], float] | None = None, count_cells: bool = False) -> None:
        if invariant not in ("homotopy", "homology"):
            raise ValueError(f"unknown invariant {invariant!r}")
        if class_key not in CLASS_KEYS:
            raise ValueError(f"unknown class_key {class_key!r}")
        if engine not in ("auto", "python", "compiled"):
            raise ValueError(f"unknown engine {engine!r}")
        if k is not None and k < 1:
            raise ValueError("k is a positive number of classes or None")
        self.graph = graph
        self.start = int(start)
        self.goals = [int(v) for v in goals]
        self.invariant = invariant
        self.k = k
        self.start_letters = tuple(int(x) for x in start_letters)
        self._flat_goal_letters = goal_letters if isinstance(goal_letters, FlatLetters) else None
        self._goal_letters = (None if self._flat_goal_letters is not None else
                              {int(v): tuple(int(x) for x in t) for v, t in (goal_letters or {}).items() if t})
        self.class_key = class_key
        self.group_of: dict[int, int] = {}
        self.modulo_ones: list[bool] = []
        if class_key == "group":
            if goal_groups is None or len(goal_groups) != len(self.goals):
                raise ValueError("class_key='group' needs one goal_groups entry per goal")
            self.group_of = {v: int(gr) for v, gr in zip(self.goals, goal_groups)}
            n_groups = max(self.group_of.values(), default=-1) + 1
            mods = list(group_modulo_ones) if group_modulo_ones is not None else []
            self.modulo_ones = [bool(mods[i]) if i < len(mods) else False for i in range(n_groups)]
            if any(self.modulo_ones) and invariant != "homology":
                raise ValueError("group_modulo_ones compares H vectors: use invariant='homology'")
        # Anything with a float ``.value`` is a live bound (Bound, multiprocessing.RawValue('d')).
        self.live_bound = hasattr(bound, "value")
        self.bound = bound if self.live_bound else Bound(float(bound))
        self.max_states = max_states
        self.no_repeat = no_repeat
        self.prune = prune
        self.heuristic = heuristic
        self.word_heuristic = word_heuristic
        self.resumable = resumable
        self.count_cells = count_cells
        self.progress = progress
        self.engine = engine
        self.table: WordTrie | VectorTable = (WordTrie(graph.rays.n) if invariant == "homotopy"
                                              else VectorTable(graph.rays.n))
        self.target = self._as_id(target) if target is not None else None
        self.exclude = frozenset(self._as_id(e) for e in exclude)
        self.stats = SearchStats()
        self.frontier = 0.0
        self.cell_counts: list[int] | np.ndarray | None = None
        if engine == "compiled" and word_heuristic is not None:
            raise ValueError("the compiled engine takes no word_heuristic (use engine='python')")

    @property
    def goal_letters(self) -> dict[int, tuple[int, ...]]:
        """Letters after each goal vertex (``{vertex: letters}``, built on first use when given
        as :class:`FlatLetters`)."""
        if self._goal_letters is None:
            self._goal_letters = self._flat_goal_letters.as_dict()  # type: ignore[union-attr]
        return self._goal_letters

    # -- helpers shared by both engines -------------------------------------------------------
    def _as_id(self, sig) -> int:
        if isinstance(sig, (int, np.integer)):
            return int(sig)
        if self.invariant == "homotopy":
            return self.table.intern(tuple(sig))  # type: ignore[union-attr]
        return self.table.intern_vector(tuple(sig))  # type: ignore[union-attr]

    def letters_of(self, sig_id: int) -> tuple[int, ...]:
        """A word of signature ``sig_id`` (the word itself, or one with that H vector)."""
        t = self.table
        return t.word(sig_id) if isinstance(t, WordTrie) else vector_letters(t.vector(sig_id))

    def pruning(self) -> bool:
        """Whether per-vertex pruning applies (see the module docstring)."""
        return bool(self.prune and self.k is not None and not self.exclude and self.target is None
                    and not self.no_repeat and self.word_heuristic is None and not any(self.modulo_ones))

    def uses_compiled(self) -> bool:
        """Whether iterating runs the compiled kernel (ahead of time or numba's JIT)."""
        if self.engine == "python" or self.word_heuristic is not None:
            return False
        if self.engine == "compiled":
            return True
        from topocli.search import kernel

        if kernel.uses_aot():
            return True
        if self.small():
            return False
        return compiled_available()

    def small(self) -> bool:
        """Whether ``engine="auto"`` runs this search in Python when the compiled kernel would be
        numba's JIT (see ``SMALL_SEARCH``)."""
        if self.resumable or self.live_bound:
            return False
        most = self.expansion_bound()
        return most is not None and most <= SMALL_SEARCH

    def expansion_bound(self) -> int | None:
        """An upper bound on the states this search can expand (None: none known).

        Pruned: each vertex at most k times. Otherwise ``no_repeat`` bounds the signatures (see
        :func:`no_repeat_signatures`); with a consistent heuristic a state is expanded at most once.
        """
        n_cells = self.graph.n_cells
        if self.pruning():
            return self.k * n_cells
        if not self.no_repeat or self.word_heuristic is not None:
            return None
        return no_repeat_signatures(self.invariant, self.graph.rays.n) * n_cells

    def heuristic_values(self) -> np.ndarray:
        """Admissible, consistent estimate of the cost to the nearest goal, per cell."""
        g = self.graph
        h = self.heuristic
        if not isinstance(h, str):
            arr = np.asarray(h, dtype=np.float64)
            if arr.shape != (g.n_cells,):
                raise ValueError("a heuristic array has one value per cell")
            return arr
        if h == "none":
            return np.zeros(g.n_cells)
        if h == "euclid":
            xy = g.coords(np.arange(g.n_cells))
            d = np.full(g.n_cells, np.inf)
            for p in g.coords(np.asarray(self.goals)):
                d = np.minimum(d, np.hypot(xy[:, 0] - p[0], xy[:, 1] - p[1]))
            return d
        if h != "exact":
            raise ValueError(f"unknown heuristic {h!r}")
        if self.uses_compiled():
            from topocli.search import kernel

            return kernel.load().grid_distances(*g.kernel_arrays()[:3], np.asarray(self.goals, dtype=np.int64))
        return plain_distances(g, self.goals)

    def _signature(self, wf: int, group: int | None) -> tuple[int, ...]:
        if self.invariant == "homotopy":
            return self.table.word(wf)  # type: ignore[union-attr]
        vec = self.table.vector(wf)
        if group is not None and self.modulo_ones[group]:
            return tuple(a - vec[0] for a in vec)
        return vec

    def _class_of(self, v: int, wf: int):
        if self.class_key == "signature":
            return wf
        if self.class_key == "goal":
            return (v, wf)
        grp = self.group_of[v]
        return (grp, self._signature(wf, grp) if self.modulo_ones[grp] else wf)

    def _found(self, cost: float, wf: int, v: int, path: list[int]) -> FoundClass:
        grp = self.group_of.get(v) if self.class_key == "group" else None
        return FoundClass(cost=cost, signature_id=wf, goal=v, vertices=path, group=grp,
                          signature=self._signature(wf, grp))

    def _done(self) -> bool:
        return self.target is not None or (self.k is not None and self.stats.found >= self.k)

    def __iter__(self) -> Iterator[FoundClass | None]:
        return self._run_compiled() if self.uses_compiled() else self._run_python()

    # -- the Python reference -----------------------------------------------------------------
    def _run_python(self) -> Iterator[FoundClass | None]:  # noqa: C901 - the hot loop, flat on purpose
        graph = self.graph
        N = graph.n_cells
        table = self.table
        append, repeat = table.append, table.repeat
        mask, crosses, letters = graph.mask, graph.crosses, graph.letters
        dirs_of = graph.move_table()
        h = self.heuristic_values().tolist()
        is_goal = bytearray(N)
        for v in self.goals:
            is_goal[v] = 1
        k = self.k
        prune = self.pruning()
        visits = [0] * N if prune else None
        no_repeat = self.no_repeat
        bound = self.bound
        resumable = self.resumable
        wh = self.word_heuristic
        use_stack = wh is None
        eps = 1e-9 * graph.occupancy.resolution
        max_states = self.max_states if self.max_states is not None else math.inf
        stats = self.stats
        progress = self.progress
        counts = [0] * N if self.count_cells else None
        self.cell_counts = counts
        goal_letters, exclude, target = self.goal_letters, self.exclude, self.target
        inf = math.inf
        w0 = table.extend(0, self.start_letters)
        if no_repeat and repeat[w0]:
            stats.exhausted = True
            return
        key0 = w0 * N + self.start
        g: dict[int, float] = {key0: 0.0}
        parent: dict[int, int] = {key0: -1}
        h0 = h[self.start] if wh is None else max(h[self.start], wh(self.start, w0))
        heap: list[tuple[float, float, int]] = [(h0, -0.0, key0)]
        heappop, heappush = heapq.heappop, heapq.heappush
        seen: set = set()
        stack: list[tuple[float, float, int]] = []
        pop_stack, push_stack = stack.pop, stack.append
        expanded, pushed, pruned = stats.expanded, stats.pushed + 1, stats.pruned
        while True:
            if stack:
                f, ng, key = pop_stack()
            elif heap:
                f, ng, key = heappop(heap)
            else:  # exhausted, unless states were left out for the bound
                stats.exhausted = not stats.max_cost_reached
                break
            gk = -ng
            if gk > g[key]:
                continue
            if f > bound.value:
                if resumable:  # pause: put the state back and let the caller raise the bound
                    heappush(heap, (f, ng, key))
                    self.frontier = f
                    stats.expanded, stats.pushed, stats.pruned = expanded, pushed, pruned
                    yield None
                    continue
                stats.max_cost_reached = True
                break
            v = key % N
            if prune:
                c = visits[v]
                if c >= k:
                    pruned += 1
                    continue
                visits[v] = c + 1
            if expanded >= max_states:
                stats.truncated = True
                break
            expanded += 1
            if counts is not None:
                counts[v] += 1
            if progress is not None and not expanded & _PROGRESS:
                progress(expanded)
            w = key // N
            hit = None
            if is_goal[v]:
                tail = goal_letters.get(v)
                wf = table.extend(w, tail) if tail else w
                if not (no_repeat and repeat[wf]):
                    cls = self._class_of(v, wf)
                    if cls not in seen:
                        seen.add(cls)
                        if wf not in exclude and (target is None or wf == target):
                            hit = self._found(gk, wf, v, [s % N for s in trace_back(parent, key)])
            f_flat = f + eps
            push_bound = inf if resumable else bound.value
            crossing = crosses[v]
            for d, off, c in dirs_of[mask[v]]:
                u = v + off
                hu = h[u]
                if hu == inf:
                    continue
                w2 = w
                if crossing:
                    lt = letters.get(v * 8 + d)
                    if lt is not None:
                        for x in lt:
                            w2 = append(w2, x)
                        if no_repeat and repeat[w2]:
                            continue
                g2 = gk + c
                if wh is not None:
                    hw = wh(u, w2)
                    if hw > hu:
                        hu = hw
                f2 = g2 + hu
                if f2 > push_bound:
                    stats.max_cost_reached = True
                    continue
                k2 = w2 * N + u
                old = g.get(k2)
                if old is None or g2 < old - eps:
                    g[k2] = g2
                    parent[k2] = key
                    if use_stack and f2 <= f_flat:
                        push_stack((f2, -g2, k2))
                    else:
                        heappush(heap, (f2, -g2, k2))
                    pushed += 1
            if hit is not None:  # reported once the state is fully expanded, as the kernel does
                stats.found += 1
                stats.expanded, stats.pushed, stats.pruned = expanded, pushed, pruned
                yield hit
                if self._done():
                    return
        stats.expanded, stats.pushed, stats.pruned = expanded, pushed, pruned

    # -- the compiled kernel ------------------------------------------------------------------
    def _run_compiled(self) -> Iterator[FoundClass | None]:
        from topocli.search import kernel

        kern = kernel.load()  # the AOT module, or numba's JIT (imported only when a compiled search runs)
        graph = self.graph
        N = graph.n_cells
        mask, offs, costs, let_idx, let_ptr, let_vals = graph.kernel_arrays()
        flat = self._flat_goal_letters
        tail_idx, tail_ptr, tail_vals = ((flat.idx, flat.ptr, flat.vals) if flat is not None
                                         else kernel.flat_letters(self.goal_letters, N))
        is_goal = np.zeros(N, dtype=np.bool_)
        is_goal[np.asarray(self.goals, dtype=np.int64)] = True
        group_of = np.zeros(N, dtype=np.int64)
        for v, gr in self.group_of.items():
            group_of[v] = gr
        modulo = np.asarray(self.modulo_ones or [False], dtype=np.bool_)
        homology = self.invariant == "homology"
        n_rays = graph.rays.n
        target = np.asarray(self.letters_of(self.target) if self.target is not None else (), dtype=np.int64)
        excl_ptr, excl_vals = kernel.flat_words([self.letters_of(w) for w in sorted(self.exclude)])
        h = np.asarray(self.heuristic_values(), dtype=np.float64)
        state = kern.new_state(np.int64(N), np.int64(n_rays), homology, np.int64(self.start),
                               np.asarray(self.start_letters, dtype=np.int64), target, self.target is not None,
                               excl_ptr, excl_vals, h, bool(self.count_cells), let_ptr, tail_ptr)
        scal = state[-1]
        if self.count_cells:
            self.cell_counts = state[-2]
        stats = self.stats
        opts = (mask, offs, costs, let_idx, let_ptr, let_vals, h, is_goal, tail_idx, tail_ptr, tail_vals,
                group_of, modulo, np.int64(len(modulo)), np.int64(CLASS_KEYS.index(self.class_key)),
                np.int64(n_rays), np.int64(self.k or 0), self.pruning(), bool(self.no_repeat),
                np.int64(self.max_states if self.max_states is not None else np.iinfo(np.int64).max),
                1e-9 * graph.occupancy.resolution, homology, bool(self.resumable),
                np.int64(_CHUNK_LIVE if self.live_bound else _CHUNK))
        table = self.table
        while True:
            b = float(self.bound.value)
            out = kern.step(*opts, b, *state)
            code, cost, v, wf, path = out[:5]
            state = out[5:]
            stats.expanded, stats.pushed, stats.pruned = int(scal[0]), int(scal[1]), int(scal[2])
            stats.truncated, stats.exhausted, stats.max_cost_reached = bool(scal[3]), bool(scal[4]), bool(scal[5])
            if code == kernel.FOUND:
                if homology:
                    wid = table.intern_direct(kern.vector_array(np.int64(wf), state[2], np.int64(n_rays)).tolist())
                else:
                    wid = table.intern(tuple(kern.word_array(np.int64(wf), state[0]).tolist()))
                stats.found += 1
                yield self._found(float(cost), wid, int(v), path.tolist())
                if self._done():
                    return
            elif code == kernel.PAUSED:
                self.frontier = kernel.frontier(scal)
                yield None
            elif code == kernel.CHUNK:
                if self.progress is not None and not stats.expanded & _PROGRESS:
                    self.progress(stats.expanded)
            else:
                return
