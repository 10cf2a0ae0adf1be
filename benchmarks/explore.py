"""Exploration benchmark: the thesis's 4.4.1 scene and the Willow Garage office (4.4.2), both
strategies, iterations beside the thesis's, wall time, iterations per second, planning-cycle times.

    python benchmarks/explore.py             # both scenes (a markdown table)
    python benchmarks/explore.py --quick     # the 4.4.1 scene only
    python benchmarks/explore.py --willow    # the Willow scene only

Each scene runs in this process after a warm-up (numba kernels compiled or loaded from the
cache); wall times are for `solve` (simulation, planning, verification; no plotting).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from topocli.explore.known import load_explore_world  # noqa: E402
from topocli.explore.model import ExploreRequest  # noqa: E402
from topocli.explore.solve import solve  # noqa: E402

SCENES = [
    ("4.4.1 partially known, 4 robots", ROOT / "maps/explore/partially_known.yaml", {}, {"topological": 1045, "frontier": 2359}),
    ("4.4.2 Willow Garage, 8 robots", ROOT / "maps/real/ros/willow-full.yaml",
     {"robots": 8, "start": (29.35, 21.75), "max_iterations": 3000}, {}),
]


def warm_up() -> None:
    world, known = load_explore_world(ROOT / "maps/explore/fig4_1b.yaml")
    solve(world, ExploreRequest(strategy="both", max_iterations=5), known)


def run(path: Path, extra: dict) -> list[dict]:
    world, known = load_explore_world(path)
    rows = []
    for strategy, more in (("topological", {}), ("frontier", {}), ("frontier", {"coordinate": False})):
        t0 = time.perf_counter()
        out = solve(world, ExploreRequest(strategy=strategy, **extra, **more), known)
        wall = time.perf_counter() - t0
        res = out.result
        rec = out.records[strategy]
        cyc = np.asarray(rec.cycle_seconds) if rec.cycle_seconds else np.zeros(1)
        label = strategy if more.get("coordinate", True) else "frontier, uncoordinated"
        rows.append({"strategy": label, "status": res.status, "iterations": res.iterations,
                     "coverage": res.coverage[-1][1], "wall": wall, "it_per_s": res.iterations / wall,
                     "cycles": len(rec.cycle_seconds), "cycle_mean": float(cyc.mean()),
                     "cycle_max": float(cyc.max()), "planning": float(cyc.sum()),
                     "verified": res.verification.passed,
                     "distance": sum(r.distance for r in res.robots)})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--willow", action="store_true", help="the Willow scene only")
    args = ap.parse_args()
    warm_up()
    header = ("| scene | strategy | status | iterations | thesis | coverage | robot distance m | wall s | "
              "iterations/s | cycles | cycle mean s | cycle max s | planning s | verified |")
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    scenes = SCENES[:1] if args.quick else SCENES[1:] if args.willow else SCENES
    for name, path, extra, thesis in scenes:
        for row in run(path, extra):
            print(f"| {name} | {row['strategy']} | {row['status']} | {row['iterations']} | "
                  f"{thesis.get(row['strategy'].split(',')[0], '-')} | {row['coverage']:.3f} | {row['distance']:.0f} | "
                  f"{row['wall']:.1f} | {row['it_per_s']:.1f} | {row['cycles']} | {row['cycle_mean']:.3f} | "
                  f"{row['cycle_max']:.3f} | {row['planning']:.1f} | {'yes' if row['verified'] else 'NO'} |",
                  flush=True)


if __name__ == "__main__":
    main()
