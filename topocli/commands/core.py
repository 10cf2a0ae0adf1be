"""The shared-core subcommands: classes, signature, validate, schema."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from topocli.commands.common import Progress, execute, fail, parse_point
from topocli.errors import InputError

WORLD_ARG = typer.Argument(..., help="World file: YAML, GeoJSON, ROS map_server YAML (+PGM) or MovingAI .map")


def load(world_file: Path, min_area: float | None = None):
    """Load a world for a subcommand (InputError on anything wrong with it)."""
    from topocli.world.load import load_world

    return load_world(world_file, min_obstacle_area=min_area)


def classes(
    world_file: Path = WORLD_ARG,
    start: Optional[str] = typer.Option(None, "--start", help="start X,Y (default: the world's first robot)"),
    goal: Optional[str] = typer.Option(None, "--goal", help="goal X,Y (default: the world's first robot)"),
    k: int = typer.Option(3, "-k", "--k", min=1, help="how many classes, cheapest first"),
    invariant: str = typer.Option("homotopy", "--invariant", help="homotopy (h-words) or homology (H vectors)"),
    max_cost: Optional[float] = typer.Option(None, "--max-cost", help="ignore paths costlier than this"),
    no_repeat: bool = typer.Option(False, "--no-repeat", help="forbid words in which a ray appears twice"),
    max_states: Optional[int] = typer.Option(None, "--max-states", help="stop after this many expanded states"),
    target: Optional[str] = typer.Option(None, "--class", help="only this class: [1,0,-1] (H) or 'r1+ r2-' (h)"),
    exclude: list[str] = typer.Option([], "--exclude", help="skip this class (repeatable)"),
    resolution: Optional[float] = typer.Option(None, "--resolution", help="grid cell size (m)"),
    connectivity: Optional[int] = typer.Option(None, "--connectivity", help="4 or 8"),
    min_area: Optional[float] = typer.Option(None, "--min-obstacle-area", help="grid maps: ignore smaller obstacles"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here (must be new)"),
    json_out: bool = typer.Option(False, "--json", help="also print the result on stdout"),
) -> None:
    """The optimal path of each of the K cheapest homotopy (or homology) classes."""

    def compute():
        from topocli.plots.classes import plot_classes
        from topocli.search.classes import ClassesRequest, find_classes

        if invariant not in ("homotopy", "homology"):
            raise InputError(f"unknown invariant {invariant!r}", field="--invariant", hint="homotopy or homology")
        if connectivity not in (None, 4, 8):
            raise InputError(f"connectivity {connectivity} is not 4 or 8", field="--connectivity")
        if resolution is not None and resolution <= 0:
            raise InputError("resolution must be positive", field="--resolution")
        import threading

        def preload() -> None:
            # Heavy imports in a thread: they overlap the world's rasterization (numpy and
            # shapely release the GIL) and the compiled search (which releases it too).
            try:
                import topocli.search.fast  # noqa: F401
            except ImportError:
                pass
            from topocli.plots.common import preload as preload_matplotlib

            preload_matplotlib()

        threading.Thread(target=preload, daemon=True).start()
        world = load(world_file, min_area)
        req = ClassesRequest(start=parse_point(start, "--start"), goal=parse_point(goal, "--goal"), k=k,
                             invariant=invariant, max_cost=max_cost, no_repeat=no_repeat,
                             max_states=max_states, target=target, exclude=list(exclude),
                             resolution=resolution, connectivity=connectivity)
        with Progress("searching") as bar:
            result = find_classes(world, req, progress=bar.update if bar.active else None)
        return result, {"plot.png": lambda p: plot_classes(result, world, p)}

    execute("classes", compute, inputs=_inputs(world_file), out=out, json_out=json_out,
            options={"k": k, "invariant": invariant, "max_cost": max_cost, "no_repeat": no_repeat,
                     "max_states": max_states, "class": target, "exclude": list(exclude),
                     "resolution": resolution, "connectivity": connectivity, "start": start, "goal": goal,
                     "min_obstacle_area": min_area})


def _inputs(world_file: Path) -> list[Path]:
    """The world file and, for a map_server YAML, its image."""
    files = [world_file]
    if world_file.suffix.lower() in (".yaml", ".yml") and world_file.is_file():
        try:
            import yaml

            data = yaml.safe_load(world_file.read_text(encoding="utf-8"))
            if isinstance(data, dict) and isinstance(data.get("image"), str):
                image = (world_file.parent / data["image"])
                if image.is_file():
                    files.append(image)
        except Exception:  # noqa: BLE001 - the loader reports real problems
            pass
    return files


def signature(
    world_file: Path = WORLD_ARG,
    path_file: Path = typer.Option(..., "--path", help="JSON list of [x, y] or a GeoJSON LineString"),
    json_out: bool = typer.Option(False, "--json", help="print JSON instead of text"),
) -> None:
    """Print the H- and h-signature of a polyline, and whether it is closed."""
    try:
        from topocli.topology.signature import polyline_signature
        from topocli.world.load import load_path
        import numpy as np

        world = load(world_file)
        pts = np.asarray(load_path(path_file), dtype=float)
        rays, moved = signature_rays(world, pts)
        sig = polyline_signature(pts, rays)
    except InputError as err:
        fail(err)
        return
    from topocli.topology.signature import SignatureReport

    report = SignatureReport(**sig.model_dump(), world=world.name,
                             reference_points=[(float(x), float(y)) for x, y in rays.points],
                             ray_direction=world.ray_direction, moved_reference_points=moved)
    if json_out:
        from topocli.runs import result_json

        typer.echo(result_json(report), nl=False)
    else:
        typer.echo(f"H = {sig.H}")
        typer.echo(f"h = {sig.h_text}")
        typer.echo(f"closed = {str(sig.closed).lower()}")
        for m in moved:
            typer.echo(f"note: reference point of {m} moved off a path vertex", err=True)


def signature_rays(world, pts):
    """The world's rays, with any reference point moved whose ray a path vertex lies on."""
    from topocli.topology.rays import RaySet
    from topocli.world.geometry import point_inside, reference_points

    points = reference_points(world)
    try:
        rays = RaySet(points, world.ray_direction)
    except ValueError as exc:
        raise InputError(str(exc), field="obstacles.ref_point") from None
    moved = []
    hit = rays.on_ray(pts).any(axis=0) if len(points) else []
    scale = max(world.workspace.width, world.workspace.height)
    lateral = (world.ray_direction[1], -world.ray_direction[0])
    for j in [j for j, h in enumerate(hit) if h]:
        for step in (1e-4, -1e-4, 1e-3, -1e-3, 1e-2, -1e-2):
            cand = points.copy()
            cand[j] = points[j] + step * scale * (0.5 ** 0.5 + 0.1) * (lateral[0], lateral[1])
            if not point_inside(world.obstacles[j], tuple(cand[j])):
                continue
            try:
                trial = RaySet(cand, world.ray_direction)
            except ValueError:
                continue
            if not trial.on_ray(pts)[:, j].any():
                points, rays = cand, trial
                moved.append(world.obstacles[j].id)
                break
        else:
            raise InputError(f"a path vertex lies on the ray of {world.obstacles[j].id!r} and its reference "
                             "point cannot be moved", field="obstacles.ref_point", hint="set ref_point")
    return rays, moved


