"""`separate --teams --dynamics`: one transport run through the project's cable dynamics (6.5.2,
``topocli.dynamics``): the LCP simulator with the team's taut cable at g_l, g_r, the disks where
they are now (near the workspace, and those already in the destination basket) and the robots
tracking their transport paths. ``solve`` runs it for every transport right after the round's
plans, and the positions it leaves are the ones the next round plans from (closed loop); a disk
the dynamics carry into a basket is delivered there, whatever the plan enclosed.

The transport has two legs: ``pull_first_paths`` (the loop pulled straight out of the workspace,
at most to just short of the basket's mouth line, then to the basket's mouth and on straight in
by what is left of the pull) and ``deposit_paths`` (from there on into the basket until the
carried bundle, which trails the robots, lies at the basket's middle or in front of the disks
already there); ``straight_on`` legs come first while enclosed disks in the loop still lag in
the workspace. The baskets have
no walls in the simulation: they are regions, and a disk is in a basket when its centre is."""

from __future__ import annotations

import time

import numpy as np
from shapely.geometry import Point, Polygon

from topocli.dynamics.control import Gains
from topocli.dynamics.model import Scene, chain_from_polyline, pack_state
from topocli.dynamics.simulator import Simulator
from topocli.teams.frame import SIDES, Frame
from topocli.teams.models import RoundRecord, TeamOutcome
from topocli.teams.transport import PULL_MARGIN, pull_depth
from topocli.teams.verify import UP
from topocli.topology.rays import RaySet
from topocli.world.model import World

#: Disks within this distance (m) of the workspace take part in its transport's simulation.
GROW = 2.0
#: A disk the simulation displaced by more than this (m) counts as moved (``others_moved``).
MOVED = 0.1
#: Deposit legs at most, and how close (m) to the basket's middle the carried bundle's centroid
#: must come (the bundle trails the robots by a distance that grows a little while they move; the
#: sideways moves are clipped at the basket's sides, so a bundle far to the side needs several).
DEPOSIT_LEGS = 6
DEPOSIT_TOL = 0.5
#: The disks' drag: ``mu`` of the Stokes law c_j = 3 pi mu R_j (eq. 6.5.12), an effective value for
#: a floating object (c = 2.0 N s/m at R = 0.3 m: a 1.4 kg disk stops within about 0.7 s). With
#: seawater's 1.07e-3 (``--simulate``'s default) a disk the cable has set moving coasts for minutes
#: (time constant about 470 s): when the robots stop at the basket, the bundle keeps going and leaves
#: through the loop's open side (of the first 8 transports of the 100/4 scene, 3 brought all their
#: disks into the basket; measured).
FLOATING_MU = 0.7
#: How far apart the robots reach the basket's mouth, as a share of its width (symmetric about its
#: middle; 0.8 of the taut cable if that is less): the room the deposit legs need to move the bundle
#: sideways with no robot passing the basket's side. Measured (benchmarks/teams.py --dynamics-all):
#: at 1.0 a bundle dragged in from far to the side stayed at the mouth's far corner (196/8: reds in
#: the neighbouring blue basket); at 0.2 the loop trailed so far behind that 5 of 100 (100/4) ended
#: beside their baskets.
MOUTH_SHARE = 0.6
#: How far (m) short of the basket's mouth line (its top in the team's frame) the straight pull
#: out of the workspace stops at most (``pull_first_paths``).
LANE_CLEAR = 1.0
#: Room (m) a deposit leaves between the bundle and the disks already in the basket before it.
HELD_GAP = 0.3
#: A deposit stops the bundle in front of the held disks in its way when those lie within this
#: (m) of the basket's far side (``deposit_paths``).
PUSH_ROOM = 1.0


