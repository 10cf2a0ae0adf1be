"""`solve(world, request)`: set up the team, the truth and the known region, run the chosen
strategies on identical inputs, verify each run, and build the result."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from topocli.errors import InputError
from topocli.explore.frontier import FrontierExplorer, FrontierParams
from topocli.explore.model import (Cycle, Dropped, ExploreRequest, ExploreResult, Remaining, RobotTrack,
                                   StrategyResult)
from topocli.explore.occupancy import FREE, UNKNOWN, MapModel
from topocli.explore.sensor import Laser
from topocli.explore.simulate import SimConfig, SimRecord, Truth, reachable_cells, simulate
from topocli.explore.space import EIGHT, clear_of, planning_radius
from topocli.explore.topological import TopologicalExplorer, TopoParams
from topocli.explore.verify import verify_run
from topocli.result import Check, Verification
from topocli.world.grid import occupancy_grid
from topocli.world.model import World


@dataclass
class Team:
    ids: list[str]
    starts: np.ndarray
    radius: float


@dataclass
class ExploreRun:
    """The result and what the plots and extra files are drawn from."""

    result: ExploreResult | StrategyResult
    records: dict[str, SimRecord]
    truth: Truth
    team: Team
    known: np.ndarray
    world: World


def make_team(world: World, req: ExploreRequest, blocked: np.ndarray, origin, res: float) -> Team:
    """The world's robots, or ``--robots N`` on free cells next to ``--start``."""
    ws = world.workspace
    if req.robots is None and world.robots:
        robots = world.robots
        if any(r.start is None for r in robots):
            i = next(i for i, r in enumerate(robots) if r.start is None)
            raise InputError("robot has no start", field=f"robots.{i}.start", hint="give every robot a start")
        radii = {r.radius for r in robots}
        radius = max(radii) if max(radii) > 0 else req.radius
        starts = np.array([r.start for r in robots], dtype=float)
        ids = [r.id for r in robots]
        fields = [f"robots.{i}.start" for i in range(len(robots))]
    else:
        if req.start is None:
            start = world.robots[0].start if world.robots and world.robots[0].start else None
            if start is None:
                raise InputError("no start for the team", field="--start",
                                 hint="give --start X,Y (and --robots N), or robots in the world")
        else:
            start = req.start
        n = req.robots or 1
        radius = req.radius
        _check_start(world, start, blocked, origin, res, radius, "--start")
        starts = _cluster(start, n, blocked, origin, res, radius)
        ids = [f"r{i + 1}" for i in range(n)]
        fields = ["--start"] * n
    for p, f in zip(starts, fields):
        _check_start(world, (float(p[0]), float(p[1])), blocked, origin, res, radius, f)
    for i in range(len(starts)):
        for j in range(i):
            if math.dist(starts[i], starts[j]) < 2 * radius:
                raise InputError(f"robots {ids[j]!r} and {ids[i]!r} overlap (their starts are "
                                 f"{math.dist(starts[i], starts[j]):.3g} m apart, radius {radius:g} m)",
                                 field=fields[i], hint="place the robots at least two radii apart")
    del ws
    return Team(ids=ids, starts=starts, radius=radius)


def _check_start(world: World, p, blocked, origin, res, radius, field) -> None:
    if not world.workspace.contains(p):
        raise InputError(f"start {tuple(p)} is outside the workspace", field=field)
    row, col = int(math.floor((p[1] - origin[1]) / res)), int(math.floor((p[0] - origin[0]) / res))
    inside = 0 <= row < blocked.shape[0] and 0 <= col < blocked.shape[1]
    if not inside or not clear_of(blocked, radius / res)[row, col]:
        raise InputError(f"start {tuple(p)} is in an obstacle (or within the robot's radius {radius:g} m of one)",
                         field=field, hint="move the start into free space")
    margin = planning_radius(radius, res)
    if not clear_of(blocked, margin / res)[row, col]:
        raise InputError(f"start {tuple(p)} is within {margin:g} m (the robot's radius plus 0.75 of a "
                         f"{res:g} m cell) of an obstacle or the edge: the robot could not move from there",
                         field=field, hint="move the start, or use a finer --resolution")


