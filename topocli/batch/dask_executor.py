"""The Dask executor: the same jobs submitted to a Dask distributed cluster.

Workers need topocli installed, not a shared file system: each task carries its input files'
bytes (used only when the worker does not see the same files under the same paths), runs the
job through the CLI's code path into a temporary folder on the worker, and returns the run
folder's files; the client writes them as ``jobs/<id>/``. A job runs inside the worker process
(one thread per worker is the intended set-up): a job that kills its process costs Dask that
worker, and after Dask's own retries (``distributed.scheduler.allowed-failures``) the job is
recorded as failed (KilledWorker). ``dask`` is an optional extra (``topocli[dask]``), imported
only here and only when this executor is used.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from topocli.batch.expand import Job
from topocli.batch.folder import write_run_files
from topocli.batch.worker import Outcome, run_job
from topocli.errors import InputError


def connect(scheduler: Any, timeout: str = "15s"):  # noqa: ANN201 - distributed.Client
    """A client of ``scheduler`` (an address such as ``tcp://host:8786``, or a cluster object);
    ``InputError`` when dask is not installed or the scheduler cannot be reached."""
    try:
        from distributed import Client  # lazy: optional extra
    except ImportError:
        raise InputError("the dask executor needs dask[distributed]", field="--executor",
                         hint="pip install 'topocli[dask]', or use --executor local") from None
    try:
        return Client(scheduler, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"cannot reach the Dask scheduler {scheduler!r} ({exc})", field="--scheduler",
                         hint="give the address the scheduler prints, e.g. tcp://host:8786") from None


def payload(job: Job) -> dict[str, bytes]:
    """The job's input files, by path relative to the world file's folder."""
    base = Path(job.inputs[0]).parent
    return {os.path.relpath(p, base): Path(p).read_bytes() for p in job.inputs}


def remote_job(job_id: str, argv: list[str], world_at: int, inputs: list[str], shas: list[str],
               files: dict[str, bytes]) -> dict[str, Any]:
    """Run one job on a worker; return its outcome and its run folder's files (path -> bytes)."""
    from topocli.runs import sha256_of

    work = Path(tempfile.mkdtemp(prefix="topocli-batch-"))
    try:
        argv = list(argv)
        if not all(Path(p).is_file() and sha256_of(Path(p)) == s for p, s in zip(inputs, shas)):
            for rel, data in files.items():
                target = work / "inputs" / rel
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(data)
            argv[world_at] = str(work / "inputs" / Path(inputs[0]).name)
        out = work / "run"
        outcome = run_job(job_id, argv, out)
        back = ({str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}
                if outcome.completed else {})
        return {"outcome": outcome.to_dict(), "files": back}
    finally:
        shutil.rmtree(work, ignore_errors=True)


def run_dask(client: Any, jobs: list[Job], jobs_dir: Path, on_done: Callable[[Outcome], None]) -> None:
    """Submit ``jobs`` to ``client``'s cluster, write each returned run folder, report outcomes."""
    from distributed import as_completed

    futures = {}
    shipped: dict[tuple[str, ...], Any] = {}  # each world's bytes go to the cluster once, not once per job
    for job in jobs:
        if job.inputs not in shipped:
            [shipped[job.inputs]] = client.scatter([payload(job)], hash=False)
        future = client.submit(remote_job, job.id, job.argv, len(job.command), list(job.inputs),
                               list(job.input_sha256), shipped[job.inputs], pure=False,
                               key=f"topocli-{job.id}-{os.urandom(3).hex()}")
        futures[future] = job
    for future in as_completed(list(futures)):
        job = futures[future]
        try:
            answer = future.result()
        except Exception as exc:  # noqa: BLE001 - KilledWorker, a lost connection, ...
            on_done(Outcome(job.id, None, False, f"dask: {type(exc).__name__}: {exc}", 0.0, None))
            continue
        outcome = Outcome(**answer["outcome"])
        if outcome.completed:
            write_run_files(jobs_dir, job.id, answer["files"])
        on_done(outcome)
