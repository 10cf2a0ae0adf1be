"""The shared-core subcommands: classes, signature, validate, schema.

Each command parses and checks its options here (bad input: exit 2 before any work), calls one
library function, and hands the result to ``execute`` (classes) or prints it. Libraries are
imported inside the commands: ``topocli --help`` must not pay for them.
"""

from __future__ import annotations

import json
import math
import os
import secrets
from pathlib import Path
from typing import Any, Optional

import typer

from topocli.commands.common import (NO_PLOT_HELP, Progress, background, check_count, check_positive, execute, fail,
                                     interrupted, parse_point, plots_disabled, world_inputs)
from topocli.errors import InputError, from_validation

WORLD_ARG = typer.Argument(..., help="World file: YAML, GeoJSON, ROS map_server YAML (+PGM) or MovingAI .map")


def load(world_file: Path, min_area: float | None = None, start: tuple[float, float] | None = None):
    """Load a world for a subcommand (InputError on anything wrong with it); ``start`` picks the
    free component of a grid map whose holes are the obstacles."""
    from topocli.world.load import load_world

    return load_world(world_file, min_obstacle_area=min_area, start=start)


def check_class_option(target: str | None) -> None:
    """``--class ''`` (blank) is refused: the empty h-word is spelt ``e``."""
    if target is not None and not target.strip():
        raise InputError("empty class", field="--class",
                         hint="write --class e for the class of paths that cross no ray (the empty "
                              "h-word), or an H vector like [0,0]")


def classes(
    world_file: Path = WORLD_ARG,
    start: Optional[str] = typer.Option(None, "--start", help="start X,Y (default: the world's first robot)"),
    goal: Optional[str] = typer.Option(None, "--goal", help="goal X,Y (default: the world's first robot)"),
    k: int = typer.Option(3, "-k", "--k", min=1, help="how many classes, cheapest first"),
    invariant: str = typer.Option("homotopy", "--invariant", help="homotopy (h-words) or homology (H vectors)"),
    max_cost: Optional[float] = typer.Option(None, "--max-cost", help="ignore paths costlier than this (> 0)"),
    no_repeat: bool = typer.Option(False, "--no-repeat", help="forbid words in which a ray appears twice"),
    max_states: Optional[int] = typer.Option(None, "--max-states", min=1, help="stop after this many expanded states"),
    target: Optional[str] = typer.Option(None, "--class", help="only this class: [1,0,-1] (H) or 'r1+ r2-' (h); "
                                         "e is the empty word"),
    exclude: list[str] = typer.Option([], "--exclude", help="skip this class (repeatable)"),
    resolution: Optional[float] = typer.Option(None, "--resolution", help="grid cell size (m, > 0)"),
    connectivity: Optional[int] = typer.Option(None, "--connectivity", help="4 or 8"),
    min_area: Optional[float] = typer.Option(None, "--min-obstacle-area", help="grid maps: ignore smaller obstacles"),
    out: Optional[Path] = typer.Option(None, "--out", help="write the run folder here (must be new)"),
    json_out: bool = typer.Option(False, "--json", help="also print the result on stdout"),
    no_plot: bool = typer.Option(False, "--no-plot", help=NO_PLOT_HELP),
) -> None:
    """The optimal path of each of the K cheapest homotopy (or homology) classes."""

    def compute():
        from pydantic import ValidationError

        from topocli.search.classes import ClassesRequest, compiled_search_likely, find_classes

        if invariant not in ("homotopy", "homology"):
            raise InputError(f"unknown invariant {invariant!r}", field="--invariant", hint="homotopy or homology")
        if connectivity not in (None, 4, 8):
            raise InputError(f"connectivity {connectivity} is not 4 or 8", field="--connectivity")
        check_positive(resolution, "--resolution")
        check_positive(min_area, "--min-obstacle-area", allow_zero=True)
        check_count(k, "-k")
        check_count(max_states, "--max-states")
        if max_cost is not None and not (max_cost > 0):  # NaN fails too; +inf means no bound
            raise InputError(f"must be a number > 0, got {max_cost!r}", field="--max-cost")
        check_class_option(target)
        for item in exclude:
            if not item.strip():
                raise InputError("empty class", field="--exclude", hint="write e for the empty h-word")
        p_start, p_goal = parse_point(start, "--start"), parse_point(goal, "--goal")
        try:
            req = ClassesRequest(start=p_start, goal=p_goal, k=k, invariant=invariant,
                                 max_cost=None if max_cost == math.inf else max_cost, no_repeat=no_repeat,
                                 max_states=max_states, target=target, exclude=list(exclude),
                                 resolution=resolution, connectivity=connectivity)
        except ValidationError as exc:
            raise from_validation(exc, option=True) from None
        world = load(world_file, min_area, p_start)
        if compiled_search_likely(world, req):
            background(_import_kernel)
        with Progress("searching") as bar:
            result = find_classes(world, req, progress=bar.update if bar.active else None)
        return result, {"plot.png": lambda p: _plot_classes(result, world, p)}

    execute("classes", compute, inputs=world_inputs(world_file), out=out, json_out=json_out, plot=not no_plot,
            options={"k": k, "invariant": invariant, "max_cost": max_cost, "no_repeat": no_repeat,
                     "max_states": max_states, "class": target, "exclude": list(exclude),
                     "resolution": resolution, "connectivity": connectivity, "start": start, "goal": goal,
                     "min_obstacle_area": min_area, "plot": not no_plot})


