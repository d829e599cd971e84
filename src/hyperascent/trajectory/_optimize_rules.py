"""Node-by-node schedules: maximum acceleration, constant acceleration, sequential optimum.

Each rule picks a_i at node i from the fuel on board there and is marched in
speed by :meth:`hyperascent.trajectory._optimize_problem.Problem.march`.

- maximum acceleration: a_i = a_max(M_i, f_i, q);
- constant acceleration (paper Table 2, note b): a_i = min(a, a_max(M_i, f_i, q)),
  the constant value where it is achievable and the envelope below it;
- sequential (Eqs. 19–20): a_i minimises mdot_f(M_i, a, f_i) / a over
  [a_min, a_max(M_i, f_i, q)] — at an interior minimum ∂mdot_f/∂a = mdot_f / a
  (Eq. 20), otherwise the minimum sits on a bound.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from hyperascent.trajectory._optimize_problem import Problem

__all__ = ["constant_schedule", "max_acceleration_schedule", "sequential_schedule"]

#: Accelerations tried between the bounds before the 1-D refinement of the sequential rule.
_SCAN = 129


def max_acceleration_schedule(problem: Problem) -> np.ndarray:
    """Ride the envelope: a_i = a_max(M_i, f_i, q), f_i the fuel on board at node i.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.

    Returns
    -------
    numpy.ndarray
        a_i at each node [m/s^2].
    """
    return problem.follow_envelope(np.inf)


def constant_schedule(problem: Problem, acceleration: float) -> np.ndarray:
    """Fly a constant acceleration, lowered to the envelope where it is not achievable.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    acceleration : float
        The constant acceleration [m/s^2], > 0.

    Returns
    -------
    numpy.ndarray
        a_i = min(acceleration, a_max(M_i, f_i, q)) [m/s^2] (paper Table 2, note b).
    """
    return problem.follow_envelope(acceleration)


def best_ratio(problem: Problem, node: int, fraction: float) -> float:
    """Find the acceleration minimising mdot_f / a at one node within the envelope [m/s^2].

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    node : int
        Node index i.
    fraction : float
        Fuel on board at the node [-].

    Returns
    -------
    float
        argmin over a in [a_min, a_max] of mdot_f(M_i, a, f, q) / a (Eq. 20 at
        an interior minimum): a scan of 129 values, then a bounded Brent
        refinement between the neighbours of the best one.
    """
    low, top = problem.min_acceleration, problem.checked_envelope(node, fraction)
    if top <= low:
        return low
    grid = np.linspace(low, top, _SCAN)
    ratio = problem.flow(node, grid, fraction) / grid
    k = int(np.nanargmin(ratio))
    left, right = grid[max(k - 1, 0)], grid[min(k + 1, _SCAN - 1)]
    found = minimize_scalar(lambda a: float(problem.flow(node, a, fraction)) / a,
                            bounds=(left, right), method="bounded",
                            options={"xatol": 1e-10 * top})
    if found.success and found.fun <= ratio[k]:
        return float(found.x)
    return float(grid[k])


def sequential_schedule(problem: Problem) -> np.ndarray:
    """Return the sequential optimum of Eqs. (19)–(20), marched with the fuel on board.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.

    Returns
    -------
    numpy.ndarray
        a_i = argmin over [a_min, a_max(M_i, f_i, q)] of mdot_f(M_i, a, f_i, q) / a
        at each node [m/s^2] (:func:`best_ratio`).
    """
    return problem.march(lambda i, f: best_ratio(problem, i, f))
