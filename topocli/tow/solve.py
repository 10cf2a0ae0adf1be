"""The library entry point of `tow ground` and `tow aerial`: ``solve(scene, request) -> Result``."""

from __future__ import annotations

from collections.abc import Callable

from topocli.errors import InputError
from topocli.tow.aerial_model import AerialRequest, AerialScene
from topocli.tow.aerial_result import AerialResult
from topocli.tow.aerial_solve import solve_aerial
from topocli.tow.ground_model import Goal, GroundRequest, GroundScene
from topocli.tow.ground_result import GroundResult
from topocli.tow.planning import plan_to_goal, simulate_checked
from topocli.tow.simulate import StepBudget


def solve_ground(scene: GroundScene, request: GroundRequest | None = None,
                 progress: Callable[[int], None] | None = None) -> GroundResult:
    """Simulate the scene's robot motion, or plan towing to a goal pose (request or scene).

    Parameters
    ----------
    scene
        The ground-towing scene.
    request
        Overrides of the scene's goal, tolerance, time step and step budget.
    progress
        Called with the number of time steps simulated so far.

    Returns
    -------
    GroundResult

    Raises
    ------
    InputError
        A tolerance without a goal, no motion and no goal, a goal pose inside an obstacle, ...
    """
    req = request or GroundRequest()
    sim = scene.simulation
    if req.dt is not None or req.max_steps is not None:
        sim = sim.model_copy(update={k: v for k, v in (("dt", req.dt), ("max_steps", req.max_steps))
                                     if v is not None})
        scene = scene.model_copy(update={"simulation": sim})
    goal = scene.goal
    if req.goal is not None:
        goal = Goal(pose=req.goal) if goal is None else goal.model_copy(update={"pose": req.goal})
    if req.tolerance is not None:
        if goal is None:
            raise InputError("--tolerance needs a goal", field="--tolerance", hint="add --goal X,Y,THETA")
        goal = goal.model_copy(update={"tolerance_xy": req.tolerance})
    budget = StepBudget(sim.max_steps, progress)
    if goal is not None:
        return plan_to_goal(scene, goal, budget=budget)
    if not any(r.motion for r in scene.robots):
        raise InputError("no robot has a motion and no goal is given", field="robots.0.motion",
                         hint="add motion primitives or pass --goal X,Y,THETA")
    return simulate_checked(scene, budget)


def solve(scene: GroundScene | AerialScene, request: GroundRequest | AerialRequest | None = None,
          progress: Callable[[int], None] | None = None) -> GroundResult | AerialResult:
    """`tow ground` for a :class:`GroundScene`, `tow aerial` for an :class:`AerialScene`."""
    if isinstance(scene, AerialScene):
        return solve_aerial(scene, seed=(request.seed if isinstance(request, AerialRequest) else 0))
    return solve_ground(scene, request if isinstance(request, GroundRequest) else None, progress)
