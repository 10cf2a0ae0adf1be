"""Time allocation (eq. 3.3.2): the segment durations of a fixed-corridor QP.

With ``t_f`` fixed, the durations are first set from the guide (:func:`initial_durations`: the
rest-to-rest minimum-effort timing of a point moving along the guide's arc length), then
improved by Newton's method (guided; homotopy: L-BFGS, see :func:`refine_durations_lbfgs`) on
the QP's optimal cost ``J*(T)`` restricted to ``sum T = t_f``,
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


#: Largest relative change of a duration in one step (see :func:`_newton_step`).
MAX_STEP = 0.5


@dataclass
class TimingResult:
    """The best solution found and the anytime history ``[(evaluation, cost), ...]``."""

    best: QPSolution
    history: list[tuple[int, float]] = field(default_factory=list)
    iterations: int = 0
    qp_solves: int = 0
    converged: bool = False


@dataclass
class LbfgsMemory:
    """L-BFGS correction pairs and the last accepted step length, carried between calls."""

    S: list[np.ndarray] = field(default_factory=list)
    Y: list[np.ndarray] = field(default_factory=list)
    step: float | None = None


@dataclass
class LbfgsResult(TimingResult):
    """:class:`TimingResult` plus the L-BFGS memory that continues it."""

    memory: LbfgsMemory | None = None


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
                     first: QPSolution | None = None, evals0: int = 0, max_step: float = MAX_STEP) -> TimingResult:
    """Improve the durations of a fixed-corridor QP by Newton's method on ``sum T = t_f``.

    The Newton step solves ``min g'd + d'Hd/2`` over ``sum d = 0`` (see :func:`_newton_step`),
    then an Armijo backtracking line search along its projection onto ``{sum T = t_f, T >= tmin}``. Written here rather than with ``scipy.optimize``: the evaluation budget must be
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
        A step changes a duration by at most this fraction of it (trust region).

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
    while res.qp_solves < max_evals:
        sol = res.best
        f = sol.cost
        d = _newton_step(sol.gradient, sol.hessian, T, tmin, max_step)
        if not float(sol.gradient @ d) < -2 * rel_tol * abs(f):
            res.converged = True
            break
        t = 1.0
        accepted = False
        while res.qp_solves < max_evals and t > 1e-6:
            Tt = project_durations(T + t * d, tf, tmin)
            trial = solve(Tt, gradient=True, hessian=True)
            res.qp_solves += 1
            if trial.status == "optimal" and trial.gradient is not None and \
                    trial.cost <= f + 1e-4 * float(sol.gradient @ (Tt - T)):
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


def project_durations(T: np.ndarray, tf: float, tmin: float) -> np.ndarray:
    """The closest durations to ``T`` with ``sum = tf`` and each ``>= tmin`` (Euclidean projection
    onto a shifted simplex, by sorting)."""
    y = np.asarray(T, float) - tmin
    z = tf - len(y) * tmin
    u = np.sort(y)[::-1]
    css = np.cumsum(u) - z
    k = np.arange(1, len(y) + 1)
    rho = int(np.flatnonzero(u - css / k > 0)[-1])
    return np.maximum(y - css[rho] / (rho + 1), 0.0) + tmin


def _newton_step(g: np.ndarray, H: np.ndarray | None, T: np.ndarray, tmin: float, max_step: float) -> np.ndarray:
    """The (modified) projected Newton step on ``sum d = 0``; steepest descent without a Hessian.

    Durations at their lower bound that the step would shorten are held fixed and the step is
    recomputed for the others (Bertsekas' projected Newton); the Hessian's eigenvalues on the
    subspace are floored at a small positive value (so a non-convex spot still gives a descent
    step); the step then changes no duration by more than ``max_step`` of it (a trust region:
    the model is only good while the active set of the QP stays the same).
    """
    n = len(T)
    fixed = np.zeros(n, dtype=bool)
    d = np.zeros(n)
    at_bound = T <= tmin * (1 + 1e-6)
    for _ in range(n):
        free = ~fixed
        k = int(free.sum())
        d = np.zeros(n)
        if k < 2:
            return d
        Z = np.linalg.svd(np.eye(k) - 1.0 / k)[0][:, : k - 1]  # orthonormal basis of sum = 0
        gz = Z.T @ g[free]
        if H is not None and np.all(np.isfinite(H)):
            w, U = np.linalg.eigh(Z.T @ H[np.ix_(free, free)] @ Z)
            floor = 1e-8 * max(float(np.abs(w).max()), 1e-300)
            w = np.where(w > floor, w, np.maximum(np.abs(w), floor))  # keep the step a descent one
            d[free] = -(Z @ (U @ ((U.T @ gz) / w)))
        else:
            d[free] = -(Z @ gz)
        newly = free & at_bound & (d < 0)
        if not newly.any():
            break
        fixed |= newly
    return d * min(1.0, max_step / max(float(np.max(np.abs(d) / T)), 1e-300))


