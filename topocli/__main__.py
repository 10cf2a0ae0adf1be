"""Entry point of ``topocli`` and ``python -m topocli``.

SIGTERM is handled like SIGINT (both raise ``KeyboardInterrupt``), and the handlers are in place
before the application is imported, so an interrupt at any moment ends with one line and exit
130, no traceback, and no run folder (complete or partial) left behind; one that comes once the
command has ended (its folder complete) changes nothing, even during the interpreter's shutdown.
"""

from __future__ import annotations

import os
import signal
import sys

# OpenBLAS's worker threads spin on the small dense systems this CLI solves (the trajectory KKT
# systems have a few hundred rows): on a loaded 2-core machine a 200x200 solve cost 25-70 ms of
# CPU threaded against 3 ms on one thread. A batch tool runs one BLAS thread unless the user sets
# the variable; it must be set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


def main(argv: list[str] | None = None) -> None:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``)."""
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, _interrupt)
    args = list(sys.argv[1:] if argv is None else argv)
    code: int | str | None = 0
    try:
        from topocli import runs
        from topocli.cli import app

        runs.INVOCATION[:] = ["topocli", *args]
        app(args=args, prog_name="topocli")
    except KeyboardInterrupt:
        code = 130
    except SystemExit as exc:
        code = exc.code
    common = sys.modules.get("topocli.commands.common")
    if code == 130:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)  # a second interrupt must not interrupt the exit
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        if not (hasattr(common, "interrupt_reported") and common.interrupt_reported()):
            sys.stderr.write("topocli: interrupted; nothing was written\n")
    try:
        if hasattr(common, "join_background"):
            # Until the background imports finish: a daemon thread holding an import lock while the
            # interpreter shuts down can deadlock (or abort) the exit. They take seconds at most.
            common.join_background(60.0)
    except KeyboardInterrupt:
        pass  # the command has already ended (its folder complete, or nothing written)
    # Nothing is left to stop: an interrupt during the interpreter's own shutdown (where the
    # default handlers are back) would otherwise kill it by the signal after a complete run.
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    sys.exit(code)

if __name__ == "__main__":
    main()
