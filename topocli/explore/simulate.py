"""One simulation loop for both strategies (so the comparison is fair).

One iteration: every robot moves one step of ``speed`` metres along its route, then every
robot scans. A planning cycle (Algorithm 1's Line 4) runs at the start, when a group or
robot reached its goal (at most every ``arrival_interval`` iterations unless every robot is
idle), or when more than ``replan_cells`` cells changed state since the last cycle (at most
every ``replan_interval`` iterations). The end: the reachable cells known
to ``coverage`` (complete), no goal left for the robots (complete or stalled), or
``max_iterations`` (truncated). The ground truth decides the end only; the planners see
the robots' map.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from scipy import ndimage

from topocli.explore.occupancy import UNKNOWN, MapModel, OccupancyMap
from topocli.explore.routes import Route
from topocli.explore.sensor import Laser
from topocli.explore.space import EIGHT, View, build_view, clear_of, planning_radius
from topocli.world.grid import inflate
from topocli.explore.outcome import PlanOutcome


class Explorer(Protocol):
    name: str

    def plan(self, view: View, positions: np.ndarray, iteration: int) -> PlanOutcome: ...

    def advance(self, distance: float) -> None: ...

    def reached(self) -> bool: ...

    def take_arrivals(self) -> list[int]: ...

    def idle(self, routes: dict[int, Route]) -> bool: ...


@dataclass
class Truth:
    """The ground truth on the map's grid (for sensing and for the end of the run only)."""

    blocked: np.ndarray
    origin: tuple[float, float]
    resolution: float
    target: np.ndarray          # reachable cells (robot footprint) that count for coverage

    @property
    def n_target(self) -> int:
        return int(self.target.sum())


def reachable_cells(blocked: np.ndarray, starts_rc: list[tuple[int, int]], radius: float,
                    resolution: float) -> np.ndarray:
    """Free cells the robot's disk can cover from the starts: the centres reachable under the
    planning inflation (8-connected: the planners' moves between such centres may cut corners,
    as a move between two of them keeps the radius), widened by the robot's radius."""
    centres = clear_of(blocked, planning_radius(radius, resolution) / resolution)
    labels, _ = ndimage.label(centres, structure=EIGHT)
    keep = sorted({int(labels[rc]) for rc in starts_rc if labels[rc] > 0})
    reach = np.isin(labels, keep)
    return inflate(reach, radius / resolution + 0.5) & ~blocked


@dataclass
class SimConfig:
    laser: Laser
    speed: float
    radius: float
    max_iterations: int
    coverage: float
    replan_cells: int
    replan_interval: int
    seed: int
    model: MapModel = field(default_factory=MapModel)
    frame_every: int = 0
    arrival_interval: int = 3
    min_unknown_cells: int = 9


@dataclass
class Frame:
    iteration: int
    state: np.ndarray
    positions: np.ndarray
    planned: list[list[tuple[float, float]]]


@dataclass
class SimRecord:
    """What a run did, enough to replay it (poses, headings, the scans when noisy)."""

    status: str
    reason: str
    iterations: int
    poses: np.ndarray                   # (T + 1, N, 3): x, y, heading
    coverage: list[tuple[int, float]]
    state: np.ndarray
    logodds: np.ndarray
    cycles: list[dict]
    cycle_seconds: list[float]
    events: list[dict]
    dropped: list[dict]
    dropped_mask: np.ndarray
    planned: list[list[tuple[float, float]]]
    snapshots: list[Frame]
    frames: list[Frame]
    scans: list[tuple[np.ndarray, np.ndarray]] | None
    goal_free_end: np.ndarray           # goal cells (ignoring drops) at the end, for the report
    blocked_moves: int


