"""Verification of a separation plan by code that did not produce it.

The closed loop ``e1 -> (robot 1's path reversed) -> s1 -> (initial cable) -> s2 -> (robot 2's path)
-> e2 -> (boundary arc) -> e1`` is homotopic to the final cable closed by the arc; its winding
number about a point of each object (the object's own representative point, not the grid's
possibly moved ray origins) says which objects the cable encloses (Prop. 6.3.1 in the complex
form, eq. 2.2.1). Words are recomputed from the coordinates with exact ray crossings.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely

from topocli.separate.conditions import Enclose, separates
from topocli.result import Check
from topocli.separate.models import SeparateVerification
from topocli.topology.homology import winding_numbers
from topocli.topology.homotopy import hurewicz, reduce_word
from topocli.topology.rays import RaySet
from topocli.world.geometry import default_ref_point, obstacle_shape, path_clearance
from topocli.world.model import World


def check_loop(world: World, rays: RaySet, cable: np.ndarray, path1: np.ndarray, path2: np.ndarray,
               arc: np.ndarray, enclose: Enclose, *, reported_enclosed: Sequence[str] = (),
               reported_H_closed: Sequence[int] | None = None, reported_h: Sequence[int] | None = None,
               tightened: np.ndarray | None = None, radius: float = 0.0,
               goal_x: tuple[float, float] | None = None) -> SeparateVerification:
    """Check a plan from its coordinates alone.

    Parameters
    ----------
    world
        The world (objects, kinds).
    rays
        The rays the reported words refer to.
    cable
        Initial cable, robot 1's start to robot 2's start.
    path1, path2
        Robot paths, start to final position.
    arc
        Boundary arc from robot 2's final position to robot 1's.
    enclose
        Colour that may be enclosed.
    reported_enclosed, reported_H_closed, reported_h
        What the planner claims (object ids enclosed, H of cable + arc, h of the final cable).
    tightened
        The tightened final cable (robot 1 to robot 2), if any.
    radius
        Robot radius for the clearance check.
    goal_x
        x of the two goal edges (left, right) the final positions must lie on (within radius + 1e-9).
    """
    problems: list[str] = []
    cable = np.asarray(cable, float)
    p1, p2, arc = (np.asarray(a, float) for a in (path1, path2, arc))
    tol = 1e-9 * max(world.workspace.width, world.workspace.height)
    ends_ok = (np.allclose(p1[0], cable[0]) and np.allclose(p2[0], cable[-1])
               and np.allclose(arc[0], p2[-1]) and np.allclose(arc[-1], p1[-1]))
    if not ends_ok:
        problems.append("the paths do not start at the cable's ends or the arc does not join their ends")
    if goal_x is not None:
        xs = sorted([p1[-1][0], p2[-1][0]])
        if not (abs(xs[0] - goal_x[0]) <= tol + 1e-9 and abs(xs[1] - goal_x[1]) <= tol + 1e-9):
            ends_ok = False
            problems.append(f"final positions x={xs} are not on opposite goal edges {goal_x}")
    loop = np.vstack([p1[::-1], cable[1:], p2[1:], arc[1:]])
    points = np.array([default_ref_point(ob) for ob in world.obstacles], float).reshape(-1, 2)
    wind = list(winding_numbers(loop, points))
    kinds = [ob.kind or "" for ob in world.obstacles]
    colour = separates([-w for w in wind], kinds, enclose)
    if colour is None:
        problems.append(f"the loop's winding numbers {wind} do not separate the colours")
    enclosed = [ob.id for ob, w in zip(world.obstacles, wind) if w != 0]
    enc_ok = sorted(enclosed) == sorted(reported_enclosed)
    if not enc_ok:
        problems.append(f"enclosed objects {enclosed} differ from the reported {list(reported_enclosed)}")
    H_ok = reported_H_closed is not None and list(reported_H_closed) == [-w for w in wind]
    if not H_ok:
        problems.append("reported H of cable + arc differs from minus the winding numbers")
    loose = np.vstack([p1[::-1], cable[1:], p2[1:]])
    try:
        h_geom = reduce_word(rays.polyline_letters(loose))
    except ValueError as exc:
        h_geom = None
        problems.append(str(exc))
    h_ok = h_geom is not None and reported_h is not None and list(h_geom) == list(reported_h)
    if not h_ok:
        problems.append("reported h of the final cable differs from the word of -tau1.C.tau2")
    if h_geom is not None and list(hurewicz(h_geom, rays.n)) != list(
            a - b for a, b in zip([-w for w in wind], hurewicz(reduce_word(rays.polyline_letters(arc)), rays.n))):
        problems.append("ray-form H of the loop disagrees with its winding numbers")
        H_ok = False
    clear = [path_clearance(world, p1), path_clearance(world, p2)]
    paths_free = all(c >= radius - tol for c in clear)
    if not paths_free:
        problems.append(f"a robot path comes closer than its radius to an object (clearances {clear})")
    t_ok, cable_free = False, False
    if tightened is not None:
        t = np.asarray(tightened, float)
        line = shapely.LineString(t)
        cable_free = not any(line.intersects(obstacle_shape(ob)) for ob in world.obstacles)
        if not cable_free:
            problems.append("the tightened cable crosses an object")
        try:
            t_ok = (np.allclose(t[0], p1[-1]) and np.allclose(t[-1], p2[-1]) and h_geom is not None
                    and reduce_word(rays.polyline_letters(t)) == h_geom)
        except ValueError:
            t_ok = False
        if not t_ok:
            problems.append("the tightened cable is not in the final cable's homotopy class")
    checks = [Check(name="endpoints", passed=bool(ends_ok)),
              Check(name="separates", passed=colour is not None, detail=f"winding numbers {list(wind)}"),
              Check(name="enclosed", passed=bool(enc_ok)), Check(name="H_closed", passed=bool(H_ok)),
              Check(name="h_cable", passed=bool(h_ok)),
              Check(name="paths_collision_free", passed=bool(paths_free), detail=f"clearances {clear}")]
    if tightened is not None:
        checks += [Check(name="tightened_h", passed=bool(t_ok)), Check(name="cable_collision_free", passed=bool(cable_free))]
    return SeparateVerification(passed=all(c.passed for c in checks), checks=checks, winding=wind,
                                separates=colour is not None, enclosed_colour=colour,
                                enclosed_matches=enc_ok, H_matches=H_ok, h_matches=h_ok,
                                tightened_h_matches=t_ok, paths_collision_free=paths_free,
                                cable_collision_free=cable_free, endpoints_ok=ends_ok, problems=problems)
