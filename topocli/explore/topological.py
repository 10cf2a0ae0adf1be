"""TopologicalExplore (Algorithm 1, 4.3.2): groups of robots split along the homology classes
of paths into the unknown region.

At every planning cycle each group runs FindPaths: the H-augmented search of the core,
started at the group's position with the H-signature of the group's whole traversed path
(p0 is the base point of every group at every cycle), which keeps a path each time a goal
cell next to an unknown component is reached in a new class of the quotient space
(``topocli.explore.quotient``). The group subroutines (``topocli.explore.groups``) then
assign the classes, move robots between nearby groups, rejoin idle groups and split groups
with several classes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from topocli.explore.groups import (ClassKey, Offer, assign_classes, redistribute, rejoin_target,
                                    split_members)
from topocli.explore.findpaths import find_paths, planning_graph, start_letters
from topocli.explore.obstacles import ObstacleTracker
from topocli.explore.routes import Route, descend, distances_from, route_along
from topocli.explore.outcome import PlanOutcome
from topocli.explore.space import View
from topocli.search.engine import FoundClass
from topocli.search.graph import GridGraph
from topocli.world.model import Workspace


@dataclass(frozen=True)
class TopoParams:
    """Parameters of Algorithm 1 (c, R of CheckNearbyGroupsForRedistribution, D of
    RejoinWithClosestGroup, the speck threshold and the search's budgets)."""

    c: float = 1.5
    R: float = 5.0
    D: int = 2
    min_obstacle_cells: float = 4.0
    max_classes: int | None = None   # per group search; None: robots in the group + 1
    max_states: int = 2_000_000
    class_cost_ratio: float = 2.0    # classes dearer than this times the cheapest (+ class_cost_slack) are left
    class_cost_slack: float = 2.0


@dataclass
class Group:
    ident: int
    members: list[int]
    parent: int | None
    route: Route
    trail: list[tuple[float, float]]
    H: dict[int, int] | None = None
    modulo_ones: bool = False
    key: ClassKey | None = None


class TopologicalExplorer:
    """The state of Algorithm 1 between planning cycles (groups, family tree, last classes)."""

    name = "topological"

    def __init__(self, n_robots: int, p0: tuple[float, float], workspace: Workspace,
                 ray_direction: tuple[float, float], origin: tuple[float, float], resolution: float,
                 params: TopoParams) -> None:
        self.params = params
        self.workspace = workspace
        self.ray_direction = ray_direction
        self.tracker = ObstacleTracker(origin=origin, resolution=resolution,
                                       min_cells=params.min_obstacle_cells)
        self.groups: list[Group] = [Group(ident=1, members=list(range(n_robots)), parent=None,
                                          route=Route(points=[p0]), trail=[p0])]
        self.parent: dict[int, int | None] = {1: None}
        self.next_id = 2
        self.arrived: list[int] = []

    # -- between cycles ------------------------------------------------------------------------
    def advance(self, distance: float) -> None:
        """Move every group's point along its path (Algorithm 1's P_{t+1}^g)."""
        for g in self.groups:
            was_done = g.route.done
            g.trail.extend(g.route.advance(distance))
            if g.route.done and not was_done and g.route.goal is not None:
                self.arrived.append(g.route.goal)

    def reached(self) -> bool:
        return any(g.route.done for g in self.groups)

    def take_arrivals(self) -> list[int]:
        out, self.arrived = self.arrived, []
        return out

    def idle(self, routes) -> bool:
        """Whether every group has reached the end of its path."""
        return all(g.route.done for g in self.groups)

    # -- a planning cycle ----------------------------------------------------------------------
    def plan(self, view: View, positions: np.ndarray, iteration: int) -> PlanOutcome:
        p = self.params
        cg = planning_graph(view, self.tracker, self.workspace, self.ray_direction,
                            [view.cell(g.route.points[0]) for g in self.groups])
        graph, ids, modulo = cg.graph, cg.ids, cg.modulo
        self._ids = ids
        offers: dict[int, list[Offer]] = {}
        found_of: dict[int, dict[ClassKey, FoundClass]] = {}
        expanded = 0
        memo: dict[tuple, list[FoundClass]] = {}
        for g in self.groups:
            start, letters = start_letters(cg, g.trail, g.route.points[0])
            k = p.max_classes or (len(g.members) + 1)
            # Groups that stand together with the same H(traversed path) (just split) search alike.
            lt = np.asarray(letters, dtype=np.int64)
            h_start = (np.bincount(lt[lt > 0] - 1, minlength=graph.rays.n)
                       - np.bincount(-lt[lt < 0] - 1, minlength=graph.rays.n))
            memo_key = (start, tuple(h_start.tolist()), k)
            if memo_key not in memo:
                memo[memo_key], n_exp = find_paths(cg, start, letters, k, ratio=p.class_cost_ratio,
                                                   slack=p.class_cost_slack, max_states=p.max_states)
                expanded += n_exp
            found = memo[memo_key]
            offers[g.ident] = []
            found_of[g.ident] = {}
            for f in found:
                key = (int(f.group), tuple(map(int, f.signature)))
                if key in found_of[g.ident]:
                    continue
                found_of[g.ident][key] = f
                offers[g.ident].append(Offer(key=key, cost=f.cost, H=dict(zip(ids, key[1])),
                                             modulo_ones=bool(modulo[f.group])))
        events: list[dict] = []
        if not any(offers.values()):
            return PlanOutcome(routes={}, planned=[], expanded=expanded, classes=0, events=events,
                               idle=[r for g in self.groups for r in g.members])
        last = {g.ident: ((g.H, g.modulo_ones) if g.H is not None else None) for g in self.groups}
        assigned = assign_classes(offers, last)
        by_id = {g.ident: g for g in self.groups}
        pos = {g.ident: g.route.points[0] for g in self.groups}
        for src, dst, robots in redistribute({g.ident: g.members for g in self.groups}, assigned, pos, p.c, p.R):
            by_id[src].members = [r for r in by_id[src].members if r not in robots]
            by_id[dst].members = by_id[dst].members + robots
            events.append({"event": "redistribute", "iteration": iteration, "from": src, "to": dst,
                           "robots": robots})
        # Rejoin idle groups (no class) with their closest cousin, else the closest group.
        for g in list(self.groups):
            if assigned.get(g.ident) or not g.members:
                continue
            cands = [h.ident for h in self.groups if h.ident != g.ident and assigned.get(h.ident)]
            target = rejoin_target(g.ident, cands, self.parent, pos, p.D)
            if target is None:
                continue
            by_id[target].members = by_id[target].members + g.members
            events.append({"event": "rejoin", "iteration": iteration, "group": g.ident, "into": target,
                           "robots": list(g.members)})
            g.members = []
        # Split groups with several classes; each new group keeps its parent's position and trail.
        new_groups: list[Group] = []
        for g in self.groups:
            if not g.members:
                continue
            keys = assigned.get(g.ident, [])
            if not keys:
                new_groups.append(g)
                continue
            parts = split_members(g.members, keys)
            if len(parts) == 1:
                self._follow(g, parts[0][1], found_of[g.ident][parts[0][1]], graph, modulo)
                new_groups.append(g)
                continue
            children = []
            for members, key in parts:
                child = Group(ident=self.next_id, members=members, parent=g.ident,
                              route=Route(points=[g.route.points[0]]), trail=list(g.trail))
                self.parent[child.ident] = g.ident
                self.next_id += 1
                self._follow(child, key, found_of[g.ident][key], graph, modulo)
                children.append(child)
                new_groups.append(child)
            events.append({"event": "split", "iteration": iteration, "group": g.ident,
                           "into": [{"group": c.ident, "robots": c.members,
                                     "H": {f"K{i}": n for i, n in (c.H or {}).items()},
                                     "modulo_ones": c.modulo_ones} for c in children]})
        self.groups = new_groups
        for g in self.groups:
            if g.route.done and g.route.goal is not None:
                # Standing on the goal already: that is an arrival (and, if the unknown beside it
                # stays unknown, a failed approach), not a reason to plan the same path again.
                self.arrived.append(g.route.goal)
        routes = self._robot_routes(graph, positions)
        planned = [list(g.route.points) for g in self.groups]
        n_classes = len({o.key for offs in offers.values() for o in offs})
        return PlanOutcome(routes=routes, planned=planned, expanded=expanded, classes=n_classes, events=events)

    def _follow(self, g: Group, key: ClassKey, found: FoundClass, graph: GridGraph, modulo) -> None:
        """Group g takes class ``key`` and follows its path."""
        g.key = key
        g.H = dict(zip(self._ids, key[1]))
        g.modulo_ones = bool(modulo[key[0]])
        g.route = route_along(graph, g.route.points[0], found.vertices, goal=found.goal)

    def _robot_routes(self, graph: GridGraph, positions: np.ndarray) -> dict[int, Route]:
        """Each robot follows its group: straight onto the group's path when it stands in the
        group's cell, else along the shortest path to the group's position first."""
        routes: dict[int, Route] = {}
        for g in self.groups:
            start = graph.vertex_at(g.route.points[0])
            dist = None
            away = [c for c in (graph.vertex_at((float(positions[r][0]), float(positions[r][1])))
                                for r in g.members) if c is not None and c != start]
            for r in g.members:
                here = (float(positions[r][0]), float(positions[r][1]))
                cell = graph.vertex_at(here)
                tail = list(g.route.cells)
                if cell == start or cell is None:
                    routes[r] = route_along(graph, here, tail, goal=g.route.goal)
                    continue
                if dist is None:
                    dist = distances_from(graph, start, away)
                if not np.isfinite(dist[cell]):
                    routes[r] = Route(points=[here])
                    continue
                back = descend(graph, dist, cell)[::-1]
                routes[r] = route_along(graph, here, back + tail, goal=g.route.goal)
        return routes