def simulate_transport(rec: RoundRecord, side: str, ids: list[str], centres: np.ndarray, radii: np.ndarray,
                       basket: list[tuple[float, float]], segments: int = 40, dt: float = 1e-3, speed: float = 1.0,
                       robot_mass: float = 50.0, f_max: float = 150.0, keep_trajectory: bool = False) -> dict:
    """Simulate the transport of round record ``rec`` (team on ``side``) with the cable dynamics.

    Parameters
    ----------
    rec
        The round's plan (workspace, taut cable, transport paths, enclosed ids).
    ids, centres, radii
        The disks that may take part, where they are now (world): those in the field and those
        already in the destination basket. The ones within ``GROW`` of the workspace or inside
        the basket are simulated; the others stay where they are.
    basket
        The destination basket's polygon (world).

    Returns
    -------
    dict
        ``simulated`` and ``wall`` seconds, ``steps``, ``finished`` (the robots arrived at
        the end of every leg), ``ids`` and ``final`` (the simulated disks and where they ended, world),
        ``carried_ids`` (enclosed disks that left the workspace with the cable),
        ``others_moved`` (other disks displaced by more than ``MOVED``), ``max_contacts``,
        ``objects`` (how many were simulated); with ``keep_trajectory`` the recorded frames.
    """
    frame = Frame(SIDES[side])
    up = np.asarray(UP[side])
    x0, y0, x1, y1 = rec.workspace
    poly = Polygon(basket)
    grown = poly.buffer(GROW)
    centres = np.asarray(centres, dtype=float).reshape(-1, 2)
    take = [j for j, c in enumerate(centres)
            if (x0 - GROW <= c[0] <= x1 + GROW and y0 - GROW <= c[1] <= y1 + GROW) or grown.contains(Point(c))]
    sim_ids = [ids[j] for j in take]
    c0 = centres[take].reshape(-1, 2)
    r0 = np.asarray(radii, dtype=float)[take]
    chain_q, L = chain_from_polyline(np.asarray(rec.cable, dtype=float), segments)
    density = 5.0
    scene = Scene(L=L, m=0.3 * L, m_left=robot_mass, m_right=robot_mass, r_end=0.2, radii=r0,
                  m_obj=density * np.pi * r0 ** 2, c_v=0.5, c_s=5.0, mu=FLOATING_MU)
    g = Gains.critically_damped(robot_mass, 1.5, f_max, speed, max_lag=max(1.0, 2.0 * speed / 1.5))
    reach = max((r for oid, r in zip(sim_ids, r0) if oid in rec.enclosed), default=0.0)
    base = frame.rect_to_frame(rec.workspace)[1]
    t0 = time.perf_counter()
    legs = [pull_first_paths(rec, side, reach)]
    rays = ray_direction(up, c0)
    sim = Simulator(scene, pack_state(chain_q, c0), np.zeros(len(chain_q) + 2 * len(c0)), dt, legs[0], (g, g),
                    rays, frame_every=0.5)
    out = sim.run(_limit(legs[0], speed), arrive_tol=0.5)
    finished, simulated, steps = out.finished, out.time, out.steps
    frames = [out.trajectory.arrays()]
    enclosed_now = [k for k, oid in enumerate(sim_ids) if oid in rec.enclosed]
    for _ in range(DEPOSIT_LEGS):
        now = scene.objects(out.q)
        carried = [k for k in enclosed_now if frame.to_frame(now[k])[1] < base]
        # Disks still in the workspace but in the loop (the robots converged on the mouth, which
        # deepens it): the robots pull on straight until those have left it too.
        lagging = [k for k in enclosed_now if k not in carried and in_loop(sim.joints(), now[k])]
        if not finished or not (carried or lagging):
            break
        if lagging:
            top = float(frame.to_frame(now[lagging])[:, 1].max())
            leg = straight_on(sim.robots(), frame, top - (base - reach - PULL_MARGIN))
        else:
            held = [k for k in range(len(sim_ids)) if k not in enclosed_now and poly.contains(Point(now[k]))]
            leg = deposit_paths(sim.robots(), now[carried], basket, frame, now[held], r0[carried], r0[held])
        if leg is None:
            break
        legs.append(leg)
        sim = Simulator(scene, out.q, out.qd, dt, leg, (g, g), ray_direction(up, scene.objects(out.q)),
                        frame_every=0.5)
        out = sim.run(_limit(leg, speed), arrive_tol=0.5)
        finished, simulated, steps = out.finished, simulated + out.time, steps + out.steps
        frames.append(out.trajectory.arrays())
    wall = time.perf_counter() - t0
    final = scene.objects(out.q)
    below = frame.to_frame(final)[:, 1] < base
    carried_ids = [oid for oid, b in zip(sim_ids, below) if oid in rec.enclosed and b]
    moved = [oid for oid, a, b in zip(sim_ids, c0, final)
             if oid not in rec.enclosed and float(np.hypot(*(b - a))) > MOVED]
    extra = {}
    if keep_trajectory:
        extra = {"trajectory": frames, "centres0": c0, "radii": r0, "paths": legs, "workspace": rec.workspace,
                 "enclosed": list(rec.enclosed), "cable0": np.asarray(rec.cable, dtype=float), "side": side}
    return {"simulated": simulated, "wall": wall, "steps": steps, "finished": finished, "ids": sim_ids,
            "final": final, "enclosed": len(rec.enclosed), "carried_out": len(carried_ids),
            "carried_ids": carried_ids, "others_moved": moved, "max_contacts": out.stats["max_contacts"],
            "objects": len(sim_ids), **extra}


