"""Plots of `tow` results: the ground towing run (plot.png, phi.png) and the aerial payload
(plot.png, and coupler.png for n = 2).

Drawn with Pillow, as the classes, plan-trajectory and separate plots (whose font, tick, axis,
dashed-line, legend, title and viridis helpers it uses): with matplotlib the two ground
pictures were about 1.2 s of a 2.35 s `tow ground` run and the aerial one about 1 s of 2.9 s,
mostly the import. The pictures keep what the matplotlib ones had:

- ground plot.png: the obstacles (grey), up to 12 payload footprints along the way in viridis
  (early dark, late yellow; translucent fill, opaque edge), each footprint's cables from anchor
  to robot in the same colour (solid when taut, dotted when slack), the payload's centre of
  mass path (black), each robot's path dashed in its tab10 colour with a dot where it ended,
  the goal footprint outlined red (when planning), equal axes in metres, a legend and a title;
- ground phi.png: phi_j(t) over the cable tensions against time, one line per robot, the
  phi = 0 line, axis labels and legends;
- aerial plot.png: x against the vertical coordinate (for a 3-D scene a fixed orthographic
  side view: the y coordinate is dropped, as the matplotlib plot did), robots as green
  triangles, cables blue with their tensions, the payload red with its centre of mass as a
  cross, the other stable equilibria dotted, and for the inverse problem every sample with the
  robots' paths dotted green; square axes around all drawn data;
- aerial coupler.png (n = 2): the coupler curve, the robots and the equilibria as diamonds
  (filled: stable, open: unstable) with a title counting them.

Every picture is built as a list of primitives in data coordinates first, so that the axis
limits can be taken from all drawn data (as matplotlib's autoscaling did) before drawing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import numpy as np

from topocli.plots.classes import TAB10, _font, nice_ticks
from topocli.plots.separate import _dashed, _legend, _line_sample, _text_up, _title
from topocli.plots.trajectory import _axes, _Panel, viridis

MARGIN = (62, 32, 16, 44)  # left (y label, tick labels), top (title), right, bottom (ticks, x label)
GROUND_PX = (640, 540)  # the largest plotting area of the ground plot (equal axes: one side shrinks)
PHI_PX = (640, 190)  # each of phi.png's two panels
AERIAL_PX = 440  # the aerial and coupler plots' (square at most) plotting area
OBSTACLE = "#adadad"  # matplotlib's "0.6" at alpha 0.8 over white
FOOTPRINT_ALPHA = 0.25
BLUE, GREEN, RED = TAB10[0], TAB10[2], TAB10[3]
PATH_GREEN = "#008000"  # matplotlib's "g" (the inverse problem's robot paths)
DASH = {"-": None, "--": (6.0, 4.0), ":": (2.0, 3.0)}


@dataclass
class _Op:
    """One primitive in data coordinates: a polyline, a filled polygon, a marker or a text."""

    kind: str  # "line", "fill", "marker", "text"
    xy: np.ndarray
    colour: Any = "black"
    width: int = 1
    style: str = "-"  # line style, or the marker's shape ("^", "o", "D", "x")
    edge: Any = None  # a fill's outline; a marker's fill (None: hollow, for "D")
    size: float = 5.0
    text: str = ""


@dataclass
class _Plot:
    """The primitives of one panel, drawn in order, and the range of the data they cover."""

    ops: list[_Op] = field(default_factory=list)

    def add(self, kind: str, xy: Any, **kw: Any) -> None:
        self.ops.append(_Op(kind, np.asarray(xy, dtype=float).reshape(-1, 2), **kw))

    def limits(self) -> tuple[float, float, float, float]:
        """``xmin, xmax, ymin, ymax`` of every finite point (text anchors included)."""
        pts = np.vstack([o.xy for o in self.ops] or [np.zeros((1, 2))])
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if not len(pts):
            return 0.0, 1.0, 0.0, 1.0
        return float(pts[:, 0].min()), float(pts[:, 0].max()), float(pts[:, 1].min()), float(pts[:, 1].max())

    def draw(self, img: Any, draw: Any, pn: _Panel, font: Any) -> None:
        for o in self.ops:
            pts = pn.px(o.xy)
            if o.kind == "fill":
                draw.polygon(pts, fill=o.colour)
                if o.edge is not None:
                    draw.line(pts + pts[:1], fill=o.edge, width=o.width)
            elif o.kind == "line":
                if DASH[o.style] is None:
                    draw.line(pts, fill=o.colour, width=o.width, joint="curve")
                else:
                    _dashed(draw, pts, o.colour, width=o.width, dash=DASH[o.style][0], gap=DASH[o.style][1])
            elif o.kind == "marker":
                for x, y in pts:
                    _marker(draw, x, y, o.style, o.size, o.colour, o.edge)
            else:
                (x, y), = pts
                draw.text((x, y), o.text, fill=o.colour, font=font, anchor="lb")


def _marker(draw: Any, x: float, y: float, shape: str, r: float, colour: Any, fill: Any) -> None:
    if shape == "^":
        draw.polygon([(x, y - r), (x - 0.9 * r, y + 0.6 * r), (x + 0.9 * r, y + 0.6 * r)], fill=colour, outline=colour)
    elif shape == "o":
        draw.ellipse((x - r, y - r, x + r, y + r), fill=colour, outline=colour)
    elif shape == "D":
        draw.polygon([(x, y - r), (x + 0.7 * r, y), (x, y + r), (x - 0.7 * r, y)], fill=fill, outline=colour)
    else:  # "x"
        draw.line([(x - r, y - r), (x + r, y + r)], fill=colour, width=1)
        draw.line([(x - r, y + r), (x + r, y - r)], fill=colour, width=1)


def _ticks(lo: float, hi: float, px: int, per: int = 60) -> list[float]:
    """Round ticks for an axis of ``px`` pixels: about one per ``per`` pixels (at most 9), at
    least two."""
    target = max(2, min(9, px // per))
    ticks = nice_ticks(lo, hi, target)
    while len(ticks) < 2 and target < 12:
        target += 2
        ticks = nice_ticks(lo, hi, target)
    return ticks


def _padded(lo: float, hi: float, margin: float = 0.05) -> tuple[float, float]:
    """matplotlib's default margins (5 % each side); a flat range gets +-0.5 or 5 % of the value."""
    if hi - lo > 1e-12:
        pad = margin * (hi - lo)
        return lo - pad, hi + pad
    pad = 0.05 * abs(lo) or 0.5
    return lo - pad, hi + pad