def _cluster(start, n: int, blocked, origin, res, radius) -> np.ndarray:
    """n non-overlapping starts on free cells nearest ``start`` (the first is ``start``), each
    where the robot can move from (clear by the planning radius)."""
    clear = clear_of(blocked, planning_radius(radius, res) / res)
    rows, cols = np.nonzero(clear)
    xy = np.column_stack([origin[0] + (cols + 0.5) * res, origin[1] + (rows + 0.5) * res])
    order = np.lexsort((xy[:, 0], xy[:, 1], np.hypot(xy[:, 0] - start[0], xy[:, 1] - start[1])))
    out = [np.asarray(start, dtype=float)]
    for k in order:
        if len(out) >= n:
            break
        p = xy[k]
        if all(math.dist(p, q) >= 2 * radius + 1e-9 for q in out):
            out.append(p)
    if len(out) < n:
        raise InputError(f"no room for {n} robots near the start", field="--robots")
    return np.asarray(out)


def known_mask(shape, origin, res, polygon, radius: float | None, centre) -> np.ndarray:
    """Cells whose centre lies in the known region (outer ring, holes), or within ``radius``
    of ``centre``."""
    ny, nx = shape
    xs = origin[0] + (np.arange(nx) + 0.5) * res
    ys = origin[1] + (np.arange(ny) + 0.5) * res
    X, Y = np.meshgrid(xs, ys)
    mask = np.zeros(shape, dtype=bool)
    if polygon is not None:
        import shapely

        shell, holes = polygon
        mask |= shapely.contains_xy(shapely.Polygon(shell, holes), X, Y)
    if radius is not None:
        mask |= np.hypot(X - centre[0], Y - centre[1]) <= radius
    return mask


