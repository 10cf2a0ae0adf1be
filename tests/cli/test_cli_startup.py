"""Start-up: what `topocli --help` and `validate` import, and interrupts (Ctrl-C, SIGTERM) at any
moment end with one line, exit 130, no traceback and nothing left on disk."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("matplotlib", "cvxpy", "numba", "scipy")


def imported_after(args: list[str]) -> set[str]:
    """Top-level packages imported by running `topocli ARGS` in a fresh interpreter."""
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted({m.split('.')[0] for m in sys.modules})))\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    return set(line[-1].split()[1:])


@pytest.mark.parametrize("args,heavy", [
    (["--help"], HEAVY),
    (["classes", "--help"], HEAVY),
    (["--help"], ("pydantic", "numpy")),
    (["validate", "maps/two_blocks.yaml"], HEAVY),
])
def test_startup_does_not_import_heavy_libraries(args, heavy):
    mods = imported_after(args)
    assert "topocli" in mods and "typer" in mods
    assert not mods & set(heavy), f"`topocli {' '.join(args)}` imported {sorted(mods & set(heavy))}"


def test_a_small_search_runs_without_numba_or_matplotlib(tmp_path):
    # k x cells within engine.SMALL_SEARCH: the Python engine (identical results) beats the
    # 1.5 s CPU of importing numba and loading its cached kernels
    mods = imported_after(["classes", "maps/fig2_3.yaml", "-k", "3", "--no-plot", "--out", str(tmp_path / "run")])
    assert (tmp_path / "run" / "plan.json").is_file()
    assert not mods & {"numba", "matplotlib", "cvxpy"}, sorted(mods & {"numba", "matplotlib", "cvxpy"})


def spawn(args: list[str], cwd: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-m", "topocli", *args], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("delay", [0.05, 0.15, 0.3, 0.6])
def test_ctrl_c_during_start_up_gives_no_traceback(tmp_path, delay):
    proc = spawn(["classes", str(ROOT / "maps/two_blocks.yaml"), "--out", str(tmp_path / "run")], tmp_path)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    if "Traceback" in err:
        # Only an interrupt that hits the interpreter's own start-up (site.py and its .pth
        # files, io, runpy finding the package), before any topocli code runs, is out of this
        # program's reach: no frame of the traceback may be in topocli's sources.
        frames = [ln for ln in err.splitlines() if ln.strip().startswith("File ")]
        assert frames and not any(str(ROOT / "topocli") in ln for ln in frames), err
        left = [p.name for p in tmp_path.iterdir()]
        # no run folder and no half-written one (the interpreter may leave its own files here)
        assert "run" not in left and not any(n.startswith(".tmp") for n in left), left
        return
    # 130 once our handler is in place; killed by the signal if it came before Python set any.
    assert proc.returncode in (0, 130, -signal.SIGINT), (proc.returncode, err)
    assert not any(p.name.startswith(".tmp") for p in tmp_path.iterdir())


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_sigterm_like_sigint_leaves_nothing_behind(tmp_path, sig):
    out = tmp_path / "run"
    proc = spawn(["classes", str(ROOT / "maps/bench/random1000_50.yaml"), "-k", "10", "--out", str(out)], tmp_path)
    time.sleep(2.5)  # inside the world load or the search
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert "Traceback" not in err, err
    if proc.returncode == 0:  # the machine was fast enough to finish first: a complete folder
        assert (out / "plan.json").is_file()
    else:
        assert proc.returncode == 130, (proc.returncode, err)
        assert "interrupted" in err and not out.exists()
    assert not any(p.name.startswith(".tmp") for p in tmp_path.iterdir())