def refine_durations_lbfgs(solve: Callable[..., QPSolution], durations0: np.ndarray, tf: float,
                           max_evals: int, min_fraction: float = 0.02, rel_tol: float = 1e-7,
                           first: QPSolution | None = None, evals0: int = 0, max_step: float = 0.3,
                           memory: int = 6, state: LbfgsMemory | None = None) -> "LbfgsResult":
    """Improve the durations of a fixed-corridor QP by L-BFGS in softmax coordinates (gradient only).

    The homotopy method's refinement: its cell corridors have degenerate active sets (a junction
    on the face two cells share) where the Hessian is not defined, and its optima put some
    durations at their lower bound, which the softmax coordinates approach smoothly; there the
    Newton refinement (:func:`refine_durations`) was measured worse at the same budget.

    ``T = tmin + (t_f - N tmin) softmax(z)``, the exact gradient dJ*/dT mapped to z, an Armijo
    backtracking line search. Written here rather than with ``scipy.optimize.minimize``: the
    evaluation budget must be exact (each evaluation is a QP) and importing scipy.optimize
    costs more than the whole descent.

    Parameters
    ----------
    solve, durations0, tf, max_evals, min_fraction, evals0
        As for :func:`refine_durations` (``solve`` is called with ``gradient=True`` only).
    rel_tol
        Stop when an accepted step improves the cost by less than this fraction.
    first
        The solution at ``durations0`` with its gradient, when the caller has it already.
    max_step
        Largest change of a log-duration in a first (steepest-descent) step.
    memory
        Number of L-BFGS correction pairs kept.
    state
        The memory of an earlier call on the same (or a re-grown) corridor, to continue from.

    Returns
    -------
    LbfgsResult
        As :func:`refine_durations`'s result; ``memory`` continues it.
    """
    T = np.asarray(durations0, dtype=float) * (tf / float(np.sum(durations0)))
    res = LbfgsResult(best=first if first is not None else solve(T, gradient=True))
    if first is None:
        res.qp_solves = 1
    if res.best.status != "optimal" or res.best.gradient is None:
        return res
    res.history.append((evals0 + res.qp_solves, res.best.cost))
    n = len(T)
    tmin = min_fraction * tf / n
    if n < 2 or res.qp_solves >= max_evals or not np.all(T > tmin):
        return res
    span = tf - n * tmin
    z = np.log(np.maximum(T - tmin, 1e-12 * tf) / span)

    def durations(zz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        e = np.exp(zz - zz.max())
        sig = e / e.sum()
        return tmin + span * sig, sig

    def grad_z(sol: QPSolution, sig: np.ndarray) -> np.ndarray:
        g = sol.gradient
        return span * sig * (g - float(sig @ g))

    g = grad_z(res.best, durations(z)[1])
    f = res.best.cost
    mem = state if state is not None else LbfgsMemory()
    res.memory = mem
    S, Y = mem.S, mem.Y
    while res.qp_solves < max_evals:
        d = -_two_loop(g, S, Y)
        if float(d @ g) >= 0:  # not a descent direction: restart from steepest descent
            S.clear()
            Y.clear()
            d = -g
        if not S:  # first step (or restart): move the log-durations by at most max_step
            d *= min(max_step, mem.step or max_step) / max(float(np.abs(d).max()), 1e-300)
        t = 1.0
        accepted = False
        while res.qp_solves < max_evals and t > 1e-4:
            zt = z + t * d
            Tt, sig = durations(zt)
            sol = solve(Tt, gradient=True)
            res.qp_solves += 1
            if sol.status == "optimal" and sol.gradient is not None and sol.cost <= f + 1e-4 * t * float(d @ g):
                accepted = True
                break
            t *= 0.3
        if not accepted:
            res.converged = t <= 1e-4
            break
        gt = grad_z(sol, sig)
        s_k, y_k = zt - z, gt - g
        if float(s_k @ y_k) > 1e-12 * float(np.linalg.norm(s_k) * np.linalg.norm(y_k)):
            S.append(s_k)
            Y.append(y_k)
            if len(S) > memory:
                S.pop(0)
                Y.pop(0)
        mem.step = float(np.abs(s_k).max())
        rel = (f - sol.cost) / max(abs(f), 1e-300)
        z, g, f = zt, gt, sol.cost
        res.best = sol
        res.history.append((evals0 + res.qp_solves, sol.cost))
        res.iterations += 1
        if rel < rel_tol:
            res.converged = True
            break
    return res


def _two_loop(g: np.ndarray, S: list[np.ndarray], Y: list[np.ndarray]) -> np.ndarray:
    """The L-BFGS product ``H g`` (two-loop recursion, initial scaling s'y / y'y)."""
    q = g.copy()
    alphas = []
    for s, y in zip(reversed(S), reversed(Y)):
        a = float(s @ q) / float(y @ s)
        alphas.append(a)
        q -= a * y
    if S:
        q *= float(S[-1] @ Y[-1]) / float(Y[-1] @ Y[-1])
    for (s, y), a in zip(zip(S, Y), reversed(alphas)):
        b = float(y @ q) / float(y @ s)
        q += (a - b) * s
    return q
