"""`separate --teams` speed: rounds, simulated time, wall and CPU seconds and per-round planning
time for seeded scenes of growing size (topocli.teams.scenes), 100 objects / 4 teams (Fig. 6.21)
and 400 / 8 among them.

    PYTHONPATH=. python benchmarks/teams.py [--sizes 36:4,100:4,196:8,400:8] [--seed 1] [--dynamics 3]
                                            [--dynamics-all [--dynamics-sizes 36:4,100:4] [--per-transport]]
                                            [--no-plain]

``--dynamics N`` also runs the first N transports of the 100/4 scene through the LCP cable
dynamics (topocli.teams.dynamics_check; the first call compiles the kernels, about a minute of
CPU, cached on disk afterwards) and prints their cost beside the kinematic model's.
``--dynamics-all`` runs the 36/4 and 100/4 scenes with ``TeamsRequest(dynamics=True)`` (``separate --teams
--dynamics``: every transport simulated right after its round, the next round planned from the
simulated positions) and prints a row per scene: transports as planned (exactly the enclosed
disks delivered, no disk in the field moved), nudging a disk in the field, and what that cost;
``--per-transport`` also lists the transports that were not as planned.

Targets (issue 13): 100/4 under 10 min wall on 2 cores; each round's planning under 1 s.
"""

from __future__ import annotations

import argparse
import resource
import time

from topocli.teams.dynamics_check import simulate_round
from topocli.teams.models import TeamsRequest
from topocli.teams.scenes import teams_scene
from topocli.teams.solve import solve
from topocli.world.model import World


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="36:4,100:4,196:8,400:8", help="objects:teams, comma separated")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--classes", type=int, default=30)
    ap.add_argument("--dynamics", type=int, default=0, help="transports of 100/4 to simulate with the LCP dynamics")
    ap.add_argument("--dynamics-all", action="store_true", help="36/4 and 100/4 with every transport simulated (--dynamics)")
    ap.add_argument("--dynamics-sizes", default="36:4,100:4", help="the scenes of --dynamics-all")
    ap.add_argument("--per-transport", action="store_true", help="--dynamics-all: list the transports not as planned")
    ap.add_argument("--no-plain", action="store_true", help="skip the plain (kinematic) rows")
    args = ap.parse_args()
    if not args.no_plain:
        print(f"{'objects':>7} {'teams':>5} {'status':>10} {'deliv':>5} {'left':>4} {'rounds':>6} {'sim s':>8} "
              f"{'wall s':>7} {'cpu s':>7} {'plan/round wall mean':>20} {'max':>6} {'cpu mean':>8} {'max':>6} "
              f"{'verified':>8}")
    # Load the compiled kernels (numba's disk cache; compiled on the very first run) before timing,
    # so the first round's planning is not charged with it.
    solve(World.model_validate(teams_scene(4, 4, args.seed, radius=0.3)), TeamsRequest(dynamics=args.dynamics_all))
    for item in ([] if args.no_plain else args.sizes.split(",")):
        n, k = (int(v) for v in item.split(":"))
        world = World.model_validate(teams_scene(n, k, args.seed, radius=0.3))
        c0, w0 = _cpu(), time.perf_counter()
        r = solve(world, TeamsRequest(classes=args.classes))
        wall, cpu = time.perf_counter() - w0, _cpu() - c0
        per, per_cpu = r.stats.round_planning_seconds, r.stats.round_planning_cpu_seconds
        print(f"{n:>7} {k:>5} {r.status:>10} {r.totals.delivered:>5} {r.totals.left:>4} {r.totals.rounds:>6} "
              f"{r.totals.simulated_time:>8.0f} {wall:>7.1f} {cpu:>7.1f} {sum(per) / max(len(per), 1):>20.3f} "
              f"{max(per, default=0):>6.2f} {sum(per_cpu) / max(len(per_cpu), 1):>8.3f} {max(per_cpu, default=0):>6.2f} "
              f"{str(r.verification.passed):>8}")
        failed = [c.name for c in r.verification.checks if not c.passed]
        if failed:
            print(f"        failed checks: {', '.join(failed)}")
    if args.dynamics:
        _dynamics(args.seed, args.dynamics)
    if args.dynamics_all:
        _dynamics_all(args.seed, args.classes, args.dynamics_sizes, args.per_transport)


