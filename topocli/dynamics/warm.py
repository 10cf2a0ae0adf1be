"""Compile the cable-dynamics kernels into numba's on-disk cache ahead of a user's first
``separate --simulate`` or ``--teams --dynamics`` run (``make`` runs ``python -m
topocli.dynamics.warm``).

Besides saving that first run the compile (about 15 s), this keeps runs alike: a process that
compiles the kernels itself computed trajectories that differed from those of later processes,
which load the cached kernels, by up to 3e-12 (measured on fig6_17: ``plan.json`` was identical,
``trajectory.npz`` was not)."""

from __future__ import annotations

from pathlib import Path

WORLD = Path(__file__).resolve().parents[2] / "maps" / "separate" / "fig6_17.yaml"


def warm_up(t_max: float = 2.0) -> None:
    """Plan the bundled Fig. 6.17 scene and simulate ``t_max`` seconds of it (contacts and the
    LCP included), so that every kernel a simulation calls is compiled and cached."""
    from topocli.separate.models import SeparateRequest
    from topocli.separate.sim_models import SimulateOptions
    from topocli.separate.simulate import attach_simulation
    from topocli.separate.solve import solve
    from topocli.world.load import load_world

    world = load_world(WORLD)
    req = SeparateRequest(workers="serial")
    attach_simulation(world, req, solve(world, req), SimulateOptions(t_max=t_max))


if __name__ == "__main__":
    warm_up()
