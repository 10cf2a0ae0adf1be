"""One job through the CLI's own code path, in the calling process.

``run_cli`` calls the CLI's click command tree (``topocli.cli.app``, built once per process) as
``topocli`` does (``runs.INVOCATION`` is set, so the manifest's ``argv`` is the job's command line),
so a job's run folder is what the command line writes. Executors call it in long-lived worker
processes that run many jobs; whatever a job raises becomes an exit code.
"""

from __future__ import annotations

import functools
import io
import resource
import sys
import time
import traceback
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

RESULT_CODES = frozenset({0, 3, 4, 5})
"""Exit codes after which the CLI has written a complete run folder."""


@dataclass
class Outcome:
    """What running a job gave: exit code (``-N``: killed by signal N; ``None``: lost on a Dask
    cluster), whether it wrote its run folder, the failure message, wall seconds of the CLI call
    and the job's peak resident MiB (its worker's peak since the job started)."""

    job_id: str
    exit_code: int | None
    completed: bool
    message: str
    seconds: float
    peak_mib: float | None
    attempts: int = 1

    def to_dict(self) -> dict:
        return asdict(self)


def reset_peak() -> None:
    """Restart this process's peak resident memory at its current size, so that ``peak_mib``
    after a job is that job's peak, not the worker's (Linux: ``/proc/self/clear_refs``; elsewhere
    the peak stays the process's)."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass


def peak_mib() -> float:
    """Peak resident memory of this process since ``reset_peak`` (``getrusage``, which Linux
    reports in KiB and resets with the peak)."""
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1)


@functools.cache
def click_app() -> Any:
    """The click command tree of ``topocli.cli.app``, built once per process: typer rebuilds it
    on every ``app(...)`` call, which was ~40% of a small job's time in a long-lived worker."""
    import typer.main

    from topocli.cli import app

    return typer.main.get_command(app)


def run_cli(argv: list[str]) -> int:
    """Run ``topocli <argv>`` in this process and return its exit code (1 for an exception)."""
    from topocli import runs
    from topocli.commands import common

    runs.INVOCATION[:] = ["topocli", *argv]
    try:
        value = click_app().main(args=list(argv), prog_name="topocli", standalone_mode=False)
        code = value if isinstance(value, int) else 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except KeyboardInterrupt:
        code = common.INTERRUPTED
    except Exception as exc:  # noqa: BLE001 - a usage error (click) or a bug in the command
        if hasattr(exc, "format_message") and hasattr(exc, "exit_code"):
            sys.stderr.write(f"topocli: error: {exc.format_message()}\n")
            code = int(exc.exit_code)
        else:
            traceback.print_exc()
            code = 1
    finally:
        common.join_background(60.0)
        # A worker runs many jobs: forget the finished import threads of this one, and drop any
        # figure a plot left open (the renderers close theirs; this keeps a leak from adding up).
        common.BACKGROUND[:] = [t for t in common.BACKGROUND if t.is_alive()]
        pyplot = sys.modules.get("matplotlib.pyplot")
        if pyplot is not None:
            pyplot.close("all")
    return code


def last_line(text: str) -> str:
    """The last non-empty line of a job's output (its error message)."""
    lines = [line.strip() for line in text.replace("\r", "\n").splitlines() if line.strip()]
    return lines[-1] if lines else ""


def run_job(job_id: str, argv: list[str], out: Path, capture: bool = True) -> Outcome:
    """Run one job with ``--out out`` and report its outcome (stdout and stderr captured when
    ``capture``; otherwise the caller has redirected them)."""
    buffer = io.StringIO()
    reset_peak()
    t0 = time.perf_counter()
    if capture:
        with redirect_stderr(buffer), redirect_stdout(buffer):
            code = run_cli([*argv, "--out", str(out)])
    else:
        code = run_cli([*argv, "--out", str(out)])
    seconds = time.perf_counter() - t0
    completed = code in RESULT_CODES and (out / "plan.json").is_file() and (out / "manifest.json").is_file()
    message = "" if completed else (last_line(buffer.getvalue()) or f"exit code {code}")
    return Outcome(job_id, code, completed, message, round(seconds, 4), peak_mib())
