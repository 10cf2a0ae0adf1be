"""Plots of a `separate --teams` run in the style of thesis Figs. 6.19 and 6.21: workspaces
(yellow), baskets (red and blue outlines), the robots' paths (magenta), the cables of the
manipulations (green), the objects where they started and where they ended.

Drawn with Pillow, as the classes, plan-trajectory and separate plots (whose font, axis,
dashed-line, legend and title helpers it uses): with matplotlib the plot was about 1 s of a
2 s `separate --teams` run (its import 0.6 s) and the animation another 3 s. The pictures keep
what the matplotlib ones had: each basket outlined in its colour; every round's workspace up
to the one shown, that round's filled yellow and the earlier ones faint; the current round's
edge window dashed orange; the cables green (the current round's thicker); the transit and
transport paths magenta; the objects as disks in their colours where they were after the
round shown (with ``--dynamics`` where the simulated transports left them); axis ticks in
metres and a title. The still picture adds a legend. The GIF has one frame per round
(0 .. rounds) at 2 frames a second; what does not change from frame to frame (the axes and
baskets, the faint earlier rounds) is drawn once and copied.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from topocli.plots.classes import KIND_COLOURS, TAB10, _font, _rgb
from topocli.plots.separate import MARGIN, _dashed, _legend, _line_sample, _map_panel, _title
from topocli.plots.trajectory import _Panel
from topocli.teams.models import RoundRecord, TeamsResult
from topocli.world.model import World

PNG_MAP_PX = 650  # the longer side of the map area, in pixels
GIF_MAP_PX = 520  # the animation's (the matplotlib GIF was 600 x 600 in all)
WORKSPACE_FILL, WORKSPACE_EDGE = "#ffff99", "#d4b000"
WINDOW = TAB10[1]  # orange
CABLE = TAB10[2]  # green
PATHS = TAB10[6]  # magenta
OTHER = TAB10[7]  # an object of neither colour
# Alphas of the current round's workspace, earlier workspaces' outlines, earlier cables and the
# robots' paths: the matplotlib plot's, but 0.25 for the outlines (0.15 there, on anti-aliased
# lines; a 1-pixel Pillow line at 0.15 is hard to see).
NOW_ALPHA, EARLIER_ALPHA, CABLE_ALPHA, PATH_ALPHA = 0.35, 0.25, 0.5, 0.6


def _records(result: TeamsResult) -> list[RoundRecord]:
    return [r for t in result.teams for r in t.history]


def _enclosed_in(result: TeamsResult) -> dict[str, int]:
    """Object id -> the (last) round whose cable enclosed it."""
    done: dict[str, int] = {}
    for r in _records(result):
        for oid in r.enclosed:
            done[oid] = r.round
    return done


class _Canvas:
    """One picture's geometry, and its strokes laid at an alpha: drawn opaque on a mask, then
    the colour pasted through the mask scaled by alpha (so a polyline's joints, and lines of one
    kind in one round where they cross, are not blended twice)."""

    def __init__(self, world: World, map_px: int) -> None:
        ws = world.workspace
        scale = map_px / max(ws.width, ws.height)
        w, h = max(1, round(ws.width * scale)), max(1, round(ws.height * scale))
        ml, mt, mr, mb = MARGIN
        self.size = (ml + w + mr, mt + h + mb)
        self.pn = _Panel(ml, mt, w, h, (ws.xmin, ws.xmax), (ws.ymin, ws.ymax))

    def rect(self, box: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        """World ``xmin, ymin, xmax, ymax`` -> pixel ``left, top, right, bottom``."""
        (a, b), (c, d) = self.pn.px(np.array([[box[0], box[3]], [box[2], box[1]]]))
        return a, b, c, d

    def lay(self, img: Any, colour: str, alpha: float, strokes: Any) -> None:
        """``strokes(draw)`` (drawing in 255 on a mask) laid over ``img`` in ``colour`` at ``alpha``."""
        from PIL import Image, ImageDraw

        mask = Image.new("L", self.size, 0)
        strokes(ImageDraw.Draw(mask))
        box = mask.getbbox()
        if box is not None:  # only the strokes' bounding box: most of the picture is left alone
            img.paste(_rgb(colour), box, mask.crop(box).point(lambda v: round(v * alpha)))

    def paths(self, img: Any, rs: list[RoundRecord]) -> None:
        """The robots' transit and transport paths of the rounds ``rs`` (alike in every round)."""
        def strokes(d: Any) -> None:
            for r in rs:
                for p in r.transit + r.transport:
                    if len(p) > 1:
                        d.line(self.pn.px(np.asarray(p)), fill=255, width=1)

        self.lay(img, PATHS, PATH_ALPHA, strokes)

    def earlier(self, img: Any, rs: list[RoundRecord]) -> None:
        """Rounds ``rs`` as past rounds are drawn: faint workspace outlines and cables, and paths."""
        self.lay(img, WORKSPACE_EDGE, EARLIER_ALPHA,
                 lambda d: [d.rectangle(self.rect(r.workspace), outline=255) for r in rs])
        self.lay(img, CABLE, CABLE_ALPHA, lambda d: [d.line(self.pn.px(_cable(r)), fill=255, width=1) for r in rs])
        self.paths(img, rs)


