"""`topocli tow ground|aerial SCENE`: cooperative towing and aerial payloads (thesis chapter 5).

The CLI reads the scene (the one place with file I/O), calls one library function from
``topocli.tow`` and hands the result to the run writer through ``common.execute``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional

import typer

if TYPE_CHECKING:  # pydantic is imported by the commands that run, not by `--help`
    from pydantic import BaseModel

from topocli.commands.common import execute, parse_floats, world_inputs
from topocli.errors import InputError, from_validation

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
    max_steps: Optional[int] = typer.Option(None, "--max-steps", help="time steps all simulations may take "
                                            "together (default: the scene's simulation.max_steps, 20000); "
                                            "more ends with status truncated"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here"),
    json_out: bool = typer.Option(False, "--json", help="also print the result JSON on stdout"),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="render plot.png and phi.png"),
) -> None:
    """Simulate the scene's robot motion, or plan straight-line towing to a goal pose."""

    def compute() -> tuple[BaseModel, dict[str, Any]]:
        # library imports here, not at the top: `topocli --help` must not pay for them
        from pydantic import ValidationError

        from topocli.commands.common import Progress
        from topocli.tow.ground_model import GroundRequest, GroundScene
        from topocli.tow.scene import load_scene
        from topocli.tow.solve import solve

        try:
            req = GroundRequest(goal=parse_floats(goal, "--goal", 3) if goal is not None else None,
                                tolerance=tolerance, dt=dt, max_steps=max_steps)
        except ValidationError as exc:
            raise from_validation(exc, option=True) from None
        sc = load_scene(scene, GroundScene)
        # elapsed time only: Progress counts "states expanded", not time steps (TODO(lead): a unit)
        with Progress("simulating"):
            try:
                result = solve(sc, req)
            except InputError as err:
                raise err.with_file(str(scene)) from None
        return result, (_ground_plots(result) if plot else {})

    execute("tow-ground", compute, inputs=world_inputs(scene), out=out, json_out=json_out,
            options={"goal": goal, "tolerance": tolerance, "dt": dt, "max_steps": max_steps, "plot": plot})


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
        # library imports here, not at the top: `topocli --help` must not pay for them
        from topocli.tow.aerial_model import AerialRequest, AerialScene
        from topocli.tow.scene import load_scene
        from topocli.tow.solve import solve

        result = solve(load_scene(scene, AerialScene), AerialRequest(seed=seed))
        return result, (_aerial_plots(result) if plot else {})

    execute("tow-aerial", compute, inputs=world_inputs(scene), out=out, json_out=json_out, seed=seed,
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