def _equal(lims: tuple[float, float, float, float], box: tuple[int, int]) -> tuple[int, int]:
    """The plotting area (pixels) of equal axes over ``lims`` fitting in ``box``."""
    dx, dy = lims[1] - lims[0], lims[3] - lims[2]
    s = min(box[0] / dx, box[1] / dy)
    return max(1, round(dx * s)), max(1, round(dy * s))


def _corner(pn: _Panel, plot: _Plot, w: float, h: float) -> Optional[tuple[float, float]]:
    """matplotlib's legend loc="best" among the four corners: the upper-left corner of a ``w`` x
    ``h`` box that hides the fewest drawn points (None when the box does not fit in the panel)."""
    if w > pn.w - 12 or h > pn.h - 12:
        return None
    pts = np.array([p for o in plot.ops for p in pn.px(o.xy)] or [(0.0, 0.0)])
    corners = [(pn.left + pn.w - w - 6, pn.top + 6), (pn.left + 6, pn.top + 6),
               (pn.left + 6, pn.top + pn.h - h - 6), (pn.left + pn.w - w - 6, pn.top + pn.h - h - 6)]

    def covered(c: tuple[float, float]) -> int:
        inside = (pts[:, 0] >= c[0]) & (pts[:, 0] <= c[0] + w) & (pts[:, 1] >= c[1]) & (pts[:, 1] <= c[1] + h)
        return int(inside.sum())

    return min(corners, key=covered)


def _legend_size(draw: Any, entries: list[tuple[Any, str]], font: Any) -> tuple[float, float]:
    """The box ``separate._legend`` draws for ``entries``."""
    return 34 + max(draw.textlength(t, font=font) for _, t in entries), 14 * len(entries) + 6


