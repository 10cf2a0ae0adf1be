"""Speed of ``topocli batch`` (issue 14's targets), printed as a table.

1. A 40-job sweep of small ``classes`` runs (the 40 bundled ``.scen`` rows, k = 1, 8-connected,
   no plot): one ``topocli`` process per job one after the other (how it was done by hand), the
   local executor with one worker (jobs one after the other in forked children), and with
   ``--workers N`` (default: the cores). Target: the local executor >= 1.7x faster than one after
   the other on 2 cores.
2. Overhead per job on a Dask ``LocalCluster`` (processes, 2 workers, 1 thread each): the same
   40 jobs; overhead = (workers x wall - sum of the jobs' own CLI seconds) / jobs, i.e. the time
   per job not spent inside the CLI call (submission, transfer of inputs and run-folder files,
   writing them on the client); plus the round trip of an empty task. Target: < 50 ms.

Usage: python benchmarks/batch.py [--workers N] [--skip-processes] [--skip-dask]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from topocli.batch.expand import expand  # noqa: E402
from topocli.batch.model import Sweep  # noqa: E402
from topocli.batch.sweep import Progress, execute_jobs  # noqa: E402

SWEEP = Sweep.model_validate({"name": "bench", "jobs": [{"command": "classes", "scen": "maps/sweeps/*.scen",
                                                         "options": {"k": 1, "connectivity": 8, "no_plot": True}}]})


def _local(jobs, workers: int, tmp: Path) -> tuple[float, list]:
    folder = tmp / f"local{workers}" / "jobs"
    folder.mkdir(parents=True)
    t0 = time.perf_counter()
    outcomes = execute_jobs(jobs, folder, "local", workers, None, 0, Progress(0))
    return time.perf_counter() - t0, list(outcomes.values())


def _processes(jobs, tmp: Path) -> float:
    t0 = time.perf_counter()
    for job in jobs:
        subprocess.run([sys.executable, "-m", "topocli", *job.argv, "--out", str(tmp / "proc" / job.id)],
                       check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    return time.perf_counter() - t0


def _noop() -> int:
    return 0


def _dask(jobs, tmp: Path) -> tuple[float, list, float]:
    from distributed import Client, LocalCluster

    with LocalCluster(processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("topocli.search.classes").search.classes.warm_up())  # imports, kernels
        trips = []
        for _ in range(20):
            t0 = time.perf_counter()
            client.submit(_noop, pure=False).result()
            trips.append(time.perf_counter() - t0)
        folder = tmp / "dask" / "jobs"
        folder.mkdir(parents=True)
        t0 = time.perf_counter()
        outcomes = execute_jobs(jobs, folder, "dask", 2, client, 0, Progress(0))
        wall = time.perf_counter() - t0
    return wall, list(outcomes.values()), sorted(trips)[len(trips) // 2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=len(os.sched_getaffinity(0)))
    parser.add_argument("--skip-processes", action="store_true", help="skip one topocli process per job")
    parser.add_argument("--skip-dask", action="store_true")
    args = parser.parse_args()
    os.chdir(ROOT)
    jobs = expand(SWEEP)
    load = os.getloadavg()[0]
    tmp = Path(tempfile.mkdtemp(prefix="topocli-bench-batch-"))
    try:
        rows = []
        if not args.skip_processes:
            rows.append(("one topocli process per job, one after the other", _processes(jobs, tmp), None))
        one, outcomes = _local(jobs, 1, tmp)
        rows.append(("local executor, --workers 1", one, outcomes))
        many, outcomes = _local(jobs, args.workers, tmp)
        rows.append((f"local executor, --workers {args.workers}", many, outcomes))
        base = rows[0][1]
        print(f"{len(jobs)} classes jobs (k=1, 8-connected, no plot), {os.cpu_count()} cores, "
              f"load average {load:.1f} at the start\n")
        print("| how | wall s | jobs/s | speed-up vs first row | vs --workers 1 | failed |")
        print("|---|---:|---:|---:|---:|---:|")
        for name, wall, outs in rows:
            failed = "" if outs is None else sum(1 for o in outs if not o.completed)
            print(f"| {name} | {wall:.1f} | {len(jobs) / wall:.2f} | {base / wall:.2f}x | {one / wall:.2f}x | {failed} |")
        if not args.skip_dask:
            wall, outs, trip = _dask(jobs, tmp)
            inside = sum(o.seconds for o in outs)
            overhead = (2 * wall - inside) / len(jobs)
            print("\n| Dask LocalCluster (2 worker processes, 1 thread each) | value |")
            print("|---|---:|")
            print(f"| wall s for the {len(jobs)} jobs | {wall:.2f} |")
            print(f"| sum of the jobs' own CLI seconds | {inside:.2f} |")
            print(f"| overhead per job: (2 x wall - sum) / jobs | {overhead * 1000:.0f} ms |")
            print(f"| round trip of an empty task (median of 20) | {trip * 1000:.1f} ms |")
            print(f"| failed | {sum(1 for o in outs if not o.completed)} |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