def solve(world: World, req: ExploreRequest, known_polygon=None,
          progress: Callable[[str, int, float], None] | None = None) -> ExploreRun:
    """Explore ``world`` with the requested strategies (see the module docstring)."""
    res = req.resolution or world.default_resolution()
    occ = occupancy_grid(world, res, 0.0)
    blocked, origin = occ.blocked, occ.origin
    team = make_team(world, req, blocked, origin, res)
    known = known_mask(blocked.shape, origin, res, known_polygon, req.known_radius, team.starts[0])
    if known_polygon is not None or req.known_radius is not None:
        for i, p in enumerate(team.starts):
            row, col = int((p[1] - origin[1]) // res), int((p[0] - origin[0]) // res)
            if not known[row, col]:
                raise InputError(f"the known region does not hold the start of robot {team.ids[i]!r} {tuple(p)}",
                                 field="explore.known" if known_polygon is not None else "--known-radius",
                                 hint="make the known region cover every start")
    starts_rc = [(int((p[1] - origin[1]) // res), int((p[0] - origin[0]) // res)) for p in team.starts]
    truth = Truth(blocked=blocked, origin=origin, resolution=res,
                  target=reachable_cells(blocked, starts_rc, team.radius, res))
    laser = Laser(range=req.range, fov=req.fov, beams=req.beams, range_noise=req.range_noise,
                  miss_rate=req.miss_rate)
    cfg = SimConfig(laser=laser, speed=req.speed, radius=team.radius, max_iterations=req.max_iterations,
                    coverage=req.coverage,
                    replan_cells=req.replan_cells or max(50, blocked.size // 100),
                    replan_interval=req.replan_interval, seed=req.seed, model=MapModel(),
                    frame_every=req.frame_every if req.animate else 0)
    names = ["topological", "frontier"] if req.strategy == "both" else [req.strategy]
    min_cells = (req.min_obstacle_area / (res * res)) if req.min_obstacle_area is not None else 4.0
    records: dict[str, SimRecord] = {}
    results: dict[str, StrategyResult] = {}
    for name in names:
        if name == "topological":
            explorer = TopologicalExplorer(len(team.starts), tuple(map(float, team.starts[0])), world.workspace,
                                           world.ray_direction, origin, res,
                                           TopoParams(c=req.c, R=req.R, D=req.D, min_obstacle_cells=min_cells,
                                                      max_classes=req.max_classes))
        else:
            explorer = FrontierExplorer(world.workspace, FrontierParams(
                min_frontier_size=req.min_frontier_size, potential_scale=req.potential_scale,
                gain_scale=req.gain_scale, sensor_range=req.range, coordinate=req.coordinate,
                shared_target=req.shared_frontier_target))
        cb = (lambda t, c, _n=name: progress(_n, t, c)) if progress else None
        rec = simulate(explorer, truth, team.starts, known, cfg, progress=cb)
        records[name] = rec
        results[name] = _strategy_result(name, world, rec, truth, team, known, laser, cfg, req)
    if len(names) == 1:
        result: ExploreResult | StrategyResult = results[names[0]]
    else:
        result = _both(results)
    return ExploreRun(result=result, records=records, truth=truth, team=team, known=known, world=world)


def _strategy_result(name, world, rec: SimRecord, truth: Truth, team: Team, known, laser: Laser, cfg: SimConfig,
                     req: ExploreRequest) -> StrategyResult:
    poses = rec.poses
    tracks = []
    dists = []
    for r, rid in enumerate(team.ids):
        pts = poses[:, r, :2]
        d = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0
        dists.append(d)
        tracks.append(RobotTrack(id=rid, radius=team.radius, path=[(float(x), float(y)) for x, y in pts],
                                 distance=d))
    checks = verify_run(rec, truth, known, laser, cfg.model, team.radius, cfg.speed, cfg.coverage,
                        world.workspace, dists)
    remaining = remaining_causes(rec.state, truth.target, rec.dropped_mask)
    notes = [rec.reason]
    if rec.blocked_moves:
        notes.append(f"{rec.blocked_moves} moves refused by the bumper (they would have entered a true obstacle)")
    notes.extend(world.notes)
    res = truth.resolution
    status = rec.status
    result = StrategyResult(
        status=status, strategy=name, world=world.name, iterations=rec.iterations,
        coverage=[(int(t), float(c)) for t, c in rec.coverage], reachable_cells=truth.n_target,
        robots=tracks, groups=rec.events,
        cycles=[Cycle(**c) for c in rec.cycles],
        dropped=[Dropped(**d) for d in rec.dropped],
        remaining=remaining,
        sensor={"range": laser.range, "fov": laser.fov, "beams": laser.beams, "range_noise": laser.range_noise,
                "miss_rate": laser.miss_rate},
        grid={"resolution": res, "nx": int(truth.blocked.shape[1]), "ny": int(truth.blocked.shape[0]),
              "origin": [float(truth.origin[0]), float(truth.origin[1])]},
        notes=notes, stats={"cycles": len(rec.cycles), "speed": cfg.speed, "robot_radius": team.radius,
                            "seed": cfg.seed, "replan_cells": cfg.replan_cells,
                            "replan_interval": cfg.replan_interval},
        verification=Verification.of(checks, method="replay of every recorded pose with an independent beam "
                                                    "sweep; exact clearances with scipy's k-d tree"))
    result.finalize()
    return result


def remaining_causes(state: np.ndarray, target: np.ndarray, dropped: np.ndarray) -> Remaining:
    """The reachable cells still unknown at the end, by cause: dropped after a failed approach;
    at a frontier (their unknown area borders known free cells: the laser saw up to it; at a
    stalled end no robot could reach a cell to look from); unseen (no known free cell beside
    their area)."""
    left = target & (state == UNKNOWN)
    rest = left & ~dropped
    labels, n = ndimage.label(rest, structure=EIGHT)
    seen_up_to = np.unique(labels[ndimage.binary_dilation(state == FREE, structure=EIGHT) & rest])
    closed = int(np.isin(labels, seen_up_to[seen_up_to > 0]).sum()) if n else 0
    n_left, n_dropped = int(left.sum()), int((left & dropped).sum())
    return Remaining(cells=n_left, dropped=n_dropped, at_frontier=closed, unseen=n_left - n_dropped - closed)


def _both(results: dict[str, StrategyResult]) -> ExploreResult:
    order = ["complete", "truncated", "stalled", "unverified"]
    status = max((r.status for r in results.values()), key=order.index)
    topo, front = results["topological"], results["frontier"]
    comparison = {
        "iterations": {k: r.iterations for k, r in results.items()},
        "status": {k: r.status for k, r in results.items()},
        "distance": {k: sum(t.distance for t in r.robots) for k, r in results.items()},
        "iterations_ratio_frontier_over_topological": (front.iterations / topo.iterations
                                                       if topo.iterations else None),
        "thesis_4_4_1": {"topological": 1045, "frontier": 2359},
    }
    checks = [Check(name=f"{k}.{c.name}", passed=c.passed, detail=c.detail)
              for k, r in results.items() for c in r.verification.checks]
    out = ExploreResult(status=status, strategies=results, comparison=comparison,
                        notes=["both strategies ran on identical inputs and seeds"],
                        stats={"strategies": list(results)}, verification=Verification.of(checks))
    out.finalize()
    return out
