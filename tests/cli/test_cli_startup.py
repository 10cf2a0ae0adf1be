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


def submodules_after(args: list[str], **env_vars: str) -> set[str]:
    """Every module (dotted names) imported by running `topocli ARGS` in a fresh interpreter
    (with ``env_vars`` added to the environment)."""
    code = ("import sys\nfrom topocli.__main__ import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "sys.stderr.write('\\nMODULES ' + ' '.join(sorted(sys.modules)))\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT), **env_vars)
    r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith("MODULES ")]
    assert line, r.stderr
    return set(line[-1].split()[1:])


def imported_after(args: list[str], **env_vars: str) -> set[str]:
    """Top-level packages imported by running `topocli ARGS` in a fresh interpreter."""
    return {m.split(".")[0] for m in submodules_after(args, **env_vars)}


@pytest.mark.parametrize("args,heavy", [
    (["--help"], HEAVY),
    (["classes", "--help"], HEAVY),
    (["--help"], ("pydantic", "numpy")),
    (["validate", "maps/two_blocks.yaml"], HEAVY),
    (["validate", "maps/real/movingai/den312d.map"], HEAVY),
])
def test_startup_does_not_import_heavy_libraries(args, heavy):
    mods = imported_after(args)
    assert "topocli" in mods and "typer" in mods
    assert not mods & set(heavy), f"`topocli {' '.join(args)}` imported {sorted(mods & set(heavy))}"


def test_a_small_grid_map_with_its_plot_needs_no_scipy_numba_or_matplotlib(tmp_path):
    # holes are labelled in numpy (topocli.world.labelling), the small search's heuristic is the
    # Python Dijkstra and the classes plot is drawn with Pillow: scipy.ndimage (0.7 s),
    # scipy.sparse.csgraph (0.6 s) and matplotlib (1.2 s) are not imported
    rows = ["." * 40] * 10 + ["." * 10 + "@" * 8 + "." * 6 + "@" * 8 + "." * 8] * 12 + ["." * 40] * 18
    grid = tmp_path / "two.map"
    grid.write_text("type octile\nheight 40\nwidth 40\nmap\n" + "\n".join(rows) + "\n")
    out = tmp_path / "run"
    mods = submodules_after(["classes", str(grid), "-k", "3", "--start", "1.5,1.5", "--goal", "38.5,38.5",
                             "--out", str(out)])
    assert (out / "plan.json").is_file() and (out / "plot.png").stat().st_size > 5_000
    assert not {m.split(".")[0] for m in mods} & {"matplotlib", "cvxpy", "numba", "scipy"}


def test_the_compiled_kernel_loads_without_scipy_linalg():
    # numba's BLAS probe (an import of scipy.linalg, ~0.85 s) is skipped while the JIT kernel
    # loads; numba's np.dot still works afterwards
    code = ("import sys, numpy as np\nimport topocli.search.fast\nfrom topocli.search.classes import warm_up\n"
            "warm_up()\nassert 'scipy.linalg' not in sys.modules, 'scipy.linalg imported'\n"
            "import numba\nf = numba.njit(lambda a, b: np.dot(a, b))\nassert f(np.ones(3), np.ones(3)) == 3.0\n"
            "assert not any(getattr(m, 'thread', None) for m in sys.meta_path if type(m).__name__ == "
            "'_NoScipyLinalgHere')\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT), TOPOCLI_KERNEL="jit")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env)
    assert r.returncode == 0, r.stderr


def test_a_compiled_search_runs_without_numba_when_the_aot_kernel_is_built(tmp_path):
    # K = 20 on 160,000 cells: the compiled engine, from the AOT module (numpy only), not numba
    from topocli.search import kernel

    if kernel.aot_module() is None:
        if os.environ.get("TOPOCLI_REQUIRE_AOT"):
            pytest.fail("no current AOT kernel: `python -m topocli.search.aot` failed or was not run")
        pytest.skip("no current AOT kernel (run `make` or `python -m topocli.search.aot`)")
    mods = submodules_after(["classes", "maps/bench/random400_20.yaml", "-k", "20", "--no-plot",
                             "--out", str(tmp_path / "run")])
    assert (tmp_path / "run" / "plan.json").is_file()
    assert "topocli.search._fast_aot" in mods and "topocli.search.fast" not in mods
    assert not {m.split(".")[0] for m in mods} & {"numba", "llvmlite", "scipy"}


@pytest.mark.parametrize("kernel", ["jit", "aot"])
def test_a_small_search_runs_without_numba_or_matplotlib(tmp_path, kernel):
    # k x cells within engine.SMALL_SEARCH: without the AOT kernel, the Python engine (identical
    # results) beats the 1.5 s CPU of importing numba and loading its cached kernels; with it,
    # the compiled engine runs and needs no numba either
    mods = imported_after(["classes", "maps/fig2_3.yaml", "-k", "3", "--no-plot", "--out", str(tmp_path / "run")],
                          TOPOCLI_KERNEL=kernel)
    assert (tmp_path / "run" / "plan.json").is_file()
    assert not mods & {"numba", "matplotlib", "cvxpy", "scipy"}, sorted(mods & {"numba", "matplotlib", "cvxpy", "scipy"})


def test_a_small_search_on_a_large_grid_needs_no_scipy(tmp_path):
    # 160,000 cells, K = 1: the Python engine, whose heuristic on a grid this size ran scipy's
    # Dijkstra (0.6 s to import); the numpy rounds of distances.wave_distances replace it
    mods = imported_after(["classes", "maps/bench/random400_20.yaml", "-k", "1", "--no-plot",
                           "--out", str(tmp_path / "run")])
    assert (tmp_path / "run" / "plan.json").is_file()
    assert not mods & {"numba", "scipy"}, sorted(mods & {"numba", "scipy"})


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
    # K = 100: about 4 s (the compiled search alone about 3), so the signal lands inside it
    proc = spawn(["classes", str(ROOT / "maps/bench/random1000_50.yaml"), "-k", "100", "--out", str(out)], tmp_path)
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


def test_an_interrupt_a_library_wrapped_in_its_own_error_still_ends_the_run_cleanly(tmp_path):
    # numba's cache loader turns a KeyboardInterrupt raised while it unpickles a kernel into a
    # SystemError ("returned a result with an exception set"): exit 130, one line, nothing written
    import typer

    from topocli.commands.common import execute, raised_by_interrupt

    def compute():
        try:
            raise KeyboardInterrupt("SIGINT")
        except KeyboardInterrupt as exc:
            raise SystemError("<function _numba_unpickle> returned a result with an exception set") from exc

    with pytest.raises(typer.Exit) as info:
        execute("classes", compute, inputs=[], options={}, out=tmp_path / "run", json_out=False)
    assert info.value.exit_code == 130 and not (tmp_path / "run").exists()
    assert not raised_by_interrupt(SystemError("no interrupt inside"))
    with pytest.raises(SystemError):  # any other error is not swallowed
        execute("classes", lambda: (_ for _ in ()).throw(SystemError("bug")), inputs=[], options={},
                out=tmp_path / "run2", json_out=False)
