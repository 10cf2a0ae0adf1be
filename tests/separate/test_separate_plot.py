"""The `separate` plot (Pillow): the command imports no matplotlib, and the PNG shows the plan
and the search for the decoupled and the sequential planner."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from topocli.plots.classes import KIND_COLOURS, _faded, _rgb
from topocli.plots.separate import GAP, GREY, MARGIN, PANEL_PX, RED, ROBOT_COLOURS, plot_separate
from topocli.plots.trajectory import VIRIDIS
from topocli.separate.models import SeparateRequest
from topocli.separate.solve import solve

ROOT = Path(__file__).resolve().parents[2]


def test_the_command_with_its_plot_imports_no_matplotlib(tmp_path: Path) -> None:
    # matplotlib's import alone was about 0.6 s of a 1.8 s run (grid100, decoupled)
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)))\n")
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-c", code, "separate", "maps/separate/grid100.yaml", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    mods = {m.split(".")[0] for m in line[-1].split()[1:]}
    assert (out / "plan.json").is_file() and (out / "plot.png").stat().st_size > 20_000
    assert "PIL" in mods and "matplotlib" not in mods


def _pixels(path: Path) -> np.ndarray:
    img = Image.open(path)
    assert img.format == "PNG" and img.mode == "RGB"
    w, h = img.size
    assert 1000 <= w <= 1600 and 400 <= h <= 800, img.size  # two panels side by side
    return np.asarray(img)


def _has(px: np.ndarray, colour: tuple[int, int, int], at_least: int = 1) -> bool:
    return int(np.all(px.reshape(-1, 3) == colour, axis=1).sum()) >= at_least


@pytest.mark.parametrize("planner", ["decoupled", "sequential"])
def test_the_plot_shows_the_objects_paths_and_the_search(tmp_path: Path, small_world, planner: str) -> None:
    result = solve(small_world, SeparateRequest(planner=planner, cost_order="max", workers="serial"))
    assert result.status == "optimal"
    out = tmp_path / "plot.png"
    plot_separate(result, small_world, out)
    px = _pixels(out)
    # the small world is square: each panel's plotting area is PANEL_PX wide and high
    ml, mt = MARGIN[:2]
    left = px[mt:mt + PANEL_PX, ml:ml + PANEL_PX]
    x2 = ml + PANEL_PX + GAP
    right = px[mt:mt + PANEL_PX, x2:x2 + PANEL_PX]  # without the colour bar
    assert len(np.unique(px.reshape(-1, 3), axis=0)) > 30  # not blank: anti-aliased text, fills, lines
    for kind in ("red", "blue"):  # the objects filled in their colours on the plan panel
        assert _has(left, _faded(KIND_COLOURS[kind]), 500), kind
    for colour in ROBOT_COLOURS:  # both robots' paths and markers
        assert _has(left, _rgb(colour), 20), colour
    assert _has(left, (0x44, 0x44, 0x44), 20)  # the initial cable
    if planner == "decoupled":
        # the states expanded per cell: many viridis shades (and the objects over them)
        colours = np.unique(right.reshape(-1, 3), axis=0).astype(float)
        near = np.abs(colours[:, None, :] - VIRIDIS[None, :, :]).max(axis=2).min(axis=1) <= 20
        assert near.sum() >= 5
        assert _has(right, _faded(KIND_COLOURS["red"]), 500) and _has(right, _faded(KIND_COLOURS["blue"]), 500)
    else:
        assert result.stats.pairs_tried
        assert _has(right, _rgb(RED), 60)  # the accepted pair (both costs exact) and its legend sample
        if any(not (t.exact1 and t.exact2) for t in result.stats.pairs_tried):
            assert _has(right, _rgb(GREY), 10)
