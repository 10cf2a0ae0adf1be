"""What every subcommand shares: option parsing helpers, error handling and run writing."""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from topocli.errors import InputError

if TYPE_CHECKING:
    from pydantic import BaseModel

# Statuses of results not yet on the envelope (``topocli.result``) and their envelope status.
LEGACY_STATUSES = {"solver_failed": "error", "not_converged": "truncated", "collision": "infeasible"}

INTERRUPTED = 130
"""Exit code of a run ended by Ctrl-C or SIGTERM (nothing is written; 128 + SIGINT)."""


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
        point = (float(parts[0]), float(parts[1]))
    except ValueError:
        raise InputError(f"expected X,Y but got {text!r}", field=option, hint="e.g. 1.5,2") from None
    if not all(math.isfinite(c) for c in point):
        raise InputError(f"coordinates must be finite numbers, got {text!r}", field=option, hint="e.g. 1.5,2")
    return point


def parse_floats(text: str, option: str, count: int | None = None) -> tuple[float, ...]:
    """Parse a comma-separated list of floats (exactly ``count`` of them when given)."""
    try:
        values = tuple(float(p) for p in text.replace(" ", "").split(",") if p != "")
    except ValueError:
        raise InputError(f"expected comma-separated numbers but got {text!r}", field=option) from None
    if count is not None and len(values) != count:
        raise InputError(f"expected {count} comma-separated numbers but got {text!r}", field=option)
    if not all(math.isfinite(v) for v in values):
        raise InputError(f"numbers must be finite, got {text!r}", field=option)
    return values


def check_positive(value: float | None, option: str, *, allow_zero: bool = False) -> None:
    """Refuse a NaN, infinite, negative (or zero) option value; ``None`` (not given) passes."""
    if value is None:
        return
    ok = math.isfinite(value) and (value >= 0 if allow_zero else value > 0)
    if not ok:
        need = "a finite number >= 0" if allow_zero else "a finite number > 0"
        raise InputError(f"must be {need}, got {value!r}", field=option)


MAX_COUNT = 2**53
"""Largest count option (``-k``, budgets) accepted: the searches keep counts in 64-bit ints."""


def check_count(value: int | None, option: str, minimum: int = 1) -> None:
    """Refuse a count option below ``minimum`` or above ``MAX_COUNT``; ``None`` (not given) passes."""
    if value is not None and not (minimum <= value <= MAX_COUNT):
        raise InputError(f"must be an integer from {minimum} to 2^53, got {value}", field=option,
                         hint="a budget that large is no budget: leave the option out for the default")


def world_inputs(world_file: Path) -> list[Path]:
    """The input files of a run: the world (or scene) file and, for a map_server YAML, its image
    (copied into the run folder and hashed in the manifest).

    A file that cannot be read or parsed here is left to the loader to report (exit 2).
    """
    files = [world_file]
    if world_file.suffix.lower() in (".yaml", ".yml") and world_file.is_file():
        from topocli.world.reading import yaml_data  # lazy: `topocli --help` must not pay for yaml

        try:
            text = world_file.read_text(encoding="utf-8")
            if "image" not in text:  # not a map_server YAML: no need to parse it twice
                return files
            data = yaml_data(text)
        except Exception:  # noqa: BLE001 - the loader reports real problems (YAML errors, recursion...)
            return files
        if isinstance(data, dict) and isinstance(data.get("image"), str):
            image = world_file.parent / data["image"]
            if image.is_file():
                files.append(image)
    return files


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


def _verification_passed(result: Any) -> bool | None:
    """``verification.passed`` / ``verification.ok`` / ``verification_ok`` of a result, if any."""
    ver = getattr(result, "verification", None)
    for name in ("passed", "ok"):
        value = getattr(ver, name, None)
        if isinstance(value, bool):
            return value
    value = getattr(result, "verification_ok", None)
    return value if isinstance(value, bool) else None


