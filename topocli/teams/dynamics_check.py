"""`separate --teams` transports run through the project's cable dynamics (6.5.2,
``topocli.dynamics``): the LCP simulator with the team's taut cable at g_l, g_r, the disks of its
workspace and the robots tracking their transport paths. The plan uses the kinematic model of
``transport``; ``--dynamics`` (``TeamsRequest.dynamics``) simulates every transport afterwards and
``verify`` checks the simulated outcome: the enclosed disks must leave the workspace with the
cable and the other disks must stay where they were (benchmarks/teams.py --dynamics N runs a
sample and prints the cost). Each round is simulated from the planned state of its objects, not
from the previous round's simulated positions."""

from __future__ import annotations

import time

import numpy as np

from topocli.dynamics.control import Gains
from topocli.dynamics.model import Scene, chain_from_polyline, pack_state
from topocli.dynamics.simulator import Simulator
from topocli.teams.frame import SIDES, Frame
from topocli.teams.models import RoundRecord, TeamOutcome
from topocli.teams.transport import pull_depth
from topocli.teams.verify import UP
from topocli.world.model import World


def simulate_round(world: World, teams: list[TeamOutcome], team: str, rnd: int, segments: int = 40, dt: float = 1e-3,
                   speed: float = 1.0, robot_mass: float = 50.0, f_max: float = 150.0,
                   keep_trajectory: bool = False) -> dict:
    """Simulate the transport of round ``rnd`` of ``team`` with the cable dynamics.

    Returns
    -------
    dict
        ``simulated`` and ``wall`` seconds, ``steps``, ``carried_out`` (how many enclosed disks
        left the workspace with the cable, of ``enclosed``; ``carried_ids`` names them),
        ``others_moved`` (other disks of the workspace displaced by more than 0.1 m),
        ``max_contacts``.
    """
    rec: RoundRecord = next(r for t in teams if t.id == team for r in t.history if r.round == rnd)
    side = next(t.side for t in teams if t.id == team)
    up = np.asarray(UP[side])
    delivered_before = {oid for t in teams for r in t.history if r.round < rnd for oid in r.enclosed}
    x0, y0, x1, y1 = rec.workspace
    grow = 2.0
    obs = [ob for ob in world.obstacles if ob.id not in delivered_before
           and x0 - grow <= ob.center[0] <= x1 + grow and y0 - grow <= ob.center[1] <= y1 + grow]
    centres = np.array([ob.center for ob in obs], dtype=float).reshape(-1, 2)
    radii = np.array([ob.radius for ob in obs], dtype=float)
    chain_q, L = chain_from_polyline(np.asarray(rec.cable, dtype=float), segments)
    density = 5.0
    scene = Scene(L=L, m=0.3 * L, m_left=robot_mass, m_right=robot_mass, r_end=0.2, radii=radii,
                  m_obj=density * np.pi * radii ** 2, c_v=0.5, c_s=5.0)
    g = Gains.critically_damped(robot_mass, 1.5, f_max, speed, max_lag=max(1.0, 2.0 * speed / 1.5))
    reach = max((ob.radius for ob in obs if ob.id in rec.enclosed), default=0.0)
    paths = pull_first_paths(rec, side, reach)
    q0 = pack_state(chain_q, centres)
    sim = Simulator(scene, q0, np.zeros_like(q0), dt, paths, (g, g), tuple(up), frame_every=0.5)
    length = max(float(np.hypot(*np.diff(p, axis=0).T).sum()) for p in paths)
    t0 = time.perf_counter()
    out = sim.run(3.0 * length / speed + 20.0, arrive_tol=0.5)
    wall = time.perf_counter() - t0
    if keep_trajectory:
        extra = {"trajectory": out.trajectory.arrays(), "ids": [ob.id for ob in obs], "centres0": centres,
                 "radii": radii, "paths": paths, "workspace": rec.workspace, "enclosed": list(rec.enclosed),
                 "cable0": np.asarray(rec.cable, dtype=float), "side": side}
    else:
        extra = {}
    final = scene.objects(out.q)
    # "left the workspace": the centre is below the workspace's base edge in the team's frame
    frame = Frame(SIDES[side])
    base = frame.rect_to_frame(rec.workspace)[1]
    below = frame.to_frame(final)[:, 1] < base
    ids = [ob.id for ob in obs]
    carried = [oid for oid, b in zip(ids, below) if oid in rec.enclosed and b]
    moved = [oid for oid, c0, c1 in zip(ids, centres, final)
             if oid not in rec.enclosed and float(np.hypot(*(c1 - c0))) > 0.1]
    return {"simulated": out.time, "wall": wall, "steps": out.steps, "finished": out.finished,
            "enclosed": len(rec.enclosed), "carried_out": len(carried), "carried_ids": carried, "others_moved": moved,
            "max_contacts": out.stats["max_contacts"], "objects": len(obs), **extra}



def pull_first_paths(rec: RoundRecord, side: str, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """The robots' paths (world) the dynamics follow for round ``rec``: both cable ends straight
    down (the team's frame -y) by ``transport.pull_depth``, then to the basket's mouth corners as
    planned.

    g_l, g_r lie on the workspace's base edge, so the planned paths' first leg (down to that edge)
    has no length: followed as planned, the robots drag a long loop sideways towards the basket's
    narrower mouth and leave its disks in the workspace (on the 100/4 scene 26 of 100 enclosed
    disks). The kinematic model (and verify's pull sweep) translates the loop down out of the
    workspace first; these paths do that. ``reach`` is the largest enclosed radius.

    The simulated cable is the taut one (``rec.cable``'s length): when that is shorter than the
    mouth is wide (a loop around one disk near the base edge), the robots cannot stand on both
    mouth corners, so they end on the mouth's top edge, symmetric about its middle, 0.8 cable
    lengths apart."""
    frame = Frame(SIDES[side])
    up = np.asarray(UP[side], dtype=float)
    base = frame.rect_to_frame(rec.workspace)[1]
    drop = pull_depth(frame.to_frame(np.asarray(rec.cable, dtype=float)), base, reach)
    ends = np.array([np.asarray(p, dtype=float)[-1] for p in rec.transport])
    span = float(np.hypot(*(ends[1] - ends[0])))
    length = float(np.hypot(*np.diff(np.asarray(rec.cable, dtype=float), axis=0).T).sum())
    if span > 0.8 * length:
        mid = ends.mean(axis=0)
        ends = mid + (ends - mid) * (0.8 * length / span)
    out = []
    for p, end in zip(rec.transport, ends):
        p = np.asarray(p, dtype=float)
        out.append(np.vstack([p[:1], p[:1] - up * drop, p[2:-1], end[None, :]]))
    return out[0], out[1]
