"""Option values at the edges (issue 9, hunted in every command): NaN, and counts beyond what
the 64-bit searches hold, are bad input (exit 2, one line naming the option, nothing written),
never a traceback. And a command run in-process leaves the caller's SIGTERM handler alone."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest
from typer.testing import CliRunner

from topocli.cli import app

ROOT = Path(__file__).resolve().parents[2]
HUGE = "99999999999999999999"  # > 2^64

CASES = [
    (["separate", "maps/separate/grid30.yaml", "--resolution", "nan", "--workers", "serial"], "--resolution"),
    (["separate", "maps/separate/grid30.yaml", "--max-states", HUGE, "--workers", "serial"], "--max-states"),
    (["separate", "maps/separate/grid30.yaml", "--max-words", "0"], "--max-words"),
    (["classes", "maps/single_obstacle.yaml", "-k", HUGE], "-k"),
    (["classes", "maps/single_obstacle.yaml", "--max-states", HUGE], "--max-states"),
    (["plan-trajectory", "maps/trajectory/fig3_6.yaml", "-k", HUGE], "-k"),
    (["plan-trajectory", "maps/trajectory/fig3_6.yaml", "--segments", HUGE, "-k", "1"], "--segments"),
]


@pytest.mark.parametrize("args,option", CASES, ids=[" ".join(a[:1] + a[2:4]) for a, _ in CASES])
def test_bad_option_values_exit_2_naming_the_option(tmp_path, monkeypatch, args, option) -> None:
    monkeypatch.chdir(ROOT)
    out = tmp_path / "run"
    res = CliRunner().invoke(app, [*args, "--out", str(out)])
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert res.exit_code == 2, res.output
    assert f"{option}:" in res.output and not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_separate_in_process_restores_the_callers_sigterm_handler(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    before = signal.getsignal(signal.SIGTERM)
    res = CliRunner().invoke(app, ["separate", "maps/separate/grid30.yaml", "--max-words", "0",
                                   "--out", str(tmp_path / "run")])
    assert res.exit_code == 2
    assert signal.getsignal(signal.SIGTERM) is before