def validate(
    world_file: Path = WORLD_ARG,
    resolution: Optional[float] = typer.Option(None, "--resolution", help="grid cell size for the summary"),
    min_area: Optional[float] = typer.Option(None, "--min-obstacle-area", help="grid maps: ignore smaller obstacles"),
) -> None:
    """Check a world file and print a short summary."""
    try:
        from topocli.world.geometry import check_obstacles, reference_points
        from topocli.world.grid import occupancy_grid

        world = load(world_file, min_area)
        check_obstacles(world)
        res = resolution or world.default_resolution()
        radius = max((r.radius for r in world.robots), default=0.0)
        occ = occupancy_grid(world, res, radius)
    except InputError as err:
        fail(err)
        return
    ws = world.workspace
    kinds = {}
    for ob in world.obstacles:
        kinds[ob.kind or "-"] = kinds.get(ob.kind or "-", 0) + 1
    typer.echo(f"{world_file}: ok")
    typer.echo(f"  world      {world.name}")
    typer.echo(f"  workspace  [{ws.xmin:g}, {ws.xmax:g}] x [{ws.ymin:g}, {ws.ymax:g}]")
    typer.echo(f"  obstacles  {len(world.obstacles)} (" + ", ".join(f"{k}: {v}" for k, v in sorted(kinds.items())) + ")")
    if world.raster is not None:
        typer.echo(f"  raster     {world.raster.shape[1]} x {world.raster.shape[0]} cells of {world.raster.resolution:g} m; "
                   f"{len(world.obstacles)} holes with reference points")
    typer.echo(f"  reference points {len(reference_points(world))}, rays along {tuple(round(c, 6) for c in world.ray_direction)}")
    typer.echo(f"  grid       {occ.shape[1]} x {occ.shape[0]} cells of {res:g} m, {int((~occ.blocked).sum())} free, "
               f"connectivity {world.grid.connectivity}")
    for r in world.robots:
        typer.echo(f"  robot      {r.id}: start {r.start} goal {r.goal} radius {r.radius:g}")
    if world.cable:
        typer.echo(f"  cable      {len(world.cable)} points")
    for note in world.notes:
        typer.echo(f"  note       {note}")


def schema(
    out: Path = typer.Option(Path("schemas"), "--out", help="folder for the JSON Schema files"),
) -> None:
    """Write JSON Schemas of the world format and of every result kind."""
    from topocli.schemas import all_schemas

    out.mkdir(parents=True, exist_ok=True)
    for name, text in all_schemas().items():
        (out / f"{name}.json").write_text(text, encoding="utf-8")
        typer.echo(f"wrote {out / (name + '.json')}")


def register(app: typer.Typer) -> None:
    """Add the core subcommands to ``app``."""
    app.command("classes")(classes)
    app.command("signature")(signature)
    app.command("validate")(validate)
    app.command("schema")(schema)
