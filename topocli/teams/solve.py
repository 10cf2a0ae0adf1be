"""`solve(world, request)`: sequential manipulation of many objects by several cable-robot teams
(thesis 6.6). Each round every team with objects in its workspace (6.6.1) plans on its coarse
grid (Fig. 6.20): the k cheapest classes of each robot's path from s to g_l and g_r, then the pair
maximising eq. 6.6.2; the enclosed objects are pulled to the basket of their colour (``transport``).
Rounds repeat until no object is left or no team can take one (the rest are reported with why);
``verify`` then checks the outcome with code of its own."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from shapely.geometry import Point, Polygon

from topocli.teams.frame import SIDES, Frame, side_of
from topocli.teams.models import (SCHEMA, LeftObject, ObjectOutcome, RoundRecord, TeamOutcome, TeamsRequest,
                                  TransportDynamics,
                                  TeamsResult, TeamsStats, Totals)
from topocli.teams.plan import Plan, Scene, plan_in
from topocli.teams.transport import basket_slots, delta_to, mouth, polyline_length, transport_paths
from topocli.teams.validate import check_teams_world
from topocli.teams.verify import verify_teams
from topocli.teams.windows import windows_for
from topocli.teams.workspace import TeamSpec, objects_box, owners, team_workspaces
from topocli.world.model import World


#: Edge objects whose windows a team tries per round when its whole workspace admits no plan.
WINDOW_TARGETS = 4
#: With --dynamics: rounds in a row whose simulated transports bring nothing into a basket after
#: which the run stops (status stalled; a transport the dynamics cannot carry would repeat).
IDLE_ROUNDS = 3
#: With --dynamics: transports that left a disk they enclosed outside the field and in no basket
#: after which no workspace reaches it (it is left; see ``solve``).
STRAND_AFTER = 2


def _pts(a: np.ndarray) -> list[tuple[float, float]]:
    return [(round(float(x), 9) + 0.0, round(float(y), 9) + 0.0) for x, y in np.asarray(a).reshape(-1, 2)]


def _plan_team(rect_f: tuple[float, float, float, float], scene: Scene, req: TeamsRequest, stats: TeamsStats,
               targets: int) -> tuple[Plan | None, dict[int, str]]:
    """The team's plan for this round: eq. 6.6.2's best over its whole workspace; failing that,
    the best (eq. 6.6.2, then the order tried) over the edge windows of its first ``targets``
    objects nearest the base edge. Also, per owned object (remaining index) not taken, why."""
    def run(rect, window=False):
        out = plan_in(rect, scene, req.classes, window)
        stats.states_expanded += out.expanded
        stats.classes_found += out.classes
        stats.pairs_evaluated += out.evaluated
        return out

    whole = run(rect_f)
    if whole.plan is not None:
        return whole.plan, {}
    in_windows: dict[int, list[str]] = {}
    best: Plan | None = None
    for w in windows_for(scene.owned, rect_f, scene.centres, scene.radii, req.clearance, req.margin, targets):
        out = run(w.rect, True)
        if out.plan is not None:
            if best is None or out.plan.choice.efficiency > best.choice.efficiency + 1e-12:
                best = out.plan
        elif w.target in out.why and out.why[w.target] not in in_windows.setdefault(w.target, []):
            in_windows[w.target].append(out.why[w.target])
    if best is not None:
        return best, {}
    why = dict(whole.why)
    for j, texts in in_windows.items():
        why[j] = f"{why[j]}; in its edge windows: {'; '.join(texts)}" if j in why else f"in its edge windows: {'; '.join(texts)}"
    return None, why


def _simulate(world: World, rec: RoundRecord, side: str, pos: np.ndarray, radii: np.ndarray,
              where: list[str | None], lost: list[int], req: TeamsRequest, stats: TeamsStats) -> None:
    """Carry out ``rec``'s transport in the LCP cable dynamics (``dynamics_check``) from where the
    objects are now (``pos``, world): the objects in the field and those already in the
    destination basket take part. Updates ``pos`` (rounded as plan.json, so ``verify`` replays
    the same positions), ``where`` (the basket holding each simulated object's centre, or None)
    and ``lost`` (objects pushed out of the world's workspace), and writes the outcome into
    ``rec.dynamics``."""
    # Imported here: the dynamics load compiled kernels, which a run without --dynamics never needs.
    from topocli.teams.dynamics_check import simulate_transport

    c0 = time.process_time()
    obs = world.obstacles
    take = [i for i in range(len(obs)) if i not in lost and where[i] in (None, rec.basket)]
    out = simulate_transport(rec, side, [obs[i].id for i in take], pos[take], radii[take],
                             next(b.polygon for b in world.baskets if b.id == rec.basket), speed=req.speed)
    index = {obs[i].id: i for i in take}
    held = {obs[i].id for i in take if where[i] is not None}  # already in the basket: packed tighter, not nudged
    polys = [(b.id, Polygon(b.polygon)) for b in world.baskets]
    ws = world.workspace
    delivered, positions, gone = {}, {}, []
    for oid, c in zip(out["ids"], out["final"]):
        i = index[oid]
        p = np.array([round(float(c[0]), 9) + 0.0, round(float(c[1]), 9) + 0.0])
        if np.array_equal(p, pos[i]):
            continue
        pos[i] = p
        positions[oid] = (float(p[0]), float(p[1]))
        before = where[i]
        where[i] = next((bid for bid, poly in polys if poly.contains(Point(p))), None)
        if where[i] is not None and before is None:
            delivered[oid] = where[i]
        if where[i] is None and not (ws.xmin <= p[0] <= ws.xmax and ws.ymin <= p[1] <= ws.ymax):
            lost.append(i)
            gone.append(oid)
    rec.dynamics = TransportDynamics(simulated=round(float(out["simulated"]), 3), finished=bool(out["finished"]),
                                     carried_out=sorted(out["carried_ids"]),
                                     others_moved=sorted(set(out["others_moved"]) - held),
                                     delivered=dict(sorted(delivered.items())), positions=dict(sorted(positions.items())),
                                     lost=sorted(gone))
    stats.dynamics_cpu_seconds += time.process_time() - c0


def _outside(points: np.ndarray, rect: tuple[float, float, float, float]) -> np.ndarray:
    """Which ``points`` lie outside the box ``rect``."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return ~((p[:, 0] >= rect[0]) & (p[:, 0] <= rect[2]) & (p[:, 1] >= rect[1]) & (p[:, 1] <= rect[3]))


def team_specs(world: World, centres: np.ndarray, radii: np.ndarray, margin: float) -> list[TeamSpec]:
    """Each team's frame (from the side of the objects' box its baskets lie beyond) and order."""
    baskets = {b.id: b for b in world.baskets}
    box = objects_box(centres, radii, margin) if len(centres) else (0.0, 0.0, 1.0, 1.0)
    specs = []
    for t in world.teams:
        pts = np.array([p for bid in t.baskets for p in baskets[bid].polygon], dtype=float)
        mid = pts.mean(axis=0)
        frame = Frame(SIDES[side_of((float(mid[0]), float(mid[1])), box)])
        specs.append(TeamSpec(id=t.id, frame=frame, cable_length=t.cable_length,
                              basket_x=float(frame.to_frame(mid)[0])))
    return specs


def solve(world: World, request: TeamsRequest | None = None,
          progress: Callable[[int, int, int], None] | None = None) -> TeamsResult:
    """Plan and carry out the sequential manipulation of every object of ``world``.

    Parameters
    ----------
    world
        A world with red/blue disk objects, ``baskets`` and ``teams``.
    request
        Options (margin delta, classes per robot, speed, clearance, round budget).
    progress
        ``progress(round, delivered, total)`` after every round (the CLI's progress line).

    Returns
    -------
    TeamsResult
        Status ``complete`` (every object in a basket of its colour), ``stalled`` (some left, with
        reasons) or ``truncated`` (round budget); verified by ``verify.verify_teams``.
    """
    req = request or TeamsRequest()
    check_teams_world(world, req.margin)
    obs = list(world.obstacles)
    n = len(obs)
    centres = np.array([ob.center for ob in obs], dtype=float).reshape(-1, 2)
    radii = np.array([ob.radius for ob in obs], dtype=float)
    kinds = [str(ob.kind) for ob in obs]
    specs = team_specs(world, centres, radii, req.margin)
    baskets = {b.id: b for b in world.baskets}
    slots = {bid: basket_slots(baskets[bid].polygon, float(radii.max()) if n else 0.5, specs[k].frame)
             for k, t in enumerate(world.teams) for bid in t.baskets}
    used = {bid: 0 for bid in slots}
    # With --dynamics the rounds plan from where the simulated transports left every object
    # (closed loop); without, the objects stay where they are until carried.
    pos = centres.copy()
    lost: list[int] = []
    # With --dynamics a transport may leave a disk it enclosed outside the field (between it and the
    # baskets, beside a basket). Such a disk is planned again, but once STRAND_AFTER transports
    # have left it outside, no workspace reaches it any more (a team whose workspace grew to such
    # a disk beside its basket pulled it on, round after round, out of the world on 196/8), and it
    # is left, with why.
    field = objects_box(centres, radii, req.margin) if n else (0.0, 0.0, 0.0, 0.0)
    outside_after = np.zeros(n, dtype=int)
    # Nor does a workspace reach a disk outside the field past a basket's mouth line (less a disk
    # and the margin, in the basket's team's frame): beside or between the baskets its base edge
    # would lie inside them (100/4 seed 3: a blue pushed out of its basket's side, and the team
    # then pulled the disks of its red basket out of its far side).
    reach = float(radii.max()) + req.margin if n else 0.0
    mouth_lines = [(specs[k].frame,
                    float(specs[k].frame.to_frame(np.asarray(baskets[bid].polygon, dtype=float))[:, 1].max()) + reach)
                   for k, t in enumerate(world.teams) for bid in t.baskets]

    def past_mouths(points: np.ndarray) -> np.ndarray:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        out = np.zeros(len(p), dtype=bool)
        for fr, line in mouth_lines:
            out |= fr.to_frame(p)[:, 1] < line
        return out

    idle = 0
    # A workspace narrower than this holds no disk with room for the cable on both sides.
    min_side = 2.0 * (float(radii.max()) + req.clearance + req.margin) if n else 0.0
    final = centres.copy()
    where: list[str | None] = [None] * n
    robots = [np.array(t.robots, dtype=float) for t in world.teams]
    history: list[list[RoundRecord]] = [[] for _ in world.teams]
    stats = TeamsStats()
    sim_time = 0.0
    stop_reason = "done"
    last_owner = np.full(n, -1)
    last_why: dict[int, str] = {}
    rounds = 0
    for rnd in range(1, req.max_rounds + 2):
        rem = np.array([i for i in range(n) if where[i] is None and i not in lost], dtype=int)
        if len(rem) == 0:
            break
        if rnd > req.max_rounds:
            stop_reason = "rounds"
            break
        if idle >= IDLE_ROUNDS:
            stop_reason = "idle"
            break
        t0, c0 = time.perf_counter(), time.process_time()
        order = [(rnd - 1 + j) % len(specs) for j in range(len(specs))]
        stranded = _outside(pos[rem], field) & ((outside_after[rem] >= STRAND_AFTER) | past_mouths(pos[rem]))
        boxes = team_workspaces(pos[rem[~stranded]], radii[rem[~stranded]], specs, req.margin, order, min_side)
        own = owners(pos[rem], boxes)
        own[stranded] = -1
        last_owner[:] = -1
        last_owner[rem] = own
        plans: list = []
        # Every team tries its workspace and the windows of its first WINDOW_TARGETS edge objects;
        # a round in which no team found a plan is tried again with the windows of every object
        # (this also gives each object left its own reason), and then, with a sweep margin, with
        # none (the exact pull test: with --dynamics a disk the pull may brush is then nudged,
        # and the next round plans from where it went; two disks of different colours lying
        # within the margin of each other are otherwise never taken).
        margin = req.effective_sweep_margin()
        attempts = [(WINDOW_TARGETS, margin), (len(rem), margin)] + ([(len(rem), 0.0)] if margin > 0 else [])
        for targets, sweep_margin in attempts:
            last_why = {}
            for k, (t, spec, rect) in enumerate(zip(world.teams, specs, boxes)):
                if rect is None or not (own == k).any():
                    continue
                fr = spec.frame
                rect_f = fr.rect_to_frame(rect)
                delta = {"red": delta_to(rect, baskets[t.baskets[0]].polygon),
                         "blue": delta_to(rect, baskets[t.baskets[1]].polygon)}
                scene = Scene(centres=fr.to_frame(pos[rem]), radii=radii[rem], kinds=[kinds[i] for i in rem],
                              ids=[obs[i].id for i in rem],
                              owned=np.flatnonzero(own == k), cable_length=t.cable_length, clearance=req.clearance,
                              delta=delta, sweep_margin=sweep_margin,
                              capacity={c: len(slots[bid]) - used[bid] for c, bid in zip(("red", "blue"), t.baskets)})
                plan, why = _plan_team(rect_f, scene, req, stats, targets)
                for j, text in why.items():
                    last_why[int(rem[j])] = f"in team {t.id!r}'s workspace, but {text}"
                if plan is None:
                    continue
                plans.append((k, rect, plan, [int(rem[j]) for j in plan.objects], delta[plan.choice.colour]))
            if plans:
                break
        stats.round_planning_seconds.append(time.perf_counter() - t0)
        stats.round_planning_cpu_seconds.append(time.process_time() - c0)
        if not plans:
            stop_reason = "stuck"
            break
        rounds = rnd
        longest = 0.0
        moved_in = 0
        for k, rect, plan, objs, delta in plans:
            grid, pl, pr, choice, cable = plan.grid, plan.left, plan.right, plan.choice, plan.cable
            t = world.teams[k]
            fr = specs[k].frame
            bid = t.baskets[0] if choice.colour == "red" else t.baskets[1]
            lf, rf = grid.centres(pl.cells), grid.centres(pr.cells)
            rect_f = fr.rect_to_frame(rect)
            # To s by the point below it on the workspace's bottom edge (outside every object's box).
            via = fr.to_world(np.array([[lf[0][0], rect_f[1]], lf[0]]))
            transit = [np.vstack([robots[k][0], via]), np.vstack([robots[k][1], via])]
            m_l, m_r, _ = mouth(baskets[bid].polygon, fr)
            tl, tr = transport_paths(lf[-1], rf[-1], rect_f[1], m_l, m_r)
            if not req.dynamics:
                for i in objs:
                    final[i] = slots[bid][used[bid]]
                    used[bid] += 1
                    where[i] = bid
            lens = [polyline_length(p) for p in transit], [pl.cost, pr.cost], [polyline_length(tl), polyline_length(tr)]
            t_round = sum(max(pair) for pair in lens) / req.speed
            longest = max(longest, t_round)
            robots[k] = fr.to_world(np.array([m_l, m_r]))
            history[k].append(RoundRecord(
                round=rnd, workspace=tuple(round(v, 9) + 0.0 for v in rect),
                window=None if plan.rect == rect_f else tuple(round(v, 9) + 0.0 for v in fr.rect_to_world(plan.rect)),
                colour=choice.colour, basket=bid,
                enclosed=[obs[i].id for i in objs], cost_left=round(pl.cost, 9), cost_right=round(pr.cost, 9),
                delta=round(delta, 9), efficiency=round(choice.efficiency, 9), left_path=_pts(fr.to_world(lf)),
                right_path=_pts(fr.to_world(rf)), cable=_pts(fr.to_world(cable)), transit=[_pts(p) for p in transit],
                transport=[_pts(fr.to_world(tl)), _pts(fr.to_world(tr))],
                path_length=round(sum(sum(pair) for pair in lens), 9), time=round(t_round, 9)))
            if req.dynamics:
                before = sum(w is not None for w in where)
                _simulate(world, history[k][-1], next(s for s, v in SIDES.items() if v == fr.turns), pos, radii,
                          where, lost, req, stats)
                for bid in used:
                    used[bid] = sum(w == bid for w in where)
                for i in objs:
                    if where[i] is None and _outside(pos[i:i + 1], field)[0]:
                        outside_after[i] += 1
                moved_in += sum(w is not None for w in where) - before
        sim_time += longest
        if req.dynamics:
            idle = 0 if moved_in > 0 else idle + 1
        if progress is not None:
            progress(rnd, sum(w is not None for w in where), n)
    stats.max_round_planning_seconds = max(stats.round_planning_seconds, default=0.0)
    left_objs = []
    for i in range(n):
        if where[i] is not None:
            continue
        if stop_reason == "rounds":
            why = f"the round budget ({req.max_rounds}, --max-rounds) ran out"
        elif i in lost:
            why = "a simulated transport pushed it out of the world's workspace"
        elif _outside(pos[i:i + 1], field)[0] and past_mouths(pos[i:i + 1])[0]:
            why = (f"a simulated transport left it at ({pos[i, 0]:.2f}, {pos[i, 1]:.2f}), outside the field (the "
                   "objects' first box grown by --margin), in no basket and past a basket's mouth line (less a disk "
                   "and the margin), where no team's workspace reaches")
        elif outside_after[i] >= STRAND_AFTER and _outside(pos[i:i + 1], field)[0]:
            why = (f"{outside_after[i]} simulated transports left it outside the field (the objects' first box "
                   f"grown by --margin) and in no basket, last at ({pos[i, 0]:.2f}, {pos[i, 1]:.2f}), where no "
                   "team's workspace reaches any more")
        elif stop_reason == "idle":
            why = f"the simulated transports of {IDLE_ROUNDS} rounds in a row brought no object into a basket"
        elif last_owner[i] < 0:
            why = "in no team's workspace (6.6.1) when no team could take an object any more"
        else:
            why = last_why.get(i, "no plan took it in the last round")
        left_objs.append(LeftObject(id=obs[i].id, kind=kinds[i], reason=why))
    kind_of = {ob.id: str(ob.kind) for ob in obs}
    teams_out = []
    for k, t in enumerate(world.teams):
        hist = history[k]
        # What the round's transport put into the baskets: the plan (kinematic), or the dynamics.
        into = [(oid, r.basket) for r in hist for oid in r.enclosed] if not req.dynamics else \
            [(oid, bid) for r in hist for oid, bid in r.dynamics.delivered.items()]
        delivered = {bid: sum(1 for _, b in into if b == bid) for bid in t.baskets}
        wrong = sum(1 for oid, b in into if baskets[b].kind != kind_of[oid])
        teams_out.append(TeamOutcome(
            id=t.id, side=next(s for s, v in SIDES.items() if v == specs[k].frame.turns), rounds=len(hist),
            delivered=delivered, wrong_colour=wrong, path_length=round(sum(r.path_length for r in hist), 9),
            time=round(sum(r.time for r in hist), 9), history=hist))
    if req.dynamics:
        final = pos
    objects = [ObjectOutcome(id=obs[i].id, kind=kinds[i], final=(round(float(final[i, 0]), 9) + 0.0,
                                                                  round(float(final[i, 1]), 9) + 0.0),
                             basket=where[i]) for i in range(n)]
    totals = Totals(objects=n, delivered=sum(w is not None for w in where), left=len(left_objs),
                    wrong_colour=sum(t.wrong_colour for t in teams_out), rounds=rounds,
                    simulated_time=round(sim_time, 9), path_length=round(sum(t.path_length for t in teams_out), 9))
    status = "complete" if not left_objs else ("truncated" if stop_reason == "rounds" else "stalled")
    if req.dynamics:
        stats.transport_model = "dynamics"
        notes = ["transport in the LCP cable dynamics (docs/DESIGN.md, separate --teams --dynamics): every round "
                 "plans from where the simulated transports left the objects; final positions are simulated"]
    else:
        notes = ["transport is kinematic (docs/DESIGN.md, separate --teams): the enclosed disks are carried with "
                 "the cable and packed into the basket; contacts during transport are not integrated"]
    if left_objs:
        notes.append(f"{len(left_objs)} object(s) left: see 'left'")
    result = TeamsResult(schema=SCHEMA, status=status, notes=notes, world=world.name, objects=objects,
                         teams=teams_out, totals=totals, left=left_objs, stats=stats,
                         verification=verify_teams(world, objects, teams_out, left_objs))
    return result.finalize()  # type: ignore[return-value]
