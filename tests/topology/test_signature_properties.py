"""Property tests of the signatures: ray form vs complex form vs point-in-polygon winding,
homotopy invariance under detours, the Hurewicz map, and reversal."""

import math

import numpy as np
import shapely
from hypothesis import given, settings, assume
from hypothesis import strategies as st

from topocli.topology.homology import h_signature_complex, h_signature_rays, winding_numbers
from topocli.topology.homotopy import hurewicz, inverse, reduce_word
from topocli.topology.rays import RaySet
from topocli.topology.signature import polyline_signature

coord = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
points = st.lists(st.tuples(coord, coord), min_size=1, max_size=5, unique=True)
directions = st.sampled_from([(0.0, 1.0), (1.0, 0.0), (0.6, -0.8), (-0.28, 0.96)])


def star_polygon(center, radii, phase):
    n = len(radii)
    ang = phase + 2 * math.pi * np.arange(n) / n
    return np.stack([center[0] + np.array(radii) * np.cos(ang), center[1] + np.array(radii) * np.sin(ang)], 1)


@settings(max_examples=150, deadline=None)
@given(refs=points, center=st.tuples(coord, coord),
       radii=st.lists(st.floats(0.5, 8), min_size=3, max_size=12), phase=st.floats(0, 6.28),
       ccw=st.booleans(), d=directions)
def test_closed_loop_H_is_minus_winding_number(refs, center, radii, phase, ccw, d):
    poly = star_polygon(center, radii, phase)
    if not ccw:
        poly = poly[::-1]
    shape = shapely.Polygon(poly)
    zs = np.array(refs)
    boundary_dist = [shape.exterior.distance(shapely.Point(p)) for p in zs]
    assume(min(boundary_dist) > 1e-6)
    try:
        rays = RaySet(zs, d)
    except ValueError:
        assume(False)
    loop = np.vstack([poly, poly[:1]])
    inside = [shape.contains(shapely.Point(p)) for p in zs]
    expected_winding = [(1 if ccw else -1) if i else 0 for i in inside]
    H = h_signature_rays(loop, rays)
    assert list(H) == [-w for w in expected_winding]
    assert list(winding_numbers(loop, zs)) == expected_winding


@settings(max_examples=150, deadline=None)
@given(refs=points, path=st.lists(st.tuples(coord, coord), min_size=2, max_size=8), d=directions)
def test_hurewicz_of_h_is_H_and_reverse_is_inverse(refs, path, d):
    try:
        rays = RaySet(np.array(refs), d)
    except ValueError:
        assume(False)
    pts = np.array(path)
    assume(not (len(pts) > 2 and np.all(pts[0] == pts[-1])))
    try:
        sig = polyline_signature(pts, rays)
        rev = polyline_signature(pts[::-1], rays)
    except ValueError:  # a segment through a reference point
        assume(False)
    assert tuple(sig.H) == hurewicz(sig.h, rays.n)
    assert tuple(rev.h) == inverse(sig.h)


@settings(max_examples=150, deadline=None)
@given(refs=points, path=st.lists(st.tuples(coord, coord), min_size=2, max_size=6),
       at=st.integers(0, 5), detour=st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=2, max_size=4),
       d=directions)
def test_detour_enclosing_no_reference_point_keeps_h(refs, path, at, detour, d):
    zs = np.array(refs)
    try:
        rays = RaySet(zs, d)
    except ValueError:
        assume(False)
    pts = np.array(path)
    i = at % len(pts)
    base = pts[i]
    loop = np.vstack([base, base + np.array(detour), base])
    ring = shapely.LineString(loop)
    assume(ring.is_simple)
    region = shapely.Polygon(loop)
    # The detour (a closed loop at a path vertex) must enclose no reference point and pass
    # through none.
    assume(region.is_valid)
    assume(all(not region.buffer(1e-6).contains(shapely.Point(p)) for p in zs))
    new = np.vstack([pts[:i], loop, pts[i + 1:]])
    try:
        a = polyline_signature(pts, rays)
        b = polyline_signature(new, rays)
    except ValueError:
        assume(False)
    assume(not a.closed)
    assert a.h == b.h
    assert a.H == b.H


