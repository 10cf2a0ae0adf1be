"""The h-augmented search of one robot (section 6.4.2) on the one engine of ``topocli.search``:
A* over (cell, reduced word) from the robot's start, reporting the optimal path of every new
class that reaches a goal edge, in increasing cost.

A class here is ``(goal side, word, H of the boundary-arc piece)``: everything Proposition 6.3.1
needs, so one path per class suffices. It is the engine's ``class_key="group"`` with the goal
cell's group ``side * n_pieces + down_key``. The decoupled planner passes a live
:class:`~topocli.search.engine.Bound` (lowered while the search runs, from another thread or
process); the sequential planner asks for one ``target`` word at one side, resumably, with its
word heuristic (which keeps that search on the Python engine).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from topocli.search.engine import AugmentedSearch, Bound, SearchStats
from topocli.separate.problem import Problem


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


class RobotSearch:
    """One robot's search; iterate it for bookmarks in increasing cost (``None`` when a
    resumable search pauses at its bound: ``frontier`` is then a lower bound on later costs).

    Parameters
    ----------
    problem
        The separation problem (graph, goal sides, boundary pieces, distances).
    robot
        Robot index (0 or 1).
    bound
        Live bound on f (grid cost, without the start stub).
    max_states
        Expansion budget (``stats.truncated`` when hit).
    target, target_side
        Only this word at this goal side, then stop (the sequential planner).
    count_cells
        Keep per-cell expansion counts in ``cell_counts`` (for the plot).
    resumable
        Pause at the bound instead of stopping (see ``AugmentedSearch``).
    engine
        Engine choice passed on (``auto``: compiled unless a word heuristic is set).
    """

    def __init__(self, problem: Problem, robot: int, *, bound: Bound | None = None, max_states: int | None = None,
                 target: tuple[int, ...] | None = None, target_side: int = 0, count_cells: bool = False,
                 resumable: bool = False, engine: str = "auto") -> None:
        self.robot = robot
        self.target_side = target_side
        side_of = np.frombuffer(bytes(problem.side_of), dtype=np.uint8)
        self.n_pieces = max(len(problem.down_vectors), 1)
        dist = problem.dist[robot]
        if target is not None:
            goals = np.nonzero(side_of == target_side)[0]
            heuristic = dist[target_side]
            extra: dict = {"target": tuple(target)}
        else:
            goals = np.nonzero(side_of)[0]
            heuristic = np.minimum(dist[1], dist[2])
            down = np.asarray(problem.down_key, dtype=np.int64)
            extra = {"class_key": "group", "goal_groups": (side_of[goals] * self.n_pieces + down[goals]).tolist()}
        self.search = AugmentedSearch(problem.graph, problem.start_v[robot], goals.tolist(),
                                      start_letters=problem.stub_letters[robot],
                                      bound=bound if bound is not None else Bound(), max_states=max_states,
                                      heuristic=heuristic, prune=False, resumable=resumable,
                                      count_cells=count_cells, engine=engine, **extra)

    @property
    def stats(self) -> SearchStats:
        return self.search.stats

    @property
    def bound(self) -> Bound:
        return self.search.bound

    @property
    def frontier(self) -> float:
        return self.search.frontier

    @property
    def cell_counts(self) -> list[int] | None:
        c = self.search.cell_counts
        return None if c is None else (c.tolist() if isinstance(c, np.ndarray) else list(c))

    @property
    def table(self):
        return self.search.table

    def set_word_heuristic(self, fn: Callable[[int, int], float] | None) -> None:
        """An admissible ``(cell, word id) -> bound`` raising the heuristic (Python engine)."""
        self.search.word_heuristic = fn

    def __iter__(self) -> Iterator[Bookmark | None]:
        M = self.n_pieces
        for fc in self.search:
            if fc is None:
                yield None
                continue
            group = fc.group if fc.group is not None else self.target_side * M
            yield Bookmark(robot=self.robot, cost=fc.cost, side=group // M, word=fc.signature, vertex=fc.goal,
                           vertices=fc.vertices, down_key=group % M)