def _cable(r: RoundRecord) -> np.ndarray:
    """The round's cable as planned: the left robot's path reversed, then the right one's."""
    return np.vstack([np.asarray(r.left_path)[::-1], np.asarray(r.right_path)[1:]])


def _base(cv: _Canvas, world: World, font: Any) -> Any:
    """The white picture with the baskets outlined in their colours and the axes."""
    from PIL import Image, ImageDraw

    img = Image.new("RGB", cv.size, "white")
    draw = ImageDraw.Draw(img)
    for b in world.baskets:
        draw.polygon(cv.pn.px(np.asarray(b.polygon)), outline=KIND_COLOURS[b.kind], width=2)
    _map_panel(img, draw, cv.pn, world, font)
    return img


def _positions(result: TeamsResult, world: World, upto: int, done: dict[str, int]) -> dict[str, tuple[float, float]]:
    """Where every object is after round ``upto``: with --dynamics where the simulated transports
    up to that round left it, else its final position once enclosed and its start before."""
    obs = {o.id: o for o in world.obstacles}
    records = sorted((r.round, k, r) for k, t in enumerate(result.teams) for r in t.history if r.dynamics is not None)
    at = {oid: p for rnd, _, r in records if rnd <= upto for oid, p in r.dynamics.positions.items()}
    out = {}
    for o in result.objects:
        start = tuple(obs[o.id].center)
        if records:
            out[o.id] = tuple(at.get(o.id, start))
        else:
            out[o.id] = tuple(o.final) if o.id in done and done[o.id] <= upto else start
    return out


def _rounds(result: TeamsResult) -> dict[int, list[RoundRecord]]:
    """Round number -> every team's record of that round."""
    out: dict[int, list[RoundRecord]] = {}
    for r in _records(result):
        out.setdefault(r.round, []).append(r)
    return out


def _frame(img: Any, cv: _Canvas, result: TeamsResult, world: World, upto: int, now: list[RoundRecord],
           done: dict[str, int]) -> Any:
    """Round ``upto`` (its records ``now``) over ``img``, which has the earlier rounds: the
    round's workspaces filled, its paths, windows dashed and cables thick, and the objects.
    Returns the ImageDraw used (RGBA: its fills blend)."""
    from PIL import ImageDraw

    draw = ImageDraw.Draw(img, "RGBA")
    alpha = round(255 * NOW_ALPHA)
    for r in now:
        draw.rectangle(cv.rect(r.workspace), fill=(*_rgb(WORKSPACE_FILL), alpha),
                       outline=(*_rgb(WORKSPACE_EDGE), alpha))
    cv.paths(img, now)
    for r in now:
        if r.window is not None:  # the edge window the round planned in
            a, b, c, d = cv.rect(r.window)
            _dashed(draw, [(a, b), (c, b), (c, d), (a, d), (a, b)], WINDOW, width=1, dash=5.0, gap=3.0)
        draw.line(cv.pn.px(_cable(r)), fill=CABLE, width=2, joint="curve")
    obs = {o.id: o for o in world.obstacles}
    at = _positions(result, world, upto, done)
    for o in result.objects:
        (x, y), = cv.pn.px(np.asarray([at[o.id]]))
        rad = max(1.5, obs[o.id].radius * cv.pn.sx)
        draw.ellipse((x - rad, y - rad, x + rad, y + rad), fill=KIND_COLOURS.get(o.kind, OTHER))
    return draw


def _corner(img: Any, pn: _Panel, w: float, h: float) -> tuple[float, float]:
    """The upper left of a ``w`` x ``h`` box in the map's emptiest corner (fewest non-white pixels)."""
    px = np.asarray(img)
    corners = [(pn.left + 6, pn.top + 6), (pn.left + pn.w - 6 - w, pn.top + 6),
               (pn.left + 6, pn.top + pn.h - 6 - h), (pn.left + pn.w - 6 - w, pn.top + pn.h - 6 - h)]

    def ink(c: tuple[float, float]) -> int:
        x, y = max(0, round(c[0])), max(0, round(c[1]))
        return int((px[y:y + round(h), x:x + round(w)] < 250).any(axis=2).sum())

    return min(corners, key=ink)


