"""A group's trail letters kept between cycles (``explore.trail``) against the whole trail
walked as a polyline each cycle, while the trail grows and rays appear, vanish and move."""

import numpy as np

from topocli.explore.trail import trail_letters
from topocli.topology.rays import RaySet


def test_kept_trail_crossings_equal_the_whole_polyline_s_letters():
    rng = np.random.default_rng(2)
    checked = 0
    for direction in ((0.0, 1.0), (0.6, 0.8)):
        rays = {i: tuple(rng.uniform(0, 10, 2)) for i in range(1, 9)}
        next_id = 9
        trail = [tuple(rng.uniform(0, 10, 2))]
        before = None
        for cycle in range(30):
            # The trail grows by a random walk; obstacles appear, vanish and move their point.
            for _ in range(int(rng.integers(0, 12))):
                x, y = trail[-1]
                trail.append((float(np.clip(x + rng.normal(0, 0.8), 0, 10)), float(np.clip(y + rng.normal(0, 0.8), 0, 10))))
            event = rng.integers(4)
            if event == 0:
                rays[next_id] = tuple(rng.uniform(0, 10, 2))
                next_id += 1
            elif event == 1 and len(rays) > 1:
                rays.pop(int(rng.choice(list(rays))))
            elif event == 2:
                rays[int(rng.choice(list(rays)))] = tuple(rng.uniform(0, 10, 2))
            ids = sorted(rays)
            rs = RaySet(np.array([rays[i] for i in ids]), direction)
            pts = np.asarray(trail)
            letters, before = trail_letters(pts, rs, ids, before)
            assert letters == rs.polyline_letters(pts), (direction, cycle)
            checked += len(letters)
    assert checked > 200, "too few crossings: the comparison proves little"
