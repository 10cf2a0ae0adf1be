"""``topocli batch``: sweeps of many runs over worlds, options, seeds and MovingAI scenario rows.

model.py (the sweep file, pydantic), scen.py (MovingAI .scen files and their optimal lengths),
expand.py (sweep -> jobs with stable ids, checked against the CLI's own options), worker.py (one
job through the CLI's own code path), local.py / dask_executor.py (executors), folder.py (the
batch folder: checks, resumability), table.py (results.csv / .parquet), summary.py (summary.png),
sweep.py (the library call: ``run_sweep``).
"""
