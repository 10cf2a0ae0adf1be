"""`topocli explore`: multi-robot exploration, topological (Algorithm 1) against frontiers."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from topocli.commands.common import execute, parse_point, world_inputs
from topocli.errors import InputError

WORLD_ARG = typer.Argument(..., help="ground-truth world: YAML, GeoJSON, ROS map_server YAML (+PGM) or MovingAI .map")


def explore(
    world_file: Path = WORLD_ARG,
    strategy: str = typer.Option("both", "--strategy", help="topological, frontier or both"),
    robots: Optional[int] = typer.Option(None, "--robots", help="team size (instead of the world's robots)"),
    start: Optional[str] = typer.Option(None, "--start", help="X,Y of the team (with --robots)"),
    radius: float = typer.Option(0.2, "--radius", help="robot radius (m) when the world gives none"),
    known_radius: Optional[float] = typer.Option(None, "--known-radius", help="known disk (m) around the start"),
    laser_range: float = typer.Option(5.6, "--range", help="laser range (m); default: a Hokuyo URG-04LX"),
    fov: float = typer.Option(240.0, "--fov", help="laser field of view (degrees)"),
    beams: int = typer.Option(682, "--beams", help="laser beams per scan"),
    range_noise: float = typer.Option(0.0, "--range-noise", help="sd of range noise (m), needs --seed"),
    miss_rate: float = typer.Option(0.0, "--miss-rate", help="probability of a missed return"),
    speed: float = typer.Option(0.1, "--speed", help="metres per iteration"),
    seed: int = typer.Option(0, "--seed", help="seed of every random draw"),
    max_iterations: int = typer.Option(5000, "--max-iterations", help="end the run as truncated after this"),
    coverage: float = typer.Option(0.99, "--coverage", help="fraction of reachable cells that completes"),
    replan_cells: Optional[int] = typer.Option(None, "--replan-cells", help="re-plan after this many cells changed (default 1% of the grid)"),
    replan_interval: int = typer.Option(5, "--replan-interval", help="at most one map-triggered re-plan per this many iterations"),
    resolution: Optional[float] = typer.Option(None, "--resolution", help="grid cell size (m)"),
    min_area: Optional[float] = typer.Option(None, "--min-obstacle-area", help="no reference point on smaller obstacles (m^2)"),
    c: float = typer.Option(1.5, "--redistribute-c", help="c of CheckNearbyGroupsForRedistribution (> 1)"),
    R: float = typer.Option(5.0, "--redistribute-radius", help="R of CheckNearbyGroupsForRedistribution (m)"),
    D: int = typer.Option(2, "--rejoin-generations", help="D of RejoinWithClosestGroup"),
    max_classes: Optional[int] = typer.Option(None, "--max-classes", help="classes per group search (default: robots + 1)"),
    min_frontier_size: float = typer.Option(0.75, "--min-frontier-size", help="explore_lite: smallest frontier (m)"),
    potential_scale: float = typer.Option(3.0, "--potential-scale", help="explore_lite: weight of the path length"),
    gain_scale: float = typer.Option(1.0, "--gain-scale", help="explore_lite: weight of the frontier size"),
    coordinate: bool = typer.Option(True, "--coordinate/--no-coordinate",
                                    help="frontier baseline: lower a frontier's utility once a robot is sent near it"),
    shared_target: bool = typer.Option(False, "--shared-frontier-target",
                                       help="frontier baseline, a diagnostic: one goal cell per frontier (robots sent "
                                            "to one frontier drive there together), not each robot's nearest cell"),
    animate: bool = typer.Option(False, "--animate", help="also write explore.gif"),
    frame_every: int = typer.Option(10, "--frame-every", help="iterations per GIF frame"),
    no_plot: bool = typer.Option(False, "--no-plot", help="no plots, snapshots or GIF"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here (must be new)"),
    json_out: bool = typer.Option(False, "--json", help="also print the result on stdout"),
) -> None:
    """Simulate a robot team exploring WORLD with the topological strategy (thesis ch. 4), the
    frontier baseline, or both on identical inputs."""
    options = {"strategy": strategy, "robots": robots, "start": start, "radius": radius,
               "known_radius": known_radius, "range": laser_range, "fov": fov, "beams": beams,
               "range_noise": range_noise, "miss_rate": miss_rate, "speed": speed, "seed": seed,
               "max_iterations": max_iterations, "coverage": coverage, "replan_cells": replan_cells,
               "replan_interval": replan_interval, "resolution": resolution, "min_obstacle_area": min_area,
               "c": c, "R": R, "D": D, "max_classes": max_classes, "min_frontier_size": min_frontier_size,
               "potential_scale": potential_scale, "gain_scale": gain_scale, "coordinate": coordinate,
               "shared_frontier_target": shared_target, "animate": animate,
               "frame_every": frame_every}

    def compute():
        from pydantic import ValidationError

        from topocli.explore.known import load_explore_world
        from topocli.explore.model import ExploreRequest
        from topocli.explore.solve import solve

        if strategy not in ("topological", "frontier", "both"):
            raise InputError(f"unknown strategy {strategy!r}", field="--strategy", hint="topological, frontier or both")
        try:
            req = ExploreRequest(**{**options, "start": parse_point(start, "--start")})
        except ValidationError as exc:
            err = exc.errors(include_url=False)[0]
            name = str(err["loc"][0]) if err["loc"] else ""
            flag = {"range": "--range", "c": "--redistribute-c", "R": "--redistribute-radius",
                    "D": "--rejoin-generations", "min_obstacle_area": "--min-obstacle-area"}.get(
                        name, "--" + name.replace("_", "-"))
            raise InputError(err["msg"], field=flag) from None
        world, known = load_explore_world(world_file, req.min_obstacle_area)
        progress = _progress() if sys.stderr.isatty() else None
        run = solve(world, req, known, progress=progress)
        if progress is not None:
            sys.stderr.write("\r" + " " * 72 + "\r")
        return run.result, ({} if no_plot else _outputs(run, animate)) | _files(run)

    execute("explore", compute, inputs=world_inputs(world_file), options=options, out=out, json_out=json_out,
            seed=seed)


def _progress():
    def show(name: str, t: int, cov: float) -> None:
        if t % 10 == 0:
            sys.stderr.write(f"\r  explore {name}: iteration {t}, {100 * cov:5.1f} % known   ")
            sys.stderr.flush()
    return show




def _files(run) -> dict:
    """The explored map (map_server pair per strategy), the replay record and the timings."""
    import numpy as np

    from topocli.explore.mapserver import map_yaml, pgm_bytes

    out = {}
    truth = run.truth
    for name, rec in run.records.items():
        stem = f"map_{name}"
        out[f"{stem}.pgm"] = (lambda p, s=rec.state: p.write_bytes(pgm_bytes(s)))
        out[f"{stem}.yaml"] = (lambda p, i=f"{stem}.pgm": p.write_text(
            map_yaml(i, truth.resolution, truth.origin), encoding="utf-8"))

    def record(p: Path) -> None:
        arrays = {f"{k}_poses": r.poses for k, r in run.records.items()}
        for k, r in run.records.items():
            if r.scans is not None:
                arrays[f"{k}_ranges"] = np.stack([s[0] for s in r.scans])
                arrays[f"{k}_outcome"] = np.stack([s[1] for s in r.scans])
        with open(p, "wb") as f:
            np.savez_compressed(f, **arrays)

    out["trajectory.npz"] = record
    out["timings.json"] = lambda p: p.write_text(json.dumps(
        {k: {"cycle_seconds": [round(x, 4) for x in r.cycle_seconds]} for k, r in run.records.items()},
        indent=1) + "\n", encoding="utf-8")
    return out


def _outputs(run, animate: bool) -> dict:
    from topocli.plots.explore import plot_coverage, plot_final, plot_snapshots, write_gif

    out = {"plot.png": lambda p: plot_final(run, p), "coverage.png": lambda p: plot_coverage(run, p),
           "snapshots.png": lambda p: plot_snapshots(run, p)}
    if animate:
        out["explore.gif"] = lambda p: write_gif(run, p)
    return out


def register(app: typer.Typer) -> None:
    """Add `explore` to ``app``."""
    app.command("explore")(explore)


def schemas() -> dict:
    """The result models of `explore`, for `topocli schema`."""
    from topocli.explore.model import ExploreResult, StrategyResult

    return {"explore-result": ExploreResult, "explore-strategy-result": StrategyResult}
