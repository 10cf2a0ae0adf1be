"""``run_sweep``: the library call behind ``topocli batch``.

Expand the sweep (every job checked before anything is written), pick or resume the batch
folder, run the jobs that have no complete run folder (with retries), then write the results
table, ``summary.png`` and the sweep manifest ``batch.json``.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from topocli import __version__
from topocli.batch import folder as batch_folder
from topocli.batch.expand import Job, expand
from topocli.batch.model import Sweep
from topocli.batch.table import row, to_csv, to_parquet
from topocli.batch.worker import Outcome
from topocli.errors import InputError


def load_sweep(path: Path) -> Sweep:
    """Read and validate a sweep file (YAML or JSON); ``InputError`` naming the field."""
    import yaml
    from pydantic import ValidationError

    from topocli.errors import from_validation

    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(f"cannot read the sweep file ({exc.strerror})", file=str(path)) from None
    except yaml.YAMLError as exc:
        raise InputError(f"not valid YAML ({exc})", file=str(path)) from None
    try:
        return Sweep.model_validate(data)
    except ValidationError as exc:
        raise from_validation(exc).with_file(str(path)) from None


@dataclass
class BatchReport:
    """What a batch did: its folder, rows, counts and the exit code."""

    folder: Path
    rows: list[dict[str, Any]]
    counts: dict[str, int]
    parquet: bool
    exit_code: int
    jobs: list[Job] = field(default_factory=list)


class Progress:
    """``jobs done, failed, time left`` on one stderr line, only on a terminal."""

    def __init__(self, total: int) -> None:
        self.total, self.done, self.failed = total, 0, 0
        self.t0 = time.perf_counter()
        self.active = sys.stderr.isatty() and total > 0

    def tick(self, outcome: Outcome) -> None:
        self.done += 1
        self.failed += 0 if outcome.completed else 1
        if self.active:
            spent = time.perf_counter() - self.t0
            left = spent / self.done * (self.total - self.done)
            sys.stderr.write(f"\r  batch: {self.done}/{self.total} done, {self.failed} failed, "
                             f"~{left:.0f} s left   ")
            sys.stderr.flush()

    def close(self) -> None:
        if self.active:
            sys.stderr.write("\r" + " " * 70 + "\r")


def execute_jobs(jobs: list[Job], jobs_dir: Path, executor: str, workers: int, client: Any, retries: int,
             progress: Progress) -> dict[str, Outcome]:
    """Run ``jobs``, retrying failed ones up to ``retries`` times; job id -> last outcome."""
    from topocli.batch.local import prewarm, run_local

    outcomes: dict[str, Outcome] = {}
    queue = list(jobs)
    for attempt in range(1, retries + 2):
        finished: list[Outcome] = []

        def done(outcome: Outcome) -> None:
            outcome.attempts = attempt
            finished.append(outcome)
            if outcome.completed or attempt == retries + 1:
                progress.tick(outcome)

        if executor == "dask":
            from topocli.batch.dask_executor import run_dask

            run_dask(client, queue, jobs_dir, done)
        else:
            prewarm(grid_maps=any(j.world.lower().endswith(".map") or len(j.inputs) > 1 for j in queue))
            run_local([(j.id, j.argv, jobs_dir / j.id) for j in queue], workers, done)
        by_id = {j.id: j for j in queue}
        outcomes.update({o.job_id: o for o in finished})
        queue = [by_id[o.job_id] for o in finished if not o.completed]
        for job in queue:
            batch_folder.clear_partial(jobs_dir, job)
        if not queue:
            break
    return outcomes


def run_sweep(sweep_file: Path, *, out: Path | None = None, executor: str = "local", workers: int | None = None,
              scheduler: Any = None, retries: int = 0) -> BatchReport:
    """Run every job of a sweep and write its batch folder.

    Parameters
    ----------
    sweep_file
        The sweep (``topocli.batch.model.Sweep`` as YAML).
    out
        The batch folder (default ``runs/batch/<name>-<timestamp>``); an earlier batch folder of
        the same sweep is resumed: jobs with a complete, matching run folder are skipped.
    executor
        ``local`` (forked processes) or ``dask``.
    workers
        Local processes at once (default: the usable cores).
    scheduler
        Dask scheduler address (or a cluster object) for ``executor="dask"``.
    retries
        How many more times a failed job is tried.

    Returns
    -------
    BatchReport
        Exit code 0 when every job wrote its run folder and every checked ``.scen`` row matched;
        4 when a row did not match or a job's answer failed its verification; 5 when a job failed.

    Raises
    ------
    InputError
        Bad sweep, folder, executor or options; nothing was written.
    """
    t0 = time.perf_counter()
    sweep = load_sweep(sweep_file)
    jobs = expand(sweep, str(sweep_file))
    if executor not in ("local", "dask"):
        raise InputError(f"unknown executor {executor!r}", field="--executor", hint="local or dask")
    if executor == "dask" and scheduler is None:
        raise InputError("the dask executor needs a scheduler", field="--scheduler", hint="e.g. tcp://host:8786")
    if retries < 0:
        raise InputError(f"must be >= 0, got {retries}", field="--retries")
    workers = len(os.sched_getaffinity(0)) if workers is None else workers
    if workers < 1:
        raise InputError(f"must be >= 1, got {workers}", field="--workers")
    target = out if out is not None else batch_folder.default_folder(sweep.name)
    resumed = batch_folder.check_folder(target, sweep.name)
    client = None
    if executor == "dask":
        from topocli.batch.dask_executor import connect

        client = connect(scheduler)
    try:
        jobs_dir = target / "jobs"
        jobs_dir.mkdir(parents=True, exist_ok=True)
        previous = batch_folder.previous_outcomes(target) if resumed else {}
        if not resumed:  # from now on the folder is this sweep's, resumable even after a crash
            _write_manifest(target, sweep.name, sweep_file, jobs, {}, {"started": True})
        todo = [j for j in jobs if not batch_folder.is_complete(j, jobs_dir / j.id)]
        for job in todo:
            batch_folder.clear_partial(jobs_dir, job)
        progress = Progress(len(todo))
        try:
            ran = execute_jobs(todo, jobs_dir, executor, workers, client, retries, progress)
        finally:
            progress.close()
    finally:
        if client is not None:
            client.close()
    records = {}
    for job in jobs:
        if job.id in ran:
            records[job.id] = ran[job.id].to_dict()
        else:
            records[job.id] = {**previous.get(job.id, {}), "completed": True, "skipped": True}
    rows = [row(j, records[j.id], jobs_dir / j.id) for j in jobs]
    counts = {"jobs": len(jobs), "run": len(todo), "skipped": len(jobs) - len(todo),
              "failed": sum(1 for r in rows if r["status"] == "failed"),
              "unverified": sum(1 for r in rows if r["status"] == "unverified"),
              "scen_checked": sum(1 for r in rows if r["optimal_match"] is not None),
              "scen_mismatched": sum(1 for r in rows if r["optimal_match"] is False)}
    batch_folder.write_atomic(target / "results.csv", to_csv(rows))
    parquet = to_parquet(rows, target / "results.parquet")
    if rows:
        from topocli.batch.summary import plot_summary

        plot_summary(rows, target / "summary.png", f"{sweep.name}: {len(rows)} jobs")
    code = 5 if counts["failed"] else 4 if counts["scen_mismatched"] or counts["unverified"] else 0
    _write_manifest(target, sweep.name, sweep_file, jobs, records, {
        "executor": executor, "workers": workers if executor == "local" else None,
        "scheduler": str(scheduler) if executor == "dask" else None, "retries": retries, "resumed": resumed,
        "wall_time_s": round(time.perf_counter() - t0, 3), "counts": counts, "parquet": parquet,
        "exit_code": code})
    return BatchReport(target, rows, counts, parquet, code, jobs)


def _write_manifest(target: Path, name: str, sweep_file: Path, jobs: list[Job], records: dict[str, Any],
                    run: dict[str, Any]) -> None:
    """Write ``batch.json`` (and ``sweep.yaml``, the sweep as read) atomically."""
    from topocli.runs import sha256_of

    jobs_dir = target / "jobs"
    manifest = {
        "schema": "topocli.batch/1", "name": name, "topocli_version": __version__,
        "sweep_file": str(sweep_file), "sweep_sha256": sha256_of(sweep_file),
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"), **run,
        "jobs": [{"id": j.id, "spec": j.spec, "command": " ".join(j.command), "world": j.world,
                  "inputs": [{"path": p, "sha256": s} for p, s in zip(j.inputs, j.input_sha256)],
                  "options": j.options, "scen": j.scen, "argv": ["topocli", *j.argv, "--out", str(jobs_dir / j.id)],
                  "outcome": records.get(j.id)} for j in jobs],
    }
    batch_folder.write_atomic(target / "sweep.yaml", sweep_file.read_bytes())
    batch_folder.write_atomic(target / batch_folder.MANIFEST, json.dumps(manifest, indent=1, default=str) + "\n")


def dry_run(sweep_file: Path, out: Path | None = None) -> list[tuple[Job, bool]]:
    """The sweep's jobs, each with whether ``out`` already holds its complete run folder."""
    sweep = load_sweep(sweep_file)
    jobs = expand(sweep, str(sweep_file))
    done = out is not None and batch_folder.check_folder(out, sweep.name)
    return [(j, done and batch_folder.is_complete(j, out / "jobs" / j.id)) for j in jobs]
