"""Identical inputs and options give a byte-identical plan.json, in every command; what is
measured on the machine (wall seconds, peak memory) goes to timings.json instead."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

CASES = {
    "classes": ["classes", "maps/fig2_3.yaml", "-k", "3"],
    "plan-trajectory": ["plan-trajectory", "maps/trajectory/fig3_6.yaml", "--class", "all"],
    "separate": ["separate", "maps/separate/grid30.yaml"],
    "separate --simulate": ["separate", "maps/separate/fig6_17.yaml", "--simulate"],
    "separate --teams": ["separate", "maps/separate/teams_small.yaml", "--teams"],
    # closed loop: every round plans from the simulated positions of the previous transports
    "separate --teams --dynamics": ["separate", "maps/separate/teams_small.yaml", "--teams", "--dynamics"],
    "tow ground": ["tow", "ground", "maps/tow/two_robots_parallel.yaml"],
    "tow aerial": ["tow", "aerial", "maps/tow/aerial_n1.yaml"],
    "explore": ["explore", "maps/explore/fig4_1b.yaml", "--strategy", "both", "--seed", "3"],
}


def _run(args: list[str], out: Path) -> Path:
    env = {**os.environ, "TOPOCLI_NO_PLOT": "1"}
    proc = subprocess.run([sys.executable, "-m", "topocli", *args, "--out", str(out)], cwd=ROOT, env=env,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_plan_json_is_byte_identical(name, tmp_path):
    first = _run(CASES[name], tmp_path / "a")
    second = _run(CASES[name], tmp_path / "b")
    assert (first / "plan.json").read_bytes() == (second / "plan.json").read_bytes()


def test_measured_fields_go_to_timings_json(tmp_path):
    run = _run(CASES["separate"], tmp_path / "a")
    plan = json.loads((run / "plan.json").read_text())
    timings = json.loads((run / "timings.json").read_text())
    assert "seconds" not in plan["stats"] and "worker_peak_mib" not in plan["stats"]
    assert timings["stats"]["seconds"] > 0
    assert plan["stats"]["states_expanded"] > 0  # computed figures stay in the plan


@pytest.mark.slow
def test_simulation_trajectory_identical_from_the_first_run_after_warming(tmp_path):
    """With numba's cache empty, `python -m topocli.dynamics.warm` (what `make` runs) first: the
    first simulation then writes the same trajectory.npz as the next one (a process that compiled
    the kernels itself differed by ~1e-12)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    subprocess.run([sys.executable, "-m", "topocli.dynamics.warm"], cwd=ROOT, env=env, check=True)
    runs = []
    for name in ("a", "b"):
        out = tmp_path / name
        subprocess.run([sys.executable, "-m", "topocli", "separate", "maps/separate/fig6_17.yaml", "--simulate",
                        "--no-plot", "--out", str(out)], cwd=ROOT, env=env, check=True, capture_output=True)
        runs.append((out / "trajectory.npz").read_bytes())
    assert runs[0] == runs[1]
