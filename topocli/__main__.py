from topocli.cli import app

app(prog_name="topocli")
