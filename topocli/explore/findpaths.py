"""FindPaths (4.3.2): one path per class of the quotient space from a group's position into the
unknown region, by the core's H-augmented search.

The search starts at the group's cell with H of the group's whole traversed path as its
start signature, so p0 is the base point of every group at every cycle. Goal cells are the
free cells next to an unknown component, grouped by component; each goal's signature is
extended by the piece into the component (``quotient.goal_tails``), and classes compare
exactly, or modulo all-ones for a component touching the boundary (Prop. 4.2.1).
Non-looping: signatures with some |H_j| > 1 are skipped (with a retry without the rule
if nothing is left, so a group never stalls), and a class dearer than ``ratio`` times the
cheapest class into the same component (plus ``slack``) is a detour around an obstacle,
not a direction, and is dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.explore.obstacles import ObstacleTracker
from topocli.explore.quotient import goal_tails
from topocli.explore.space import View
from topocli.search.engine import AugmentedSearch, Bound, FlatLetters, FoundClass
from topocli.search.fast import grid_distances
from topocli.search.graph import GridGraph, build_grid_graph
from topocli.world.grid import Occupancy
from topocli.world.model import Workspace


@dataclass
class CycleGraph:
    """The planning graph of one cycle and its goals (shared by every group's search)."""

    graph: GridGraph
    ids: list[int]                 # tracked obstacle identity of each ray
    goals: np.ndarray              # goal vertices
    comps: np.ndarray              # unknown component (0-based) of each goal
    modulo: np.ndarray             # per component: compare modulo all-ones
    goal_letters: FlatLetters      # each goal's tail (the piece into its component) as letters
    heuristic: np.ndarray          # grid distance to the nearest goal (every group's search shares it)


def planning_graph(view: View, tracker: ObstacleTracker, workspace: Workspace,
                   ray_direction: tuple[float, float], also_free: list[tuple[int, int]] = ()) -> CycleGraph:
    """Track the known obstacles, place their reference points and build the cycle's graph
    over the free cells (plus ``also_free``, the cells the groups stand in)."""
    tracked = tracker.update(view.state)
    world = tracker.planning_world(tracked, workspace, ray_direction)
    free = view.free.copy()
    for cell in also_free:
        free[cell] = True
    # Planning cells keep radius + 0.75 cell from everything unknown or blocked, so a diagonal
    # between two of them is safe whatever its side cells are (the Willow study, README).
    graph = build_grid_graph(world, Occupancy(blocked=~free, origin=view.origin, resolution=view.resolution), 8,
                             cut_corners=True)
    goal_v = np.flatnonzero(view.goal_comp.ravel() >= 0)
    comps = view.goal_comp.ravel()[goal_v] - 1
    tails = goal_tails(view, graph.rays, goal_v)
    letters = FlatLetters.from_vectors(goal_v, tails, graph.n_cells)
    mask, offs, costs = graph.kernel_arrays()[:3]
    h = grid_distances(mask, offs, costs, goal_v.astype(np.int64)) if len(goal_v) else np.zeros(graph.n_cells)
    return CycleGraph(graph=graph, ids=[ob.ident for ob in tracked], goals=goal_v, comps=comps,
                      modulo=view.touches_border[1:view.n_comps + 1].copy(), goal_letters=letters,
                      heuristic=h)


def start_letters(cg: CycleGraph, trail: list[tuple[float, float]], here: tuple[float, float]) -> tuple[int, list[int]]:
    """The start vertex (the cell holding ``here``) and the letters of the traversed path
    ``trail`` + ``here`` + that cell's centre, for the cycle's rays."""
    graph = cg.graph
    start = graph.vertex_at(here)
    centre = tuple(graph.coords(start))
    return start, graph.rays.polyline_letters(np.asarray(list(trail) + [here, centre]))


def find_paths(cg: CycleGraph, start: int, letters: list[int], k: int, *, ratio: float = 2.0,
               slack: float = 2.0, horizon: float = 5.0, max_states: int | None = None
               ) -> tuple[list[FoundClass], int]:
    """The classes from ``start`` (with ``letters`` before it), cheapest first, and the
    number of states expanded. The search stops at ``ratio`` times the cheapest class plus
    ``slack + horizon`` metres: farther components wait for a later cycle."""
    expanded = 0
    found: list[FoundClass] = []
    for no_repeat in (True, False):
        bound = Bound()
        s = AugmentedSearch(cg.graph, start, cg.goals.tolist(), invariant="homology", k=k,
                            start_letters=letters, goal_letters=cg.goal_letters, class_key="group",
                            goal_groups=cg.comps.tolist(), group_modulo_ones=cg.modulo.tolist(),
                            no_repeat=no_repeat, max_states=max_states, bound=bound,
                            heuristic=cg.heuristic)
        found = []
        for f in s:
            if f is None:
                continue
            if not found:
                bound.value = ratio * f.cost + slack + horizon
            found.append(f)
        expanded += s.stats.expanded
        if found or len(cg.goals) == 0:
            break
    cheapest: dict[int, float] = {}
    for f in found:
        cheapest.setdefault(int(f.group), f.cost)
    return [f for f in found if f.cost <= ratio * cheapest[int(f.group)] + slack], expanded
