"""The command-line edge: one module per subcommand, each a thin typer wrapper around one
library call whose result is handed to ``topocli.commands.common.execute`` (which writes the run
folder through ``topocli.runs``).

Every module in ``COMMAND_MODULES`` exposes ``register(app)`` (adds its command(s) to the typer
app) and ``schemas()`` (name -> pydantic model, for ``topocli schema``). ``cli.py`` and
``schemas.py`` both read this one list.
"""

COMMAND_MODULES: tuple[str, ...] = ("core", "trajectory", "explore", "tow", "separate", "batch")
