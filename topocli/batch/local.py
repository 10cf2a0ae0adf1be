"""The local executor: up to ``workers`` jobs at once, each in a forked child process.

One child per job (forked from the batch process, which has already imported the CLI and the
search kernel, so a job starts in milliseconds): a job that raises, calls ``os._exit`` or is
killed (SIGKILL, out of memory) ends only its own process and is recorded as failed with what
it said; ``getrusage`` in the child gives the job's own peak memory. A pool of long-lived
workers (``concurrent.futures``) would break as a whole on one killed worker.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import tempfile
from collections.abc import Callable, Iterable
from multiprocessing.connection import wait
from pathlib import Path

from topocli.batch.worker import Outcome, last_line, run_job

Task = tuple[str, list[str], Path]
"""(job id, argv after ``topocli`` without ``--out``, run folder)."""


def prewarm() -> None:
    """Import what every job needs once, before forking (the children share it). No threads
    may run at fork time, so nothing here starts one."""
    import topocli.cli  # noqa: F401
    import topocli.world.load  # noqa: F401
    from topocli.search.classes import warm_up

    try:
        warm_up()  # loads the numba kernels (from the disk cache) here once, not in every child
    except ImportError:  # numba missing: the jobs run the Python engine
        pass


def _child(conn, task: Task, log_fd: int) -> None:  # noqa: ANN001 - a multiprocessing Connection
    os.dup2(log_fd, 1)
    os.dup2(log_fd, 2)
    # Python-level streams too: the parent's may be replaced (a test runner, a notebook).
    sys.stdout = sys.stderr = open(log_fd, "w", buffering=1, closefd=False)  # noqa: SIM115
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    job_id, argv, out = task
    outcome = run_job(job_id, argv, out, capture=False)
    sys.stdout.flush()
    sys.stderr.flush()
    conn.send(outcome)
    conn.close()
    os._exit(0)  # skip interpreter teardown: the parent owns every shared resource


def _received(conn) -> Outcome | None:  # noqa: ANN001 - a multiprocessing Connection
    """The outcome a finished child sent, or ``None`` when it died first (the pipe is at EOF)."""
    try:
        return conn.recv() if conn.poll() else None
    except (EOFError, OSError):
        return None


def _death(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"the job's process exited with code {code} without reporting a result"


def run_local(tasks: Iterable[Task], workers: int, on_done: Callable[[Outcome], None]) -> None:
    """Run ``tasks`` with at most ``workers`` children at a time; ``on_done`` gets each outcome
    (in completion order). Ctrl-C kills the running children and re-raises."""
    ctx = multiprocessing.get_context("fork")
    pending = list(tasks)[::-1]
    running: dict[int, tuple] = {}
    try:
        while pending or running:
            while pending and len(running) < workers:
                task = pending.pop()
                log = tempfile.TemporaryFile()
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_child, args=(send, task, log.fileno()), daemon=True)
                proc.start()
                send.close()
                running[proc.sentinel] = (proc, recv, log, task)
            for sentinel in wait(list(running)):
                proc, recv, log, task = running.pop(sentinel)
                outcome = _received(recv)
                proc.join()
                recv.close()
                if outcome is None:
                    log.seek(0)
                    said = last_line(log.read().decode("utf-8", "replace"))
                    reason = _death(proc.exitcode)
                    outcome = Outcome(task[0], proc.exitcode, False, f"{reason}: {said}" if said else reason,
                                      0.0, None)
                elif not outcome.completed and outcome.message.startswith("exit code"):
                    log.seek(0)
                    outcome.message = last_line(log.read().decode("utf-8", "replace")) or outcome.message
                log.close()
                on_done(outcome)
    except BaseException:
        for proc, recv, log, _ in running.values():
            proc.kill()
            proc.join()
            log.close()
        raise
