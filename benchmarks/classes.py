"""Speed and memory of the K-cheapest-classes search (`topocli classes`).

Prints one table row per case: grid size, obstacles, K, states expanded, seconds of search,
expansions per second, peak memory (RSS of a fresh process per case), and the same search
without pruning and with a Euclidean heuristic (the "before" figure). Then times the whole
`topocli classes` command on the 400x400 case, start-up included, and measures the memory of
a 2-million-state search.

Usage: python benchmarks/classes.py [--quick]
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BEFORE_BUDGET = 3_000_000  # state budget of the unpruned, Euclidean-heuristic comparison run

CASES = [
    # name, world file, K, start, goal
    ("400x400, 20 obstacles", "maps/bench/random400_20.yaml", 20, None, None),
    ("Willow Garage (map_server)", "maps/real/ros/willow-full.yaml", 10, "35.35,0.85", "54.05,22.05"),
    ("1000x1000, 50 obstacles", "maps/bench/random1000_50.yaml", 10, None, None),
]


def one_case(world: str, k: int, start: str | None, goal: str | None, heuristic: str, prune: bool,
             max_states: int | None = None) -> dict:
    """Run in this process (called in a child): returns the figures as a dict."""
    from topocli.search.classes import build_graph, endpoint_vertex, warm_up
    from topocli.search.engine import AugmentedSearch
    from topocli.world.load import load_world

    w = load_world(ROOT / world)
    t0 = time.perf_counter()
    graph = build_graph(w, None, None, 0.0)
    t_build = time.perf_counter() - t0
    s = tuple(map(float, start.split(","))) if start else tuple(w.robots[0].start)
    g = tuple(map(float, goal.split(","))) if goal else tuple(w.robots[0].goal)
    sv, gv = endpoint_vertex(graph, w, s, "start"), endpoint_vertex(graph, w, g, "goal")
    search = AugmentedSearch(graph, sv, [gv], k=k, heuristic=heuristic, prune=prune, max_states=max_states)
    warm_up()  # load the compiled kernel before timing
    t0 = time.perf_counter()
    found = list(search)
    t_search = time.perf_counter() - t0
    rss_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"grid": f"{graph.nx}x{graph.ny}", "obstacles": graph.rays.n, "k": k, "found": len(found),
            "expanded": search.stats.expanded, "pushed": search.stats.pushed, "pruned": search.stats.pruned,
            "build_s": t_build, "search_s": t_search, "rate": search.stats.expanded / max(t_search, 1e-9),
         "rss_mib": rss_mib, "costs": [round(f.cost, 3) for f in found[:3]]}


def _has_numba() -> bool:
    try:
        import numba  # noqa: F401
        return True
    except ImportError:
        return False


def child(args: list[str]) -> dict:
    out = subprocess.run([sys.executable, __file__, "--child", json.dumps(args)], capture_output=True,
                         text=True, cwd=ROOT)
    if out.returncode != 0:
        raise SystemExit(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    quick = "--quick" in sys.argv
    cases = CASES[:2] if quick else CASES
    print(f"engine: {'compiled (numba)' if _has_numba() else 'python'}; search seconds include the exact-distance "
          "heuristic (one compiled Dijkstra over the plain grid)\n")
    print("| case | grid | obstacles | K | expanded | search s | expansions/s | build s | peak RSS MiB "
          "| expanded without pruning, Euclidean h | its seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, world, k, s, g in cases:
        a = child([world, k, s, g, "exact", True])
        b = child([world, k, s, g, "euclid", False, BEFORE_BUDGET])
        truncated = b["found"] < k
        if not truncated:
            assert a["costs"] == b["costs"], (a["costs"], b["costs"])
        before = f"{'>= ' if truncated else ''}{b['expanded']:,}{' (budget hit)' if truncated else ''}"
        print(f"| {name} | {a['grid']} | {a['obstacles']} | {k} | {a['expanded']:,} | {a['search_s']:.2f} | "
              f"{a['rate']:,.0f} | {a['build_s']:.2f} | {a['rss_mib']:.0f} | {before} | {b['search_s']:.2f} |")
    # The whole command, start-up included.
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "topocli", "classes", "maps/bench/random400_20.yaml", "-k", "20",
                        "--out", f"/tmp/topocli-bench-{time.time_ns()}"], capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    print(f"\nwhole `topocli classes maps/bench/random400_20.yaml -k 20` (run folder and plot included): "
          f"{wall:.2f} s wall, exit {r.returncode}")
    if not quick:
        m = child(["maps/bench/random1000_50.yaml", 100000, None, None, "none", False, 2_000_000])
        print(f"memory at 2,000,000 expanded states (1000x1000, no heuristic, no pruning): "
              f"peak RSS {m['rss_mib']:.0f} MiB, {m['rate']:,.0f} expansions/s")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        world, k, s, g, heuristic, prune, *rest = json.loads(sys.argv[2])
        print(json.dumps(one_case(world, k, s, g, heuristic, prune, rest[0] if rest else None)))
    else:
        main()
