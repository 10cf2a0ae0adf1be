"""Independent checks of a `separate --teams` result, from its coordinates alone (shapely and
``topocli.topology``; nothing of the planner's coarse grid, pair choice or transport is used).

Each round is replayed on the objects where they were then (kinematic transport: not yet
delivered, where they started; delivered, where they ended. With ``--dynamics``: where the
previous rounds' simulated transports left them, replayed from their records): the cable
-tau_l ⊔ tau_r is rebuilt from the two paths, its H-signature recomputed against every object's
ray, and the region it closes with the workspace's bottom edge tested point by point.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPoint, Point, Polygon, box
from shapely.ops import unary_union

from topocli.result import Check, Verification
from topocli.teams.models import LeftObject, ObjectOutcome, TeamOutcome
from topocli.topology.homology import h_signature_rays
from topocli.topology.rays import RaySet
from topocli.world.model import World

#: The reference rays' direction (away from the baskets) of a team on each side.
UP = {"bottom": (0.0, 1.0), "right": (-1.0, 0.0), "top": (0.0, -1.0), "left": (1.0, 0.0)}
TOL = 1e-6
#: Overlap allowed between final disks that the LCP dynamics placed (``--simulate``'s penetration bound).
SIM_OVERLAP = 0.02


def _check(name: str, problems: list[str], ok_detail: str) -> Check:
    return Check(name=name, passed=not problems, detail=ok_detail if not problems else
                 "; ".join(problems[:5]) + (f" (+{len(problems) - 5} more)" if len(problems) > 5 else ""))


def ray_classes(cable: np.ndarray, centres: np.ndarray, up: tuple[float, float]) -> list[int]:
    """H component of the cable against each centre's ray along ``up`` (one ray per object when
    two objects share a ray line, so those need no perturbation)."""
    try:
        return list(h_signature_rays(cable, RaySet(points=centres.reshape(-1, 2), direction=up)))
    except ValueError:
        return [h_signature_rays(cable, RaySet(points=c.reshape(1, 2), direction=up))[0] for c in centres]


def pair_sweep(paths: list[list[tuple[float, float]]]):
    """Region swept by a cable held straight between two robots walking their paths in step
    (waypoint k of one with waypoint k of the other)."""
    a, b = np.asarray(paths[0], dtype=float), np.asarray(paths[1], dtype=float)
    parts = [MultiPoint([tuple(a[k]), tuple(b[k]), tuple(a[k + 1]), tuple(b[k + 1])]).convex_hull.buffer(TOL)
             for k in range(min(len(a), len(b)) - 1)]
    return unary_union(parts)


def translation_sweep(cable: np.ndarray, shift: np.ndarray):
    """Region swept by the polyline ``cable`` translated along ``shift`` (exact: the hulls of
    each segment with its translate)."""
    parts = [MultiPoint([tuple(p), tuple(q), tuple(p + shift), tuple(q + shift)]).convex_hull.buffer(TOL)
             for p, q in zip(cable[:-1], cable[1:])]
    return unary_union(parts)


def verify_teams(world: World, objects: list[ObjectOutcome], teams: list[TeamOutcome],
                 left: list[LeftObject]) -> Verification:
    """Verification of the outcome (see the module docstring for what is recomputed)."""
    ids = [ob.id for ob in world.obstacles]
    start = {ob.id: np.asarray(ob.center, dtype=float) for ob in world.obstacles}
    radius = {ob.id: float(ob.radius) for ob in world.obstacles}
    kind = {ob.id: str(ob.kind) for ob in world.obstacles}
    bpoly = {b.id: Polygon(b.polygon) for b in world.baskets}
    bkind = {b.id: b.kind for b in world.baskets}
    cable_len = {t.id: t.cable_length for t in world.teams}
    out = {o.id: o for o in objects}
    left_ids = {o.id for o in left}

    acc, inb, wrong_p, over, cls, colour, inws, length, clear, contact, sweep = ([] for _ in range(11))
    # Every object delivered or listed as left, not both.
    for oid in ids:
        o = out.get(oid)
        if o is None:
            acc.append(f"{oid} missing from objects")
        elif (o.basket is None) == (oid not in left_ids):
            acc.append(f"{oid}: basket {o.basket!r} but {'listed' if oid in left_ids else 'not listed'} as left")
    # With --dynamics what a round delivered is what its simulated transport left in a basket,
    # and the objects move between rounds as the simulations left them (records in round order).
    dynamic = any(r.dynamics is not None for t in teams for r in t.history)
    records = sorted(((r.round, k, r) for k, t in enumerate(teams) for r in t.history), key=lambda x: x[:2])
    delivered_round: dict[str, int] = {}
    for rnd, _, r in records:
        for oid in (r.dynamics.delivered if dynamic and r.dynamics is not None else [] if dynamic else r.enclosed):
            if oid in delivered_round and not dynamic:  # dynamics: a disk pushed out of a basket may return
                acc.append(f"{oid} delivered twice")
            delivered_round[oid] = rnd
    ws_box = world.workspace

    def basket_at(p) -> str | None:
        return next((bid for bid, poly in bpoly.items() if poly.contains(Point(p))), None)

    def in_world(p) -> bool:
        return ws_box.xmin <= p[0] <= ws_box.xmax and ws_box.ymin <= p[1] <= ws_box.ymax

    now = dict(start)
    replayed = dict(start)
    for _, _, r in records:
        if r.dynamics is not None:
            for oid, p in r.dynamics.positions.items():
                replayed[oid] = np.asarray(p, dtype=float)
    # Final positions against the baskets.
    wrong = 0
    for oid, o in out.items():
        disk = Point(o.final).buffer(radius[oid], 32)
        if o.basket is not None:
            if o.basket not in bpoly or not bpoly[o.basket].buffer(TOL).contains(disk):
                inb.append(f"{oid} is not inside basket {o.basket!r}")
            if delivered_round.get(oid) is None:
                inb.append(f"{oid} is in basket {o.basket!r} but no round carried it")
        elif not dynamic and float(np.hypot(*(np.asarray(o.final) - start[oid]))) > TOL:
            inb.append(f"{oid} is left but moved")
        if dynamic and not np.allclose(o.final, replayed[oid], atol=TOL, rtol=0.0):
            inb.append(f"{oid} ends at {list(o.final)}, the simulated transports left it at {replayed[oid].tolist()}")
        if dynamic and o.basket != basket_at(o.final):
            inb.append(f"{oid} is listed in basket {o.basket!r} but its centre lies in {basket_at(o.final)!r}")
        for bid, poly in bpoly.items():
            if bkind[bid] != kind[oid] and poly.intersects(disk):
                wrong += 1
                wrong_p.append(f"{oid} ({kind[oid]}) ends in {bkind[bid]} basket {bid!r}")
    if sum(t.wrong_colour for t in teams) != wrong:
        wrong_p.append(f"teams report {sum(t.wrong_colour for t in teams)} wrong-colour deliveries, recount {wrong}")
    fin = np.array([out[i].final for i in ids], dtype=float).reshape(-1, 2)
    rad = np.array([radius[i] for i in ids])
    if len(ids) > 1:
        d = np.hypot(fin[:, None, 0] - fin[None, :, 0], fin[:, None, 1] - fin[None, :, 1])
        bad = np.argwhere(np.triu(d < rad[:, None] + rad[None, :] - (SIM_OVERLAP if dynamic else TOL), 1))
        over += [f"{ids[a]} overlaps {ids[b]}" for a, b in bad[:10]]

    n_rounds = max((r.round for t in teams for r in t.history), default=0)
    for rnd in range(1, n_rounds + 1):
        def position(oid: str) -> np.ndarray:
            if dynamic:
                return now[oid]
            dr = delivered_round.get(oid)
            return np.asarray(out[oid].final) if dr is not None and dr < rnd else start[oid]

        if dynamic:  # in the field: the centre in no basket and inside the world's workspace
            remaining = [i for i in ids if basket_at(now[i]) is None and in_world(now[i])]
        else:
            remaining = [i for i in ids if delivered_round.get(i, math.inf) >= rnd]
        rc = np.array([position(i) for i in remaining]).reshape(-1, 2)
        regions, spaces = [], []
        for t in teams:
            for r in (r for r in t.history if r.round == rnd):
                tag = f"round {rnd} team {t.id}"
                lp, rp = np.asarray(r.left_path), np.asarray(r.right_path)
                cable = np.asarray(r.cable)
                if not (np.allclose(cable[0], lp[-1]) and np.allclose(cable[-1], rp[-1])):
                    length.append(f"{tag}: the cable does not end at the robots")
                x0, y0, x1, y1 = r.workspace
                ws = box(x0, y0, x1, y1)
                spaces.append((t.id, ws))
                # H-signature of -tau_l ⊔ tau_r from the rays, and the region it closes.
                h = ray_classes(cable, rc, UP[t.side])
                by_ray = {remaining[j] for j, v in enumerate(h) if v == 1}
                odd = [remaining[j] for j, v in enumerate(h) if v not in (0, 1)]
                up = np.asarray(UP[t.side])
                base = np.array([cable[-1] - up * 1e3, cable[0] - up * 1e3])  # closed below the workspace
                loop = Polygon(np.vstack([cable, base])).buffer(0)
                foot = loop.intersection(ws)
                by_poly = {oid for oid, c in zip(remaining, rc) if foot.contains(Point(c))}
                if by_ray != set(r.enclosed) or odd:
                    cls.append(f"{tag}: rays give {sorted(by_ray)}{' and ' + str(odd) if odd else ''}, the round "
                               f"says {sorted(r.enclosed)}")
                if by_poly != set(r.enclosed):
                    cls.append(f"{tag}: the cable's region holds {sorted(by_poly)}, the round says {sorted(r.enclosed)}")
                kinds = {kind[o] for o in r.enclosed}
                if kinds != {r.colour} or bkind.get(r.basket) != r.colour:
                    colour.append(f"{tag}: encloses {sorted(kinds)} for a {bkind.get(r.basket)} basket")
                # The team stays in its workspace, whose side respects sqrt(2) l <= L.
                if not ws.buffer(TOL).covers(LineString(cable)):
                    inws.append(f"{tag}: the cable leaves the workspace")
                for path in (lp, rp):
                    if not ws.buffer(TOL).covers(LineString(path) if len(path) > 1 else Point(path[0])):
                        inws.append(f"{tag}: a robot leaves the workspace")
                if max(x1 - x0, y1 - y0) * math.sqrt(2.0) > cable_len[t.id] + TOL:
                    inws.append(f"{tag}: workspace side exceeds L / sqrt(2)")
                if LineString(cable).length > cable_len[t.id] + TOL:
                    length.append(f"{tag}: the cable needs {LineString(cable).length:.3f} m of {cable_len[t.id]:g}")
                line = LineString(cable)
                for oid, c in zip(remaining, rc):
                    if line.distance(Point(c)) < radius[oid] - TOL:
                        clear.append(f"{tag}: the cable cuts object {oid}")
                # What the team sweeps this round: transit, the loop pulled down, transport to the basket.
                # The pull drags the loop down through the whole workspace; below it the bundle
                # travels between the robots to the basket.
                transit = pair_sweep(r.transit)
                pull = translation_sweep(cable, -up * (max(x1 - x0, y1 - y0) + 1.0)).intersection(ws)
                carry = unary_union([pair_sweep(r.transport), bpoly[r.basket]])
                regions.append((t.id, unary_union([transit, foot, pull, carry])))
                moving = unary_union([transit, pull, carry])
                shapely.prepare(moving)
                for oid in ids:
                    held = basket_at(now[oid]) == r.basket if dynamic else \
                        delivered_round.get(oid, math.inf) < rnd and out[oid].basket == r.basket
                    if oid in r.enclosed or held:
                        continue
                    disk = Point(position(oid)).buffer(radius[oid] - TOL, 16)
                    if moving.intersects(disk):
                        phase = [n for n, g in (("transit", transit), ("pull", pull), ("carry", carry))
                                 if g.intersects(disk)]
                        sweep.append(f"{tag}: the {'/'.join(phase)} sweeps object {oid}")
        for a in range(len(regions)):
            for b in range(a + 1, len(regions)):
                if regions[a][1].intersects(regions[b][1]):
                    contact.append(f"round {rnd}: teams {regions[a][0]} and {regions[b][0]} may touch cables")
        for a in range(len(spaces)):
            for b in range(a + 1, len(spaces)):
                if spaces[a][1].intersection(spaces[b][1]).area > TOL:
                    inws.append(f"round {rnd}: workspaces of {spaces[a][0]} and {spaces[b][0]} overlap")
        for _, _, r in (x for x in records if x[0] == rnd and x[2].dynamics is not None):
            now.update({oid: np.asarray(p, dtype=float) for oid, p in r.dynamics.positions.items()})

    dyn: list[str] = []
    simulated = [(t.id, r) for t in teams for r in t.history if r.dynamics is not None]
    for tid, r in simulated:
        d = r.dynamics
        tag = f"round {r.round} team {tid}"
        if not d.finished:
            dyn.append(f"{tag}: the simulated robots did not reach the basket")
        for oid, bid in d.delivered.items():
            if bkind.get(bid) != kind[oid]:
                dyn.append(f"{tag}: the simulated transport brought {oid} ({kind[oid]}) into {bkind.get(bid)} "
                           f"basket {bid!r}")
            elif not bpoly[bid].contains(Point(d.positions[oid])):
                dyn.append(f"{tag}: {oid} is recorded in basket {bid!r} but lies outside it")
        if d.lost:
            dyn.append(f"{tag}: the simulated transport pushed {d.lost} out of the world's workspace")
    checks = [
        _check("objects_accounted", acc, f"{len(ids)} objects: each delivered once or listed as left"),
        _check("final_in_basket_of_colour", inb, "every delivered disk lies inside its basket; " +
               ("every final position is where the simulated transports left it" if dynamic else
                "left ones did not move")),
        _check("wrong_colour_deliveries_zero", wrong_p, "no disk ends in a basket of the other colour"),
        _check("final_no_overlap", over, "no two final disks overlap"),
        _check("enclosure_classes", cls, "each round's enclosed set equals the cable's H = 1 components "
                                         "(topology.rays) and the objects in its region (shapely)"),
        _check("one_colour_per_round", colour, "each round encloses one colour, for the basket of that colour"),
        _check("teams_in_workspaces", inws, "cables inside their workspaces; sides <= L / sqrt(2); no overlap"),
        _check("cable_length", length, "every cable fits along its two paths"),
        _check("cable_clear_of_objects", clear, "no cable passes through an object disk"),
        _check("no_cable_cable_contact", contact, "the regions teams sweep in one round are disjoint"),
        _check("transport_clear", sweep, "transit and transport sweep no object but the carried ones"),
    ]
    if simulated:
        checks.append(_check("dynamics_transports", dyn, f"all {len(simulated)} transports simulated with the LCP "
                                                         "cable dynamics arrived, delivered only to baskets of the "
                                                         "disks' colour and lost no disk"))
    return Verification.of(checks, method="replayed from the result's coordinates: H-signatures by "
                                          "topocli.topology.rays, regions and distances by shapely")
