"""Speed of the cable dynamics (thesis 6.5.2): steps per second, real-time factor, LCP sizes and
Lemke pivots, for chains of several lengths dragged through a field of free disks.

    .venv/bin/python benchmarks/dynamics.py            # the table (about a minute)
    .venv/bin/python benchmarks/dynamics.py --markdown

The scene: two robots 12 m apart drive straight up at 0.5 m/s for ``--seconds`` simulated
seconds, the cable (n segments) between them sweeping ``N`` disks (two staggered rows) up
against each other and the top wall, so most steps carry an LCP. The first run of each
configuration compiles nothing (numba caches on disk); a warm-up run is excluded from timing.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from topocli.dynamics.control import Gains
from topocli.dynamics.model import Scene, chain_from_polyline, pack_state
from topocli.dynamics.simulator import Simulator


def scene(n: int, n_obj: int, delta: float = 0.05) -> tuple[Scene, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """The benchmark scene: chain, disks, and the robots' straight paths."""
    left, right = np.array([9.0, 6.0]), np.array([21.0, 6.0])
    chain_q, L = chain_from_polyline(np.array([left, [15.0, 4.0], right]), n)
    per_row = (n_obj + 1) // 2
    xs = np.linspace(10.5, 19.5, per_row)
    centres = [(x, 12.0) for x in xs] + [(x + 0.9, 16.0) for x in xs[: n_obj - per_row]]
    radii = np.full(n_obj, 0.6)
    rho = 0.2  # cable, kg/m
    sc = Scene(L=L, m=rho * L, m_left=10.0, m_right=10.0, r_end=0.4, radii=radii, m_obj=np.full(n_obj, 4.0),
               c_v=0.2, c_s=2.0, bounds=np.array([0.0, 0.0, 30.0, 30.0]), delta=delta)
    q0 = pack_state(chain_q, np.array(centres))
    paths = (np.array([left, [9.0, 26.0]]), np.array([right, [21.0, 26.0]]))
    return sc, q0, paths


def run(n: int, n_obj: int, dt: float, seconds: float) -> dict:
    sc, q0, paths = scene(n, n_obj)
    g = Gains.critically_damped(10.0, 2.0, 60.0, 0.5, 1.0)
    sim = Simulator(sc, q0, np.zeros_like(q0), dt, paths, (g, g), (0.0, 1.0))
    t0, c0 = time.perf_counter(), time.process_time()
    out = sim.run(seconds)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    st = out.stats
    return {"n": n, "objects": n_obj, "dt": dt, "sim_s": out.time, "wall_s": wall, "steps_per_s": out.steps / wall,
            "rtf": out.time / wall, "cpu_s": cpu, "rtf_cpu": out.time / cpu, "lcp_share": st["lcp_steps"] / max(out.steps, 1),
            "mean_m": st["mean_contacts"], "max_m": st["max_contacts"], "mean_piv": st["mean_pivots"],
            "max_piv": st["max_pivots"], "residual": st["max_residual"], "min_dist": st["min_distance"],
            "fails": st["lemke_failures"], "word_changes": out.word_changes}


def replan_row(world_path: Path, planner: str) -> dict:
    """Seconds of one 6.5.27 re-plan from the world's initial state (cable word and target word of
    the static plan), as the simulator's trigger would call it."""
    from topocli.dynamics.model import resample_polyline
    from topocli.dynamics.simulator import SimState
    from topocli.separate.models import SeparateRequest
    from topocli.separate.problem import build_problem
    from topocli.separate.simulate import Replanner, goal_sides
    from topocli.separate.solve import solve
    from topocli.world.load import load_world

    world = load_world(world_path)
    static = solve(world, SeparateRequest(planner=planner))
    problem = build_problem(world, "either", None)
    paths = [np.asarray(r.path) for r in static.robots]
    rep = Replanner(world=world, enclose="either", resolution=None, sides=goal_sides(problem, *paths),
                    max_states=200_000, margin=0.01 * problem.graph.occupancy.resolution)
    centres = np.array([ob.center for ob in world.obstacles], dtype=float)
    state = SimState(time=0.0, joints=resample_polyline(np.asarray(world.cable), 40), centres=centres,
                     cable_word=problem.cable_word, target_word=tuple(static.cable.h), trigger="benchmark")
    t0 = time.perf_counter()
    plan = rep(state)
    sec = time.perf_counter() - t0
    return {"world": world.name, "grid": f"{problem.graph.nx}x{problem.graph.ny}", "target": static.cable.h_text,
            "candidates": plan.candidates if plan else 0, "cost": plan.cost if plan else float("nan"),
            "static_cost": static.cost, "seconds": sec}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per row")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    run(10, 2, 1e-3, 0.2)  # warm-up (loads the compiled kernels)
    rows = [run(n, no, dt, args.seconds) for n, no, dt in ((20, 10, 1e-3), (40, 10, 1e-3), (40, 10, 5e-4), (80, 10, 1e-3))]
    cols = [("n", "{:d}"), ("objects", "{:d}"), ("dt", "{:g}"), ("sim_s", "{:.1f}"), ("wall_s", "{:.2f}"),
            ("steps_per_s", "{:.0f}"), ("rtf", "{:.1f}"), ("cpu_s", "{:.2f}"), ("rtf_cpu", "{:.1f}"), ("lcp_share", "{:.2f}"), ("mean_m", "{:.1f}"),
            ("max_m", "{:d}"), ("mean_piv", "{:.1f}"), ("max_piv", "{:d}"), ("residual", "{:.1e}"),
            ("min_dist", "{:.1e}"), ("fails", "{:d}"), ("word_changes", "{:d}")]
    head = [c for c, _ in cols]
    lines = [[fmt.format(r[c]) for c, fmt in cols] for r in rows]
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for ln in lines:
            print("| " + " | ".join(ln) + " |")
    else:
        widths = [max(len(h), *(len(ln[i]) for ln in lines)) for i, h in enumerate(head)]
        print("  ".join(h.rjust(w) for h, w in zip(head, widths)))
        for ln in lines:
            print("  ".join(v.rjust(w) for v, w in zip(ln, widths)))
    print(f"load average at the end: {' '.join(f'{x:.1f}' for x in os.getloadavg())} (2 cores; other jobs share them)")
    maps = Path(__file__).resolve().parents[1] / "maps" / "separate"
    print()
    print("re-plan (eq. 6.5.27 + sequential class searches) from the initial state:")
    print(f"{'world':>10} {'grid':>8} {'target word':>22} {'pairs':>6} {'cost':>9} {'static':>9} {'seconds':>8}")
    for name, planner in (("fig6_17.yaml", "sequential"), ("grid100.yaml", "decoupled")):
        r = replan_row(maps / name, planner)
        print(f"{r['world']:>10} {r['grid']:>8} {r['target']:>22} {r['candidates']:>6} {r['cost']:>9.3f} "
              f"{r['static_cost']:>9.3f} {r['seconds']:>8.2f}")
    print("columns: rtf = simulated / wall seconds; rtf_cpu = simulated / this process's CPU seconds; lcp_share = steps with an LCP; mean_m / max_m = LCP size;"
          " piv = Lemke pivots per LCP; residual = largest complementarity residual; min_dist = smallest distance"
          " function at any step start (negative: penetration)")


if __name__ == "__main__":
    main()
