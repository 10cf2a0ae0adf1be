"""The typer application. Each subcommand lives in ``topocli.commands.<name>``; heavy
modules are imported inside the commands so that start-up stays fast."""

from __future__ import annotations

import typer

app = typer.Typer(
    name="topocli",
    help="Plan paths, trajectories and cable configurations in chosen homology/homotopy classes.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _register() -> None:
    from topocli.commands import core

    core.register(app)
    for name in ("trajectory", "explore", "tow", "separate"):
        try:
            module = __import__(f"topocli.commands.{name}", fromlist=["register"])
        except ModuleNotFoundError as exc:
            if exc.name != f"topocli.commands.{name}":
                raise
            continue
        module.register(app)


_register()
