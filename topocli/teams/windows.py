"""Edge windows: the reduced workspaces a team falls back on when no one-colour enclosure of its
whole workspace fits its cable (6.6.1 "reduce l_x and l_y properly"; the thesis's "objects
nearest the robots first").

In the team's frame a window around a target object is the strip ``[x_a, x_b]`` of the
workspace around the target's x, from just below the lowest disk meeting that strip (so nothing
lies between the window and the workspace's bottom edge: the robots enter from there, and the
pull drags the loop straight down through it) to a little above the target. The goals g_l, g_r
are then the window's bottom corners, a short way apart, so the cable only needs the window's
width plus twice the target's height in it, however deep the target sits in the workspace.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Rect = tuple[float, float, float, float]

#: (half width, height above the target) of the windows tried per target, in units of
#: ``radius + clearance + margin``: a wide one that may take a one-colour cluster, a narrow one
#: that takes the target alone.
SHAPES = ((4.0, 4.0), (1.0, 1.0))


@dataclass(frozen=True)
class Window:
    """A window (frame box) around ``target`` (index into the remaining objects)."""

    target: int
    rect: Rect


def edge_targets(owned: np.ndarray, centres_f: np.ndarray, radii: np.ndarray) -> list[int]:
    """The owned objects nearest the team's base edge first (frame y of the disk's bottom,
    ties by x then index)."""
    return sorted((int(i) for i in owned),
                  key=lambda i: (round(float(centres_f[i, 1] - radii[i]), 9), round(float(centres_f[i, 0]), 9), i))


def window_around(target: int, ws: Rect, centres_f: np.ndarray, radii: np.ndarray, clearance: float,
                  margin: float, half_width: float, height: float) -> Rect | None:
    """The window around ``target`` (see the module docstring), or None when the strip cannot
    hold it.

    Parameters
    ----------
    target
        Index of the target among ``centres_f`` (every remaining object, team frame).
    ws
        The team's workspace (frame box).
    half_width, height
        In units of ``radius + clearance + margin``.
    """
    x0, y0, x1, y1 = ws
    tx, ty = float(centres_f[target, 0]), float(centres_f[target, 1])
    unit = float(radii[target]) + clearance + margin
    a, b = max(x0, tx - half_width * unit), min(x1, tx + half_width * unit)
    if b <= a:
        return None
    reach = radii + clearance
    meets = (centres_f[:, 0] + reach > a) & (centres_f[:, 0] - reach < b)
    lowest = float((centres_f[meets, 1] - reach[meets]).min())
    bottom = max(y0, lowest - 0.5 * margin)
    top = min(y1, ty + height * unit)
    if top <= ty or bottom >= ty:
        return None
    return (a, bottom, b, top)


def windows_for(owned: np.ndarray, ws: Rect, centres_f: np.ndarray, radii: np.ndarray, clearance: float,
                margin: float, targets: int) -> list[Window]:
    """The windows of the first ``targets`` edge targets, each in every shape of ``SHAPES``;
    windows holding the centre of an object the team does not own are left out (two teams
    must never enclose one object), and so are repeats."""
    own = set(int(i) for i in owned)
    out: list[Window] = []
    seen: set[Rect] = set()
    for t in edge_targets(owned, centres_f, radii)[:targets]:
        for hw, h in SHAPES:
            rect = window_around(t, ws, centres_f, radii, clearance, margin, hw, h)
            if rect is None or rect in seen:
                continue
            inside = np.flatnonzero((centres_f[:, 0] >= rect[0]) & (centres_f[:, 0] <= rect[2])
                                    & (centres_f[:, 1] >= rect[1]) & (centres_f[:, 1] <= rect[3]))
            if any(int(i) not in own for i in inside):
                continue
            seen.add(rect)
            out.append(Window(target=t, rect=rect))
    return out
