"""Shared fixtures of the tow tests: the `tow` sub-app."""

from __future__ import annotations

import pytest
import typer

from topocli.commands import tow


@pytest.fixture(scope="module")
def app() -> typer.Typer:
    a = typer.Typer()
    tow.register(a)

    @a.callback()
    def _main() -> None:  # keep `tow` a sub-command
        pass

    return a
