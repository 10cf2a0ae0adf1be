"""`topocli separate WORLD`: two robots carry a cable into a configuration that separates the red
objects from the blue ones (thesis chapter 6.1-6.4); with ``--teams`` several cable-robot teams
carry many objects into their baskets (6.6, ``topocli.teams.solve``). Reads the world (the one place with file
I/O), calls ``topocli.separate.solve.solve`` and writes the run folder via ``common.execute``."""

from __future__ import annotations

import signal
import threading
from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer

if TYPE_CHECKING:  # pydantic is imported by the commands that run, not by `--help`
    from pydantic import BaseModel

from topocli.commands.common import NO_PLOT_HELP, check_count, check_positive, execute, world_inputs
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
    simulate: bool = typer.Option(False, "--simulate", help="simulate the plan: cable dynamics, floating disks, "
                                  "contacts, re-planning as the objects move (thesis 6.5.2)"),
    animate: bool = typer.Option(False, "--animate", help="with --simulate or --teams: also write animation.gif"),
    teams: bool = typer.Option(False, "--teams", help="many objects, several cable-robot teams and their baskets: "
                               "sequential manipulation and transport (thesis 6.6)"),
    margin: float = typer.Option(1.0, "--margin", help="--teams: delta, the margin around the objects' box, m"),
    classes: int = typer.Option(30, "--classes", help="--teams: classes searched per robot and round"),
    max_rounds: int = typer.Option(500, "--max-rounds", help="--teams: rounds before the run stops"),
    dynamics: bool = typer.Option(False, "--dynamics", help="--teams: also simulate every transport with the LCP "
                                  "cable dynamics and verify what it carried"),
    sweep_margin: Optional[float] = typer.Option(None, "--sweep-margin", help="--teams: a disk this close to the "
                                                 "taut cable (m) counts as swept by the pull; default 1.0 with "
                                                 "--dynamics, 0 without"),
    segments: int = typer.Option(40, "--segments", help="--simulate: rigid segments of the cable"),
    dt: float = typer.Option(1e-3, "--dt", help="--simulate: time step, s"),
    t_max: Optional[float] = typer.Option(None, "--t-max", help="--simulate: simulated seconds "
                                          "(default: 3 x the planned time + 30)"),
    speed: float = typer.Option(1.0, "--speed", help="--simulate: the robots' speed along their paths, m/s"),
    f_max: float = typer.Option(150.0, "--f-max", help="--simulate: the robots' force limit, N"),
    robot_mass: float = typer.Option(50.0, "--robot-mass", help="--simulate: mass of each robot, kg"),
    cable_density: float = typer.Option(0.3, "--cable-density", help="--simulate: cable mass per length, kg/m"),
    object_density: float = typer.Option(5.0, "--object-density", help="--simulate: object mass per disk area, "
                                         "kg/m^2"),
    c_v: float = typer.Option(0.5, "--c-v", help="--simulate: cable drag along a segment, N s/m^2"),
    c_s: float = typer.Option(5.0, "--c-s", help="--simulate: cable drag across a segment, N s/m^2"),
    mu: float = typer.Option(1.07e-3, "--mu", help="--simulate: fluid viscosity for the objects' Stokes drag, "
                             "kg/(m s)"),
    no_plot: bool = typer.Option(False, "--no-plot", help=NO_PLOT_HELP + "; no animation either"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here (must be new)"),
    json_out: bool = typer.Option(False, "--json", help="also print the result on stdout"),
) -> None:
    """Optimal robot paths that carry the cable into a separating configuration."""
    sim_values = {"segments": segments, "dt": dt, "t_max": t_max, "speed": speed, "f_max": f_max,
                  "robot_mass": robot_mass, "cable_density": cable_density, "object_density": object_density,
                  "c_v": c_v, "c_s": c_s, "mu": mu}
    # SIGTERM ends the run like Ctrl-C: the search processes are stopped and no partial run
    # folder is left (the default action would kill this process with its clean-up undone).
    # Only the main thread may set a handler: a Dask worker runs the command in another thread,
    # where the worker's own handling of SIGTERM stays in place.
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _interrupt) if main_thread else None
    if teams:
        if sweep_margin is None:  # the manifest records the margin used
            from topocli.teams.transport import SWEEP_MARGIN

            sweep_margin = SWEEP_MARGIN if dynamics else 0.0
        try:
            execute("separate", lambda: _teams_compute(world_file, margin, classes, max_rounds, speed, animate, simulate,
                                                       dynamics, sweep_margin),
                    inputs=world_inputs(world_file), out=out, json_out=json_out, plot=not no_plot,
                    options={"teams": True, "margin": margin, "classes": classes, "max_rounds": max_rounds,
                             "speed": speed, "animate": animate, "dynamics": dynamics,
                             "sweep_margin": sweep_margin, "plot": not no_plot})
        finally:
            _restore(previous)
        return

    def compute():
        from topocli.separate.models import SeparateRequest
        from topocli.separate.solve import solve
        from topocli.world.load import load_world

        if dynamics:
            raise InputError("--dynamics simulates the transports of --teams", field="--dynamics",
                             hint="add --teams, or use --simulate for a single team's plan")
        for name, value, allowed in (("--planner", planner, PLANNERS), ("--cost-order", cost_order, ("sum", "max")),
                                     ("--enclose", enclose, ("red", "blue", "either")),
                                     ("--workers", workers, ("processes", "threads", "serial"))):
            if value not in allowed:
                raise InputError(f"unknown value {value!r}", field=name, hint=" | ".join(allowed))
        check_positive(resolution, "--resolution")  # NaN and Inf too
        check_count(max_states, "--max-states")
        check_count(max_words, "--max-words")
        sim_opts = _simulate_options(sim_values) if simulate else None
        if animate and not simulate:
            raise InputError("--animate animates a simulation", field="--animate", hint="add --simulate")
        world = load_world(world_file)
        if simulate:
            from topocli.separate.simulate import require_disks

            try:
                require_disks(world)
            except InputError as err:
                raise err.with_file(str(world_file)) from None
        req = SeparateRequest(planner=planner, cost_order=cost_order, enclose=enclose, resolution=resolution,
                              max_states=max_states, max_words=max_words, workers=workers)
        try:
            result = solve(world, req)
        except InputError as err:
            raise err.with_file(str(world_file)) from None

        def render(path: Path) -> None:
            from topocli.plots.separate import plot_separate

            plot_separate(result, world, path)

        if sim_opts is None:
            return result, {"plot.png": render}
        from topocli.separate.simulate import attach_simulation

        try:
            result, traj = attach_simulation(world, req, result, sim_opts)
        except InputError as err:
            raise err.with_file(str(world_file)) from None
        if traj is None:
            return result, {"plot.png": render}
        return result, {"plan.png": render, **_simulation_outputs(result, world, traj, animate)}

    try:
        execute("separate", compute, inputs=world_inputs(world_file), out=out, json_out=json_out, plot=not no_plot,
                options={"planner": planner, "cost_order": cost_order, "enclose": enclose, "resolution": resolution,
                         "max_states": max_states, "max_words": max_words, "workers": workers, "plot": not no_plot,
                         **({"simulate": True, "animate": animate, **sim_values} if simulate else {})})
    finally:  # a caller that runs the command in-process (tests, notebooks) keeps its own handler
        _restore(previous)


