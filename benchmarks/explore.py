"""Exploration benchmark: the thesis's 4.4.1 scene and the Willow Garage office (4.4.2), both
strategies, iterations beside the thesis's, coverage, robot distance, planning cycles and their
times, CPU and wall seconds, iterations per second.

    python benchmarks/explore.py             # the 4.4.1 scene (a minute or two of CPU)
    python benchmarks/explore.py --willow    # Willow Garage, 8 robots, both strategies to the end
    python benchmarks/explore.py --study     # 4.4.1 variants of the comparison study (README)
    python benchmarks/explore.py --all       # all of them

Each run is in this process after a warm-up (numba kernels compiled or loaded from the cache);
times are for `solve` (simulation, planning, verification; no plotting). CPU seconds are the
process's user + system time (the machine is shared: decide speed on CPU, the wall column is
what the run took under the load there was).
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from topocli.explore.known import load_explore_world  # noqa: E402
from topocli.explore.model import ExploreRequest  # noqa: E402
from topocli.explore.solve import solve  # noqa: E402

PK = ROOT / "maps/explore/partially_known.yaml"
WILLOW = ROOT / "maps/real/ros/willow-full.yaml"
THESIS_441 = {"topological": 1045, "frontier": 2359}
W8 = {"robots": 8, "start": (29.35, 21.75), "max_iterations": 6000}

# (scene label, world, strategy, label of the variant, request options, thesis iterations)
QUICK = [
    ("4.4.1, 4 robots", PK, "topological", "", {}, THESIS_441),
    ("4.4.1, 4 robots", PK, "frontier", "coordinated", {}, THESIS_441),
    ("4.4.1, 4 robots", PK, "frontier", "`--no-coordinate`", {"coordinate": False}, THESIS_441),
]
WILLOW_RUNS = [
    ("Willow, 8 robots", WILLOW, "topological", "", W8, {}),
    ("Willow, 8 robots", WILLOW, "frontier", "coordinated", W8, {}),
]
STUDY = [
    # "explores the entire environment": run until no goal is left instead of 99 % coverage.
    ("4.4.1, to no goal left", PK, "topological", "`--coverage 1`", {"coverage": 1.0}, THESIS_441),
    ("4.4.1, to no goal left", PK, "frontier", "`--coverage 1`", {"coverage": 1.0}, THESIS_441),
    # A shorter, narrower laser (the thesis does not give its sensor): does the order change?
    ("4.4.1, 2.5 m / 180 deg laser", PK, "topological", "", {"range": 2.5, "fov": 180.0}, THESIS_441),
    ("4.4.1, 2.5 m / 180 deg laser", PK, "frontier", "coordinated", {"range": 2.5, "fov": 180.0}, THESIS_441),
    # Diagnostic, not the baseline: one goal cell per frontier, so a team sent to the one
    # frontier drives there together (Fig. 4.4(a)) instead of each robot to its nearest cell.
    ("4.4.1, 4 robots", PK, "frontier", "`--shared-frontier-target`", {"shared_frontier_target": True}, THESIS_441),
    ("4.4.1, 4 robots", PK, "frontier", "`--shared-frontier-target --no-coordinate`",
     {"shared_frontier_target": True, "coordinate": False}, THESIS_441),
]


def warm_up() -> None:
    world, known = load_explore_world(ROOT / "maps/explore/fig4_1b.yaml")
    solve(world, ExploreRequest(strategy="both", max_iterations=5), known)


def cpu_seconds() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def run(path: Path, strategy: str, options: dict) -> dict:
    """One strategy on one world: the table's numbers."""
    world, known = load_explore_world(path)
    c0, t0 = cpu_seconds(), time.perf_counter()
    out = solve(world, ExploreRequest(strategy=strategy, **options), known)
    wall, cpu = time.perf_counter() - t0, cpu_seconds() - c0
    res = out.result
    rec = out.records[strategy]
    cyc = np.asarray(rec.cycle_seconds) if rec.cycle_seconds else np.zeros(1)
    return {"spread": {t: spread(rec.poses, t) for t in SPREAD_AT}, "status": res.status, "iterations": res.iterations, "coverage": res.coverage[-1][1],
            "distance": sum(r.distance for r in res.robots), "cycles": len(rec.cycle_seconds),
            "cycle_mean": float(cyc.mean()), "cycle_max": float(cyc.max()), "cpu": cpu, "wall": wall,
            "verified": res.verification.passed, "remaining": res.remaining}


SPREAD_AT = (50, 100, 200)
HEADER = ("| scene | strategy | status | iterations | thesis | coverage | robot distance m | cycles | "
          "cycle mean s | cycle max s | CPU s | wall s | iterations/s (CPU) | verified | "
          "unknown left: dropped / at a frontier / unseen | "
          + " | ".join(f"spread m @{t}" for t in SPREAD_AT) + " |")


def spread(poses: np.ndarray, t: int) -> float:
    """Mean distance between two robots of the team at iteration t (how far the team fanned out)."""
    p = poses[min(t, len(poses) - 1), :, :2]
    n = len(p)
    if n < 2:
        return 0.0
    d = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1])
    return float(d.sum() / (n * (n - 1)))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--willow", action="store_true", help="the Willow scene only")
    ap.add_argument("--study", action="store_true", help="the 4.4.1 study variants only")
    ap.add_argument("--all", action="store_true", help="every row")
    args = ap.parse_args()
    rows = (QUICK + WILLOW_RUNS + STUDY if args.all else WILLOW_RUNS if args.willow
            else STUDY if args.study else QUICK)
    warm_up()
    print(HEADER)
    print("|" + "---|" * (HEADER.count("|") - 1))
    for scene, path, strategy, variant, options, thesis in rows:
        r = run(path, strategy, options)
        label = f"{strategy} ({variant})" if variant else strategy
        print(f"| {scene} | {label} | {r['status']} | {r['iterations']} | {thesis.get(strategy, '-')} | "
              f"{r['coverage']:.3f} | {r['distance']:.0f} | {r['cycles']} | {r['cycle_mean']:.3f} | "
              f"{r['cycle_max']:.3f} | {r['cpu']:.1f} | {r['wall']:.1f} | {r['iterations'] / r['cpu']:.1f} | "
              f"{'yes' if r['verified'] else 'NO'} | "
              f"{r['remaining'].dropped} / {r['remaining'].at_frontier} / {r['remaining'].unseen} | "
              + " | ".join(f"{r['spread'][t]:.1f}" for t in SPREAD_AT) + " |", flush=True)


if __name__ == "__main__":
    main()
