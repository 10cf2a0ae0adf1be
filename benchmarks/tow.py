"""Benchmark `tow`: ground simulation steps per second (1, 2, 3 robots) and aerial solve times.

Run: .venv/bin/python benchmarks/tow.py

The per-step program is solved by building the 6-variable conic problem for Clarabel directly
(topocli.tow.ground.solve_twist). The same program compiled once in cvxpy with Parameters and
re-solved (CvxpyTwistSolver) is timed alongside, to show why: its solves alone run at about
250/s, barely above the 200 steps/s target before any of the rest of a step is counted.
"""

from __future__ import annotations

import math
import time

import numpy as np

from topocli.tow.aerial import solve_relaxation
from topocli.tow.equilibria import four_bar_equilibria
from topocli.tow.ground import CvxpyTwistSolver, cable_rows, rot
from topocli.tow.ground_model import GroundScene
from topocli.tow.simulate import TowSystem, simulate_scene, verification_of

SUPPORTS = [[0.5, 0.0], [-0.4, 0.4], [-0.4, -0.4]]
ROBOTS = [
    dict(id="a", anchor=[0.6, 0.0], cable_length=1.0),
    dict(id="b", anchor=[0.3, 0.4], cable_length=1.1),
    dict(id="c", anchor=[0.3, -0.4], cable_length=1.1),
]


def ground_scene(m: int, duration: float = 20.0) -> GroundScene:
    robots = [dict(r, motion=[dict(kind="line", velocity=[0.4, 0.05], duration=duration / 2),
                              dict(kind="arc", center=[4.0, 3.0], angle=0.6, duration=duration / 2)])
              for r in ROBOTS[:m]]
    return GroundScene.model_validate(dict(payload=dict(mass=3.0, mu=0.5, supports=SUPPORTS),
                                           robots=robots, simulation=dict(dt=0.02)))


def cvxpy_steps_per_second(m: int, steps: int = 150) -> float:
    sc = ground_scene(m)
    sy = TowSystem.from_scene(sc)
    solver = CvxpyTwistSolver(m, sy.B, sy.w)
    rng = np.random.default_rng(0)
    ang = rng.uniform(-math.pi, math.pi, (steps, m))
    t0 = time.perf_counter()
    for k in range(steps):
        u = np.column_stack([np.cos(ang[k]), np.sin(ang[k])]) @ rot(0.0)
        solver.solve(cable_rows(u, sy.anchors), np.full(m, 0.3))
    return steps / (time.perf_counter() - t0)


def main() -> None:
    print("ground towing (dt = 0.02 s, 1000 steps, line then arc)")
    print(f"{'robots':>6} | {'steps/s (Clarabel direct)':>26} | {'solves/s (cvxpy, Parameters)':>29}"
          f" | {'taut cables/step':>16} | verified")
    print("-" * 98)
    for m in (1, 2, 3):
        sc = ground_scene(m)
        simulate_scene(sc)  # warm-up
        best = 0.0
        for _ in range(3):
            trace, _ = simulate_scene(sc)
            best = max(best, (len(trace.times) - 1) / trace.wall)
        ok = verification_of(trace).passed
        taut = float(np.mean(np.sum(trace.tensions[:-1] > 1e-9, axis=1)))
        print(f"{m:>6} | {best:>26.0f} | {cvxpy_steps_per_second(m):>29.0f} | {taut:>16.2f} | {ok}")
    print()
    print("aerial direct problem (convex relaxation with cvxpy + Clarabel; median of 20)")
    print(f"{'case':>26} | {'prob.solve (ms)':>15} | {'with problem build (ms)':>23}")
    print("-" * 72)
    cases = {
        "n = 1 pendulum": (np.array([[0.0, 2.0]]), 1.0, 1.0),
        "n = 2 planar": (np.array([[0.0, 2.0], [1.6, 2.2]]), 1.0, 1.0),
        "n = 3 spatial": (np.array([[0.0, 0.8, 2.0], [-0.7, -0.4, 2.0], [0.7, -0.4, 2.0]]), 1.0, 1.0),
    }
    for name, (q, l, R) in cases.items():
        solve, total = [], []
        for _ in range(20):
            t0 = time.perf_counter()
            s = solve_relaxation(q, l, R, 1.0, 9.81)
            total.append(time.perf_counter() - t0)
            solve.append(s.solve_time_s)
        print(f"{name:>26} | {1e3 * np.median(solve):>15.1f} | {1e3 * np.median(total):>23.1f}")
    q = np.array([[0.0, 0.0], [1.6, 0.3]])
    t0 = time.perf_counter()
    eqs = four_bar_equilibria(q, 1.75, 1.55)
    dt = time.perf_counter() - t0
    print(f"{'n = 2 equilibria (Fig 5.6)':>26} | {1e3 * dt:>15.1f} | {len(eqs)} equilibria found")


if __name__ == "__main__":
    main()
