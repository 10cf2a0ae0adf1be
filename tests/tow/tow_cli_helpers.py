"""Helpers of the tow CLI tests: the bundled scenes and a runner."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

MAPS = Path(__file__).parents[2] / "maps" / "tow"


def run(app, *args):  # noqa: ANN001, ANN201
    """Invoke the app with the arguments as strings."""
    return CliRunner().invoke(app, [str(a) for a in args])
