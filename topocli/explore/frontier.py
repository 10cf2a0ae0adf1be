"""The frontier baseline (reference [100] of chapter 4): coordinated multi-robot frontier
exploration in the manner of Burgard et al., with explore_lite's cost terms.

Frontier cells are free cells next to the unknown (the same goal cells the topological
planner aims at); their 8-connected components of at least ``min_frontier_size`` metres
(cells times resolution, as explore_lite measures them) are the frontiers. Robots are
assigned one at a time, each time the (robot, frontier) pair of least
``potential_scale * path length - gain_scale * utility``; a frontier's utility starts as its
size and is lowered, for every frontier within laser range of a chosen target, by the
factor distance / range, so that the next robot prefers another part of the map.
When no frontier reaches the minimum size the smaller ones are used (explore_lite would
stop there with unknown left). Without coordination every robot picks its own best
frontier, as a team of single-robot explore_lite instances would (the baseline that 4.4.1
describes: the whole team driven to the one frontier).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from topocli.explore.routes import MoveGrid, Route, descend, distances_from, route_along
from topocli.explore.space import EIGHT, View
from topocli.explore.outcome import PlanOutcome
from topocli.world.grid import Occupancy
from topocli.world.model import Workspace


@dataclass(frozen=True)
class FrontierParams:
    """explore_lite's parameters (same names and meaning), and the laser range for the
    utility reduction."""

    min_frontier_size: float = 0.75
    potential_scale: float = 3.0
    gain_scale: float = 1.0
    sensor_range: float = 5.6
    coordinate: bool = True          # False: every robot on its own, as single-robot explore_lite
    # True: one goal cell per frontier (the first robot sent there picks it, later ones follow),
    # so a team sent to one frontier drives there together, as Fig. 4.4(a) shows; a diagnostic
    # of the 4.4.1 study (benchmarks/explore.py --study), not the baseline.
    shared_target: bool = False


def frontiers(view: View, min_size: float) -> tuple[np.ndarray, int, np.ndarray]:
    """Labels of the frontier components (8-connected goal cells), their count and sizes in
    metres; components below ``min_size`` are dropped unless none reaches it."""
    labels, n = ndimage.label(view.goals, structure=EIGHT)
    if n == 0:
        return labels, 0, np.zeros(1)
    sizes = np.bincount(labels.ravel(), minlength=n + 1).astype(float) * view.resolution
    sizes[0] = 0.0
    big = sizes >= min_size
    big[0] = False
    if big.any():
        keep = np.flatnonzero(big)
        remap = np.zeros(n + 1, dtype=np.int64)
        remap[keep] = np.arange(1, len(keep) + 1)
        labels = remap[labels]
        sizes = np.concatenate([[0.0], sizes[keep]])
        n = len(keep)
    return labels, n, sizes


class FrontierExplorer:
    """Frontier exploration: each robot on its own."""

    name = "frontier"

    def __init__(self, workspace: Workspace, params: FrontierParams) -> None:
        self.params = params
        self.workspace = workspace
        self.arrived: list[int] = []
        self.routes: dict[int, Route] = {}

    def advance(self, distance: float) -> None:  # robots move on their own routes
        return None

    def reached(self) -> bool:
        return False

    def take_arrivals(self) -> list[int]:
        return []

    def idle(self, routes) -> bool:
        """Whether every robot has reached the end of its route."""
        return all(r.done for r in routes.values())

    def plan(self, view: View, positions: np.ndarray, iteration: int) -> PlanOutcome:
        p = self.params
        free = view.free.copy()
        cells = [view.cell(pos) for pos in positions]
        for c in cells:
            free[c] = True
        graph = MoveGrid.of(Occupancy(blocked=~free, origin=view.origin, resolution=view.resolution))
        labels, n, sizes = frontiers(view, p.min_frontier_size)
        flat = labels.ravel()
        fr_cells = np.flatnonzero(flat > 0)
        fr_lab = flat[fr_cells]
        n_robots = len(positions)
        best_cost = np.full((n_robots, n + 1), np.inf)
        best_cell = np.full((n_robots, n + 1), -1, dtype=np.int64)
        dists = []
        for r, (row, col) in enumerate(cells):
            d = distances_from(graph, row * view.nx + col, fr_cells)
            dists.append(d)
            dc = d[fr_cells]
            order = np.lexsort((fr_cells, dc))
            # First occurrence per label in cost order = nearest cell of each frontier.
            lab_sorted = fr_lab[order]
            _, first = np.unique(lab_sorted, return_index=True)
            pick = order[first]
            best_cost[r, fr_lab[pick]] = dc[pick]
            best_cell[r, fr_lab[pick]] = fr_cells[pick]
        utility = sizes.copy()
        best_xy = view.xy(np.maximum(best_cell, 0)).tolist()   # once, not per pair in the loop below
        routes: dict[int, Route] = {}
        idle: list[int] = []
        todo = set(range(n_robots))
        shared: dict[int, int] = {}
        while todo:
            best = None
            for r in sorted(todo):
                for f in range(1, n + 1):
                    if not np.isfinite(best_cost[r, f]):
                        continue
                    cost = p.potential_scale * best_cost[r, f] - p.gain_scale * utility[f]
                    if best is None or cost < best[0]:
                        best = (cost, r, f)
            if best is None:
                idle.extend(sorted(todo))
                break
            _, r, f = best
            todo.discard(r)
            target = int(best_cell[r, f])
            if p.shared_target:
                target = shared.setdefault(f, target)
                if not np.isfinite(dists[r][target]):
                    target = int(best_cell[r, f])
            path = descend(graph, dists[r], target)
            routes[r] = route_along(graph, tuple(map(float, positions[r])), path, goal=target)
            tx, ty = view.xy(target).tolist()
            for f2 in range(1, n + 1):
                if best_cell[r, f2] < 0:
                    continue
                x2, y2 = best_xy[r][f2]
                d = math.hypot(x2 - tx, y2 - ty)
                if p.coordinate and d < p.sensor_range:
                    utility[f2] *= d / p.sensor_range
        planned = [list(rt.points) for _, rt in sorted(routes.items())]
        return PlanOutcome(routes=routes, planned=planned, expanded=0, classes=n, events=[], idle=idle)
