"""What every subcommand shares: option parsing helpers, error handling and run writing."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import typer
from pydantic import BaseModel

from topocli.errors import InputError
from topocli.result import EXIT_CODES

OK_STATUSES = {"ok", "optimal", "feasible", "truncated"}


def fail(err: InputError) -> None:
    """Print one clear error line on stderr and exit 2."""
    typer.echo(f"topocli: error: {err.render()}", err=True)
    raise typer.Exit(2)


def parse_point(text: str | None, option: str) -> tuple[float, float] | None:
    """Parse ``X,Y`` into a point; ``None`` stays ``None``."""
    if text is None:
        return None
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (float(parts[0]), float(parts[1]))
    except ValueError:
        raise InputError(f"expected X,Y but got {text!r}", field=option, hint="e.g. 1.5,2") from None


def parse_floats(text: str, option: str, count: int | None = None) -> tuple[float, ...]:
    """Parse a comma-separated list of floats (exactly ``count`` of them when given)."""
    try:
        values = tuple(float(p) for p in text.replace(" ", "").split(",") if p != "")
    except ValueError:
        raise InputError(f"expected comma-separated numbers but got {text!r}", field=option) from None
    if count is not None and len(values) != count:
        raise InputError(f"expected {count} comma-separated numbers but got {text!r}", field=option)
    return values


class Progress:
    """A one-line progress display on stderr, only when stderr is a terminal.

    Shows the elapsed time (a thread redraws it, so it also moves while compiled code runs)
    and, when ``update`` is called, a count of expanded states.
    """

    def __init__(self, label: str = "searching") -> None:
        self.label = label
        self.count: int | None = None
        self.active = sys.stderr.isatty()
        self._stop = None

    def update(self, count: int) -> None:
        self.count = count

    def __enter__(self) -> "Progress":
        if self.active:
            import threading

            self._stop = threading.Event()
            t0 = time.perf_counter()

            def draw() -> None:
                while not self._stop.wait(0.25):
                    states = f", {self.count:,} states expanded" if self.count is not None else ""
                    sys.stderr.write(f"\r  {self.label}... {time.perf_counter() - t0:.1f} s{states}   ")
                    sys.stderr.flush()

            threading.Thread(target=draw, daemon=True).start()
        return self

    def __exit__(self, *exc) -> None:
        if self._stop is not None:
            self._stop.set()
            sys.stderr.write("\r" + " " * 70 + "\r")
            sys.stderr.flush()


def execute(
    command: str,
    compute: Callable[[], tuple[BaseModel, dict[str, Callable[[Path], None]]]],
    *,
    inputs: list[Path],
    options: dict[str, Any],
    out: Path | None,
    json_out: bool,
    seed: int | None = None,
    status_of: Callable[[BaseModel], str] = lambda r: str(getattr(r, "status", "ok")),
) -> None:
    """Run one subcommand's computation and write its run folder.

    ``compute`` returns the result model and its plots (file name -> renderer). Bad input
    (``InputError``) exits 2 with nothing written; a result whose status is not ok is still
    written and exits 3.
    """
    from topocli import runs

    try:
        runs.check_out_dir(out)
        t0 = time.perf_counter()
        result, plots = compute()
        wall = time.perf_counter() - t0
        status = status_of(result)
        code = EXIT_CODES.get(status, 0 if status in OK_STATUSES else 3)  # the envelope's codes first
        folder = runs.write_run(command, result, inputs=inputs, options=options, seed=seed,
                                wall_time_s=wall, outcome={"status": status, "exit_code": code},
                                plots=plots, out=out)
    except InputError as err:
        fail(err)
        return
    if json_out:
        sys.stdout.write(runs.result_json(result))
    typer.echo(f"{command}: {status} -> {folder}", err=True)
    if code:
        raise typer.Exit(code)
