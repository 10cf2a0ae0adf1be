"""`separate --teams` speed: rounds, simulated time, wall and CPU seconds and per-round planning
time for seeded scenes of growing size (topocli.teams.scenes), 100 objects / 4 teams (Fig. 6.21)
and 400 / 8 among them.

    PYTHONPATH=. python benchmarks/teams.py [--sizes 36:4,100:4,196:8,400:8] [--seed 1]

Targets (issue 13): 100/4 under 10 min wall on 2 cores; each round's planning under 1 s.
"""

from __future__ import annotations

import argparse
import resource
import time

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
    args = ap.parse_args()
    print(f"{'objects':>7} {'teams':>5} {'status':>10} {'deliv':>5} {'left':>4} {'rounds':>6} {'sim s':>8} "
          f"{'wall s':>7} {'cpu s':>7} {'plan/round mean':>15} {'max':>6} {'verified':>8}")
    for item in args.sizes.split(","):
        n, k = (int(v) for v in item.split(":"))
        world = World.model_validate(teams_scene(n, k, args.seed, radius=0.3))
        c0, w0 = _cpu(), time.perf_counter()
        r = solve(world, TeamsRequest(classes=args.classes))
        wall, cpu = time.perf_counter() - w0, _cpu() - c0
        per = r.stats.round_planning_seconds
        print(f"{n:>7} {k:>5} {r.status:>10} {r.totals.delivered:>5} {r.totals.left:>4} {r.totals.rounds:>6} "
              f"{r.totals.simulated_time:>8.0f} {wall:>7.1f} {cpu:>7.1f} {sum(per) / max(len(per), 1):>15.3f} "
              f"{max(per, default=0):>6.2f} {str(r.verification.passed):>8}")
        failed = [c.name for c in r.verification.checks if not c.passed]
        if failed:
            print(f"        failed checks: {', '.join(failed)}")


if __name__ == "__main__":
    main()
