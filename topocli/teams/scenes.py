"""Seeded scenes for `separate --teams`: objects on a jittered square lattice (half red, half
blue, shuffled), teams on the four sides of the field (one or two per side), each with a red and
a blue basket outside the field and its two robots between the baskets and the field."""

from __future__ import annotations

import math

import numpy as np

#: Side -> (outward normal, along-side direction), world coordinates.
_SIDES = (("bottom", (0.0, -1.0), (1.0, 0.0)), ("right", (1.0, 0.0), (0.0, 1.0)),
          ("top", (0.0, 1.0), (-1.0, 0.0)), ("left", (-1.0, 0.0), (0.0, -1.0)))


def teams_scene(n_objects: int, n_teams: int, seed: int, pitch: float = 4.0, radius: float = 0.4,
                name: str | None = None) -> dict:
    """A world mapping (the YAML format) with ``n_objects`` disks and ``n_teams`` teams (4 or 8).

    Parameters
    ----------
    n_objects
        Number of objects (a square number fills the lattice; otherwise the first ones of it).
    n_teams
        4 (one team per side) or 8 (two per side).
    seed
        Seed of the jitter and the colour shuffle.
    """
    if n_teams not in (4, 8):
        raise ValueError("n_teams is 4 or 8")
    rng = np.random.default_rng(seed)
    side = int(math.ceil(math.sqrt(n_objects)))
    span = side * pitch
    cells = [(i, j) for j in range(side) for i in range(side)][:n_objects]
    jitter = rng.uniform(-0.3 * pitch, 0.3 * pitch, size=(len(cells), 2))
    colours = np.array(["red"] * (n_objects // 2) + ["blue"] * (n_objects - n_objects // 2))
    rng.shuffle(colours)
    obstacles = []
    for k, ((i, j), (dx, dy)) in enumerate(zip(cells, jitter)):
        x, y = (i + 0.5) * pitch + dx, (j + 0.5) * pitch + dy
        obstacles.append({"id": f"{colours[k][0].upper()}{k + 1}", "kind": str(colours[k]), "type": "disk",
                          "center": [round(float(x), 3), round(float(y), 3)], "radius": radius})
    per_side = n_teams // 4
    cable = 0.72 * span / per_side * math.sqrt(2.0) if per_side == 1 else 0.48 * span * math.sqrt(2.0)
    c = span / 2.0
    baskets, teams = [], []
    depth, width, gap = 8.0, max(8.0, span / 5.0), 10.0
    for sname, normal, along in _SIDES:
        n, a = np.array(normal), np.array(along)
        for q in range(per_side):
            mid = c + (q - (per_side - 1) / 2.0) * (span / per_side)
            centre = np.array([c, c]) + n * (c + gap + depth / 2.0) + a * (mid - c)
            tid = f"{sname}{q + 1}" if per_side > 1 else sname
            ids = []
            for colour, shift in (("red", -1.0), ("blue", 1.0)):
                bc = centre + a * shift * (width / 2.0 + 0.5)
                corners = [bc + a * sa * width / 2.0 + n * sn * depth / 2.0
                           for sa, sn in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
                bid = f"{tid}_{colour}"
                baskets.append({"id": bid, "kind": colour,
                                "polygon": [[round(float(p[0]), 3), round(float(p[1]), 3)] for p in corners]})
                ids.append(bid)
            robots = [centre - n * (depth / 2.0 + 2.0) + a * s * 3.0 for s in (-1.0, 1.0)]
            teams.append({"id": tid, "robots": [[round(float(p[0]), 3), round(float(p[1]), 3)] for p in robots],
                          "cable_length": round(cable, 3), "baskets": ids})
    margin = gap + depth + 6.0
    return {"name": name or f"teams{n_objects}_{n_teams}",
            "workspace": {"xmin": -margin, "ymin": -margin, "xmax": span + margin, "ymax": span + margin},
            "obstacles": obstacles, "baskets": baskets, "teams": teams}