def _restore(previous) -> None:
    if previous is not None:
        signal.signal(signal.SIGTERM, previous)


def _teams_compute(world_file: Path, margin: float, classes: int, max_rounds: int, speed: float, animate: bool,
                   simulate: bool, dynamics: bool = False, sweep_margin: float | None = None):
    """`separate --teams`: check the options, load the world, solve, and name the run's files."""
    import sys

    from pydantic import ValidationError

    from topocli.teams.models import TeamsRequest
    from topocli.teams.solve import solve
    from topocli.world.load import load_world

    if simulate:
        raise InputError("--teams runs its own transport model", field="--simulate", hint="drop --simulate")
    check_positive(margin, "--margin")
    check_positive(speed, "--speed")
    check_count(classes, "--classes")
    check_count(max_rounds, "--max-rounds")
    if sweep_margin is not None:
        check_positive(sweep_margin, "--sweep-margin", allow_zero=True)
    try:
        req = TeamsRequest(margin=margin, classes=classes, max_rounds=max_rounds, speed=speed, dynamics=dynamics,
                           sweep_margin=sweep_margin)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise InputError(err["msg"], field="--" + str(err["loc"][0]).replace("_", "-")) from None
    world = load_world(world_file)
    tty = sys.stderr.isatty()

    def progress(rnd: int, done: int, total: int) -> None:
        if tty:
            sys.stderr.write(f"\r  round {rnd}: {done}/{total} objects delivered   ")
            sys.stderr.flush()

    try:
        result = solve(world, req, progress=progress)
    except InputError as err:
        raise err.with_file(str(world_file)) from None
    finally:
        if tty:
            sys.stderr.write("\r" + " " * 60 + "\r")

    def render(path: Path) -> None:
        from topocli.plots.teams import plot_teams

        plot_teams(result, world, path)

    files = {"plot.png": render}
    if animate:
        def gif(path: Path) -> None:
            from topocli.plots.teams import animate_teams

            animate_teams(result, world, path)

        files["animation.gif"] = gif
    return result, files