def _limit(paths: tuple[np.ndarray, np.ndarray], speed: float) -> float:
    """Simulated seconds a leg may take: three times its longer path at ``speed``, plus 20 s."""
    return 3.0 * max(float(np.hypot(*np.diff(p, axis=0).T).sum()) for p in paths) / speed + 20.0


def simulate_round(world: World, teams: list[TeamOutcome], team: str, rnd: int, **options) -> dict:
    """Round ``rnd`` of ``team`` simulated from the objects' start positions, less those some
    earlier round enclosed (an open-loop replay of a kinematic plan, for benchmarks and tests:
    ``simulate_transport``'s options apply)."""
    rec: RoundRecord = next(r for t in teams if t.id == team for r in t.history if r.round == rnd)
    side = next(t.side for t in teams if t.id == team)
    before = {oid for t in teams for r in t.history if r.round < rnd for oid in r.enclosed}
    obs = [ob for ob in world.obstacles if ob.id not in before]
    basket = next(b.polygon for b in world.baskets if b.id == rec.basket)
    return simulate_transport(rec, side, [ob.id for ob in obs], np.array([ob.center for ob in obs], dtype=float),
                              np.array([ob.radius for ob in obs], dtype=float), basket, **options)


def ray_direction(up: np.ndarray, centres: np.ndarray) -> tuple[float, float]:
    """The direction of the rays from the disks against which the simulator tracks the cable's
    word: ``up``, or ``up`` turned by a few milliradians when two ``centres`` share a ray line
    along it (``RaySet`` refuses those; the scenes' centres have 3 decimals, and 196/8 seed 3 has
    two such disks in one transport). The transports use neither the word nor its events."""
    ux, uy = float(up[0]), float(up[1])
    for k in range(16):
        a = 1e-3 * k
        d = (ux * np.cos(a) - uy * np.sin(a), ux * np.sin(a) + uy * np.cos(a)) if k else (ux, uy)
        try:
            RaySet(points=np.asarray(centres, dtype=float).reshape(-1, 2), direction=d)
        except ValueError:
            continue
        return (float(d[0]), float(d[1]))
    raise ValueError("no ray direction near up separates the disks' rays")


def in_loop(joints: np.ndarray, point: np.ndarray) -> bool:
    """Whether ``point`` lies inside the cable ``joints`` closed by the segment between its ends
    (the robots): even-odd rule."""
    a = np.asarray(joints, dtype=float)
    b = np.roll(a, -1, axis=0)
    x, y = float(point[0]), float(point[1])
    cross = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return bool(np.count_nonzero(cross & (xs > x)) % 2)