def _dashed_sample(colour: str, width: int, style: str) -> Any:
    dash, gap = DASH[style]  # type: ignore[misc]
    return lambda draw, x, y: _dashed(draw, [(x, y), (x + 20, y)], colour, width=width, dash=dash, gap=gap)


def _canvas(size: tuple[int, int]) -> tuple[Any, Any]:
    """A white RGB picture and a drawer that blends RGBA fills (the translucent footprints)."""
    from PIL import Image, ImageDraw  # lazy: only when a plot is drawn

    img = Image.new("RGB", size, "white")
    return img, ImageDraw.Draw(img, "RGBA")


def _frame(img: Any, draw: Any, pn: _Panel, lims: tuple[float, float, float, float], xlabel: str, ylabel: str,
           small: Any, xlabels: bool = True) -> None:
    """The panel's box, ticks, tick labels and axis labels (the y label read bottom to top)."""
    _axes(draw, pn, small, xlabel, None, _ticks(lims[0], lims[1], pn.w), _ticks(lims[2], lims[3], pn.h, per=25),
          xlabels=xlabels)
    _text_up(img, (pn.left - 50, pn.top + pn.h / 2), ylabel, small)


def _save(img: Any, path: Path) -> None:
    img.save(path, format="PNG", compress_level=1)


