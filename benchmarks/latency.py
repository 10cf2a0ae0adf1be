"""Whole-command wall time of `topocli` (start-up, load, search, verification, plot, writing).

Each case runs the real command line in a fresh process (``python -m topocli ...``) several
times and prints the median, minimum and maximum wall time, with the target from issue 10.
The 300x300 raster case uses a seeded random MovingAI map written to a temporary folder.

Usage: python benchmarks/latency.py [--runs N] [--no-bytecode-cache | --bytecode-cache] [--tree CHECKOUT]
       [--only TEXT] [--skip TEXT]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def movingai_map(path: Path, size: int = 300, blocks: int = 12, seed: int = 3) -> None:
    """A seeded ``size`` x ``size`` MovingAI map with ``blocks`` rectangular obstacles."""
    rng = np.random.default_rng(seed)
    grid = np.zeros((size, size), dtype=bool)
    placed = 0
    while placed < blocks:
        w, h = rng.integers(size // 20, size // 8, 2)
        x, y = rng.integers(size // 10, size - size // 10 - max(w, h), 2)
        if grid[max(0, y - 4):y + h + 4, max(0, x - 4):x + w + 4].any():
            continue
        grid[y:y + h, x:x + w] = True
        placed += 1
    rows = ["".join("@" if c else "." for c in row) for row in grid]
    path.write_text(f"type octile\nheight {size}\nwidth {size}\nmap\n" + "\n".join(rows) + "\n")


def cases(tmp: Path) -> list[tuple[str, list[str], float | None]]:
    """(label, arguments after ``topocli``, target seconds) per row."""
    grid300 = tmp / "random300_12.map"
    movingai_map(grid300)
    return [
        ("--help", ["--help"], 0.4),
        ("validate two_blocks", ["validate", "maps/two_blocks.yaml"], 0.4),
        ("classes 400x400 K=20", ["classes", "maps/bench/random400_20.yaml", "-k", "20", "--out", "{out}"], 1.2),
        ("classes 400x400 K=20 --no-plot",
         ["classes", "maps/bench/random400_20.yaml", "-k", "20", "--no-plot", "--out", "{out}"], 0.9),
        ("classes 300x300 raster K=2",
         ["classes", str(grid300), "-k", "2", "--start", "1.5,1.5", "--goal", "298.5,298.5", "--out", "{out}"], 0.6),
        ("plan-trajectory fig3_6 --class all",
         ["plan-trajectory", "maps/trajectory/fig3_6.yaml", "--class", "all", "--out", "{out}"], 2.0),
    ]


def time_case(args: list[str], runs: int, tmp: Path, env: dict[str, str],
              tree: Path = ROOT) -> tuple[list[float], list[float], int, str]:
    """Wall and CPU (user + system) seconds of each run in ``tree``, the last exit code and
    stderr line. The run's working directory is ``tree``: ``python -m`` puts it first on the
    path, so it decides which ``topocli`` runs."""
    times, cpus, code, err = [], [], 0, ""
    for i in range(runs):
        out = tmp / f"run-{time.monotonic_ns()}-{i}"
        argv = [sys.executable, "-m", "topocli"] + [a.replace("{out}", str(out)) for a in args]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        proc = subprocess.run(argv, cwd=tree, env=env, capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        code, err = proc.returncode, proc.stderr.strip().splitlines()[-1:] and proc.stderr.strip().splitlines()[-1]
        shutil.rmtree(out, ignore_errors=True)
    return times, cpus, code, err


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3, help="runs per case (the median is reported)")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--no-bytecode-cache", action="store_true", help="set PYTHONDONTWRITEBYTECODE=1")
    mode.add_argument("--bytecode-cache", action="store_true", help="unset PYTHONDONTWRITEBYTECODE")
    ap.add_argument("--only", default=None, help="run only the cases whose label contains this text")
    ap.add_argument("--skip", default=None, help="skip the cases whose label contains this text")
    ap.add_argument("--tree", type=Path, default=ROOT,
                    help="checkout whose topocli to time (e.g. an older one, for a before/after table)")
    opts = ap.parse_args()
    env = dict(os.environ)
    env["PYTHONPATH"] = str(opts.tree.resolve()) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    if opts.no_bytecode_cache:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    elif opts.bytecode_cache:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    cache = "off" if env.get("PYTHONDONTWRITEBYTECODE") else "on"
    print(f"whole-command wall time of {opts.tree.resolve()}, {opts.runs} runs per case, bytecode cache writing {cache}, "
          f"python {sys.version.split()[0]}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f} at start")
    print("(CPU s = user + system time of the process: a guide when other jobs share the machine)")
    print(f"{'case':<38} {'median s':>9} {'min s':>7} {'max s':>7} {'CPU s':>7} {'target s':>9} {'exit':>5}  verdict")
    with tempfile.TemporaryDirectory(prefix="topocli-latency-") as tmpname:
        tmp = Path(tmpname)
        for label, args, target in cases(tmp):
            if (opts.only and opts.only not in label) or (opts.skip and opts.skip in label):
                continue
            times, cpus, code, err = time_case(args, opts.runs, tmp, env, opts.tree.resolve())
            med = statistics.median(times)
            verdict = "-" if target is None else ("ok" if med < target else "SLOW")
            print(f"{label:<38} {med:9.3f} {min(times):7.3f} {max(times):7.3f} {statistics.median(cpus):7.3f} "
                  f"{'' if target is None else f'{target:.1f}':>9} {code:5d}  {verdict}"
                  + (f"  ({err})" if code not in (0, 3) else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
