"""Shortest routes on the planning grid and robots moving along them at a fixed speed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from topocli.search.fast import grid_distances, grid_distances_until
from topocli.search.graph import DIRECTIONS, GridGraph, allowed_moves
from topocli.world.grid import Occupancy


@dataclass
class MoveGrid:
    """The moves of a planning grid without rays or letters (the frontier baseline plans on
    grid distances only): the same moves as ``search.graph.build_grid_graph`` with
    ``cut_corners`` (its own ``allowed_moves``), at a fraction of the cost of a full graph,
    which builds every edge's letters and a Python list of the masks each cycle."""

    occupancy: Occupancy
    mask: np.ndarray

    @classmethod
    def of(cls, occupancy: Occupancy) -> "MoveGrid":
        return cls(occupancy=occupancy, mask=allowed_moves(~occupancy.blocked, 8, cut_corners=True))

    @property
    def nx(self) -> int:
        return self.occupancy.shape[1]

    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(mask, offsets, step costs)`` as ``GridGraph.kernel_arrays`` gives them."""
        r = self.occupancy.resolution
        offs = np.asarray([dc + dr * self.nx for dc, dr in DIRECTIONS], dtype=np.int64)
        costs = np.asarray([r if i < 4 else r * math.sqrt(2.0) for i in range(8)], dtype=np.float64)
        return self.mask, offs, costs

    def coords(self, v: int | np.ndarray) -> np.ndarray:
        """Centre of cell(s) v."""
        v = np.asarray(v)
        x0, y0 = self.occupancy.origin
        r = self.occupancy.resolution
        return np.stack([x0 + (v % self.nx + 0.5) * r, y0 + (v // self.nx + 0.5) * r], axis=-1)


Grid = GridGraph | MoveGrid


def distances_from(graph: Grid, source: int, targets=None) -> np.ndarray:
    """Grid distance (m) from ``source`` to every cell (inf where unreachable); with
    ``targets``, exact for the targets and every cell nearer than the farthest of them (the
    search stops there), which is all ``descend`` needs to reach a target."""
    mask, offs, costs = graph.kernel_arrays()[:3]
    src = np.asarray([source], dtype=np.int64)
    if targets is None:
        return grid_distances(mask, offs, costs, src)
    return grid_distances_until(mask, offs, costs, src, np.asarray(targets, dtype=np.int64))


def descend(graph: Grid, dist: np.ndarray, target: int) -> list[int]:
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


def route_along(graph: Grid, start_xy: tuple[float, float], vertices: list[int],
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