def straight_on(robots: np.ndarray, frame: Frame, distance: float) -> tuple[np.ndarray, np.ndarray]:
    """Both robots from ``robots`` (world) straight on, the team's frame -y, by ``distance`` m."""
    step = frame.to_world(np.array([[0.0, -max(distance, DEPOSIT_TOL)]]))[0] - frame.to_world(np.zeros((1, 2)))[0]
    return (np.vstack([robots[0], robots[0] + step]), np.vstack([robots[1], robots[1] + step]))


def deposit_paths(robots: np.ndarray, bundle: np.ndarray, basket: list[tuple[float, float]], frame: Frame,
                  held: np.ndarray | None = None, bundle_radii: np.ndarray | None = None,
                  held_radii: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray] | None:
    """A deposit leg (world): both robots from ``robots`` straight on (the team's frame -y) by
    as much as the carried ``bundle``'s centroid lies above its target, so that the bundle
    trailing the robots comes to rest there, and sideways by its offset from the basket's middle,
    as far as no robot passes the basket's side; None when the move is under ``DEPOSIT_TOL``.

    The target is the basket's middle, or, when disks already ``held`` in the basket lie in the
    bundle's way (sideways within reach of it) and reach to within ``PUSH_ROOM`` of the far side,
    ``HELD_GAP`` in front of the nearest of them (towards the mouth), the whole bundle still
    inside: a bundle driven to the middle each time pushed those before it deeper, round after
    round, until one lay across the far side (196/8, seed 2). The sideways move also stops
    ``HELD_GAP`` short of held disks lying between the robots. A bundle disk still across the
    mouth's line gets a leg however short. ``bundle_radii``, ``held_radii`` default to 0."""
    fp = frame.to_frame(np.asarray(basket, dtype=float))
    middle = 0.5 * (fp.min(axis=0) + fp.max(axis=0))
    fb = frame.to_frame(np.asarray(bundle, dtype=float).reshape(-1, 2))
    rb = np.zeros(len(fb)) if bundle_radii is None else np.asarray(bundle_radii, dtype=float)
    centroid = fb.mean(axis=0)
    # Sideways by the bundle's offset, but never so far that a robot leaves the basket's side
    # span: beyond it the loop shoves the disks already in the basket out of its open side.
    side = frame.to_frame(np.asarray(robots, dtype=float))[:, 0]
    lo, hi = float(fp[:, 0].min() - side.min()), float(fp[:, 0].max() - side.max())
    target = float(middle[1])
    fh = np.zeros((0, 2)) if held is None else frame.to_frame(np.asarray(held, dtype=float).reshape(-1, 2))
    rh = np.zeros(len(fh)) if held_radii is None else np.asarray(held_radii, dtype=float)
    # Nor so far that a robot runs into the held disks lying between the two: it shoved them
    # deeper, out of the basket's far side (196/8, seed 2).
    between = (fh[:, 0] > side.min()) & (fh[:, 0] < side.max())
    if between.any():
        lo = max(lo, float((fh[between, 0] + rh[between]).max()) + HELD_GAP - side.max())
        hi = min(hi, float((fh[between, 0] - rh[between]).min()) - HELD_GAP - side.min())
    lateral = float(np.clip(middle[0] - centroid[0], min(lo, 0.0), max(hi, 0.0))) if lo <= hi else 0.0
    if len(fh):
        x = centroid[0] + lateral
        half_width = float((np.abs(fb[:, 0] - centroid[0]) + rb).max())
        below = float((centroid[1] - fb[:, 1] + rb).max())  # the bundle's reach towards the far side
        way = np.abs(fh[:, 0] - x) < half_width + rh + HELD_GAP
        # Only when those lie within PUSH_ROOM of the far side: a bundle may push the disks at
        # the middle a little deeper, and the basket fills from there towards the mouth.
        if way.any() and float((fh[way, 1] - rh[way]).min()) - float(fp[:, 1].min()) < PUSH_ROOM:
            front = float((fh[way, 1] + rh[way]).max())
            above = float((fb[:, 1] + rb - centroid[1]).max())  # the bundle's reach towards the mouth
            target = max(min(front + HELD_GAP + below, float(fp[:, 1].max()) - above - HELD_GAP), target)
    shift = float(centroid[1] - target)
    move = np.array([lateral, -max(shift, 0.0)])
    # A disk of the bundle still across the mouth's line is taken in, however short the move.
    across = float((fb[:, 1] + rb).max()) > float(fp[:, 1].max()) - 1e-9
    if float(np.hypot(*move)) < DEPOSIT_TOL and not (across and shift > 0.0):
        return None
    step = frame.to_world(move[None, :])[0] - frame.to_world(np.zeros((1, 2)))[0]
    return (np.vstack([robots[0], robots[0] + step]), np.vstack([robots[1], robots[1] + step]))


