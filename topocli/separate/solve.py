"""The library call behind `topocli separate`: build the problem, run a planner, assemble the
paths, pull the final cable tight, verify, and return a ``SeparateResult``."""

from __future__ import annotations

import time

import numpy as np

from topocli.separate.conditions import final_cable_word, separates
from topocli.separate.decoupled import plan_decoupled
from topocli.separate.joint import plan_joint
from topocli.separate.models import (
    CableResult,
    PairTried,
    ReferencePointInfo,
    RobotPlan,
    SearchStat,
    SeparateRequest,
    SeparateResult,
    SeparateStats,
    SeparateVerification,
)
from topocli.separate.problem import LEFT, SIDE_NAMES, Problem, build_problem
from topocli.separate.sequential import DEFAULT_MAX_WORDS, plan_sequential
from topocli.separate.tighten import tighten
from topocli.separate.verify import check_loop
from topocli.search.classes import path_geometry
from topocli.topology.homotopy import format_word, hurewicz, reduce_word
from topocli.world.geometry import obstacle_shape
from topocli.world.model import World

# Budgets that keep the peak memory under about 1.5 GiB (roughly 0.4 KiB per expanded state,
# two searches at once for the decoupled planner).
DEFAULT_MAX_STATES = {"joint": 3_000_000, "decoupled": 1_000_000, "sequential": 500_000}


def _polyline(problem: Problem, robot: int, vertices: list[int]) -> np.ndarray:
    return path_geometry(problem.graph, vertices, problem.starts[robot])


def _length(pts: np.ndarray) -> float:
    return float(np.sum(np.hypot(*np.diff(pts, axis=0).T))) if len(pts) > 1 else 0.0


def _no_plan(world: World, req: SeparateRequest, problem: Problem, seconds: float, notes: list[str]) -> SeparateResult:
    return SeparateResult(status="infeasible", world=world.name, planner=req.planner, cost_order=req.cost_order,
                          enclose=req.enclose, ray_direction=world.ray_direction, initial_cable=problem.cable,
                          reference_points=[ReferencePointInfo(object=ob.id, kind=ob.kind or "",
                                                               point=(float(p[0]), float(p[1])))
                                            for ob, p in zip(world.obstacles, problem.rays.points)],
                          stats=SeparateStats(seconds=seconds, searches=[], states_expanded=0),
                          verification=SeparateVerification.no_plan(),
                          notes=list(problem.notes) + notes)


