"""`make demo`: run the main jobs on bundled worlds and print where their run folders are.

Each job is the real command line (through the same typer app a user runs), writing into
runs/<command>/...; a job whose subcommand is not installed is skipped with a note.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from typer.testing import CliRunner

JOBS: list[tuple[str, list[str]]] = [
    ("5 cheapest homotopy classes, thesis Fig. 2.3 scene",
     ["classes", "maps/fig2_3.yaml", "-k", "5"]),
    ("4 cheapest homology classes around a square and a disk",
     ["classes", "maps/two_blocks.yaml", "-k", "4", "--invariant", "homology"]),
    ("disk robot (radius 0.3) through a corridor, non-looping classes only",
     ["classes", "maps/corridor_disk_robot.yaml", "-k", "6", "--no-repeat"]),
    ("10 cheapest classes on the Willow Garage office map (ROS map_server; obstacles over 1 m^2)",
     ["classes", "maps/real/ros/willow-full.yaml", "-k", "10", "--start", "35.35,0.85", "--goal", "54.05,22.05",
      "--min-obstacle-area", "1.0"]),
    ("3 cheapest classes on a MovingAI benchmark map",
     ["classes", "maps/real/movingai/room-64-64-8.map", "-k", "3", "--start", "1.5,1.5", "--goal", "62.5,62.5"]),
    ("minimum-acceleration trajectories of all classes, thesis Fig. 3.6",
     ["plan-trajectory", "maps/trajectory/fig3_6.yaml", "--class", "all"]),
    ("two robots carry a cable that separates red from blue (decoupled planner)",
     ["separate", "maps/separate/grid30.yaml", "--planner", "decoupled"]),
    ("ground towing with one robot (Theorem 5.1.1: phi -> 0)",
     ["tow", "ground", "maps/tow/one_robot_line.yaml"]),
    ("aerial payload, Fig. 5.6-5.7 equilibria",
     ["tow", "aerial", "maps/tow/aerial_fig56.yaml"]),
]


def main() -> int:
    from topocli import runs
    from topocli.cli import app

    runner = CliRunner()
    commands = {c.name for c in app.registered_commands} | {g.name for g in app.registered_groups}
    failures = 0
    for title, argv in JOBS:
        if argv[0] not in commands or not Path(argv[1 if argv[0] != "tow" else 2]).exists():
            print(f"- skipped ({argv[0]} is not available): {title}")
            continue
        runs.INVOCATION[:] = ["topocli", *argv]  # the manifest records the job, not demo.py
        t0 = time.perf_counter()
        result = runner.invoke(app, argv)
        wall = time.perf_counter() - t0
        text = (result.stderr if hasattr(result, "stderr") else "") or result.output
        where = [line.split("->", 1)[1].strip() for line in text.splitlines() if "->" in line]
        ok = result.exit_code == 0
        failures += not ok
        print(f"- {title}\n    topocli {' '.join(argv)}\n    exit {result.exit_code} in {wall:.1f} s"
              + (f" -> {where[-1]}" if where else "") + ("" if ok else f"\n    {text.strip()[-400:]}"))
    print("\nEach run folder holds plan.json, plot.png, manifest.json and the inputs as read.")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
