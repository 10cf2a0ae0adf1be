"""`separate --teams` speed: rounds, simulated time, wall and CPU seconds and per-round planning
time for seeded scenes of growing size (topocli.teams.scenes), 100 objects / 4 teams (Fig. 6.21)
and 400 / 8 among them.

    PYTHONPATH=. python benchmarks/teams.py [--sizes 36:4,100:4,196:8,400:8] [--seed 1] [--dynamics 3]
                                            [--dynamics-all]

``--dynamics N`` also runs the first N transports of the 100/4 scene through the LCP cable
dynamics (topocli.teams.dynamics_check; the first call compiles the kernels, about a minute of
CPU, cached on disk afterwards) and prints their cost beside the kinematic model's.
``--dynamics-all`` runs the 36/4 and 100/4 scenes with ``TeamsRequest(dynamics=True)`` (``separate --teams
--dynamics``: every transport simulated and checked) and prints how many transports the
dynamics carried as planned (per transport: enclosed, carried out, other disks moved) and what
that cost.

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
    args = ap.parse_args()
    print(f"{'objects':>7} {'teams':>5} {'status':>10} {'deliv':>5} {'left':>4} {'rounds':>6} {'sim s':>8} "
          f"{'wall s':>7} {'cpu s':>7} {'plan/round wall mean':>20} {'max':>6} {'cpu mean':>8} {'max':>6} "
          f"{'verified':>8}")
    # Load the compiled kernels (numba's disk cache; compiled on the very first run) before timing,
    # so the first round's planning is not charged with it.
    solve(World.model_validate(teams_scene(4, 4, args.seed, radius=0.3)))
    for item in args.sizes.split(","):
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
        _dynamics_all(args.seed, args.classes)


def _as_planned(h) -> bool:
    """Whether the dynamics carried a round's transport out as planned: its enclosed disks
    carried out, no other disk moved, the robots arrived."""
    d = h.dynamics
    return set(d.carried_out) == set(h.enclosed) and not d.others_moved and d.finished


def _dynamics_all(seed: int, classes: int, sizes: str = "36:4,100:4") -> None:
    """Scenes with every transport through the cable dynamics (``separate --teams --dynamics``):
    per transport how many enclosed disks the dynamics carried out and which other disks moved,
    then a summary line per scene."""
    for item in sizes.split(","):
        n, k = (int(v) for v in item.split(":"))
        world = World.model_validate(teams_scene(n, k, seed, radius=0.3))
        c0, w0 = _cpu(), time.perf_counter()
        r = solve(world, TeamsRequest(classes=classes, dynamics=True))
        wall, cpu = time.perf_counter() - w0, _cpu() - c0
        recs = [(t.id, h) for t in r.teams for h in t.history]
        print(f"\n{n}/{k} --dynamics, per transport:\n{'team':>7} {'round':>5} {'enclosed':>8} {'carried':>7} "
              f"{'arrived':>8} {'as planned':>10}  others moved")
        for team, h in recs:
            ok = _as_planned(h)
            print(f"{team:>7} {h.round:>5} {len(h.enclosed):>8} {len(h.dynamics.carried_out):>7} "
                  f"{str(h.dynamics.finished):>8} {str(ok):>10}  {' '.join(h.dynamics.others_moved)}")
        clean = sum(_as_planned(h) for _, h in recs)
        carried = sum(len(h.dynamics.carried_out) for _, h in recs)
        enclosed = sum(len(h.enclosed) for _, h in recs)
        moved = sum(len(h.dynamics.others_moved) for _, h in recs)
        print(f"{n}/{k} --dynamics: {r.status}, {r.totals.delivered} delivered, {r.totals.left} left, "
              f"{r.totals.rounds} rounds, {len(recs)} transports, {clean} carried exactly as planned; "
              f"{carried} of {enclosed} enclosed disks carried out, {moved} other disks moved; "
              f"simulated {sum(h.dynamics.simulated for _, h in recs):.0f} s; dynamics "
              f"{r.stats.dynamics_cpu_seconds:.1f} s CPU ({r.stats.dynamics_cpu_seconds / max(len(recs), 1):.2f} per "
              f"transport); whole run {wall:.1f} s wall, {cpu:.1f} s CPU")
        failed = [c.name for c in r.verification.checks if not c.passed]
        if failed:
            print(f"        failed checks: {', '.join(failed)}")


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