def _import_kernel() -> None:
    """Load the compiled search kernel (its AOT module, else numba's JIT), in a background
    thread, while the grid is built; only when the search will most likely use it (a small
    search runs in Python)."""
    from topocli.search import kernel

    try:
        kernel.load()
    except ImportError:  # no AOT module and no numba: the search runs the Python engine
        pass


def _plot_classes(result: Any, world: Any, path: Path) -> None:
    from topocli.plots.classes import plot_classes  # lazy: Pillow only when a plot is drawn

    plot_classes(result, world, path)


def signature_notes(world: Any, pts: Any) -> list[str]:
    """Notes on a path whose signature is still defined but is probably not what was meant:
    outside the workspace, or through an obstacle."""
    import numpy as np

    from topocli.world.geometry import path_clearance

    notes = []
    ws = world.workspace
    inside = ((pts[:, 0] >= ws.xmin) & (pts[:, 0] <= ws.xmax) & (pts[:, 1] >= ws.ymin) & (pts[:, 1] <= ws.ymax))
    if not np.all(inside):
        notes.append(f"{int((~inside).sum())} path vertex(es) lie outside the workspace")
    if np.all(inside) and path_clearance(world, pts) < 0:
        notes.append("the path passes through an obstacle (its signature is still defined by the rays)")
    return notes


def path_signature_in_world(world: Any, pts: Any):  # noqa: ANN201 - (PathSignature, RaySet, moved ids)
    """H and h of polyline ``pts`` in ``world``, with any reference point whose ray a vertex lies
    on moved inside its obstacle (the search's own mover, ``search.graph``).

    Raises
    ------
    InputError
        A vertex is a reference point, a segment passes through one (the signature is undefined
        there), or a reference point cannot be moved off the path's vertices.
    """
    import numpy as np

    from topocli.search.graph import clear_ref_points
    from topocli.topology.exact import cross_sign
    from topocli.topology.rays import RaySet
    from topocli.topology.signature import polyline_signature
    from topocli.world.geometry import reference_points

    original = reference_points(world)
    if len(original):
        a, b = pts[:-1], pts[1:]
        for j, z in enumerate(original):
            on_line = cross_sign(b[:, 0], b[:, 1], a[:, 0], a[:, 1], z[0], z[1], a[:, 0], a[:, 1]) == 0
            within = ((np.minimum(a[:, 0], b[:, 0]) <= z[0]) & (z[0] <= np.maximum(a[:, 0], b[:, 0]))
                      & (np.minimum(a[:, 1], b[:, 1]) <= z[1]) & (z[1] <= np.maximum(a[:, 1], b[:, 1])))
            if np.any(on_line & within):
                raise InputError(f"the path passes through the reference point {tuple(float(c) for c in z)} of "
                                 f"obstacle {world.obstacles[j].id!r}; its signature is undefined there",
                                 field="--path", hint="move the path off that point, or set the obstacle's "
                                                      "ref_point elsewhere inside it")
    try:
        points, moves = clear_ref_points(original, world, pts, world.ray_direction,
                                         world.default_resolution())
        rays = RaySet(points, world.ray_direction)
    except ValueError as exc:
        raise InputError(str(exc), field="obstacles.ref_point", hint="set ref_point") from None
    return polyline_signature(pts, rays), rays, [m.obstacle for m in moves]


