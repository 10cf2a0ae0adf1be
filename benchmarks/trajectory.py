"""Benchmark of `plan-trajectory` on the thesis's Fig. 3.6 scene and the Fig. 3.8 series (n = 2..5).

For each scene the K = 2^n cheapest non-looping homology classes are planned with `guided`
(first table: per class its QP evaluations, its cost before and after the time allocation and
corridor re-growth, and the CPU seconds of its solve, corridors to verification); each class is
then planned with `homotopy` (the homotopy class of the guided trajectory) and,
for the scenes given with --miqp-scenes, with `miqp` (the same H class, warm-started). Prints one
row per class: costs, QP evaluations, times, MIQP status and gap, and the ratio guided / miqp;
then per scene the class counts found and verified, the library wall time of `--class all`, the
CPU seconds of its classes' solves (corridors to verification), of the plot and of plan.json, and
the whole command (`topocli plan-trajectory WORLD --class all` in a fresh process, plots
included): its median wall time and its CPU time (user + sys; on a loaded machine the wall time
is mostly waiting).

Usage::

    .venv/bin/python benchmarks/trajectory.py                       # guided + homotopy, all scenes
    .venv/bin/python benchmarks/trajectory.py --miqp-scenes fig3_8_n2,fig3_8_n3 --miqp-time-limit 60
    .venv/bin/python benchmarks/trajectory.py --scenes fig3_6 --miqp-scenes none --command-runs 5
    .venv/bin/python benchmarks/trajectory.py --write-maps          # regenerate maps/trajectory/fig3_8_n*.yaml
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the CLI (topocli/__main__.py); before numpy
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from topocli.trajectory.model import TrajectoryRequest  # noqa: E402
from topocli.trajectory.planner import plan_trajectory  # noqa: E402
from topocli.world.model import World  # noqa: E402

MAPS = ROOT / "maps" / "trajectory"
SCENES = ["fig3_6", "fig3_8_n2", "fig3_8_n3", "fig3_8_n4", "fig3_8_n5"]
SERIES_SEEDS = {2: 2, 3: 3, 4: 4, 5: 5}


def series_obstacles(n: int, seed: int) -> list[np.ndarray]:
    """Random convex obstacles of the Fig. 3.8 series (seeded): centres in [2, 8]^2, circumradius
    0.7-1.2, 3-5 vertices, area >= 0.6, at least 0.7 apart and 1 away from start and goal."""
    import shapely

    rng = np.random.default_rng(seed)
    obs: list = []
    while len(obs) < n:
        c = rng.uniform(2.0, 8.0, size=2)
        R = rng.uniform(0.7, 1.2)
        k = int(rng.integers(3, 6))
        ang = np.sort(rng.uniform(0, 2 * np.pi, size=k))
        poly = shapely.Polygon(np.column_stack([c[0] + R * np.cos(ang), c[1] + R * np.sin(ang)])).convex_hull
        if poly.area < 0.6 or any(poly.distance(o) < 0.7 for o in obs):
            continue
        if poly.distance(shapely.Point(1, 1)) < 1.0 or poly.distance(shapely.Point(9, 9)) < 1.0:
            continue
        obs.append(poly)
    return [np.asarray(shapely.geometry.polygon.orient(p, 1.0).exterior.coords)[:-1] for p in obs]


def write_series_maps() -> None:
    """Write maps/trajectory/fig3_8_n{2..5}.yaml."""
    for n, seed in SERIES_SEEDS.items():
        lines = [f"# Thesis Fig. 3.8 series: {n} random convex obstacles (numpy default_rng({seed}); centres in [2,8]^2,",
                 "# circumradius 0.7-1.2, 3-5 vertices, at least 0.7 apart), start lower left, goal upper right.",
                 f"name: fig3_8_n{n}", "workspace: {xmin: 0, ymin: 0, xmax: 10, ymax: 10}",
                 "grid: {resolution: 0.1, connectivity: 8}", "obstacles:"]
        for i, ring in enumerate(series_obstacles(n, seed)):
            pts = ", ".join(f"[{x:.3f}, {y:.3f}]" for x, y in ring)
            lines.append(f"  - {{id: O{i + 1}, type: polygon, points: [{pts}]}}")
        lines += ["robots:", "  - {id: r1, start: [1.0, 1.0], goal: [9.0, 9.0], radius: 0.0}"]
        (MAPS / f"fig3_8_n{n}.yaml").write_text("\n".join(lines) + "\n")


def _world(name: str) -> World:
    return World.model_validate(yaml.safe_load((MAPS / f"{name}.yaml").read_text()))


def whole_command(name: str, qp_budget: int, runs: int) -> tuple[float, float]:
    """Median wall time and median CPU time (user + sys) of the whole `--class all` command."""
    walls, cpus = [], []
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for _ in range(runs):
        out = Path(tempfile.mkdtemp()) / "run"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "topocli", "plan-trajectory", str(MAPS / f"{name}.yaml"),
                        "--class", "all", "--qp-budget", str(qp_budget), "--out", str(out)],
                       check=True, env=env, capture_output=True)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        shutil.rmtree(out.parent, ignore_errors=True)
    return statistics.median(walls), statistics.median(cpus)


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def guided_classes(w: World, qp_budget: int):  # noqa: ANN201
    """Plan every class with `guided`; returns the result, its wall seconds, the search's CPU
    seconds and per class (by its requested-class text) the CPU seconds of its solve."""
    marks: list[tuple[str, float]] = []
    t0, c0 = time.perf_counter(), _cpu()
    g = plan_trajectory(w, TrajectoryRequest(class_spec="all", qp_budget=qp_budget),
                        progress=lambda msg: marks.append((msg, _cpu())))
    wall = time.perf_counter() - t0
    per_class, last, search_cpu = {}, c0, None
    for msg, c in marks:
        if msg.startswith("guide search"):
            search_cpu = c - c0
        elif msg.startswith("class "):
            per_class[msg.split(": cost")[0][len("class "):]] = c - last
        last = c
    return g, wall, search_cpu, per_class


def output_cpu(w: World, result) -> tuple[float, float]:  # noqa: ANN001
    """CPU seconds of the command's plot (Pillow) and of serialising plan.json, in this process."""
    from topocli.plots.trajectory import plot_trajectories
    from topocli.runs import result_json

    with tempfile.TemporaryDirectory() as tmp:
        c0 = _cpu()
        plot_trajectories(w, result, Path(tmp) / "plot.png")
        c1 = _cpu()
        result_json(result)
        return c1 - c0, _cpu() - c1


