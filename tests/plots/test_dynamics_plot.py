"""The `separate --simulate` snapshots and animation (Pillow): the command imports no matplotlib,
the PNG shows the cable, robots, plans in force, footprints and disks, and the GIF has the frames
the code intends, each as a redraw from scratch would draw it."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

import topocli.plots.dynamics as dyn
from topocli.plots.classes import KIND_COLOURS, _faded, _rgb
from topocli.plots.dynamics import (CABLE, COLS, DISK_ALPHA, FOOTPRINT, GAP, GIF_STYLE, GIF_WIDTH, PANEL_PX,
                                    PANEL_TITLE_PX, PLAN, TITLE_PX, _map_size, _snapshot, animate_simulation,
                                    plot_simulation)
from topocli.world.model import World

ROOT = Path(__file__).resolve().parents[2]
FIG6_17 = ROOT / "maps" / "separate" / "fig6_17.yaml"
RED, BLUE = _faded(KIND_COLOURS["red"], DISK_ALPHA), _faded(KIND_COLOURS["blue"], DISK_ALPHA)


@pytest.mark.parametrize("animate", [False, True])
def test_the_simulate_command_with_its_plots_imports_no_matplotlib(tmp_path: Path, animate: bool) -> None:
    # matplotlib drew the snapshots in about 1.2 s of a 3.3 s run (fig6_17), the GIF in 8 s more.
    # 4 simulated seconds keep it short: the run is then unverified (exit 4), its files written.
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)))\n")
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    args = ["separate", str(FIG6_17), "--simulate", "--t-max", "4", "--out", str(out)] + (["--animate"] if animate else [])
    r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    mods = {m.split(".")[0] for m in line[-1].split()[1:]}
    assert "PIL" in mods and "matplotlib" not in mods
    for name in ("plan.json", "plan.png", "trajectory.npz"):
        assert (out / name).is_file(), name
    px = np.asarray(Image.open(out / "plot.png"))
    for colour in (_rgb(PLAN), _rgb(FOOTPRINT), _rgb(CABLE), (0, 0, 0)):
        assert _count(px, colour) > 100, colour
    assert _near(px, RED, 2) > 1000 and _near(px, BLUE, 2) > 1000
    assert (out / "animation.gif").is_file() == animate
    if animate:
        n = len(np.load(out / "trajectory.npz")["t"])
        gif = Image.open(out / "animation.gif")
        assert n < 150 and gif.n_frames == n  # fewer frames than the cap: every one
        assert gif.size == (600, 390) and gif.info.get("duration") == 100
        gif.seek(n - 1)
        last = np.asarray(gif.convert("RGB"))
        assert _near(last, _rgb(FOOTPRINT), 4) > 50 and _near(last, RED, 4) > 300


def _packed(px: np.ndarray) -> np.ndarray:
    """Each pixel's colour as one integer (0xRRGGBB)."""
    rgb = px.reshape(-1, 3).astype(np.int32)
    return (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]


