"""`topocli plan-trajectory`: optimal smooth trajectories in chosen classes (thesis chapter 3)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer

if TYPE_CHECKING:  # pydantic is imported by the commands that run, not by `--help`
    from pydantic import BaseModel

from topocli.commands.common import NO_PLOT_HELP, check_count, execute, parse_point, world_inputs
from topocli.errors import from_validation


def schemas() -> dict[str, type[BaseModel]]:
    """JSON-Schema sources of this command's outputs."""
    from topocli.trajectory.model import TrajectoryResult

    return {"trajectory-result": TrajectoryResult}


def register(app: typer.Typer) -> None:
    """Add `plan-trajectory` to the application."""

    @app.command("plan-trajectory")
    def plan_trajectory_cmd(
        world: Path = typer.Argument(..., help="world file (YAML, GeoJSON, map_server YAML, MovingAI .map)"),
        class_: str = typer.Option("all", "--class", help="'all', an H vector like [1,0], or an h-word like 'r1+ r2-'"),
        method: str = typer.Option("guided", "--method", help="guided | homotopy | miqp"),
        k: Optional[int] = typer.Option(None, "-k", help="--class all: number of classes (default 2^n, at most 32)"),
        segments: Optional[int] = typer.Option(None, "--segments", help="N_s (default: max(6, what the class needs))"),
        degree: int = typer.Option(8, "--degree", help="N_p, Bezier degree (N_p + 1 basis functions)"),
        order: int = typer.Option(2, "--order", help="r: minimise int ||d^r q/dt^r||^2 (2 acceleration, 3 jerk)"),
        continuity: Optional[int] = typer.Option(None, "--continuity", help="C^k at junctions (default r)"),
        tf: float = typer.Option(10.0, "--tf", help="final time t_f"),
        qp_budget: int = typer.Option(40, "--qp-budget", help="guided/homotopy: QP evaluations per class "
                                                                  "(time allocation); the result depends on it, not on time"),
        time_limit: float = typer.Option(60.0, "--time-limit", help="miqp: SCIP's seconds per class (the miqp "
                                                                     "result then depends on the machine's speed)"),
        start: Optional[str] = typer.Option(None, "--start", help="X,Y (default: the world's robot)"),
        goal: Optional[str] = typer.Option(None, "--goal", help="X,Y"),
        start_vel: str = typer.Option("0,0", "--start-vel", help="VX,VY at the start"),
        goal_vel: str = typer.Option("0,0", "--goal-vel", help="VX,VY at the goal"),
        invariant: str = typer.Option("homology", "--invariant", help="--class all: homology | homotopy"),
        allow_loops: bool = typer.Option(False, "--allow-loops", help="allow classes crossing a ray twice"),
        resolution: Optional[float] = typer.Option(None, "--resolution", help="guide-search grid resolution"),
        vehicle: str = typer.Option("none", "--vehicle", help="none | unicycle | car: flat feedforward inputs"),
        wheelbase: float = typer.Option(0.5, "--wheelbase", help="car wheelbase"),
        out: Optional[Path] = typer.Option(None, "--out", help="run folder to write"),
        json_out: bool = typer.Option(False, "--json", help="print the result JSON to stdout"),
        seed: int = typer.Option(0, "--seed", help="random seed (the methods are deterministic)"),
        no_plot: bool = typer.Option(False, "--no-plot", help=NO_PLOT_HELP),
    ) -> None:
        """Optimal smooth trajectories in a homology/homotopy class, or the best of each class."""
        from pydantic import ValidationError

        options = dict(world=str(world), class_spec=class_, method=method, k=k, segments=segments, degree=degree,
                       order=order, continuity=continuity, tf=tf, qp_budget=qp_budget, time_limit=time_limit, start=start, goal=goal,
                       start_vel=start_vel, goal_vel=goal_vel, invariant=invariant, allow_loops=allow_loops,
                       resolution=resolution, vehicle=vehicle, wheelbase=wheelbase, seed=seed, plot=not no_plot)

        def compute():  # noqa: ANN202
            # library imports here, not at the top: `topocli --help` must not pay for them
            from topocli.trajectory.model import TrajectoryRequest
            from topocli.trajectory.planner import solve

            from topocli.world.load import load_world

            check_count(k, "-k")
            check_count(segments, "--segments")
            w = load_world(world)
            try:
                req = TrajectoryRequest(
                    class_spec=class_, method=method, k=k, segments=segments, degree=degree, order=order,
                    continuity=continuity, tf=tf, qp_budget=qp_budget, time_limit=time_limit,
                    start=parse_point(start, "--start"),
                    goal=parse_point(goal, "--goal"), start_vel=parse_point(start_vel, "--start-vel"),
                    goal_vel=parse_point(goal_vel, "--goal-vel"), invariant=invariant, allow_loops=allow_loops,
                    resolution=resolution, vehicle=vehicle, wheelbase=wheelbase, seed=seed)
            except ValidationError as exc:
                raise from_validation(exc, option=True, options={"class_spec": "--class"}) from None
            result = solve(w, req)

            def render(path: Path) -> None:
                from topocli.plots.trajectory import plot_trajectories

                plot_trajectories(w, result, path)

            return result, {"plot.png": render}

        execute("plan-trajectory", compute, inputs=world_inputs(world), options=options, out=out,
                json_out=json_out, seed=seed, plot=not no_plot)
