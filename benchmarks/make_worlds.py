"""Write the seeded random worlds the benchmarks use into maps/bench/ (committed; rerun to check).

Usage: python benchmarks/make_worlds.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent


def random_world(name: str, size: float, n_obstacles: int, seed: int, resolution: float) -> dict:
    """Non-overlapping random convex polygons and disks in a square, start and goal in corners."""
    rng = np.random.default_rng(seed)
    placed: list[tuple[float, float, float]] = []
    obstacles = []
    margin = size * 0.08
    while len(obstacles) < n_obstacles:
        r = rng.uniform(0.02, 0.05) * size
        c = rng.uniform(margin + r, size - margin - r, 2)
        if any(math.dist(c, (x, y)) < r + rr + 0.02 * size for x, y, rr in placed):
            continue
        placed.append((float(c[0]), float(c[1]), r))
        if rng.random() < 0.35:
            obstacles.append({"type": "disk", "center": [round(float(c[0]), 3), round(float(c[1]), 3)],
                              "radius": round(r, 3)})
        else:
            k = int(rng.integers(3, 7))
            ang = np.sort(rng.uniform(0, 2 * math.pi, k))
            pts = [[round(float(c[0] + r * math.cos(a)), 3), round(float(c[1] + r * math.sin(a)), 3)] for a in ang]
            obstacles.append({"type": "polygon", "points": pts})
    return {"name": name, "workspace": {"xmin": 0, "ymin": 0, "xmax": size, "ymax": size},
            "grid": {"resolution": resolution, "connectivity": 8}, "obstacles": obstacles,
            "robots": [{"id": "r1", "start": [size * 0.02, size * 0.02], "goal": [size * 0.98, size * 0.98],
                        "radius": 0.0}]}


def main() -> None:
    out = ROOT / "maps" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    for name, size, n, seed in (("random400_20", 400.0, 20, 1), ("random1000_50", 1000.0, 50, 2)):
        data = random_world(name, size, n, seed, 1.0)
        text = f"# Seeded random world (benchmarks/make_worlds.py, seed {seed}).\n" + yaml.safe_dump(data, sort_keys=False)
        (out / f"{name}.yaml").write_text(text, encoding="utf-8")
        print(f"wrote {out / (name + '.yaml')}")


if __name__ == "__main__":
    main()