def test_ray_crossing_letters_and_order():
    rays = RaySet(np.array([[0.0, 0.0], [1.0, 0.5]]))
    assert rays.segment_letters((-1, 1), (2, 1)) == (1, 2)
    assert rays.segment_letters((2, 1), (-1, 1)) == (-2, -1)
    assert rays.segment_letters((-1, -1), (2, -1)) == ()  # below both points: misses both rays
    assert rays.segment_letters((-1, 0.25), (2, 0.25)) == (1,)  # above ray 1's start only


def test_crossings_are_scale_free():
    # A configuration scaled by 1e-9 and 1e9 gives the same letters (no absolute thresholds).
    base = np.array([[0.3, 0.1], [0.7, 0.2]])
    path = np.array([[0.0, 0.5], [1.0, 0.6], [0.5, 0.9], [0.31, -1.0]])
    ref = polyline_signature(path, RaySet(base)).h
    for s in (1e-9, 1e9):
        assert polyline_signature(path * s, RaySet(base * s)).h == ref


def test_point_on_ray_line_half_open_rule():
    rays = RaySet(np.array([[0.0, 0.0]]))
    # Touch the ray and turn back: no crossing; touch then continue: one crossing.
    assert polyline_signature(np.array([[-1, 1], [0, 1], [-1, 2]]), rays).h == []
    assert polyline_signature(np.array([[-1, 1], [0, 1], [1, 2]]), rays).h == [1]
    assert polyline_signature(np.array([[1, 1], [0, 1], [-1, 2]]), rays).h == [-1]


def test_complex_form_open_path_real_part_is_swept_angle():
    z = np.array([[0.0, 0.0]])
    path = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])  # half turn counter-clockwise
    H = h_signature_complex(path, z)
    assert abs(H.real[0] - 0.5) < 1e-12


def _crossings_by_definition(P, Q, rays):
    """Per segment and ray, with rationals: the sign change across the ray's line beyond zeta,
    ordered by where along the segment the line is met."""
    from fractions import Fraction as F

    dx, dy = map(F, rays.direction)
    out = {}
    for i, (p, q) in enumerate(zip(P, Q)):
        px, py, qx, qy = map(F, (*p, *q))
        hits = []
        for j, (zx, zy) in enumerate(rays.points):
            zx, zy = F(zx), F(zy)
            sp = dx * (py - zy) - dy * (px - zx) >= 0
            sq = dx * (qy - zy) - dy * (qx - zx) >= 0
            if sp == sq:
                continue
            denom = dx * (qy - py) - dy * (qx - px)
            t = (dx * (zy - py) - dy * (zx - px)) / denom  # where the segment meets the line
            mx, my = px + t * (qx - px), py + t * (qy - py)
            if (mx - zx) * dx + (my - zy) * dy > 0:
                hits.append((t, (j + 1) if sp else -(j + 1)))
        if hits:
            out[i] = tuple(x for _, x in sorted(hits))
    return out


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31), st.sampled_from([(0.0, 1.0), (0.6, 0.8), (-1.0, 0.0)]))
def test_edge_letters_equal_the_definition_on_random_segments(seed, d):
    rng = np.random.default_rng(seed)
    rays = RaySet(rng.uniform(-5, 5, size=(7, 2)), d)
    P = rng.uniform(-9, 9, size=(300, 2))
    Q = np.where(rng.random((300, 1)) < 0.5, P + rng.normal(0, 0.7, size=(300, 2)), rng.uniform(-9, 9, (300, 2)))
    assert rays.edge_letters(P, Q) == _crossings_by_definition(P, Q, rays)