def _footprint(outline: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return outline @ np.array([[c, s], [-s, c]]) + np.array(pose[:2])


def footprint_indices(n: int, footprints: int = 12) -> list[int]:
    """The time steps whose payload footprints the ground plot draws: ``footprints`` of the
    ``n`` evenly spaced, first and last included."""
    return sorted(set(np.linspace(0, n - 1, min(footprints, n)).astype(int).tolist())) if n else []


def render_ground(result: Any, path: Path, footprints: int = 12) -> None:
    """Robots, cables and payload footprints along the way (ground towing).

    Parameters
    ----------
    result
        A ``GroundResult``.
    path
        PNG file to write.
    footprints
        Number of payload footprints drawn along the trajectory.
    """
    plot = _Plot()
    for poly in result.obstacles:
        plot.add("fill", poly, colour=OBSTACLE)
    outline = np.asarray(result.outline, dtype=float)
    poses = np.asarray(result.payload, dtype=float).reshape(-1, 3)
    n = len(poses)
    idx = footprint_indices(n, footprints)
    cols = viridis(np.array([k / max(1, n - 1) for k in idx]))
    for k, col in zip(idx, map(tuple, cols.tolist())):
        plot.add("fill", _footprint(outline, tuple(poses[k])), colour=(*col, round(255 * FOOTPRINT_ALPHA)),
                 edge=col, width=1)
        c, s = math.cos(poses[k][2]), math.sin(poses[k][2])
        for r in result.robots:
            a = np.asarray(r.anchor, dtype=float)
            anchor = poses[k][:2] + np.array([c * a[0] - s * a[1], s * a[0] + c * a[1]])
            plot.add("line", [anchor, r.positions[k]], colour=col, width=2 if r.taut[k] else 1,
                     style="-" if r.taut[k] else ":")
    entries: list[tuple[Any, str]] = []
    if n:
        plot.add("line", poses[:, :2], colour="black", width=1)
        entries.append((_line_sample("black", 1), "payload centre of mass"))
    for j, r in enumerate(result.robots):
        colour = TAB10[j % len(TAB10)]
        pts = np.asarray(r.positions, dtype=float).reshape(-1, 2)
        if len(pts):
            plot.add("line", pts, colour=colour, width=2, style="--")
            plot.add("marker", pts[-1], colour=colour, style="o", size=3.5)
        entries.append((_dashed_sample(colour, 2, "--"), f"robot {r.id}"))
    if result.plan is not None:
        fp = _footprint(outline, tuple(result.plan.goal))
        plot.add("line", np.vstack([fp, fp[:1]]), colour=RED, width=2)
        entries.append((_line_sample(RED, 2), "goal"))

    lims = (*_padded(*plot.limits()[:2]), *_padded(*plot.limits()[2:]))
    w, h = _equal(lims, GROUND_PX)
    img, draw = _canvas((1, 1))
    small, font = _font(10), _font(12)
    lw, lh = _legend_size(draw, entries, small) if entries else (0, 0)
    ml, mt, mr, mb = MARGIN
    probe = _Panel(ml, mt, w, h, lims[:2], lims[2:])
    spot = _corner(probe, plot, lw, lh) if entries else None
    below = entries and spot is None  # a flat plot (straight-line towing): the legend under the axes
    size = (ml + max(w, lw) + mr, mt + h + mb + (round(lh) + 8 if below else 0))
    img, draw = _canvas(size)
    plot.draw(img, draw, probe, small)
    _frame(img, draw, probe, lims, "x (m)", "y (m)", small)
    if entries:
        _legend(img, draw, *(spot or (ml, mt + h + mb)), entries, small)
    _title(draw, probe, f"{result.scene}: {result.status}", font, img.width)
    _save(img, path)


def render_phi(result: Any, path: Path) -> None:
    """phi_j(t) over the cable tensions against time (ground towing), one line per robot.

    Parameters
    ----------
    result
        A ``GroundResult``.
    path
        PNG file to write.
    """
    t = np.asarray(result.times, dtype=float)
    top, bottom = _Plot(), _Plot()
    top_entries, bottom_entries = [], []
    for j, r in enumerate(result.robots):
        colour = TAB10[j % len(TAB10)]
        top.add("line", np.column_stack([t, np.asarray(r.phi, dtype=float)]), colour=colour, width=2)
        bottom.add("line", np.column_stack([t, np.asarray(r.tension, dtype=float)]), colour=colour, width=2)
        top_entries.append((_line_sample(colour, 2), f"phi {r.id}"))
        bottom_entries.append((_line_sample(colour, 2), f"tension {r.id}"))
    xlim = _padded(float(t.min()), float(t.max())) if len(t) else (0.0, 1.0)
    ml, mt, mr, mb = MARGIN
    w, h = PHI_PX
    gap = 12  # between the panels: they share the x axis, the upper one has no tick labels
    img, draw = _canvas((ml + w + mr, mt + 2 * h + gap + mb))
    small = _font(10)
    for i, (plot, entries, label) in enumerate(((top, top_entries, "phi (rad)"),
                                                (bottom, bottom_entries, "tension (N)"))):
        lims = (*xlim, *_padded(*plot.limits()[2:]))
        if i == 0:  # the phi = 0 line (matplotlib's axhline: not part of the autoscaled data)
            plot.ops.insert(0, _Op("line", np.array([[xlim[0], 0.0], [xlim[1], 0.0]]), width=1))
        pn = _Panel(ml, mt + i * (h + gap), w, h, lims[:2], lims[2:])
        plot.draw(img, draw, pn, small)
        _frame(img, draw, pn, lims, "t (s)" if i else "", label, small, xlabels=bool(i))
        if entries:
            lw, lh = _legend_size(draw, entries, small)
            spot = _corner(pn, plot, lw, lh) or (pn.left + pn.w - lw - 2, pn.top + 2)
            _legend(img, draw, *spot, entries, small)
    _title(draw, _Panel(ml, mt, w, h, xlim, (0, 1)), f"{result.scene}: phi and cable tensions", _font(12), img.width)
    _save(img, path)


def _add_config(plot: _Plot, robots: np.ndarray, conf: Any, style: str = "-", label: bool = True) -> None:
    """Cables (blue, with their tensions), the payload (red) and its centre of mass (a cross)."""
    P = np.asarray(conf.anchors, dtype=float)
    C = np.asarray(conf.com, dtype=float)
    for i, (q, p) in enumerate(zip(robots, P)):
        plot.add("line", [(q[0], q[-1]), (p[0], p[-1])], colour=BLUE, width=1, style=style)
        if label:
            plot.add("text", ((q[0] + p[0]) / 2, (q[-1] + p[-1]) / 2), text=f"{conf.tensions[i]:.2f} N")
    if len(P) > 1:
        loop = np.vstack([P, P[:1]]) if len(P) > 2 else P
        plot.add("line", loop[:, [0, -1]], colour=RED, width=3, style=style)
    else:
        plot.add("line", [(P[0, 0], P[0, -1]), (C[0], C[-1])], colour=RED, width=3, style=style)
    plot.add("marker", (C[0], C[-1]), colour="black", style="x", size=4)


def _square(plot: _Plot, margin: float = 0.15) -> tuple[float, float, float, float]:
    """Equal axes that show all drawn data with a margin, never narrower than the other side."""
    x0, x1, y0, y1 = plot.limits()
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    half = max(x1 - x0, y1 - y0, 1e-3) * (0.5 + margin)
    return cx - half, cx + half, cy - half, cy + half


def _render_xy(plot: _Plot, lims: tuple[float, float, float, float], ylabel: str, title: str, path: Path) -> None:
    """One panel of equal axes over ``lims`` with its labels and title, written to ``path``."""
    w, h = _equal(lims, (AERIAL_PX, AERIAL_PX))
    ml, mt, mr, mb = MARGIN
    font, small = _font(12), _font(10)
    img, draw = _canvas((1, 1))
    width = max(ml + w + mr, round(draw.textlength(title, font=font)) + 12)
    img, draw = _canvas((width, mt + h + mb))
    pn = _Panel(ml, mt, w, h, lims[:2], lims[2:])
    plot.draw(img, draw, pn, small)
    _frame(img, draw, pn, lims, "x (m)", ylabel, small)
    _title(draw, pn, title, font, img.width)
    _save(img, path)


def render_aerial(result: Any, path: Path) -> None:
    """The payload configuration(s) with cables and tensions (x against the vertical axis; a
    3-D scene is drawn in a fixed orthographic side view, its y coordinate dropped).

    Parameters
    ----------
    result
        An ``AerialResult``.
    path
        PNG file to write.
    """
    plot = _Plot()
    if result.mode == "inverse":
        from types import SimpleNamespace

        for k, smp in enumerate(result.inverse):
            P = np.asarray(smp.anchors, dtype=float)
            conf = SimpleNamespace(anchors=P, com=P.mean(axis=0) if len(P) > 1 else np.asarray(smp.com),
                                   tensions=smp.tensions)
            q = np.asarray(smp.robots, dtype=float)
            plot.add("marker", q[:, [0, -1]], colour=GREEN, style="^", size=5)
            _add_config(plot, q, conf, label=k == len(result.inverse) - 1)
        if result.inverse:
            traj = np.array([smp.robots for smp in result.inverse], dtype=float)
            for i in range(traj.shape[1]):
                plot.add("line", traj[:, i][:, [0, -1]], colour=PATH_GREEN, width=1, style=":")
    elif result.direct is not None:
        q = np.asarray(result.direct.robots, dtype=float)
        plot.add("marker", q[:, [0, -1]], colour=GREEN, style="^", size=7)
        chosen = result.direct.configuration
        if chosen is not None:
            _add_config(plot, q, chosen)
        for e in result.equilibria:  # the other stable equilibria (cf. Fig. 5.7), dotted
            if e.stable and (chosen is None or not np.allclose(e.configuration.com, chosen.com, atol=1e-6)):
                _add_config(plot, q, e.configuration, style=":", label=False)
    _render_xy(plot, _square(plot), "z (m)" if result.dim == 3 else "y (m)",
               f"{result.scene}: n = {result.n}, {result.mode}, {result.status}", path)


def render_coupler(result: Any, path: Path) -> None:
    """n = 2: the coupler curve with the equilibria (filled: stable, open: unstable).

    Parameters
    ----------
    result
        An ``AerialResult`` of the direct problem with two robots.
    path
        PNG file to write.
    """
    plot = _Plot()
    for piece in result.coupler_curve:
        plot.add("line", piece, colour="black", width=1)
    plot.add("marker", np.asarray(result.direct.robots, dtype=float)[:, :2], colour=GREEN, style="^", size=7)
    for e in result.equilibria:
        c = e.configuration.com
        plot.add("marker", (c[0], c[1]), colour=RED, style="D", size=6, edge=RED if e.stable else None)
    cnt = result.equilibrium_counts
    title = (f"coupler curve: {cnt.get('stable', 0)} stable, {cnt.get('unstable', 0)} unstable "
             f"({cnt.get('stable_feasible', 0)} stable with tensions >= 0)")
    x0, x1, y0, y1 = plot.limits()
    _render_xy(plot, (*_padded(x0, x1), *_padded(y0, y1)), "y (m)", title, path)
