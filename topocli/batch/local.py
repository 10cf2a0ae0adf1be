"""The local executor: a pool of ``workers`` long-lived forked processes, each running many jobs.

Each worker is forked once from the batch process (which has already imported the CLI, loaded
the search kernel and, for grid maps, the grid readers) and then runs job after job, so what a
job imports lazily or caches (scipy.ndimage for a grid map, cvxpy for a convex program, numba's
dispatch) is paid once per worker, not once per job, as on a Dask worker. A job that raises
ends as a failed outcome inside its worker; a job that calls ``os._exit`` or is killed
(SIGKILL, out of memory) ends its worker: the job is recorded as failed with the last line it
printed and a fresh worker is forked for the jobs left, so one crash never stops the others.
Workers are not daemonic processes, so a job may start processes of its own (``separate``'s
two searches); they die with the batch process (``PR_SET_PDEATHSIG``), however it ends.
"""

from __future__ import annotations

import ctypes
import fcntl
import multiprocessing
import os
import signal
import sys
import tempfile
import traceback
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any

from topocli.batch.worker import Outcome, last_line, run_job

Task = tuple[str, list[str], Path]
"""(job id, argv after ``topocli`` without ``--out``, run folder)."""

_PR_SET_PDEATHSIG = 1
LOG_TAIL = 65536
"""Bytes of a job's output read back for its failure message."""


def prewarm(grid_maps: bool = False) -> None:
    """Import what the jobs need once, before forking (the workers share it). ``grid_maps``:
    also the grid readers (scipy.ndimage, scipy.sparse: ~0.7 s of imports that every worker
    would otherwise pay). No threads may run at fork time, so nothing here starts one."""
    import topocli.cli  # noqa: F401
    import topocli.world.load  # noqa: F401
    from topocli.search.classes import warm_up

    if grid_maps:
        import topocli.world.map_server  # noqa: F401
        import topocli.world.movingai  # noqa: F401
    try:
        warm_up()  # loads the numba kernels (from the disk cache) here once, not in every worker
    except ImportError:  # numba missing: the jobs run the Python engine
        pass


def log_tail(fd: int) -> str:
    """The last line a job printed into its worker's log file ``fd``."""
    size = os.fstat(fd).st_size
    data = os.pread(fd, LOG_TAIL, max(0, size - LOG_TAIL))
    return last_line(data.decode("utf-8", "replace"))


def _die_with_parent() -> None:
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
        except (OSError, AttributeError):
            pass


def _serve(conn: Any, log_fd: int, foreign: list[int]) -> None:
    """A worker's life: receive a task, run it with stdout and stderr in the log, send the
    outcome; stop at ``None`` or when the batch process has gone."""
    for fd in foreign:  # the parent's pipe ends (this worker's and the others'), inherited by the fork
        os.close(fd)
    _die_with_parent()
    # O_APPEND: after the log is truncated for a new job, every write (Python's and C's) lands at
    # its start, whatever offset a stream had cached.
    fcntl.fcntl(log_fd, fcntl.F_SETFL, fcntl.fcntl(log_fd, fcntl.F_GETFL) | os.O_APPEND)
    os.dup2(log_fd, 1)
    os.dup2(log_fd, 2)
    # Python-level streams too: the parent's may be replaced (a test runner, a notebook).
    sys.stdout = sys.stderr = open(log_fd, "w", buffering=1, closefd=False)  # noqa: SIM115
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # Ctrl-C reaches the process group: the parent reports it
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    code = 0
    try:
        while True:
            try:
                task = conn.recv()
            except (EOFError, OSError):
                break
            if task is None:
                break
            os.ftruncate(log_fd, 0)
            job_id, argv, out = task
            outcome = run_job(job_id, argv, out, capture=False)
            sys.stdout.flush()
            if not outcome.completed and outcome.message.startswith("exit code"):
                outcome.message = log_tail(log_fd) or outcome.message
            conn.send(outcome)
    except BaseException:  # noqa: BLE001 - what run_job did not catch ends this worker, not the batch
        traceback.print_exc()
        code = 1
    sys.stdout.flush()
    os._exit(code)  # skip interpreter teardown: the parent owns every shared resource


