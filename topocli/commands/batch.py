"""``topocli batch SWEEP.yaml``: every job of a sweep, locally or on a Dask cluster.

A thin wrapper around ``topocli.batch.sweep.run_sweep`` (imported inside the command: ``--help``
must not pay for it).
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from topocli.commands import common
from topocli.commands.common import INTERRUPTED, fail
from topocli.errors import InputError


def batch(
    sweep: Path = typer.Argument(..., help="sweep file (YAML): name and jobs; schema in schemas/batch-sweep.json"),
    executor: str = typer.Option("local", "--executor", help="local (process pool) or dask"),
    workers: Optional[int] = typer.Option(None, "--workers", help="local: jobs at once (default: the cores)"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="dask: scheduler address, tcp://host:8786"),
    retries: int = typer.Option(0, "--retries", help="try a failed job this many more times"),
    out: Optional[Path] = typer.Option(None, "--out", help="batch folder (default runs/batch/<name>-<stamp>); "
                                       "an earlier one of the same sweep is resumed"),
    dry_run: bool = typer.Option(False, "--dry-run", help="list the jobs (and which are done) and stop"),
) -> None:
    """Run a sweep: one run folder per job, results.csv, summary.png and batch.json."""
    from topocli.batch.sweep import dry_run as list_jobs
    from topocli.batch.sweep import run_sweep

    try:
        if dry_run:
            listed = list_jobs(sweep, out)
            for job, done in listed:
                typer.echo(f"{job.id}  {'done ' if done else 'to run'}  {job.label()}")
            typer.echo(f"{len(listed)} jobs, {sum(1 for _, d in listed if d)} done", err=True)
            return
        report = run_sweep(sweep, out=out, executor=executor, workers=workers, scheduler=scheduler,
                           retries=retries)
    except InputError as err:
        fail(err)
        return
    except KeyboardInterrupt:
        common._reported.append(True)  # said here: the entry point must not add "nothing was written"
        typer.echo("batch: interrupted; the complete run folders are kept: run it again with the same --out "
                   "to resume", err=True)
        raise typer.Exit(INTERRUPTED) from None
    c = report.counts
    typer.echo(f"batch: {c['jobs']} jobs ({c['run']} run, {c['skipped']} skipped), {c['failed']} failed"
               + (f", {c['scen_mismatched']} of {c['scen_checked']} .scen rows off their optimal length"
                  if c["scen_checked"] else "") + f" -> {report.folder}", err=True)
    for r in report.rows:
        if r["status"] == "failed":
            typer.echo(f"  failed {r['job_id']} {r['command']} {r['world']}: {r['message']}", err=True)
    if not report.parquet:
        typer.echo("  (results.parquet not written: pyarrow is not installed (pip install 'topocli[parquet]'); "
                   "results.csv has the rows)", err=True)
    if report.exit_code:
        raise typer.Exit(report.exit_code)


def register(app: typer.Typer) -> None:
    """Add ``batch`` to ``app``."""
    app.command("batch")(batch)


def schemas() -> dict[str, type]:
    """Schema file stem -> model: the sweep file."""
    from topocli.batch.model import Sweep

    return {"batch-sweep": Sweep}
