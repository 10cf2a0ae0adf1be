"""The h-augmented search of one robot (section 6.4.2): A* over (cell, reduced word) from the
robot's start, bookmarking a goal cell every time a goal edge is reached in a new class.

Unlike ``topocli.search.astar.ClassSearch`` its cost bound is *live*: ``bound.value`` may be
lowered by the caller (another thread, or another process through shared memory) while the
search runs, which is how the decoupled planner stops a robot once no later class of it can
be part of a better pair. A class here is ``(goal side, word, H of the boundary-arc piece)``:
everything Proposition 6.3.1 needs, so one bookmark per class suffices.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

from topocli.search.graph import GridGraph
from topocli.topology.homotopy import WordTrie


@dataclass
class Bound:
    """A mutable cost bound (``multiprocessing.RawValue('d')`` has the same interface)."""

    value: float = math.inf


@dataclass
class Bookmark:
    """The optimal path of one new class reaching a goal edge."""

    robot: int
    cost: float
    side: int
    word: tuple[int, ...]
    vertex: int
    vertices: list[int]
    down_key: int = 0


@dataclass
class RobotSearchStats:
    """Counters of one robot's search."""

    expanded: int = 0
    pushed: int = 0
    bookmarks: int = 0
    truncated: bool = False
    exhausted: bool = False
    bounded: bool = False


@dataclass
class RobotSearch:
    """One robot's h-augmented search; iterate it for bookmarks in increasing cost.

    Parameters
    ----------
    graph
        The grid graph (letters on edges).
    robot
        Robot index (0 or 1), copied into each bookmark.
    start
        Start cell.
    start_letters
        Letters of the segment from the robot's true start to its cell's centre.
    side_of
        Per cell: 0, or the goal side (1 left, 2 right) the cell belongs to.
    down_key
        Per cell: id of the H vector of its boundary-arc piece (all 0 with upward rays).
    heuristic
        Admissible, consistent lower bound of the cost to any goal cell, per cell.
    bound
        Live bound: states with f > ``bound.value`` are not expanded.
    max_states
        Expansion budget (``stats.truncated`` when hit).
    target
        Only report this word (at ``target_side``) and stop after it (sequential planner).
    count_cells
        Keep a per-cell expansion count in ``cell_counts`` (for the plot).
    word_heuristic
        Optional ``(cell, word id) -> bound`` replacing ``heuristic`` where it is larger
        (admissible; improved states are re-opened, so it need not be consistent).
    resumable
        When the next state's f exceeds ``bound.value``, yield ``None`` (with ``frontier`` =
        that f, a lower bound on every later bookmark's cost) instead of stopping; iterating
        again resumes the search, typically after the caller raised the bound.
    """

    graph: GridGraph
    robot: int
    start: int
    start_letters: Sequence[int]
    side_of: bytearray
    down_key: Sequence[int]
    heuristic: Sequence[float]
    bound: Bound = field(default_factory=Bound)
    max_states: int | None = None
    target: tuple[int, ...] | None = None
    target_side: int = 0
    count_cells: bool = False
    word_heuristic: Callable[[int, int], float] | None = None
    resumable: bool = False
    frontier: float = 0.0
    stats: RobotSearchStats = field(default_factory=RobotSearchStats)
    cell_counts: list[int] | None = None
    table: WordTrie = field(init=False)

    def __post_init__(self) -> None:
        self.table = WordTrie(self.graph.rays.n)

    def __iter__(self) -> Iterator[Bookmark | None]:
        return self._run()

    def _run(self) -> Iterator[Bookmark | None]:  # noqa: C901 - hot loop, flat on purpose
        graph = self.graph
        N = graph.n_cells
        table = self.table
        append = table.append
        mask, crosses, letters = graph.mask, graph.crosses, graph.letters
        offs, costs = graph.offsets(), graph.step_costs()
        dirs_of = [tuple((d, offs[d], costs[d]) for d in range(8) if m >> d & 1) for m in range(256)]
        h = list(self.heuristic)
        side_of, down_key = self.side_of, self.down_key
        bound = self.bound
        max_states = self.max_states if self.max_states is not None else math.inf
        stats = self.stats
        counts = [0] * N if self.count_cells else None
        self.cell_counts = counts
        target_id = table.intern(self.target) if self.target is not None else -1
        w0 = table.extend(0, self.start_letters)
        key0 = w0 * N + self.start
        g: dict[int, float] = {key0: 0.0}
        parent: dict[int, int] = {key0: -1}
        wh = self.word_heuristic
        heap: list[tuple[float, float, int]] = [(h[self.start] if wh is None else wh(self.start, w0), 0.0, key0)]
        heappop, heappush = heapq.heappop, heapq.heappush
        seen: set[tuple[int, int, int]] = set()
        expanded = pushed = 0
        inf = math.inf
        while heap:
            f, gk, key = heappop(heap)
            if gk > g[key]:  # stale entry
                continue
            v = key % N
            if f > bound.value:
                if self.resumable:  # pause: put the state back and let the caller raise the bound
                    heappush(heap, (f, gk, key))
                    self.frontier = f
                    stats.expanded, stats.pushed = expanded, pushed
                    yield None
                    continue
                stats.bounded = True
                break
            if expanded >= max_states:
                stats.truncated = True
                break
            expanded += 1
            if counts is not None:
                counts[v] += 1
            side = side_of[v]
            if side:
                w = key // N
                cls = (side, w, down_key[v])
                if cls not in seen:
                    seen.add(cls)
                    if target_id < 0 or (w == target_id and side == self.target_side):
                        path = trace_back(parent, key, N)
                        stats.expanded, stats.pushed = expanded, pushed
                        stats.bookmarks += 1
                        yield Bookmark(robot=self.robot, cost=gk, side=side, word=table.word(w), vertex=v,
                                       vertices=path, down_key=down_key[v])
                        if target_id >= 0:
                            return
            w = key // N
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
                g2 = gk + c
                k2 = w2 * N + u
                old = g.get(k2)
                if old is None or g2 < old:
                    g[k2] = g2
                    parent[k2] = key
                    if wh is not None:
                        hw = wh(u, w2)
                        if hw > hu:
                            hu = hw
                    heappush(heap, (g2 + hu, g2, k2))
                    pushed += 1
        else:
            stats.exhausted = True
        stats.expanded, stats.pushed = expanded, pushed


def trace_back(parent: dict[int, int], key: int, n_cells: int) -> list[int]:
    """Cells of the path ending in state ``key`` (states are ``word * n_cells + cell``)."""
    path = []
    while key != -1:
        path.append(key % n_cells)
        key = parent[key]
    path.reverse()
    return path
