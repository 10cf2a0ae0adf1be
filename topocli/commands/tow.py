"""`topocli tow ground|aerial SCENE`: cooperative towing and aerial payloads (thesis chapter 5).

The CLI reads the scene (the one place with file I/O), calls one library function from
``topocli.tow`` and hands the result to the run writer through ``common.execute``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import typer
from pydantic import BaseModel

from topocli.commands.common import execute, parse_floats
from topocli.errors import InputError
from topocli.tow.scene import load_scene

tow_app = typer.Typer(name="tow", help="Tow a payload with ground robots or carry it with aerial "
                      "robots (thesis chapter 5).", no_args_is_help=True)


def _ground_plots(result: Any) -> dict[str, Any]:
    from topocli.plots import tow as plots

    return {"plot.png": lambda p: plots.render_ground(result, p),
            "phi.png": lambda p: plots.render_phi(result, p)}


def _aerial_plots(result: Any) -> dict[str, Any]:
    from topocli.plots import tow as plots

    out = {"plot.png": lambda p: plots.render_aerial(result, p)}
    if result.n == 2 and result.coupler_curve:
        out["coupler.png"] = lambda p: plots.render_coupler(result, p)
    return out


@tow_app.command("ground")
def ground(
    scene: Path = typer.Argument(..., help="ground-towing scene (YAML), e.g. maps/tow/one_robot_line.yaml"),
    goal: Optional[str] = typer.Option(None, "--goal", help="plan to this payload pose X,Y,THETA "
                                       "(overrides the scene's goal)"),
    tolerance: Optional[float] = typer.Option(None, "--tolerance", help="goal position tolerance (m)"),
    dt: Optional[float] = typer.Option(None, "--dt", help="time step (overrides the scene's)"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here"),
    json_out: bool = typer.Option(False, "--json", help="also print the result JSON on stdout"),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="render plot.png and phi.png"),
) -> None:
    """Simulate the scene's robot motion, or plan straight-line towing to a goal pose."""

    def compute() -> tuple[BaseModel, dict[str, Any]]:
        from topocli.tow.ground_model import Goal, GroundScene
        from topocli.tow.planning import plan_to_goal, simulate_checked

        sc = load_scene(scene, GroundScene)
        if dt is not None:
            if not 0 < dt <= 1:
                raise InputError(f"time step must be in (0, 1], got {dt}", field="--dt")
            sc.simulation.dt = dt
        g = sc.goal
        if goal is not None:
            pose = parse_floats(goal, "--goal", 3)
            g = Goal(pose=pose) if g is None else g.model_copy(update={"pose": pose})
        if tolerance is not None:
            if g is None:
                raise InputError("--tolerance needs a goal", field="--tolerance", hint="add --goal X,Y,THETA")
            if tolerance <= 0:
                raise InputError("tolerance must be positive", field="--tolerance")
            g = g.model_copy(update={"tolerance_xy": tolerance})
        if g is not None:
            try:
                result = plan_to_goal(sc, g)
            except InputError as err:
                raise err.with_file(str(scene)) from None
        else:
            if not any(r.motion for r in sc.robots):
                raise InputError("no robot has a motion and no goal is given", file=str(scene),
                                 field="robots.0.motion", hint="add motion primitives or pass --goal X,Y,THETA")
            result = simulate_checked(sc)
        return result, (_ground_plots(result) if plot else {})

    execute("tow-ground", compute, inputs=[scene], out=out, json_out=json_out,
            options={"goal": goal, "tolerance": tolerance, "dt": dt, "plot": plot})


@tow_app.command("aerial")
def aerial(
    scene: Path = typer.Argument(..., help="aerial scene (YAML), e.g. maps/tow/aerial_n2.yaml"),
    seed: int = typer.Option(0, "--seed", help="seed of the multi-start search (n = 3, relaxation not tight)"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here"),
    json_out: bool = typer.Option(False, "--json", help="also print the result JSON on stdout"),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="render plot.png (and coupler.png for n = 2)"),
) -> None:
    """Solve the direct problem (robots given) or the inverse problem (payload pose or path given)."""

    def compute() -> tuple[BaseModel, dict[str, Any]]:
        from topocli.tow.aerial_model import AerialScene
        from topocli.tow.aerial_solve import solve_aerial

        sc = load_scene(scene, AerialScene)
        result = solve_aerial(sc, seed=seed)
        return result, (_aerial_plots(result) if plot else {})

    execute("tow-aerial", compute, inputs=[scene], out=out, json_out=json_out, seed=seed,
            options={"seed": seed, "plot": plot})


def register(app: typer.Typer) -> None:
    """Add the ``tow`` sub-app to the main application."""
    app.add_typer(tow_app, name="tow")


def schemas() -> dict[str, type[BaseModel]]:
    """The scene and result models whose JSON Schemas go into ``schemas/``."""
    from topocli.tow.aerial_model import AerialScene
    from topocli.tow.aerial_result import AerialResult
    from topocli.tow.ground_model import GroundScene
    from topocli.tow.ground_result import GroundResult

    return {"tow-ground-scene": GroundScene, "tow-ground-result": GroundResult,
            "tow-aerial-scene": AerialScene, "tow-aerial-result": AerialResult}