def settle(result: Any) -> tuple[str, int]:
    """The final status of a result and its exit code (``topocli.result.exit_code``).

    A ``ResultBase`` is finalized (a failed verification turns success into ``unverified``).
    Results not yet on the envelope get the same rule from their ``verification.passed`` /
    ``verification.ok`` / ``verification_ok`` field, and their own status names are mapped onto
    the envelope's (an unknown one counts as no answer, exit 3). The result's ``status`` (and
    ``notes``) are updated so that plan.json says what the exit code says.
    """
    from topocli import result as envelope  # lazy: builds pydantic models; --help needs none

    if isinstance(result, envelope.ResultBase):
        result.finalize()
        return result.status, envelope.exit_code(result.status)
    raw = str(getattr(result, "status", "ok"))
    status = LEGACY_STATUSES.get(raw, raw)
    if status not in envelope.EXIT_CODES:
        status = "infeasible"
    if status in envelope.SUCCESS and _verification_passed(result) is False:
        status = "unverified"
        notes = getattr(result, "notes", None)
        if isinstance(notes, list):
            notes.append(f"status {raw!r} withheld: the independent verification failed")
    if status == "unverified" and hasattr(result, "status"):
        result.status = status
    return status, envelope.exit_code(status)


def execute(
    command: str,
    compute: Callable[..., tuple["BaseModel", dict[str, Callable[[Path], None]]]],
    *,
    inputs: list[Path],
    options: dict[str, Any],
    out: Path | None,
    json_out: bool,
    seed: int | None = None,
    plot: bool = True,
) -> None:
    """Run one subcommand's computation and write its run folder.

    ``compute`` returns the result model and its plots (file name -> renderer). The output
    folder is checked before any work (exit 2 if it cannot be created). Bad input
    (``InputError``) exits 2 with nothing written; otherwise the run folder is written and the
    exit code is the status's (``settle``). ``plot=False`` (``--no-plot``) or the environment
    variable ``TOPOCLI_NO_PLOT=1`` (for every command, in pipelines) skips the pictures (PNG,
    GIF); the data files among ``compute``'s outputs (``trajectory.npz``, explored maps) are
    written either way.
    Ctrl-C and SIGTERM end the run with exit 130 and leave nothing behind.
    """
    from topocli import runs

    try:
        final = runs.prepare_out_dir(command, out)
        t0 = time.perf_counter()
        result, plots = compute()
        wall = time.perf_counter() - t0
        status, code = settle(result)
        folder = runs.write_run(command, result, inputs=inputs, options=options, seed=seed,
                                wall_time_s=wall, outcome={"status": status, "exit_code": code},
                                plots=plots if plot and not plots_disabled() else data_files(plots), out=final)
    except InputError as err:
        fail(err)
        return
    except KeyboardInterrupt:
        interrupted(command)
        return
    except Exception as exc:
        if not raised_by_interrupt(exc):
            raise
        interrupted(command)
        return
    if json_out:
        sys.stdout.write(runs.result_json(result))
    typer.echo(f"{command}: {status} -> {folder}", err=True)
    if code:
        raise typer.Exit(code)


def raised_by_interrupt(exc: BaseException) -> bool:
    """Whether ``exc`` is a library's own error around a Ctrl-C or SIGTERM (numba's cache loader
    turns a KeyboardInterrupt raised while it unpickles a kernel into a SystemError)."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


PICTURE_SUFFIXES = (".png", ".gif")


def data_files(outputs: dict[str, Callable[[Path], None]]) -> dict[str, Callable[[Path], None]]:
    """The outputs that are not pictures (what ``--no-plot`` still writes)."""
    return {name: write for name, write in outputs.items() if not name.endswith(PICTURE_SUFFIXES)}


def plots_disabled() -> bool:
    """Whether ``TOPOCLI_NO_PLOT`` asks every command to skip its plots."""
    return os.environ.get("TOPOCLI_NO_PLOT", "") not in ("", "0")


BACKGROUND: list[Any] = []
"""Threads started to overlap slow imports with work (see ``background``); joined before exit."""

_reported: list[bool] = []


def background(target: Callable[[], None]) -> None:
    """Run ``target`` (an import to overlap with the computation) in a daemon thread."""
    import threading

    thread = threading.Thread(target=target, daemon=True)
    BACKGROUND.append(thread)
    thread.start()


def join_background(timeout: float = 10.0) -> None:
    """Wait for the ``background`` threads: a daemon thread still importing while the
    interpreter shuts down can make it abort (SIGABRT) instead of exiting with our code."""
    for thread in BACKGROUND:
        thread.join(timeout)


def interrupted(command: str = "topocli") -> None:
    """Report an interrupted run (Ctrl-C or SIGTERM) on stderr and exit 130."""
    _reported.append(True)
    typer.echo(f"{command}: interrupted; nothing was written", err=True)
    raise typer.Exit(INTERRUPTED)


def interrupt_reported() -> bool:
    """Whether ``interrupted`` has already said so (typer ends an interrupt silently)."""
    return bool(_reported)


NO_PLOT_HELP = "do not draw the plot(s) (faster; for pipelines)"