def signature(
    world_file: Path = WORLD_ARG,
    path_file: Path = typer.Option(..., "--path", help="JSON list of [x, y] or a GeoJSON LineString"),
    json_out: bool = typer.Option(False, "--json", help="print JSON instead of text"),
) -> None:
    """Print the H- and h-signature of a polyline, and whether it is closed."""
    try:
        import numpy as np

        from topocli.topology.signature import SignatureReport
        from topocli.world.load import load_path

        world = load(world_file)
        pts = np.asarray(load_path(path_file), dtype=float)
        if not np.all(np.isfinite(pts)):
            raise InputError("path coordinates must be finite numbers", file=str(path_file))
        sig, rays, moved = path_signature_in_world(world, pts)
        notes = signature_notes(world, pts)
        notes += [f"reference point of {m} moved off a path vertex" for m in moved]
    except InputError as err:
        fail(err)
        return
    except KeyboardInterrupt:
        interrupted("signature")
        return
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
    for note in notes:
        typer.echo(f"note: {note}", err=True)


def grid_endpoint_problems(occ: Any, points: tuple[tuple[float, float] | None, ...],
                           fields: tuple[str, ...]) -> None:
    """What ``classes`` refuses beyond the geometry (``world.endpoints.check_start_goal``): an
    endpoint in a blocked cell of the grid it searches (resolution, robot radius, boundary)."""
    for p, field in zip(points, fields):
        if p is None:
            continue
        cell = occ.cell_of(p)
        if cell is None or occ.blocked[cell]:
            name = field.rsplit(".", 1)[-1].lstrip("-")
            raise InputError(f"{name} {p} is in a blocked cell of the grid (within the robot's radius of "
                             "an obstacle or of the boundary, at this grid resolution)", field=field,
                             hint="move it into free space or use a finer --resolution")


def validate(
    world_file: Path = WORLD_ARG,
    resolution: Optional[float] = typer.Option(None, "--resolution", help="grid cell size for the summary (> 0)"),
    min_area: Optional[float] = typer.Option(None, "--min-obstacle-area", help="grid maps: ignore smaller obstacles"),
    start: Optional[str] = typer.Option(None, "--start", help="check this start X,Y (default: the world's robot)"),
    goal: Optional[str] = typer.Option(None, "--goal", help="check this goal X,Y (default: the world's robot)"),
) -> None:
    """Check a world file as `classes` would (format, geometry, free space, start and goal) and
    print a short summary."""
    try:
        from topocli.world.endpoints import check_start_goal
        from topocli.world.geometry import check_obstacles, reference_points
        from topocli.world.grid import check_resolution, occupancy_grid

        check_positive(resolution, "--resolution")
        check_positive(min_area, "--min-obstacle-area", allow_zero=True)
        p_start, p_goal = parse_point(start, "--start"), parse_point(goal, "--goal")
        world = load(world_file, min_area, p_start)
        check_obstacles(world)
        p_start, p_goal = check_start_goal(world, p_start, p_goal, file=str(world_file), optional=True)
        res = resolution or world.default_resolution()
        check_resolution(world, res, option=resolution is not None)  # the rule of classes' graph build
        radius = max((r.radius for r in world.robots), default=0.0)
        occ = occupancy_grid(world, res, radius)
        free = int((~occ.blocked).sum())
        if free == 0:
            raise InputError("the world has no free cell at this resolution and robot radius",
                             file=str(world_file), hint="check the obstacles, the robot radius and --resolution")
        grid_endpoint_problems(occ, (p_start, p_goal), (
            "--start" if start is not None else "robots.0.start", "--goal" if goal is not None else "robots.0.goal"))
    except InputError as err:
        fail(err.with_file(str(world_file)) if err.field and err.field.startswith("robots") else err)
        return
    except KeyboardInterrupt:
        interrupted("validate")
        return
    ws = world.workspace
    kinds: dict[str, int] = {}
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
    typer.echo(f"  grid       {occ.shape[1]} x {occ.shape[0]} cells of {res:g} m, {free} free, "
               f"connectivity {world.grid.connectivity}")
    for r in world.robots:
        typer.echo(f"  robot      {r.id}: start {r.start} goal {r.goal} radius {r.radius:g}")
    if not world.robots and (p_start is None or p_goal is None):
        typer.echo("  note       no robot: classes needs --start X,Y and --goal X,Y")
    if world.cable:
        typer.echo(f"  cable      {len(world.cable)} points")
    for note in world.notes:
        typer.echo(f"  note       {note}")


