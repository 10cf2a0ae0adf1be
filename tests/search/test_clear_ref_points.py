"""``clear_ref_points`` (with its all-points float pre-filter) against a plain reference: every
candidate tried in order, each checked against every vertex exactly, used lines as Fractions."""

from fractions import Fraction

import numpy as np

from topocli.search.graph import clear_ref_points
from topocli.topology.exact import cross_sign
from topocli.world.geometry import point_inside
from topocli.world.model import PolygonObstacle, World, Workspace


def reference(points, world, vertices, d, res):
    out = points.copy()
    used = set()
    lateral = np.array([d[1], -d[0]])
    for j in range(len(points)):
        for k in range(200):
            cand = points[j].copy()
            if k:
                cand = cand + res * (0.1 + 0.0618 * k) * (1 if k % 2 else -1) / 2.0 * lateral
                if not point_inside(world.obstacles[j], (float(cand[0]), float(cand[1]))):
                    continue
            line = Fraction(d[0]) * Fraction(float(cand[1])) - Fraction(d[1]) * Fraction(float(cand[0]))
            if line in used:
                continue
            on = (cross_sign(d[0], d[1], 0.0, 0.0, vertices[:, 0], vertices[:, 1], cand[0], cand[1]) == 0)
            ahead = (vertices[:, 0] - cand[0]) * d[0] + (vertices[:, 1] - cand[1]) * d[1] >= 0
            if not (on & ahead).any():
                out[j] = cand
                used.add(line)
                break
    return out


def test_cleared_points_equal_the_plain_reference():
    rng = np.random.default_rng(5)
    res = 0.5
    moved = 0
    for trial in range(12):
        d = [(0.0, 1.0), (1.0, 0.0), (0.6, 0.8)][trial % 3]
        cols, rows = np.meshgrid(np.arange(20), np.arange(16))
        keep = rng.random(cols.size) < 0.6
        vertices = np.stack([(cols.ravel()[keep] + 0.5) * res, (rows.ravel()[keep] + 0.5) * res], axis=1)
        obs, pts = [], []
        for i in range(10):
            c, r = int(rng.integers(0, 20)), int(rng.integers(0, 16))
            x, y = c * res, r * res
            # Some points on a column or row of vertex centres, some sharing a line, the rest off them.
            p = rng.choice([0, 1, 2])
            ref = ((x + 0.5 * res, y + 0.5 * res) if p == 0 else
                   (pts[-1][0], pts[-1][1] + res) if p == 1 and pts else (x + 0.21 * res, y + 0.33 * res))
            ref = (min(max(ref[0], x + 0.01), x + res - 0.01), min(max(ref[1], y + 0.01), y + res - 0.01))
            obs.append(PolygonObstacle(id=f"o{i}", points=[(x, y), (x + res, y), (x + res, y + res), (x, y + res)],
                                       ref_point=ref))
            pts.append(ref)
        world = World(name="t", workspace=Workspace(xmin=0.0, ymin=0.0, xmax=10.0, ymax=8.0), obstacles=obs, ray_direction=d)
        points = np.array(pts, dtype=float)
        got, moves = clear_ref_points(points, world, vertices, d, res)
        want = reference(points, world, vertices, d, res)
        assert np.array_equal(got, want), trial
        moved += len(moves)
    assert moved > 5, "too few points moved: the comparison proves little"