def pull_first_paths(rec: RoundRecord, side: str, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """The robots' paths (world) the dynamics follow for round ``rec``: both cable ends straight
    down (the team's frame -y) by ``transport.pull_depth``, then to the basket's mouth corners as
    planned.

    g_l, g_r lie on the workspace's base edge, so the planned paths' first leg (down to that edge)
    has no length: followed as planned, the robots drag a long loop sideways towards the basket's
    narrower mouth and leave its disks in the workspace (on the 100/4 scene 26 of 100 enclosed
    disks). The kinematic model (and verify's pull sweep) translates the loop down out of the
    workspace first; these paths do that. ``reach`` is the largest enclosed radius.

    The straight pull stops ``LANE_CLEAR`` short of the mouth's line (a taller loop's pull would
    take the robots past it and back), and what is left of it the robots go on straight into the
    basket from the mouth, so they never head back towards the field.

    The robots reach the mouth's top edge, symmetric about its middle, ``MOUTH_SHARE`` of its
    width apart, or 0.8 of the simulated (taut, ``rec.cable``'s) cable if that is less (a loop
    around one disk near the base edge): the deposit legs then have room to move the bundle
    sideways."""
    frame = Frame(SIDES[side])
    up = np.asarray(UP[side], dtype=float)
    base = frame.rect_to_frame(rec.workspace)[1]
    drop = pull_depth(frame.to_frame(np.asarray(rec.cable, dtype=float)), base, reach)
    ends = np.array([np.asarray(p, dtype=float)[-1] for p in rec.transport])
    span = float(np.hypot(*(ends[1] - ends[0])))
    length = float(np.hypot(*np.diff(np.asarray(rec.cable, dtype=float), axis=0).T).sum())
    width = min(0.8 * length, MOUTH_SHARE * span)
    if span > width:
        mid = ends.mean(axis=0)
        ends = mid + (ends - mid) * (width / span)
    # The straight pull stops LANE_CLEAR short of the mouth's line: a tall loop (196/8: 53 of 126
    # transports) would take the robots past it, beside or through the baskets, and back to the
    # mouth, and the cable swept the disks already in them out of the mouth. What is left of the
    # pull the robots go on straight into the basket from the mouth.
    m_top = float(frame.to_frame(ends)[:, 1].max())
    start_y = float(frame.to_frame(np.asarray(rec.transport[0], dtype=float)[0])[1])
    first = min(drop, max(start_y - (m_top + LANE_CLEAR), 0.0))
    rest = drop - first
    # The last stretch to the mouth runs straight in (frame -y), up to half the cable long: the
    # bundle trails the robots along their way, and one dragged in at a slant from a window far
    # to the side came to rest beside the basket (196/8).
    approach = min(max(start_y - first - m_top, 0.0), 0.5 * length)
    out = []
    for p, end in zip(rec.transport, ends):
        p = np.asarray(p, dtype=float)
        lead = [end[None, :] + up * approach] if approach > 0 else []
        on = [end[None, :] - up * rest] if rest > 0 else []
        out.append(np.vstack([p[:1], p[:1] - up * first, p[2:-1], *lead, end[None, :], *on]))
    return out[0], out[1]
