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