def _death(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"the job's process exited with code {code} without reporting a result"


@dataclass
class _Worker:
    proc: Any
    conn: Any
    log: Any
    task: Task | None = None


class Pool:
    """At most ``size`` workers; a dead one is replaced when there is work left."""

    def __init__(self, size: int) -> None:
        self.size = size
        self.ctx = multiprocessing.get_context("fork")
        self.workers: list[_Worker] = []

    def start(self) -> _Worker:
        log = tempfile.TemporaryFile()
        ours, theirs = self.ctx.Pipe(duplex=True)
        foreign = [w.conn.fileno() for w in self.workers] + [ours.fileno()]
        proc = self.ctx.Process(target=_serve, args=(theirs, log.fileno(), foreign), daemon=False)
        proc.start()
        theirs.close()
        worker = _Worker(proc, ours, log)
        self.workers.append(worker)
        return worker

    def give(self, worker: _Worker, task: Task) -> None:
        """Send ``task`` to ``worker`` (a worker that has died meanwhile is noticed by ``wait``
        on its process, and the task recorded as failed)."""
        worker.task = task
        try:
            worker.conn.send(task)
        except OSError:
            pass

    def finished(self, worker: _Worker) -> Outcome:
        """The outcome of ``worker``'s task, once its pipe is readable or its process has ended;
        a worker that died is removed (its job is recorded as failed)."""
        task = worker.task
        assert task is not None
        try:
            outcome = worker.conn.recv() if worker.conn.poll() else None
        except (EOFError, OSError):
            outcome = None
        worker.task = None
        if outcome is not None:
            return outcome
        worker.proc.join()
        said = log_tail(worker.log.fileno())
        reason = _death(worker.proc.exitcode)
        self.remove(worker)
        return Outcome(task[0], worker.proc.exitcode, False, f"{reason}: {said}" if said else reason, 0.0, None)

    def remove(self, worker: _Worker) -> None:
        self.workers.remove(worker)
        worker.conn.close()
        worker.log.close()

    def close(self, kill: bool) -> None:
        """Stop every worker: ask idle ones to exit (or kill them all when ``kill``)."""
        for worker in self.workers:
            if kill or worker.task is not None:
                worker.proc.kill()
            else:
                try:
                    worker.conn.send(None)
                except OSError:
                    worker.proc.kill()
        for worker in list(self.workers):
            worker.proc.join(10.0)
            if worker.proc.exitcode is None:
                worker.proc.kill()
                worker.proc.join()
            self.remove(worker)


def run_local(tasks: Iterable[Task], workers: int, on_done: Callable[[Outcome], None]) -> None:
    """Run ``tasks`` on at most ``workers`` long-lived workers; ``on_done`` gets each outcome (in
    completion order). Ctrl-C kills the workers and re-raises."""
    pending = deque(tasks)
    pool = Pool(workers)
    ok = False
    try:
        while pending or any(w.task is not None for w in pool.workers):
            for worker in [w for w in pool.workers if w.task is None]:
                if not worker.proc.is_alive():  # ended between jobs (killed from outside)
                    worker.proc.join()
                    pool.remove(worker)
                elif pending:
                    pool.give(worker, pending.popleft())
            while pending and len(pool.workers) < pool.size:
                pool.give(pool.start(), pending.popleft())
            busy = {}
            for w in pool.workers:
                if w.task is not None:
                    busy[w.conn] = busy[w.proc.sentinel] = w
            ready = wait(list(busy))
            for worker in {id(busy[r]): busy[r] for r in ready}.values():
                on_done(pool.finished(worker))
        ok = True
    finally:
        pool.close(kill=not ok)