def _count(px: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int((_packed(px) == (colour[0] << 16 | colour[1] << 8 | colour[2])).sum())


def _near(px: np.ndarray, colour: tuple[int, int, int], tol: int) -> int:
    """Pixels within ``tol`` of ``colour`` in every channel (blended fills)."""
    return int((np.abs(px.reshape(-1, 3).astype(int) - colour).max(axis=1) <= tol).sum())


@pytest.fixture(scope="module")
def world() -> World:
    return World.model_validate(yaml.safe_load(FIG6_17.read_text()))


@pytest.fixture(scope="module")
def tr() -> dict[str, np.ndarray]:
    """A made-up run of 201 frames over 20 s in fig6_17's workspace: the robots drive straight up
    from (16, 6) and (24, 6), the cable hangs between them down to y = 2 (off their tracks), a red and a blue disk
    sit still, and a re-plan at 10 s turns both planned paths outwards."""
    n = 201
    t = np.linspace(0.0, 20.0, n)
    y = 6.0 + 0.7 * t
    robots = np.stack([np.column_stack([np.full(n, 16.0), y]), np.column_stack([np.full(n, 24.0), y])], axis=1)
    joints = np.stack([np.vstack([np.linspace(r0, (10, 2), 10), np.linspace((10, 2), (30, 2), 21)[1:-1],
                                  np.linspace((30, 2), r1, 12)]) for r0, r1 in robots])
    plans = [[(16, 6), (16, 24)], [(24, 6), (24, 24)], [(16, 13), (4, 24)], [(24, 13), (36, 24)]]
    return {"t": t, "joints": joints, "robots": robots, "objects": np.tile([[8.0, 13.0], [32.0, 13.0]], (n, 1, 1)),
            "radii": np.array([1.5, 1.5]), "object_ids": np.array(["R1", "B1"]),
            "object_kinds": np.array(["red", "blue"]), "path_times": np.array([0.0, 10.0]),
            "path_points": np.vstack(plans).astype(float), "path_offsets": np.array([0, 2, 4, 6, 8])}


def _at(world: World, left: float, top: float, w: int, h: int, xy: tuple[float, float]) -> tuple[int, int]:
    """The pixel (x, y) of world point ``xy`` in a map of ``w`` x ``h`` at ``left, top``."""
    ws = world.workspace
    return round(left + (xy[0] - ws.xmin) * w / ws.width), round(top + (ws.ymax - xy[1]) * h / ws.height)


def test_the_snapshots_show_cable_robots_plans_footprints_and_disks(tmp_path: Path, world: World, tr) -> None:
    out = tmp_path / "plot.png"
    plot_simulation(world, tr, [10.0], "made up", out)
    img = Image.open(out)
    assert img.format == "PNG" and img.mode == "RGB"
    w, h = _map_size(world, PANEL_PX)
    assert img.size == (GAP + COLS * (w + GAP), TITLE_PX + 2 * (PANEL_TITLE_PX + h + GAP))  # six panels
    px = np.asarray(img)
    assert len(np.unique(_packed(px))) > 20  # text, blended disks and strokes

    def panel(k: int) -> tuple[np.ndarray, float, float]:
        left = GAP + (k % COLS) * (w + GAP)
        top = TITLE_PX + (k // COLS) * (PANEL_TITLE_PX + h + GAP) + PANEL_TITLE_PX
        return px[top + 1:top + h, left + 1:left + w], left, top

    first, l0, t0 = panel(0)
    last, l5, t5 = panel(5)
    for p in (first, last):
        assert _count(p, _rgb(PLAN)) > 50 and _count(p, _rgb(CABLE)) > 50 and _count(p, (0, 0, 0)) > 20
        assert _near(p, RED, 2) > 500 and _near(p, BLUE, 2) > 500  # the disks, 85 % opaque
    assert _count(first, _rgb(FOOTPRINT)) == 0  # nothing driven yet
    assert _count(last, _rgb(FOOTPRINT)) > 100  # both robots' footprints up to y = 20
    # the plan in force: at the start the first one (straight up past y = 20), at the end the
    # re-plan's (turning outwards at y = 13), whose paths do not pass there
    x, y = _at(world, l0, t0, w, h, (16, 22.5))
    assert tuple(px[y, x]) == _rgb(PLAN)
    x, y = _at(world, l5, t5, w, h, (16, 22.5))
    assert tuple(px[y, x]) == (255, 255, 255)
    x, y = _at(world, l5, t5, w, h, (10, 18.5))  # on the re-plan's path from (16, 13) to (4, 24)
    assert _count(px[y - 2:y + 3, x - 2:x + 3], _rgb(PLAN)) > 0


def test_the_animation_has_the_intended_frames(tmp_path: Path, world: World, tr) -> None:
    out = tmp_path / "animation.gif"
    animate_simulation(world, tr, out)
    img = Image.open(out)
    assert img.format == "GIF" and img.n_frames == 150  # 201 frames, capped at 150
    assert img.info.get("loop") == 0 and img.info.get("duration") == 100  # 10 frames a second
    assert img.size == (GIF_WIDTH, 390)  # the matplotlib GIF's: 6 x 3.9 inches at 100 dpi
    frames = []
    for k in [*range(0, img.n_frames, 10), img.n_frames - 1]:
        img.seek(k)
        frames.append(np.asarray(img.convert("RGB")))
    # one palette for all frames, to within a few levels of each colour
    for f in frames:
        assert _near(f, RED, 4) > 300 and _near(f, BLUE, 4) > 300
        assert _near(f, _rgb(CABLE), 4) > 50 and _near(f, _rgb(PLAN), 4) > 50
    assert _near(frames[0], _rgb(FOOTPRINT), 4) == 0
    assert _near(frames[-1], _rgb(FOOTPRINT), 4) > 100
    assert not np.array_equal(frames[0], frames[-1])


def test_every_gif_frame_is_what_a_redraw_from_scratch_draws(world: World, tr, monkeypatch) -> None:
    # the animation keeps the plans and the footprints so far on one picture and adds only the
    # footprints' new pieces; each frame must still be the snapshot of that moment
    got: list = []
    monkeypatch.setattr(dyn, "write_gif", lambda frames, path, fps, sample_every=1: got.extend(frames))
    animate_simulation(world, tr, Path("unused.gif"))
    n = len(tr["t"])
    idx = np.unique(np.linspace(0, n - 1, 150).round().astype(int))
    assert len(got) == len(idx)
    black = (np.asarray(got[0]) == 0).all(axis=2)  # the map's box: rows and columns mostly black
    rows, cols = np.nonzero(black.sum(axis=1) > 300)[0], np.nonzero(black.sum(axis=0) > 200)[0]
    top, bottom, left, right = rows.min(), rows.max(), cols.min(), cols.max()
    w, h = right - left, bottom - top
    assert w > 500 and h > 300
    for frame, i in zip(got, idx):
        fresh = np.asarray(_snapshot(world, tr, int(i), w, h, GIF_STYLE))[1:h, 1:w]
        assert np.array_equal(np.asarray(frame)[top + 1:bottom, left + 1:right], fresh), i
