"""`topocli separate WORLD`: two robots carry a cable into a configuration that separates the red
objects from the blue ones (thesis chapter 6.1-6.4). Reads the world (the one place with file
I/O), calls ``topocli.separate.solve.solve`` and writes the run folder via ``common.execute``."""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Optional

import typer
from pydantic import BaseModel

from topocli.commands.common import check_count, check_positive, execute, world_inputs
from topocli.errors import InputError

PLANNERS = ("joint", "decoupled", "sequential")


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def separate(
    world_file: Path = typer.Argument(..., help="World file (YAML or GeoJSON) with red/blue objects, two robots "
                                      "and the initial cable"),
    planner: str = typer.Option("decoupled", "--planner", help="joint | decoupled | sequential"),
    cost_order: str = typer.Option("sum", "--cost-order", help="sum | max (sorted lexicographic, eq. 6.4.1)"),
    enclose: str = typer.Option("either", "--enclose", help="red | blue | either: the colour the cable encloses"),
    resolution: Optional[float] = typer.Option(None, "--resolution", help="grid cell size (default: the world's)"),
    max_states: Optional[int] = typer.Option(None, "--max-states", help="expansion budget per search"),
    max_words: Optional[int] = typer.Option(None, "--max-words",
                                            help="sequential: budget of word prefixes enumerated (default 100000)"),
    workers: str = typer.Option("processes", "--workers", help="decoupled: processes | threads | serial"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here (must be new)"),
    json_out: bool = typer.Option(False, "--json", help="also print the result on stdout"),
) -> None:
    """Optimal robot paths that carry the cable into a separating configuration."""
    # SIGTERM ends the run like Ctrl-C: the search processes are stopped and no partial run
    # folder is left (the default action would kill this process with its clean-up undone).
    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        _run_separate(world_file, planner, cost_order, enclose, resolution, max_states, max_words, workers,
                      out, json_out)
    finally:  # a caller that runs the command in-process (tests, notebooks) keeps its own handler
        signal.signal(signal.SIGTERM, previous)


def _run_separate(world_file: Path, planner: str, cost_order: str, enclose: str, resolution: float | None,
                  max_states: int | None, max_words: int | None, workers: str, out: Path | None,
                  json_out: bool) -> None:
    """The command's body: check the options, load the world, solve, write the run folder."""

    def compute():
        from topocli.separate.models import SeparateRequest
        from topocli.separate.solve import solve
        from topocli.world.load import load_world

        for name, value, allowed in (("--planner", planner, PLANNERS), ("--cost-order", cost_order, ("sum", "max")),
                                     ("--enclose", enclose, ("red", "blue", "either")),
                                     ("--workers", workers, ("processes", "threads", "serial"))):
            if value not in allowed:
                raise InputError(f"unknown value {value!r}", field=name, hint=" | ".join(allowed))
        check_positive(resolution, "--resolution")  # NaN and Inf too
        check_count(max_states, "--max-states")
        check_count(max_words, "--max-words")
        world = load_world(world_file)
        req = SeparateRequest(planner=planner, cost_order=cost_order, enclose=enclose, resolution=resolution,
                              max_states=max_states, max_words=max_words, workers=workers)
        try:
            result = solve(world, req)
        except InputError as err:
            raise err.with_file(str(world_file)) from None

        def render(path: Path) -> None:
            from topocli.plots.separate import plot_separate

            plot_separate(result, world, path)

        return result, {"plot.png": render}

    execute("separate", compute, inputs=world_inputs(world_file), out=out, json_out=json_out,
            options={"planner": planner, "cost_order": cost_order, "enclose": enclose, "resolution": resolution,
                     "max_states": max_states, "max_words": max_words, "workers": workers})


def register(app: typer.Typer) -> None:
    """Add `separate` to ``app``."""
    app.command("separate")(separate)


def schemas() -> dict[str, type[BaseModel]]:
    """The result model of `separate`, for `topocli schema`."""
    from topocli.separate.models import SeparateResult

    return {"separate-result": SeparateResult}