def _is_our_schema(path: Path, text: str) -> bool:
    """Whether ``path`` is a JSON Schema file this command wrote: a JSON object with the same
    ``title`` as the schema ``text`` that would replace it (a user's own ``world.json``, a
    world, has no such title)."""
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    new = json.loads(text)
    return isinstance(old, dict) and old.get("title") == new.get("title") and "properties" in old


def schema_targets(out: Path, texts: dict[str, str], force: bool) -> None:
    """Refuse, before writing, what the run-folder rule forbids for ``schema --out``.

    ``out`` must be a new or empty folder; a non-empty one only with ``force`` and only when
    every entry in it is a schema file this command wrote (same name, a schema of the same
    title). A file: refused.
    """
    from topocli.runs import check_creatable

    if out.exists() and not out.is_dir():
        raise InputError(f"{out} is a file, not a folder", field="--out",
                         hint="give a folder for the schema files; existing files are never overwritten")
    check_creatable(out)
    if not out.exists():
        return
    present = sorted(p.name for p in out.iterdir())
    if not present:
        return
    ours = {f"{n}.json": t for n, t in texts.items()}
    foreign = [p for p in present if p not in ours or not (out / p).is_file()
               or not _is_our_schema(out / p, ours[p])]
    if foreign:
        raise InputError(f"folder {out} holds {len(foreign)} file(s) this command does not write "
                         f"(e.g. {foreign[0]!r})", field="--out",
                         hint="choose a new or empty folder; other files are never overwritten")
    if not force:
        raise InputError(f"folder {out} already holds schema files", field="--out",
                         hint="add --force to replace them, or choose a new folder")


def schema(
    out: Path = typer.Option(Path("schemas"), "--out", help="folder for the JSON Schema files (new or empty)"),
    force: bool = typer.Option(False, "--force", help="replace the schema files of an earlier `topocli schema`"),
) -> None:
    """Write JSON Schemas of the world format and of every result kind."""
    from topocli.schemas import all_schemas

    try:
        texts = all_schemas()
        schema_targets(out, texts, force)
        out.mkdir(parents=True, exist_ok=True)
        for name, text in texts.items():
            # Written beside its final name and renamed: a file is either old or new, never cut.
            tmp = out / f".tmp-{name}-{secrets.token_hex(4)}.json"
            try:
                tmp.write_text(text, encoding="utf-8")
                os.replace(tmp, out / f"{name}.json")
            except BaseException:
                tmp.unlink(missing_ok=True)
                raise
            typer.echo(f"wrote {out / (name + '.json')}")
    except InputError as err:
        fail(err)
    except KeyboardInterrupt:
        interrupted("schema")


def register(app: typer.Typer) -> None:
    """Add the core subcommands to ``app``."""
    app.command("classes")(classes)
    app.command("signature")(signature)
    app.command("validate")(validate)
    app.command("schema")(schema)


def schemas() -> dict[str, type]:
    """Schema file stem -> model of what these commands read and write."""
    from topocli.search.classes import ClassesResult
    from topocli.topology.signature import SignatureReport
    from topocli.world.model import World

    return {"world": World, "classes-result": ClassesResult, "signature-result": SignatureReport}