def _fmt(v: float | None, spec: str = ".4g") -> str:
    return "-" if v is None else format(v, spec)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--qp-budget", type=int, default=40, help="guided/homotopy QP evaluations per class")
    ap.add_argument("--command-runs", type=int, default=3, help="fresh-process runs of the whole command "
                    "per scene (0: skip)")
    ap.add_argument("--no-homotopy", action="store_true")
    ap.add_argument("--miqp-scenes", default="fig3_6,fig3_8_n2", help="comma list, or 'none'")
    ap.add_argument("--miqp-time-limit", type=float, default=60.0)
    ap.add_argument("--write-maps", action="store_true")
    args = ap.parse_args()
    if args.write_maps:
        write_series_maps()
        print("wrote", ", ".join(f"fig3_8_n{n}.yaml" for n in SERIES_SEEDS))
        return
    miqp_scenes = set() if args.miqp_scenes == "none" else set(args.miqp_scenes.split(","))
    runs = {}
    head = f"{'scene':10} {'H':18} {'QPs':>4} {'J before':>9} {'J after':>9} {'cpu[s]':>7}"
    print(head)
    print("-" * len(head))
    for name in args.scenes.split(","):
        runs[name] = guided_classes(_world(name), args.qp_budget)
        g, _, search_cpu, per_class = runs[name]
        for tr in g.trajectories:
            print(f"{name:10} {str(tr.H).replace(' ', ''):18} {tr.solver.qp_solves:4d} {tr.cost_initial:9.5g} "
                  f"{tr.cost:9.5g} {_fmt(per_class.get(str(tr.requested)), '7.3f')}", flush=True)
        print(f"{name:10} {'(guide search)':18} {'':4} {'':9} {'':9} {_fmt(search_cpu, '7.3f')}")
    print()
    header = (f"{'scene':10} {'H':18} {'guided J':>9} {'QPs':>4} {'t[s]':>5} {'homot J':>9} {'t[s]':>5} "
              f"{'miqp J':>9} {'gap':>7} {'status':>9} {'t[s]':>5} {'g/miqp':>6}")
    print(header)
    print("-" * len(header))
    summary = []
    ratios = []
    for name in args.scenes.split(","):
        w = _world(name)
        n = len(w.obstacles)
        g, t_all = runs[name][:2]
        n_ok = sum(t.verification.ok for t in g.trajectories)
        per_class = t_all / max(1, len(g.trajectories) + len(g.failed))
        h_ok = m_ok = 0
        for tr in g.trajectories:
            hom = mi = None
            th = tm = None
            if not args.no_homotopy:
                t1 = time.perf_counter()
                hr = plan_trajectory(w, TrajectoryRequest(class_spec=tr.h_text, method="homotopy", allow_loops=True,
                                                          qp_budget=args.qp_budget))
                th = time.perf_counter() - t1
                hom = hr.trajectories[0] if hr.trajectories else None
                h_ok += bool(hom and hom.verification.ok)
            if name in miqp_scenes:
                t1 = time.perf_counter()
                mr = plan_trajectory(w, TrajectoryRequest(class_spec=str(tr.H).replace(" ", ""), method="miqp",
                                                          time_limit=args.miqp_time_limit))
                tm = time.perf_counter() - t1
                mi = mr.trajectories[0] if mr.trajectories else None
                m_ok += bool(mi and mi.verification.ok)
            ratio = tr.cost / mi.cost if mi else None
            status = mi.solver.status.split(";")[0] if mi else "-"
            if mi and status == "optimal":
                ratios.append(ratio)
            print(f"{name:10} {str(tr.H).replace(' ', ''):18} {tr.cost:9.4g} {tr.solver.qp_solves:4d} {per_class:5.2f} "
                  f"{_fmt(hom.cost if hom else None):>9} {_fmt(th, '.2f'):>5} {_fmt(mi.cost if mi else None):>9} "
                  f"{_fmt(mi.solver.gap if mi else None, '.3g'):>7} {status[:9]:>9} {_fmt(tm, '.1f'):>5} "
                  f"{_fmt(ratio, '.3f'):>6}", flush=True)
        k = min(2 ** n, 32)
        cmd = whole_command(name, args.qp_budget, args.command_runs) if args.command_runs else (None, None)
        summary.append((name, n, k, len(g.trajectories), n_ok, h_ok if not args.no_homotopy else None,
                        m_ok if name in miqp_scenes else None, t_all, sum(runs[name][3].values()))
                       + output_cpu(w, g) + cmd)
    print()
    print(f"{'scene':10} {'n':>2} {'asked':>5} {'guided found':>12} {'verified':>8} {'homotopy ok':>11} "
          f"{'miqp ok':>7} {'guided wall[s]':>14} {'classes cpu[s]':>14} {'plot cpu[s]':>11} {'json cpu[s]':>11} "
          f"{'command wall[s]':>15} {'command cpu[s]':>14}")
    for name, n, k, found, ok, hok, mok, wall, ccls, cplot, cjson, cwall, ccpu in summary:
        print(f"{name:10} {n:2d} {k:5d} {found:12d} {ok:8d} {_fmt(hok, 'd'):>11} {_fmt(mok, 'd'):>7} {wall:14.2f} "
              f"{ccls:14.3f} {cplot:11.3f} {cjson:11.3f} {_fmt(cwall, '.2f'):>15} {_fmt(ccpu, '.2f'):>14}")
    if ratios:
        print(f"\nguided / miqp where SCIP proved optimality: {', '.join(f'{r:.3f}' for r in ratios)}")


if __name__ == "__main__":
    main()