def _legend_entries() -> list[tuple[Any, str]]:
    def box(fill: tuple[int, ...] | None, edge: tuple[int, ...]) -> Any:
        return lambda d, x, y: d.rectangle((x, y - 4, x + 20, y + 4), fill=fill, outline=edge)

    now, earlier = round(255 * NOW_ALPHA), round(255 * EARLIER_ALPHA)
    return [(box((*_rgb(WORKSPACE_FILL), now), (*_rgb(WORKSPACE_EDGE), now)), "workspace of the round"),
            (box(None, (*_rgb(WORKSPACE_EDGE), earlier)), "earlier workspaces"),
            (lambda d, x, y: _dashed(d, [(x, y), (x + 20, y)], WINDOW, width=1, dash=5.0, gap=3.0),
             "edge window of the round"),
            (_line_sample(CABLE, 2), "cable of the round (earlier: faint)"),
            (_line_sample(PATHS, 1), "robots' transit and transport paths")]


def plot_teams(result: TeamsResult, world: World, path: Path) -> None:
    """The whole run in one picture (Fig. 6.21 style) as a PNG.

    The last round that enclosed an object is the current one (filled workspace, windows,
    thick cables); the objects are where the run left them.

    Parameters
    ----------
    result
        The run's TeamsResult.
    world
        The World it was planned in (the objects' start positions and radii, the baskets).
    path
        PNG file to write.
    """
    cv = _Canvas(world, PNG_MAP_PX)
    font, small = _font(12), _font(10)
    img = _base(cv, world, small)
    done = _enclosed_in(result)
    last = max(done.values(), default=0)
    rounds = _rounds(result)
    for k in sorted(rounds):  # round by round, as the animation draws them
        if k < last:
            cv.earlier(img, rounds[k])
    draw = _frame(img, cv, result, world, last, rounds.get(last, []), done)
    entries = _legend_entries()
    w = 34 + max(draw.textlength(text, font=small) for _, text in entries)
    _legend(img, draw, *_corner(img, cv.pn, w, 14 * len(entries) + 6), entries, small)
    tot = result.totals
    _title(draw, cv.pn, f"{result.world}: {tot.delivered}/{tot.objects} delivered in {tot.rounds} rounds, "
           f"{tot.simulated_time:.0f} s simulated, status {result.status}", font, img.width)
    img.save(path, format="PNG", compress_level=1)


def animate_teams(result: TeamsResult, world: World, path: Path, fps: int = 2) -> None:
    """An animated GIF, one frame per round (0: the objects where they started).

    Parameters
    ----------
    result
        The run's TeamsResult.
    world
        The World it was planned in.
    path
        GIF file to write.
    fps
        Frames per second.
    """
    cv = _Canvas(world, GIF_MAP_PX)
    font, small = _font(12), _font(10)
    history = _base(cv, world, small)  # the axes, the baskets and the rounds before k
    done = _enclosed_in(result)
    rounds = _rounds(result)
    frames = []
    for k in range(result.totals.rounds + 1):
        img = history.copy()
        draw = _frame(img, cv, result, world, k, rounds.get(k, []), done)
        _title(draw, cv.pn, f"{result.world}: round {k} of {result.totals.rounds}", font, img.width)
        frames.append(img)
        cv.earlier(history, rounds.get(k, []))
    write_gif(frames, path, fps)


def write_gif(frames: list[Any], path: Path, fps: float, sample_every: int = 1) -> None:
    """RGB ``frames`` as a looping GIF at ``fps``, all mapped to one palette.

    Parameters
    ----------
    frames
        RGB images of one size.
    path
        GIF file to write.
    fps
        Frames per second.
    sample_every
        The palette is made from every other pixel of every ``sample_every``-th frame (and the
        last); 1 (every frame) when a colour may be in one frame only.
    """
    from PIL import Image

    # One palette for all frames: Pillow's own per-frame quantisation was 30 ms a frame, mapping
    # a frame to a given palette 1 ms (to within a few levels: Pillow looks colours up in a
    # coarser cube).
    picked = frames[::sample_every] + ([frames[-1]] if (len(frames) - 1) % sample_every else [])
    sample = Image.fromarray(np.concatenate([np.asarray(f)[::2, ::2] for f in picked]))
    palette = sample.quantize(255, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    frames = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
    frames[0].save(path, format="GIF", save_all=True, append_images=frames[1:], duration=round(1000 / fps), loop=0)
