"""The command-line edge: one module per subcommand, each a thin typer wrapper around one
library call whose result is handed to ``topocli.runs.write_run``."""
