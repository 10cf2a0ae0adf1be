"""Speed of ``topocli batch`` (issue 14's targets), printed as a table.

1. A 40-job sweep of small ``classes`` runs (the 40 bundled ``.scen`` rows, k = 1, 8-connected,
   no plot): one ``topocli`` process per job one after the other (how it was done by hand), the
   local executor with one worker (its pool of long-lived forked workers, one job at a time), and
   with ``--workers N`` (default: the cores). The batch process is warmed (imports, kernels) once
   before both local rows, as ``topocli batch`` does once per batch, so the rows compare the jobs'
   execution. Besides wall seconds: the jobs' own seconds measured inside the workers (their sum,
   and per job) and the CPU seconds of the workers and of the batch process (user + sys; on a
   loaded machine CPU is the fair measure). Target: ``--workers 2`` >= 1.7x faster than
   ``--workers 1`` on 2 idle cores, and far faster than one process per job.
2. Overhead per job on a Dask ``LocalCluster`` (processes, 2 workers, 1 thread each): the same
   40 jobs; overhead = (workers x wall - sum of the jobs' own CLI seconds) / jobs, i.e. the time
   per job not spent inside the CLI call (submission, transfer of inputs and run-folder files,
   writing them on the client); plus the round trip of an empty task. Target: < 50 ms.

Usage: python benchmarks/batch.py [--workers N] [--skip-processes] [--skip-dask]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from topocli.batch.expand import expand  # noqa: E402
from topocli.batch.local import prewarm  # noqa: E402
from topocli.batch.model import Sweep  # noqa: E402
from topocli.batch.sweep import Progress, execute_jobs  # noqa: E402

SWEEP = Sweep.model_validate({"name": "bench", "jobs": [{"command": "classes", "scen": "maps/sweeps/*.scen",
                                                         "options": {"k": 1, "connectivity": 8, "no_plot": True}}]})


def _cpu(who: int) -> float:
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def _timed(run) -> tuple[float, float, float]:  # noqa: ANN001 - a callable
    """(wall s, CPU s of the reaped child processes, CPU s of this process) of ``run()``."""
    c0, s0, t0 = _cpu(resource.RUSAGE_CHILDREN), _cpu(resource.RUSAGE_SELF), time.perf_counter()
    run()
    return time.perf_counter() - t0, _cpu(resource.RUSAGE_CHILDREN) - c0, _cpu(resource.RUSAGE_SELF) - s0


def _local(jobs, workers: int, tmp: Path) -> tuple[tuple[float, float, float], list]:
    folder = tmp / f"local{workers}" / "jobs"
    folder.mkdir(parents=True)
    outcomes: dict = {}
    times = _timed(lambda: outcomes.update(execute_jobs(jobs, folder, "local", workers, None, 0, Progress(0))))
    return times, list(outcomes.values())


def _processes(jobs, tmp: Path) -> tuple[float, float, float]:
    def run() -> None:
        for job in jobs:
            subprocess.run([sys.executable, "-m", "topocli", *job.argv, "--out", str(tmp / "proc" / job.id)],
                           check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})

    return _timed(run)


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
        warm = _timed(lambda: prewarm(grid_maps=True))[0]
        one, outcomes = _local(jobs, 1, tmp)
        rows.append(("local executor, --workers 1", one, outcomes))
        many, outcomes = _local(jobs, args.workers, tmp)
        rows.append((f"local executor, --workers {args.workers}", many, outcomes))
        base = rows[0][1][0]
        print(f"{len(jobs)} classes jobs (k=1, 8-connected, no plot), {os.cpu_count()} cores, "
              f"load average {load:.1f} at the start; warming the batch process took {warm:.2f} s (once)\n")
        print("| how | wall s | jobs/s | speed-up vs first row | vs --workers 1 | jobs' own s (sum) | "
              "per job ms | CPU s workers | CPU s batch process | failed |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for name, (wall, child_cpu, own_cpu), outs in rows:
            failed = inside = per_job = ""
            if outs is not None:
                failed = sum(1 for o in outs if not o.completed)
                inside_s = sum(o.seconds for o in outs)
                inside, per_job = f"{inside_s:.2f}", f"{1000 * inside_s / len(outs):.0f}"
            print(f"| {name} | {wall:.2f} | {len(jobs) / wall:.2f} | {base / wall:.2f}x | {one[0] / wall:.2f}x | "
                  f"{inside} | {per_job} | {child_cpu:.2f} | {own_cpu:.2f} | {failed} |")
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
            print(f"| local --workers {args.workers} wall / Dask wall | {many[0] / wall:.2f} |")
            print(f"| failed | {sum(1 for o in outs if not o.completed)} |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
