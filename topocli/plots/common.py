"""Drawing pieces every plot shares: obstacles, reference points and their rays."""

from __future__ import annotations

from typing import Any

import numpy as np

from topocli.world.model import DiskObstacle, World

KIND_COLOURS = {"red": "#d62728", "blue": "#1f77b4"}


def preload() -> None:
    """Import matplotlib (with the Agg backend); run in a thread while compiled code runs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401


def new_figure(world: World, size: float = 7.0, legend_width: float = 0.0) -> tuple[Any, Any]:
    """A figure with equal axes over the workspace (Agg backend, no screen needed), with
    ``legend_width`` inches to its right for a legend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ws = world.workspace
    aspect = ws.height / ws.width
    fig, ax = plt.subplots(figsize=(size + legend_width, max(3.0, size * aspect)))
    ax.set_xlim(ws.xmin, ws.xmax)
    ax.set_ylim(ws.ymin, ws.ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return fig, ax


def polygon_path(points: Any, holes: Any = ()) -> Any:
    """A matplotlib Path of a polygon with holes: the exterior counter-clockwise and each hole
    clockwise, so that the holes stay empty under either fill rule."""
    from matplotlib.path import Path

    rings = []
    for k, ring in enumerate([points, *holes]):
        xy = np.asarray(ring, dtype=float)
        area2 = float(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(xy[:, 1], np.roll(xy[:, 0], -1)))
        if (area2 < 0) == (k == 0):  # exterior clockwise or hole counter-clockwise: reverse it
            xy = xy[::-1]
        rings.append(Path(np.vstack([xy, xy[:1]]), closed=True))
    return Path.make_compound_path(*rings)


def draw_world(ax: Any, world: World, ref_points: np.ndarray | None = None,
               direction: tuple[float, float] | None = None, label_rays: bool = True) -> None:
    """Draw the raster (if any), the obstacles, and each reference point with its ray.

    A grid map is drawn as its raster only, once, at the map's own resolution (one image; the
    hole polygons traced from it would add nothing visible and cost one patch per hole).
    """
    from matplotlib.patches import Circle, PathPatch

    raster = world.raster
    if raster is not None:
        ny, nx = raster.shape
        x0, y0 = raster.origin
        r = raster.resolution
        ax.imshow(raster.occupied, origin="lower", cmap="Greys", vmin=0, vmax=1.6,
                  extent=(x0, x0 + nx * r, y0, y0 + ny * r), interpolation="nearest")
    for ob in (world.obstacles if raster is None else []):
        colour = KIND_COLOURS.get(ob.kind or "", "#7f7f7f")
        if isinstance(ob, DiskObstacle):
            patch = Circle(ob.center, ob.radius, facecolor=colour, alpha=0.55, edgecolor="black", lw=0.6)
        else:
            patch = PathPatch(polygon_path(ob.points, ob.holes), facecolor=colour, alpha=0.55,
                              edgecolor="black", lw=0.6)
        ax.add_patch(patch)
    if ref_points is None or len(ref_points) == 0:
        return
    d = np.asarray(direction if direction is not None else world.ray_direction, dtype=float)
    ws = world.workspace
    reach = 2.0 * float(np.hypot(ws.width, ws.height))
    for j, p in enumerate(np.asarray(ref_points)):
        end = p + reach * d
        ax.plot([p[0], end[0]], [p[1], end[1]], ls=":", lw=0.8, color="#555555")
        ax.plot(p[0], p[1], "k.", ms=4)
        if label_rays and len(ref_points) <= 40:
            ax.annotate(f"r{j + 1}", p, textcoords="offset points", xytext=(3, -9), fontsize=7)


def save(fig: Any, path, tight: bool = True, dpi: int = 110) -> None:
    """Save a figure at a fixed resolution and close it (``tight=False``: the caller has laid it
    out; saves one full draw)."""
    import matplotlib.pyplot as plt

    if tight:
        fig.tight_layout()
    # zlib level 1: PNG encoding was a third of a plot's time at the default level; the file
    # grows by about a third and is still lossless.
    fig.savefig(path, dpi=dpi, pil_kwargs={"compress_level": 1})
    plt.close(fig)
