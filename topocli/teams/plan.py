"""One team's plan for one round in one box of its frame (its 6.6.1 workspace, or an edge window
of it, see ``windows``): the coarse grid of the box (Fig. 6.20), the k cheapest classes of each
robot's path from s to g_l and g_r, the pairs ranked by eq. 6.6.2, and of the best of those the
first whose taut cable fits the team's cable and whose pull-down catches nothing else.

When nothing qualifies, ``why`` says per owned object what stood in the way (the reasons a
left object is reported with)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from topocli.teams.choice import Choice, choose_pair
from topocli.teams.coarse_grid import CoarseGrid, PathClass, build_coarse_grid
from topocli.teams.fast_search import class_search_compiled
from topocli.teams.transport import cable_rays, cable_shapes, polyline_length, pull_catches, taut_cable

#: Admissible pairs (best first) tried per box before giving up on it: each try pulls the cable
#: taut and tests its length and its pull-down sweep.
TRIES = 12

Rect = tuple[float, float, float, float]


@dataclass
class Plan:
    """A chosen pair in a box: ``objects`` are indices into the remaining objects."""

    rect: Rect
    grid: CoarseGrid
    left: PathClass
    right: PathClass
    choice: Choice
    objects: list[int]
    cable: np.ndarray


@dataclass
class Outcome:
    """What planning in one box gave: the plan (or None), counters, and per object (remaining
    index) why no plan took it."""

    plan: Plan | None
    expanded: int = 0
    classes: int = 0
    evaluated: int = 0
    why: dict[int, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Scene:
    """The remaining objects in the team's frame and what the team's plans need of it."""

    centres: np.ndarray  # (n, 2) frame
    radii: np.ndarray
    kinds: list[str]
    ids: list[str]
    owned: np.ndarray  # indices of the objects this team owns this round
    cable_length: float
    clearance: float
    delta: dict[str, float]
    capacity: dict[str, int]
    sweep_margin: float = 0.0  # pull_catches' margin (TeamsRequest.effective_sweep_margin)


def plan_in(rect: Rect, scene: Scene, classes: int, rect_is_window: bool = False,
            search=class_search_compiled) -> Outcome:
    """Plan one manipulation in ``rect`` (frame) over the owned objects whose centres lie in it.

    Parameters
    ----------
    rect
        The box (the workspace, or a window of it).
    scene
        The round's objects and the team's cable, baskets and clearance.
    classes
        k: classes searched per robot.
    rect_is_window
        ``rect`` is an edge window (``windows``): no object lies below it.
    search
        The class search: the compiled ``fast_search.class_search_compiled`` or its Python
        reference ``coarse_grid.class_search`` (the same classes).
    """
    c, r = scene.centres, scene.radii
    x0, y0, x1, y1 = rect
    inside = (c[:, 0] >= x0) & (c[:, 0] <= x1) & (c[:, 1] >= y0) & (c[:, 1] <= y1)
    mine = np.array([int(i) for i in scene.owned if inside[i]], dtype=int)
    out = Outcome(plan=None)
    if len(mine) == 0:
        return out
    reach = r + scene.clearance
    close = (c[:, 0] + reach > x0) & (c[:, 0] - reach < x1) & (c[:, 1] + reach > y0) & (c[:, 1] - reach < y1)
    grid = build_coarse_grid(rect, c[mine], c[close], r[close], scene.clearance)
    gl, gr = grid.goals
    left, e1 = search(grid, grid.start, gl, classes)
    right, e2 = search(grid, grid.start, gr, classes)
    out.expanded, out.classes = e1 + e2, len(left) + len(right)
    kinds = [scene.kinds[i] for i in mine]
    full = {k for k, v in scene.capacity.items() if v <= 0}
    if not left or not right:
        for i in mine:
            out.why[int(i)] = "the coarse grid's start or corner cells are blocked by disks"
        return out
    # The cable's length is tested on the taut cable below, not on the grid paths.
    ranked, out.evaluated = choose_pair(left, right, kinds, scene.delta, scene.capacity, np.inf)
    shortest: dict[int, float] = {}
    caught: dict[int, str] = {}
    # Only owned objects' rays meet the workspace (the others' rays point away from it); in a
    # window, only those of the objects inside it (nothing lies below a window).
    ray_points = c[mine] if rect_is_window else c[scene.owned]
    # A lower bound on the taut cable of a pair enclosing object j: the cable runs from g_l to
    # g_r across j's ray above the disk, so it is at least as long as the way through the top
    # of the disk. Pairs whose bound exceeds the cable are not pulled taut at all.
    a_pt, b_pt = np.asarray(grid.centre(gl)), np.asarray(grid.centre(gr))
    tops = c[mine] + np.array([0.0, 1.0]) * r[mine, None]
    bound = np.hypot(*(tops - a_pt).T) + np.hypot(*(tops - b_pt).T)
    plausible = []
    for ch in ranked:
        need = float(bound[list(ch.enclosed)].max())
        if need > scene.cable_length:
            for j in ch.enclosed:
                o = int(mine[j])
                shortest[o] = min(shortest.get(o, np.inf), need)
        else:
            plausible.append(ch)
    if plausible:
        shapes = cable_shapes(c[close], r[close], scene.clearance)
    # The best TRIES pairs, then the best TRIES whose loose cable already fits (taut <= loose).
    fits = [ch for ch in plausible[TRIES:] if left[ch.a].cost + right[ch.b].cost <= scene.cable_length]
    for ch in plausible[:TRIES] + fits[:TRIES]:
        loose = np.vstack([grid.centres(left[ch.a].cells)[::-1], grid.centres(right[ch.b].cells)[1:]])
        # Shortcuts join points of the loose curve, so the taut one stays in its bounding box:
        # only rays starting in that box (below its top, within its x-range) can be crossed.
        lo, hi = loose.min(axis=0), loose.max(axis=0)
        near_rays = ray_points[(ray_points[:, 0] >= lo[0]) & (ray_points[:, 0] <= hi[0]) & (ray_points[:, 1] <= hi[1])]
        taut = taut_cable(loose, cable_rays(near_rays), shapes)
        objs = [int(mine[j]) for j in ch.enclosed]
        length = polyline_length(taut)
        if length > scene.cable_length:
            for o in objs:
                shortest[o] = min(shortest.get(o, np.inf), length)
            continue
        hit = pull_catches(taut, c, r, set(objs), margin=scene.sweep_margin)
        if hit:
            names = ", ".join(sorted(scene.ids[j] for j in hit))
            for o in objs:
                caught.setdefault(o, f"pulling the cable down would drag {names} with it")
            continue
        out.plan = Plan(rect=rect, grid=grid, left=left[ch.a], right=right[ch.b], choice=ch, objects=objs, cable=taut)
        return out
    enclosable = {int(mine[j]) for ch in ranked for j in ch.enclosed}
    for i in mine:
        i = int(i)
        if scene.kinds[i] in full:
            out.why[i] = f"its {scene.kinds[i]} basket is full"
        elif i in shortest:
            out.why[i] = (f"a cable enclosing it needs at least {shortest[i]:.2f} m of the team's "
                          f"{scene.cable_length:g} m")
        elif i in caught:
            out.why[i] = caught[i]
        elif i in enclosable:
            out.why[i] = f"it is enclosed only by pairs beyond the {2 * TRIES} tried"
        else:
            out.why[i] = (f"no embedded one-colour pair among the {classes} classes per robot encloses it "
                          "(other colours lie between it and the workspace's base edge)")
    return out