def simulate(explorer: Explorer, truth: Truth, starts: np.ndarray, known: np.ndarray, cfg: SimConfig,
             progress: Callable[[int, float], None] | None = None) -> SimRecord:
    """Run one exploration to its end (see the module docstring)."""
    rng = np.random.default_rng(cfg.seed)
    res = truth.resolution
    ox, oy = truth.origin
    amap = OccupancyMap(shape=truth.blocked.shape, origin=truth.origin, resolution=res, model=cfg.model)
    amap.seed(known, truth.blocked)
    radius_cells = planning_radius(cfg.radius, res) / res
    truth_clear = clear_of(truth.blocked, cfg.radius / res)
    n = len(starts)
    pos = np.asarray(starts, dtype=float).copy()
    heading = np.zeros(n)
    poses = [np.column_stack([pos, heading])]
    scans: list[tuple[np.ndarray, np.ndarray]] | None = [] if cfg.laser.noisy else None

    def scan_all() -> int:
        changed = 0
        for r in range(n):
            angles, ranges, outcome = cfg.laser.scan(truth.blocked, truth.origin, res,
                                                     (pos[r, 0], pos[r, 1], heading[r]), rng)
            if scans is not None:
                scans.append((ranges.astype(np.float64), outcome))
            changed += amap.integrate(pos[r, 0], pos[r, 1], angles, ranges, outcome)
        return changed

    scan_all()
    target = truth.target
    n_target = max(1, truth.n_target)
    dropped = np.zeros(truth.blocked.shape, dtype=bool)
    routes: dict[int, Route] = {r: Route(points=[(pos[r, 0], pos[r, 1])]) for r in range(n)}
    coverage: list[tuple[int, float]] = []
    cycles: list[dict] = []
    cycle_seconds: list[float] = []
    events: list[dict] = []
    drops: list[dict] = []
    planned: list[list[tuple[float, float]]] = []
    snapshots: list[Frame] = []
    frames: list[Frame] = []
    robot_arrivals: list[int] = []
    changed_since = 0
    last_plan = -10 ** 9
    t = 0
    status, reason = "truncated", f"--max-iterations {cfg.max_iterations} reached"
    blocked_moves = 0
    bumped = False
    pending: list[int] = []
    while True:
        cov = float((amap.known & target).sum()) / n_target
        coverage.append((t, cov))
        if progress is not None:
            progress(t, cov)
        if cov >= cfg.coverage:
            status, reason = "complete", f"{cov:.4f} of the reachable cells known"
            break
        if t >= cfg.max_iterations:
            break
        arrivals = pending + explorer.take_arrivals() + robot_arrivals
        robot_arrivals = []
        settled = t - last_plan >= cfg.arrival_interval or explorer.idle(routes)
        trigger = ("start" if t == 0 else "arrival" if arrivals and settled
                   else "goal reached" if explorer.reached() and settled
                   else "move refused" if bumped
                   else "map changed" if (changed_since >= cfg.replan_cells and t - last_plan >= cfg.replan_interval)
                   else None)
        if trigger is None:
            pending = arrivals  # an arrival waits for its cycle
        else:
            pending = []
            t0 = time.perf_counter()
            here = [(int(math.floor((y - oy) / res)), int(math.floor((x - ox) / res))) for x, y in pos]
            view = build_view(amap.state, dropped, radius_cells, truth.origin, res, cfg.min_unknown_cells, here)
            newly = _drop_failed(view, arrivals, radius_cells)
            if newly is not None:
                grew = False
                for v, mask in newly:
                    cells = int((mask & ~dropped).sum())
                    if cells:
                        drops.append({"iteration": t, "at": tuple(float(c) for c in view.xy(v)),
                                      "cells": cells})
                        dropped |= mask
                        grew = True
                if grew:  # else the view would come out the same
                    view = build_view(amap.state, dropped, radius_cells, truth.origin, res, cfg.min_unknown_cells,
                                      here, space=(view.free, view.reach))
            if not view.goals.any():
                status, reason = _end(cov, cfg.coverage, "no unknown cell is next to a cell the robots can reach")
                break
            outcome = explorer.plan(view, pos, t)
            cycle_seconds.append(time.perf_counter() - t0)
            if not outcome.routes:
                status, reason = _end(cov, cfg.coverage, "the robots can reach no goal cell")
                break
            for r in range(n):
                routes[r] = outcome.routes.get(r, Route(points=[(pos[r, 0], pos[r, 1])]))
                if explorer.name == "frontier" and routes[r].done and routes[r].goal is not None:
                    robot_arrivals.append(routes[r].goal)
            planned = outcome.planned
            events.extend(outcome.events)
            cycles.append({"iteration": t, "trigger": trigger, "classes": outcome.classes, "expanded": outcome.expanded,
                           "groups": _groups_of(explorer)})
            snapshots.append(Frame(t, amap.state.copy(), pos.copy(), [list(p) for p in planned]))
            changed_since = 0
            last_plan = t
        explorer.advance(cfg.speed)
        bumped = False
        for r in range(n):
            rt = routes[r]
            was_done = rt.done
            old = pos[r].copy()
            rt.advance(cfg.speed)
            x, y = rt.points[0]
            cell = (int(math.floor((y - oy) / res)), int(math.floor((x - ox) / res)))
            if not truth_clear[cell]:
                # Never into a true obstacle: the move is refused (a bumper), and re-planned.
                blocked_moves += 1
                rt.points = [(old[0], old[1])]
                rt.cells = []
                bumped = True
                continue
            if x != old[0] or y != old[1]:
                heading[r] = math.atan2(y - old[1], x - old[0])
            pos[r] = (x, y)
            if rt.done and not was_done and rt.goal is not None and explorer.name == "frontier":
                robot_arrivals.append(rt.goal)
        t += 1
        changed_since += scan_all()
        poses.append(np.column_stack([pos, heading]))
        if cfg.frame_every and t % cfg.frame_every == 0:
            frames.append(Frame(t, amap.state.copy(), pos.copy(), []))
    view = build_view(amap.state, np.zeros_like(dropped), radius_cells, truth.origin, res)
    return SimRecord(status=status, reason=reason, iterations=t, poses=np.asarray(poses), coverage=coverage,
                     state=amap.state.copy(), logodds=amap.logodds.copy(), cycles=cycles,
                     cycle_seconds=cycle_seconds, events=events, dropped=drops, dropped_mask=dropped,
                     planned=planned, snapshots=snapshots, frames=frames, scans=scans,
                     goal_free_end=view.goals, blocked_moves=blocked_moves)