def _as_planned(h) -> bool:
    """Whether the dynamics carried a round's transport out as planned: exactly its enclosed
    disks delivered, no other disk in the field moved, the robots arrived."""
    d = h.dynamics
    return set(d.delivered) == set(h.enclosed) and not d.others_moved and d.finished


def _dynamics_all(seed: int, classes: int, sizes: str = "36:4,100:4", per_transport: bool = False) -> None:
    """Scenes with every transport through the cable dynamics (``separate --teams --dynamics``,
    closed loop): a summary row per scene (transports as planned, nudging a disk in the field,
    delivering other than planned), and with ``per_transport`` the transports that were not as
    planned."""
    rows = []
    for item in sizes.split(","):
        n, k = (int(v) for v in item.split(":"))
        world = World.model_validate(teams_scene(n, k, seed, radius=0.3))
        c0, w0 = _cpu(), time.perf_counter()
        r = solve(world, TeamsRequest(classes=classes, dynamics=True))
        wall, cpu = time.perf_counter() - w0, _cpu() - c0
        recs = [(t.id, h) for t in r.teams for h in t.history]
        if per_transport:
            print(f"\n{n}/{k} --dynamics, transports not as planned:\n{'team':>7} {'round':>5} {'enclosed':>8} "
                  f"{'delivered':>9} {'arrived':>8}  field disks moved")
            for team, h in recs:
                if not _as_planned(h):
                    print(f"{team:>7} {h.round:>5} {len(h.enclosed):>8} {len(h.dynamics.delivered):>9} "
                          f"{str(h.dynamics.finished):>8}  {' '.join(h.dynamics.others_moved)}")
        per = r.stats.round_planning_cpu_seconds
        rows.append((f"{n} / {k}", r.status, r.totals.delivered, r.totals.wrong_colour, r.totals.rounds, len(recs),
                     sum(_as_planned(h) for _, h in recs), sum(bool(h.dynamics.others_moved) for _, h in recs),
                     sum(set(h.dynamics.delivered) != set(h.enclosed) for _, h in recs),
                     sum(h.dynamics.simulated for _, h in recs), wall, cpu, r.stats.dynamics_cpu_seconds,
                     sum(per) / max(len(per), 1), max(per, default=0.0),
                     ", ".join(c.name for c in r.verification.checks if not c.passed) or "yes"))
    print("\n| objects / teams | status | delivered | wrong colour | rounds | transports | as planned | nudged | "
          "delivered other than planned | simulated s | wall s | CPU s (dynamics) | planning per round, CPU mean / "
          "max s | verified |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
    for row in rows:
        print(f"| {row[0]} | {row[1]} | {row[2]} | {row[3]} | {row[4]} | {row[5]} | {row[6]} | {row[7]} | {row[8]} | "
              f"{row[9]:.0f} | {row[10]:.1f} | {row[11]:.1f} ({row[12]:.1f}) | {row[13]:.2f} / {row[14]:.2f} | "
              f"{row[15]} |")


def _dynamics(seed: int, count: int) -> None:
    """The first ``count`` transports of the 100/4 scene through the cable dynamics."""
    world = World.model_validate(teams_scene(100, 4, seed, radius=0.3))
    r = solve(world)
    rounds = sorted(((rec.round, t.id) for t in r.teams for rec in t.history))[:count]
    print(f"\n{'team':>7} {'round':>5} {'objects':>7} {'enclosed':>8} {'carried out':>11} {'others moved':>12} "
          f"{'sim s':>6} {'wall s':>7} {'cpu s':>6} {'cpu s per sim s':>15}")
    for rnd, team in rounds:
        c0 = _cpu()
        out = simulate_round(world, r.teams, team, rnd)
        cpu = _cpu() - c0
        print(f"{team:>7} {rnd:>5} {out['objects']:>7} {out['enclosed']:>8} {out['carried_out']:>11} "
              f"{len(out['others_moved']):>12} {out['simulated']:>6.1f} {out['wall']:>7.1f} {cpu:>6.1f} "
              f"{cpu / max(out['simulated'], 1e-9):>15.3f}")


if __name__ == "__main__":
    main()
