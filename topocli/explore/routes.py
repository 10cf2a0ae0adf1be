"""Shortest routes on the planning grid and robots moving along them at a fixed speed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from topocli.search.fast import grid_distances, grid_distances_until
from topocli.search.graph import GridGraph


def distances_from(graph: GridGraph, source: int, targets=None) -> np.ndarray:
    """Grid distance (m) from ``source`` to every cell (inf where unreachable); with
    ``targets``, exact for the targets and every cell nearer than the farthest of them (the
    search stops there), which is all ``descend`` needs to reach a target."""
    mask, offs, costs = graph.kernel_arrays()[:3]
    src = np.asarray([source], dtype=np.int64)
    if targets is None:
        return grid_distances(mask, offs, costs, src)
    return grid_distances_until(mask, offs, costs, src, np.asarray(targets, dtype=np.int64))


def descend(graph: GridGraph, dist: np.ndarray, target: int) -> list[int]:
    """The shortest path from the distances' source to ``target`` (vertices, source first),
    following decreasing distance back from the target (lowest direction index on ties)."""
    mask, offs, costs = graph.kernel_arrays()[:3]
    offs, costs = offs.tolist(), costs.tolist()
    path = [target]
    v = target
    eps = 1e-9 * graph.occupancy.resolution
    while dist[v] > 0:
        m = int(mask[v])
        for d in range(8):
            if m >> d & 1:
                u = v + offs[d]
                if abs(dist[u] + costs[d] - dist[v]) <= eps * (1 + dist[v]):
                    v = u
                    break
        else:  # pragma: no cover - distances from grid_distances always have a predecessor
            raise RuntimeError("no predecessor on a shortest path")
        path.append(v)
    path.reverse()
    return path


@dataclass
class Route:
    """A polyline followed at a fixed speed: ``points`` from the current position onwards."""

    points: list[tuple[float, float]] = field(default_factory=list)
    cells: list[int] = field(default_factory=list)   # vertex of each point after the first
    goal: int | None = None                          # the goal cell at the end, if any

    @property
    def done(self) -> bool:
        return len(self.points) <= 1

    def advance(self, distance: float) -> list[tuple[float, float]]:
        """Move ``distance`` along the route (its first point becomes the new position);
        returns the route points passed on the way."""
        pts = self.points
        x, y = pts[0]
        left = distance
        passed: list[tuple[float, float]] = []
        while len(pts) > 1 and left > 0:
            nx_, ny_ = pts[1]
            seg = math.hypot(nx_ - x, ny_ - y)
            if seg <= left + 1e-12:
                left -= seg
                x, y = nx_, ny_
                pts.pop(0)
                self.cells.pop(0)
                pts[0] = (x, y)
                passed.append((x, y))
            else:
                f = left / seg
                x, y = x + f * (nx_ - x), y + f * (ny_ - y)
                pts[0] = (x, y)
                left = 0.0
        return passed


def route_along(graph: GridGraph, start_xy: tuple[float, float], vertices: list[int],
                goal: int | None = None) -> Route:
    """A route from ``start_xy`` through the centres of ``vertices`` (the first may be the
    start's own cell, whose centre is then skipped)."""
    cells = list(vertices)
    here = graph.occupancy.cell_of(tuple(start_xy))
    if cells and here is not None and cells[0] == here[0] * graph.nx + here[1]:
        # Already in the first cell: head for the next centre straight away (no step back to
        # this cell's centre; every point of a free cell keeps the robot's clearance).
        cells.pop(0)
    xy = graph.coords(np.asarray(cells, dtype=np.int64)) if cells else np.zeros((0, 2))
    pts = [tuple(map(float, start_xy))] + [(float(a), float(b)) for a, b in xy]
    return Route(points=pts, cells=cells, goal=goal)