def _end(cov: float, wanted: float, why: str) -> tuple[str, str]:
    if cov >= wanted:
        return "complete", f"{cov:.4f} of the reachable cells known; {why}"
    return "stalled", f"{why}; {cov:.4f} of the reachable cells known"


def _groups_of(explorer: Explorer) -> list[list[int]]:
    groups = getattr(explorer, "groups", None)
    return [list(g.members) for g in groups] if groups is not None else []


def _drop_failed(view: View, arrivals: list[int], radius_cells: float):
    """Unknown cells beside a goal a robot reached that is still a goal: the laser saw into
    them but the robot cannot get closer. Returns [(vertex, cells to drop)] or None."""
    out = []
    if not arrivals:
        return None
    ny, nx = view.state.shape
    reach = radius_cells + 3.0  # every unknown cell beside a frontier cell within reach of v
    k = int(np.ceil(reach))
    for v in sorted(set(arrivals)):
        if v < 0 or view.goal_comp.ravel()[v] < 0:
            continue
        r0, c0 = divmod(int(v), nx)
        r_lo, r_hi, c_lo, c_hi = max(0, r0 - k), min(ny, r0 + k + 1), max(0, c0 - k), min(nx, c0 + k + 1)
        rr, cc = np.mgrid[r_lo:r_hi, c_lo:c_hi]
        near = np.zeros(view.state.shape, dtype=bool)
        near[r_lo:r_hi, c_lo:c_hi] = (((rr - r0) ** 2 + (cc - c0) ** 2 <= reach ** 2)
                                      & (view.state[r_lo:r_hi, c_lo:c_hi] == UNKNOWN))
        out.append((int(v), near))
    return out or None
