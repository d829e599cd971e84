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

**Held at a bound.** After a stall the solver refreshes its Jacobian by
finite differences. If the projected Newton step of that fresh Jacobian
holds an unknown on a bound that the full step would cross, and the linear
model's best point r + J dx still leaves an equation beyond its tolerance
with its sign unchanged, the model has no root with that bound held and the
solver stops: before, it iterated on with small steps of the unknowns the
model hardly determines (the roll angle of a trimmed glide) and refreshed
again after each, until its budget or a second stall (MAX-1A, q = 75 kPa,
Mach 10, a = 1 m/s^2, half tanks, ER held at 3: 52 evaluations, the
residual in V̇ unchanged from the 16th; 21 with the rule).

**At the model's edge.** When the line search meets a trial without a
solution (x_edge) within one finite-difference step of the point it ends on
(the accepted x_k+1, or x_k when every trial failed) in every unknown, the
solver stops there if some equation cannot reach zero before the edge: the
Jacobian (Broyden's updated one after an accepted step, which holds
J_k+1 dx = dr, so that the prediction is the secant's) predicts r at x_edge,
and an equation whose residual falls in size towards x_edge but keeps its
sign, beyond its tolerance at both ends, has its root past the edge. The
secant leaves out the curvature, r'' dx^2 at x_edge, twice what the linear
model missed the last step by (|dr − J_k dx| ≈ r'' dx^2 / 2), so the
predicted value must also exceed that. (A difference step as long as the
residual's own scale defeats any such local test: with h = 0.125, a root of
exp(x) − e^0.22 exactly on an edge at 0.22 is stopped short. The trim's
steps are 1e-3 of the controls' ranges.) Without
this rule the solver creeps on towards the edge by halved steps (the trim of
an engine past its thermal-choking limit: MAX-1B, q = 90 kPa, Mach 4.5,
a = 3.5 m/s^2, 30 % fuel took 33 evaluations to say so; 15 with it), then refreshes
its Jacobian to find a non-finite column. Within one difference step of the
edge a forward difference would cross it anyway, so the rule gives up only
what that refresh would have tried. When every trial of a line search
fails and the nearest is further than a difference step away, the solver
bisects between x_k and it (evaluations that only locate the edge; no step
is taken) until they are one step apart, if that takes no more evaluations
than the Jacobian refresh and one more line search it saves (n + 5 for n
unknowns and four halvings), and applies the same test from the
last point with a solution, which must also keep the blocked equation's sign
and not be further from zero than x_k. Where the test does not stop it, it
goes on as without the rule (a refresh of its Jacobian), the bisection's
evaluations spent. (Halving on past the usual four instead, and taking the
first trial with a solution as the step, saved five evaluations on one
MAX-1B trim and cost five on one MAX-1A trim.)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["EDGE_REASON", "BroydenResult", "broyden_solve"]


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


def _blocked_before_edge(r: np.ndarray, change: np.ndarray, distance: np.ndarray,
                         difference_step: np.ndarray, miss: np.ndarray) -> np.ndarray:
    """Which equations have their root past a failed trial one difference step away.

    Parameters
    ----------
    r : numpy.ndarray
        Scaled residual at the last point with a solution [-].
    change : numpy.ndarray
        The Jacobian's predicted change of r from there to the failed trial [-].
    distance : numpy.ndarray
        The failed trial minus that point (units of x).
    difference_step : numpy.ndarray
        Finite-difference steps h (units of x).
    miss : numpy.ndarray
        |dr − J dx| of the last step taken [-]: how far the linear model missed it.

    Returns
    -------
    numpy.ndarray of bool
        Per equation; all False unless |distance_j| <= h_j for every unknown. True
        where the residual falls in size towards the failed trial but keeps its
        sign there, beyond its tolerance and beyond twice the last miss (a
        second-order Taylor term the secant leaves out) (module docstring, "At
        the model's edge").
    """
    if not np.all(np.abs(distance) <= np.abs(difference_step)):
        return np.zeros(r.size, dtype=bool)
    edge = r + change
    return ((np.sign(edge) == np.sign(r)) & (np.abs(edge) > np.maximum(1.0, 2.0 * miss))
            & (np.abs(edge) < np.abs(r)))


def _locate_edge(scaled, x: np.ndarray, edge: np.ndarray, difference_step: np.ndarray,
                 budget: int) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Bisect from x (a solution) towards ``edge`` (none) until they are a step apart.

    Returns (the last point with a solution, its scaled residual, the nearest point
    without one), or None when ``budget`` evaluations do not suffice.
    """
    low, high, r_low = x, edge, None
    while not np.all(np.abs(high - low) <= np.abs(difference_step)):
        if budget <= 0:
            return None
        budget -= 1
        middle = 0.5 * (low + high)
        r_middle = scaled(middle)
        if np.all(np.isfinite(r_middle)):
            low, r_low = middle, r_middle
        else:
            high = middle
    return low, r_low, high


#: Why :func:`broyden_solve` stopped at the model's edge (module docstring).
EDGE_REASON = ("at the model's edge: no solution of the model within one difference step, "
               "and an equation that cannot reach zero before it")


def _held_short(jac, r, full, wanted, x, lower, upper) -> bool:
    """Whether the projected Newton step, held at a bound, leaves an equation short.

    True when an unknown the full Newton step would take past a bound
    (``wanted``) is held on it by the projected step ``full``, and some
    equation's predicted residual r + J full keeps its sign beyond its
    tolerance (module docstring, "Held at a bound").
    """
    target = x + full
    held = (((target <= lower) & (wanted < lower)) | ((target >= upper) & (wanted > upper)))
    if not np.any(held):
        return False
    predicted = r + jac @ full
    return bool(np.any((np.sign(predicted) == np.sign(r)) & (np.abs(predicted) > 1.0)))


#: Why :func:`broyden_solve` stopped at a bound (module docstring).
_BOUND = ("held at a bound: after a stall, the refreshed Jacobian's step holds an unknown "
          "at its bound and leaves an equation short")

#: Sufficient-decrease constant of the Armijo condition (Dennis & Schnabel, Alg. A6.3.1).
ARMIJO = 1e-4


def broyden_solve(fun: Callable[[np.ndarray], np.ndarray], x0, *, tolerance, step, lower,
                  upper, max_evaluations: int = 60, max_halvings: int = 4,
                  stop_at_edge: bool = True, stop_at_bound: bool = True) -> BroydenResult:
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
    stop_at_edge : bool
        Stop where an equation cannot reach zero before the model's edge
        (module docstring, "At the model's edge"); False creeps on to it.
    stop_at_bound : bool
        Stop after a stall where the refreshed Jacobian's step holds an unknown at
        a bound and still leaves an equation short (module docstring, "Held at a
        bound"); False iterates on.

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
    miss = np.zeros(r.size)  # |dr − J dx| of the last step taken
    while True:
        if _norm(r) <= 1.0:
            return done(x, r, True, "converged")
        if count >= max_evaluations:
            return done(x, r, False, f"no convergence within {max_evaluations} evaluations")
        if not np.all(np.isfinite(jac)):
            return done(x, r, False, "non-finite Jacobian (the model fails near this point)")
        full = _projected_newton_step(jac, r, x, lower, upper)
        wanted = x + _newton_step(jac, r)
        if stop_at_bound and refreshed and _held_short(jac, r, full, wanted, x, lower, upper):
            return done(x, r, False, _BOUND, wanted, jac)
        accepted, t, edge = False, 1.0, None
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
            # the last trial so far had no solution of the model: an edge beyond the next
            edge = None if np.all(np.isfinite(r_new)) else x + dx
            t *= 0.5
            if count >= max_evaluations:
                break
        if not accepted:
            if stop_at_edge and edge is not None and _norm(r) > 1.0:
                # no more evaluations than the refresh and one more line search would take
                located = _locate_edge(scaled, x, edge, h,
                                       min(x.size + max_halvings + 1, max_evaluations - count))
                if located is not None:
                    low, r_low, high = located
                    r_low = r if r_low is None else r_low
                    blocked = _blocked_before_edge(r_low, jac @ (high - low), high - low, h,
                                                   miss)
                    # and on the way there from x: the same sign, no larger
                    blocked &= (np.sign(r_low) == np.sign(r)) & (np.abs(r_low) <= np.abs(r))
                    if np.any(blocked):
                        return done(x, r, False, EDGE_REASON, wanted, jac)
            if refreshed or count + x.size > max_evaluations:
                return done(x, r, False, "stalled: no step reduces the residual", wanted,
                            jac)
            jac, refreshed = jacobian(x, r), True
            continue
        dr = r_new - r
        miss = np.abs(dr - jac @ dx)
        jac = jac + np.outer(dr - jac @ dx, dx) / float(dx @ dx)
        x, r = x + dx, r_new
        refreshed = False
        if (stop_at_edge and edge is not None and _norm(r) > 1.0
                and np.any(_blocked_before_edge(r, jac @ (edge - x), edge - x, h, miss))):
            return done(x, r, False, EDGE_REASON, wanted, jac)