def solve(world: World, req: SeparateRequest) -> SeparateResult:
    """Plan two robot paths that carry the cable into a separating configuration.

    Parameters
    ----------
    world
        Red and blue objects, two robots with starts, the initial cable (robot 1 to robot 2).
    req
        Planner and options.

    Raises
    ------
    InputError
        Bad input (see ``build_problem``).
    """
    t0 = time.perf_counter()
    problem = build_problem(world, req.enclose, req.resolution)
    budget = req.max_states or DEFAULT_MAX_STATES[req.planner]
    if not problem.targets:
        return _no_plan(world, req, problem, time.perf_counter() - t0, [
            "no separating configuration exists at this resolution: objects "
            + "; ".join(", ".join(g) for g in problem.joined)
            + " are joined by blocked cells, so the cable cannot be pulled between them"
            + " (a finer --resolution or a smaller robot radius may open a gap)"])
    searches: list[SearchStat] = []
    pairs_checked = 0
    classes_found: list[int] = []
    tried: list[PairTried] = []
    worker_peaks: list[float] = []
    cell_counts = None
    notes = list(problem.notes)
    truncated = False
    words_truncated = False
    words: tuple[tuple[int, ...], tuple[int, ...]] | None = None
    cells: tuple[list[int], list[int]] | None = None
    final_word: tuple[int, ...] | None = None
    if req.planner == "joint":
        out = plan_joint(problem, budget, req.joint_heuristic, req.joint_reduce_order)
        searches.append(SearchStat(name="joint", expanded=out.stats.expanded, truncated=out.stats.truncated,
                                   exhausted=out.stats.exhausted))
        truncated = out.stats.truncated
        cell_counts = [out.cell_counts]
        if out.paths is not None:
            cells = out.paths
            final_word = out.cable_word
        if req.cost_order == "max":
            notes.append("the joint planner minimises the sum of the path lengths (section 6.4.1); "
                         "--cost-order max applies to the decoupled and sequential planners")
    elif req.planner == "decoupled":
        out = plan_decoupled(problem, req.cost_order, budget, req.workers)
        for k, st in enumerate(out.stats):
            searches.append(SearchStat(name=f"robot {k + 1}", expanded=st.expanded, truncated=st.truncated,
                                       exhausted=st.exhausted))
        truncated = out.truncated
        pairs_checked = out.pairs_checked
        classes_found = [len(b) for b in out.bookmarks]
        cell_counts = out.cell_counts
        worker_peaks = out.worker_peak_mib
        if out.best is not None:
            cells = (out.best.b1.vertices, out.best.b2.vertices)
            words = (out.best.b1.word, out.best.b2.word)
    else:
        out = plan_sequential(problem, req.cost_order, budget, max_words=req.max_words or DEFAULT_MAX_WORDS)
        counts = {0: 0, 1: 0}
        for robot, word, exp, real in out.searches:
            counts[robot] += exp
            searches.append(SearchStat(name=f"robot {robot + 1} class {format_word(word)}", expanded=exp))
        truncated = out.truncated
        pairs_checked = out.pairs_formed
        classes_found = list(out.classes_enumerated)
        for t in out.trials[:500]:
            tried.append(PairTried(h1=format_word(t.words[0]), h2=format_word(t.words[1]), bound1=t.bounds[0],
                                   bound2=t.bounds[1], exact1=t.exact[0], exact2=t.exact[1]))
        if out.best is not None:
            r1, r2 = out.best
            cells = (r1.bookmark.vertices, r2.bookmark.vertices)  # type: ignore[union-attr]
            words = (r1.word, r2.word)
        notes.append("sequential planner: robot words with no ray twice (section 6.4.3)")
        if out.words_budget_hit:
            notes.append(f"the word enumeration stopped at its budget of {req.max_words or DEFAULT_MAX_WORDS:,} "
                         "prefixes (--max-words): optimality is not proven"
                         + ("" if out.best else " and no pair was resolved; --planner decoupled may do better"))
            words_truncated = True
    elapsed = time.perf_counter() - t0
    stats = SeparateStats(seconds=elapsed, searches=searches, states_expanded=sum(s.expanded for s in searches),
                          pairs_checked=pairs_checked, classes_found=classes_found, pairs_tried=tried,
                          worker_peak_mib=worker_peaks)
    rays = problem.rays
    refs = [ReferencePointInfo(object=ob.id, kind=ob.kind or "", point=(float(p[0]), float(p[1])))
            for ob, p in zip(world.obstacles, rays.points)]
    occ = problem.graph.occupancy
    grid = {"resolution": occ.resolution, "nx": problem.graph.nx, "ny": problem.graph.ny,
            "connectivity": problem.graph.connectivity, "robot_radius": problem.radius}
    base = dict(world=world.name, planner=req.planner, cost_order=req.cost_order, enclose=req.enclose, grid=grid,
                ray_direction=world.ray_direction, reference_points=refs, initial_cable=problem.cable)
    if truncated and not words_truncated:
        notes.append(f"a search stopped at its budget of {budget} states (--max-states)")
    if cells is None:
        notes.append("no separating configuration found within the limits")
        # No plan: the budget ended a search (truncated), or none exists within the limits.
        res = SeparateResult(status="truncated" if truncated else "infeasible", stats=stats, notes=notes,
                             verification=SeparateVerification.no_plan(), **base)
        res._cell_counts = cell_counts
        res._grid_shape = (problem.graph.ny, problem.graph.nx)
        return res.finalize()

    paths = [_polyline(problem, k, cells[k]) for k in range(2)]
    costs = [_length(p) for p in paths]
    hs = [reduce_word(rays.polyline_letters(p)) for p in paths]
    if words is not None:
        final_word = final_cable_word(problem.cable_word, words[0], words[1])
        if tuple(hs[0]) != tuple(words[0]) or tuple(hs[1]) != tuple(words[1]):
            notes.append("a path's geometric word differs from its search word (reported as a verification problem)")
    assert final_word is not None
    v1, v2 = cells[0][-1], cells[1][-1]
    s1, s2 = problem.side_of[v1], problem.side_of[v2]
    H = hurewicz(final_word, problem.n)
    H_closed = tuple(a + b for a, b in zip(H, problem.arc_H(v1, v2)))
    colour = separates(H_closed, problem.kinds, problem.enclose)
    enclosed = [ob.id for ob, x in zip(world.obstacles, H_closed) if x != 0]
    arc = problem.arc_points(tuple(paths[0][-1]), tuple(paths[1][-1]), s1, s2)
    loose = np.vstack([paths[0][::-1], np.asarray(problem.cable)[1:], paths[1][1:]])
    shapes = [obstacle_shape(ob) for ob in world.obstacles]
    tight = tighten(loose, rays, shapes)
    edge = problem.edge_x
    ver = check_loop(world, rays, np.asarray(problem.cable), paths[0], paths[1], arc, problem.enclose,
                     reported_enclosed=enclosed, reported_H_closed=H_closed, reported_h=final_word,
                     tightened=tight, radius=problem.radius, goal_x=(edge[LEFT], edge[3 - LEFT]))
    total = costs[0] + costs[1] if req.cost_order == "sum" or req.planner == "joint" else max(costs)
    status = "feasible" if truncated else "optimal"
    if req.planner == "sequential":
        notes.append("optimal over robot classes whose words use no ray twice")
    robots = [RobotPlan(id=world.robots[k].id, path=[(float(x), float(y)) for x, y in paths[k]], cost=costs[k],
                        goal_edge=SIDE_NAMES[problem.side_of[cells[k][-1]]],  # type: ignore[arg-type]
                        h=list(hs[k]), h_text=format_word(hs[k])) for k in range(2)]
    cable = CableResult(h=list(final_word), h_text=format_word(final_word), H=list(H), H_closed=list(H_closed),
                        initial_h=list(problem.cable_word), initial_H=list(problem.cable_H),
                        polyline=[(float(x), float(y)) for x, y in tight], length=_length(tight),
                        loose_length=_length(loose))
    if not ver.passed:
        notes.append("VERIFICATION FAILED: " + "; ".join(ver.problems))
    res = SeparateResult(status=status, cost=total, robots=robots, enclosed=enclosed, enclosed_colour=colour,
                         cable=cable, stats=stats, verification=ver, notes=notes, **base)
    res._cell_counts = cell_counts
    res._grid_shape = (problem.graph.ny, problem.graph.nx)
    return res.finalize()