def _simulate_options(values: dict):
    """``SimulateOptions`` from the CLI values; a non-positive or out-of-range value is an
    ``InputError`` naming its flag."""
    from pydantic import ValidationError

    from topocli.separate.sim_models import SimulateOptions

    for key, value in values.items():
        if value is not None and not value > 0:
            flag = "--" + key.replace("_", "-")
            raise InputError(f"{key.replace('_', ' ')} must be positive (got {value:g})", field=flag,
                             hint="give a positive value")
    try:
        return SimulateOptions(**values)
    except ValidationError as exc:
        err = exc.errors()[0]
        flag = "--" + str(err["loc"][0]).replace("_", "-")
        raise InputError(err["msg"], field=flag) from None


def _simulation_outputs(result, world, traj: dict, animate: bool) -> dict:
    """Renderers of the simulation's files: snapshots, trajectory, optional GIF."""
    import numpy as np

    def snapshots(path: Path) -> None:
        from topocli.plots.dynamics import plot_simulation

        sim = result.simulation
        title = (f"{result.world}: simulated {sim.simulated_seconds:.1f} s, {len(sim.replans)} re-plan(s), "
                 f"{'separated: ' + sim.enclosed_colour + ' enclosed' if sim.separated else 'NOT separated'}")
        plot_simulation(world, traj, [r.time for r in sim.replans], title, path)

    def trajectory(path: Path) -> None:
        with open(path, "wb") as fh:
            np.savez_compressed(fh, **traj)

    files = {"plot.png": snapshots, "trajectory.npz": trajectory}
    if animate:
        def gif(path: Path) -> None:
            from topocli.plots.dynamics import animate_simulation

            animate_simulation(world, traj, path)

        files["animation.gif"] = gif
    return files


def register(app: typer.Typer) -> None:
    """Add `separate` to ``app``."""
    app.command("separate")(separate)


def schemas() -> dict[str, type[BaseModel]]:
    """The result models of `separate` (and of `separate --simulate`), for `topocli schema`."""
    from topocli.separate.models import SeparateResult
    from topocli.separate.sim_models import SimulatedSeparateResult
    from topocli.teams.models import TeamsResult

    return {"separate-result": SeparateResult, "separate-simulate-result": SimulatedSeparateResult,
            "separate-teams-result": TeamsResult}
