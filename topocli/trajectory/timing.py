"""Time allocation (eq. 3.3.2): the segment durations of a fixed-corridor QP.

With ``t_f`` fixed, the durations are first set from the guide (:func:`initial_durations`: the
rest-to-rest minimum-effort timing of a point moving along the guide's arc length), then
improved by Newton's method on the QP's optimal cost ``J*(T)`` restricted to ``sum T = t_f``,
with its exact gradient (envelope theorem) and Hessian (sensitivity of the KKT system, see
``CorridorQP.solve``), as in minimum-snap time allocation: a handful of QP evaluations per
corridor instead of a derivative-free or quasi-Newton search. A budget of QP evaluations, not a
clock, bounds the descent, so the result depends only on the inputs and options. Every
improvement is recorded as (QP evaluation number, cost): the anytime curve of Fig. 3.7/3.8.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from math import comb

import numpy as np
from topocli.trajectory.qp import QPSolution


@dataclass
class TimingResult:
    """The best solution found and the anytime history ``[(evaluation, cost), ...]``."""

    best: QPSolution
    history: list[tuple[int, float]] = field(default_factory=list)
    iterations: int = 0
    qp_solves: int = 0
    converged: bool = False


def smoothstep(tau: np.ndarray, r: int) -> np.ndarray:
    """The rest-to-rest minimiser of ``int (s^(r))^2`` on [0, 1] from 0 to 1 (degree 2r - 1).

    Its first ``r - 1`` derivatives vanish at both ends: ``3 t^2 - 2 t^3`` for r = 2.
    """
    tau = np.clip(np.asarray(tau, float), 0.0, 1.0)
    n = r - 1
    out = np.zeros_like(tau)
    for k in range(n + 1):
        out += comb(n + k, k) * comb(2 * n + 1, n - k) * (-tau) ** k
    return tau ** (n + 1) * out


def initial_durations(lengths: np.ndarray, tf: float, r: int, min_fraction: float = 0.02) -> np.ndarray:
    """Durations of pieces of the given arc lengths for a point moving along them with the
    rest-to-rest minimum-effort profile (``s(t) = L smoothstep(t / t_f)``).

    Parameters
    ----------
    lengths
        Arc length of each piece (non-negative).
    tf
        Final time.
    r
        Cost order (the profile's degree is 2r - 1).
    min_fraction
        Each duration is at least this fraction of ``t_f / N_s``.

    Returns
    -------
    numpy.ndarray
        Positive durations summing to ``t_f``.
    """
    L = np.maximum(np.asarray(lengths, float), 0.0)
    n = len(L)
    if n == 0 or L.sum() <= 0:
        return np.full(n, tf / max(n, 1))
    cum = np.concatenate([[0.0], np.cumsum(L)]) / L.sum()
    grid = np.linspace(0.0, 1.0, 2001)
    t = np.interp(cum, smoothstep(grid, max(r, 1)), grid)  # inverse of a monotone profile
    T = np.maximum(np.diff(t) * tf, min_fraction * tf / n)
    return T * (tf / T.sum())


def refine_durations(solve: Callable[..., QPSolution], durations0: np.ndarray, tf: float,
                     max_evals: int, min_fraction: float = 0.02, rel_tol: float = 1e-7,
                     first: QPSolution | None = None, evals0: int = 0, max_step: float = 0.3) -> TimingResult:
    """Improve the durations of a fixed-corridor QP by Newton's method on ``sum T = t_f``.

    The Newton step solves ``min g'd + d'Hd/2`` over ``sum d = 0`` (the Hessian's eigenvalues on
    that subspace floored at a small positive value, so a non-convex spot still gives a descent
    step), shortened to keep every duration above its lower bound, then an Armijo backtracking
    line search. Written here rather than with ``scipy.optimize``: the evaluation budget must be
    exact (each evaluation is a QP) and importing scipy.optimize costs more than the descent.

    Parameters
    ----------
    solve
        Maps durations, ``gradient=True`` and ``hessian=True`` to the QP solution with ``dJ*/dT``
        and (when the solver has it) ``d2J*/dT2``; without a Hessian the step is steepest descent.
    durations0
        Initial durations (positive, summing to ``tf``).
    tf
        Final time.
    max_evals
        Budget of QP evaluations (including the initial one unless ``first`` is given).
    min_fraction
        Lower bound on each duration as a fraction of ``tf / N_s``.
    rel_tol
        Converged when the predicted decrease (half the Newton decrement) or an accepted step's
        decrease is below this fraction of the cost.
    first
        The solution at ``durations0`` with its gradient (and Hessian), when the caller has it.
    evals0
        Evaluation count at entry (the history numbers continue from it).
    max_step
        Steepest-descent steps (no Hessian) change a duration by at most this fraction.

    Returns
    -------
    TimingResult
        ``converged`` is true when the descent stopped by itself (no more progress), false when
        the budget ended it.
    """
    T = np.asarray(durations0, dtype=float) * (tf / float(np.sum(durations0)))
    res = TimingResult(best=first if first is not None and first.hessian is not None
                       else solve(T, gradient=True, hessian=True))
    if res.best is not first:
        res.qp_solves = 1
    if res.best.status != "optimal" or res.best.gradient is None:
        return res
    res.history.append((evals0 + res.qp_solves, res.best.cost))
    n = len(T)
    tmin = min_fraction * tf / n
    if n < 2:
        res.converged = True
        return res
    # orthonormal basis of {d : sum d = 0}
    Z = np.linalg.svd(np.eye(n) - 1.0 / n)[0][:, : n - 1]
    while res.qp_solves < max_evals:
        sol = res.best
        f = sol.cost
        d = _newton_step(sol.gradient, sol.hessian, Z, T, max_step)
        slope = float(sol.gradient @ d)
        if not slope < -2 * rel_tol * abs(f):
            res.converged = True
            break
        neg = d < 0
        t = min(1.0, 0.95 * float(np.min((T[neg] - tmin) / -d[neg]))) if neg.any() else 1.0
        accepted = False
        while res.qp_solves < max_evals and t > 1e-6:
            trial = solve(T + t * d, gradient=True, hessian=True)
            res.qp_solves += 1
            if trial.status == "optimal" and trial.gradient is not None and trial.cost <= f + 1e-4 * t * slope:
                accepted = True
                break
            t *= 0.3
        if not accepted:
            res.converged = t <= 1e-6
            break
        T = trial.durations
        res.best = trial
        res.history.append((evals0 + res.qp_solves, trial.cost))
        res.iterations += 1
        if (f - trial.cost) < rel_tol * abs(f):
            res.converged = True
            break
    return res


def _newton_step(g: np.ndarray, H: np.ndarray | None, Z: np.ndarray, T: np.ndarray,
                 max_step: float) -> np.ndarray:
    """The (modified) Newton step on ``sum d = 0``; steepest descent when there is no Hessian."""
    gz = Z.T @ g
    if H is not None and np.all(np.isfinite(H)):
        w, U = np.linalg.eigh(Z.T @ H @ Z)
        floor = 1e-8 * max(float(np.abs(w).max()), 1e-300)
        w = np.where(w > floor, w, np.maximum(np.abs(w), floor))  # keep the step a descent one
        return -(Z @ (U @ ((U.T @ gz) / w)))
    d = -(Z @ gz)
    return d * (max_step / max(float(np.max(np.abs(d) / T)), 1e-300))
