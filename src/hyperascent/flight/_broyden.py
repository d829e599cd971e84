"""Broyden's method started from a finite-difference Jacobian, with bounds and damping.

The trim of the paper (§III.B, Eqs. 6-8) solves r(v) = 0 for six unknowns by
Broyden's ("good") method (Broyden, Math. Comp. 19, 1965; Dennis & Schnabel,
*Numerical Methods for Unconstrained Optimization and Nonlinear Equations*,
1983, §8.1): J_0 from forward differences, then

    dv = -J_k^-1 r_k,   J_k+1 = J_k + (dr - J_k dv) dv^T / (dv^T dv).

SciPy's ``broyden1`` starts from a scaled identity and has no bounds, hence
this small solver. Safeguards, in order: each step is cut back to the bounds
(and by halves when the residual does not fall enough: a backtracking line
search on f = ||r||^2 / 2 with the Armijo condition f(x + t dx) <= f(x) +
1e-4 t grad f . dx, grad f = J^T r, Dennis & Schnabel §6.3 and Alg. A6.3.1),
a non-finite residual (an infeasible point, say an unstarted engine) halves
the step, and a stalled iteration refreshes the Jacobian by finite
differences once before giving up. Convergence is tested on the largest
scaled residual, max |r_i| <= 1.

The merit function is the sum of squares, not the largest residual: the
Newton direction is a descent direction of f (grad f . dx = -||r||^2 for the
full step), while the largest residual can grow along it when the model is
inexact. Trim residuals have kinks (a wave meeting the cowl trailing edge
changes the slope of the nozzle's pitching moment against ER by 30 % on
MAX-1A at Mach 12); with the largest residual as the merit, every step across
such a kink was refused and the trim stalled.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["BroydenResult", "broyden_solve"]


@dataclass(frozen=True)
class BroydenResult:
    """Outcome of :func:`broyden_solve`.

    Attributes
    ----------
    x : numpy.ndarray
        Last accepted point.
    residual : numpy.ndarray
        Scaled residual r(x) / tolerance there (converged when max |.| <= 1).
    converged : bool
    evaluations : int
        Calls of the residual function.
    reason : str
        Why it stopped.
    at_bound : numpy.ndarray of bool
        Unknowns sitting on a bound at the end.
    wanted : numpy.ndarray
        Where the last full (unbounded) Newton step pointed: beyond a bound,
        it says which limit keeps the solver from a root and by how much.
    jacobian : numpy.ndarray or None
        The last Jacobian of the scaled residual (d r_i / d x_j, r scaled by
        the tolerance), when the solver stalled; None otherwise.
    """

    x: np.ndarray
    residual: np.ndarray
    converged: bool
    evaluations: int
    reason: str
    at_bound: np.ndarray
    wanted: np.ndarray
    jacobian: np.ndarray | None = None


def _newton_step(jac: np.ndarray, r: np.ndarray) -> np.ndarray:
    try:
        return -np.linalg.solve(jac, r)
    except np.linalg.LinAlgError:
        return -np.linalg.lstsq(jac, r, rcond=None)[0]


def _projected_newton_step(jac, r, x, lower, upper) -> np.ndarray:
    """Newton step that holds the unknowns it would push past a bound at that bound.

    The unknowns whose full step leaves the box are fixed on the bound they
    cross, and the others solve the remaining linear system in the least-
    squares sense (the active-set idea of bound-constrained Newton methods,
    Kelley, *Iterative Methods for Optimization*, 1999, §5.5); repeated until
    the step stays inside.
    """
    free = np.ones(x.size, dtype=bool)
    dx = _newton_step(jac, r)
    for _ in range(x.size):
        target = x + dx
        out = free & ((target < lower) | (target > upper))
        if not out.any():
            break
        free &= ~out
        dx = np.where(free, dx, np.clip(target, lower, upper) - x)
        if not free.any():
            break
        rhs = -(r + jac[:, ~free] @ dx[~free])
        dx[free] = np.linalg.lstsq(jac[:, free], rhs, rcond=None)[0]
    return np.clip(x + dx, lower, upper) - x


def _norm(r: np.ndarray) -> float:
    return float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else np.inf


def _merit(r: np.ndarray) -> float:
    """Merit f = ||r||^2 / 2 of the scaled residual (inf where it is not finite) [-]."""
    return 0.5 * float(r @ r) if np.all(np.isfinite(r)) else np.inf


#: Sufficient-decrease constant of the Armijo condition (Dennis & Schnabel, Alg. A6.3.1).
ARMIJO = 1e-4


def broyden_solve(fun: Callable[[np.ndarray], np.ndarray], x0, *, tolerance, step, lower,
                  upper, max_evaluations: int = 60, max_halvings: int = 4) -> BroydenResult:
    """Solve fun(x) = 0 within max |fun_i(x)| / tolerance_i <= 1.

    Parameters
    ----------
    fun : callable
        x -> residual vector (same length as x); may return non-finite values
        where the model has no solution.
    x0 : array_like
        Starting point (clipped to the bounds).
    tolerance : array_like
        Per-equation tolerance (residual units); also the scaling of the equations.
    step : array_like
        Forward-difference steps of the unknowns (units of x).
    lower, upper : array_like
        Bounds of the unknowns.
    max_evaluations : int
        Budget of residual evaluations.
    max_halvings : int
        Step halvings per iteration in the backtracking line search.

    Returns
    -------
    BroydenResult
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    tol, h = np.asarray(tolerance, float), np.asarray(step, float)
    x = np.clip(np.asarray(x0, float), lower, upper)
    count = 0

    def scaled(point):
        nonlocal count
        count += 1
        return np.asarray(fun(point), float) / tol

    def done(xk, rk, ok, why, wanted=None, jac=None):
        bound = (xk <= lower) | (xk >= upper)
        wanted = xk if wanted is None else wanted
        return BroydenResult(xk, rk, ok, count, why, bound, wanted, jac)

    r = scaled(x)
    if not np.all(np.isfinite(r)):
        return done(x, r, False, "no solution of the model at the starting point")

    def jacobian(xk, rk):
        jac = np.empty((rk.size, xk.size))
        for i in range(xk.size):
            hi = h[i] if xk[i] + h[i] <= upper[i] else -h[i]
            xp = xk.copy()
            xp[i] += hi
            rp = scaled(xp)
            if not np.all(np.isfinite(rp)):
                hi, xp = -hi, xk.copy()
                xp[i] += hi
                rp = scaled(xp)
            jac[:, i] = (rp - rk) / hi
        return jac

    jac = jacobian(x, r)
    refreshed = False
    while True:
        if _norm(r) <= 1.0:
            return done(x, r, True, "converged")
        if count >= max_evaluations:
            return done(x, r, False, f"no convergence within {max_evaluations} evaluations")
        if not np.all(np.isfinite(jac)):
            return done(x, r, False, "non-finite Jacobian (the model fails near this point)")
        full = _projected_newton_step(jac, r, x, lower, upper)
        wanted = x + _newton_step(jac, r)
        accepted, t = False, 1.0
        f0 = _merit(r)
        slope = float(r @ (jac @ full))  # grad f . dx of the model, < 0 for a descent step
        sufficient = ARMIJO * slope if slope < 0.0 else 0.0
        for _ in range(max_halvings + 1):
            dx = t * full
            if not np.any(dx):
                break
            r_new = scaled(x + dx)
            if _merit(r_new) < f0 + t * sufficient:
                accepted = True
                break
            t *= 0.5
            if count >= max_evaluations:
                break
        if not accepted:
            if refreshed or count + x.size > max_evaluations:
                return done(x, r, False, "stalled: no step reduces the residual", wanted,
                            jac)
            jac, refreshed = jacobian(x, r), True
            continue
        dr = r_new - r
        jac = jac + np.outer(dr - jac @ dx, dx) / float(dx @ dx)
        x, r = x + dx, r_new
        refreshed = False
