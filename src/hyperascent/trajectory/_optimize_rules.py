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

from hyperascent.errors import ConvergenceError, InputError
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


def _golden_minimum(function, left: np.ndarray, right: np.ndarray, tolerance: np.ndarray
                    ) -> np.ndarray:
    """Golden-section search of a unimodal function on [left, right], all nodes at once.

    ``function`` maps x (n,) to values (n,); each interval shrinks by the
    golden ratio 0.618 per step until it is narrower than ``tolerance`` (n,)
    (Kiefer, Proc. AMS 4(3), 1953). Returns the midpoint of the final interval.
    """
    ratio = 0.5 * (np.sqrt(5.0) - 1.0)
    left, right = left.copy(), right.copy()
    inner_left = right - ratio * (right - left)
    inner_right = left + ratio * (right - left)
    value_left, value_right = function(inner_left), function(inner_right)
    for _ in range(200):
        if np.all(right - left <= tolerance):
            break
        keep_left = value_left <= value_right  # the minimum lies in [left, inner_right]
        right = np.where(keep_left, inner_right, right)
        left = np.where(keep_left, left, inner_left)
        new_left = right - ratio * (right - left)
        new_right = left + ratio * (right - left)
        probe = np.where(keep_left, new_left, new_right)
        value = function(probe)
        inner_left, inner_right = (np.where(keep_left, new_left, inner_right),
                                   np.where(keep_left, inner_left, new_right))
        value_left, value_right = (np.where(keep_left, value, value_right),
                                   np.where(keep_left, value_left, value))
    return 0.5 * (left + right)


def best_ratios(problem: Problem, fraction: np.ndarray) -> np.ndarray | None:
    """:func:`best_ratio` at every node at once, or None where some node cannot trim.

    The same scan of 129 values per node, then a golden-section refinement
    (to 1e-10 of the envelope) between the neighbours of the best one,
    instead of Brent's method node by node.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    fraction : numpy.ndarray
        Fuel on board at each node [-].

    Returns
    -------
    numpy.ndarray or None
        argmin over [a_min, a_max(M_i, f_i)] of mdot_f / a at each node [m/s^2];
        None if the envelope is NaN or below a_min at some node.
    """
    n = problem.path.size
    nodes = np.arange(n)
    low = problem.min_acceleration
    top = problem.envelope(nodes, fraction)
    if not (np.all(np.isfinite(top)) and np.all(top >= low)):
        return None
    grid = low + (top - low)[:, None] * np.linspace(0.0, 1.0, _SCAN)[None, :]
    ratio = problem.flow(nodes[:, None], grid, fraction[:, None]) / grid
    k = np.nanargmin(ratio, axis=1)
    left = grid[nodes, np.maximum(k - 1, 0)]
    right = grid[nodes, np.minimum(k + 1, _SCAN - 1)]
    found = _golden_minimum(lambda a: problem.flow(nodes, a, fraction) / a, left, right,
                            1e-10 * top)
    better = problem.flow(nodes, found, fraction) / found <= ratio[nodes, k]
    return np.where(top <= low, low, np.where(better, found, grid[nodes, k]))


def sequential_schedule(problem: Problem, max_sweeps: int = 50) -> np.ndarray:
    """Return the sequential optimum of Eqs. (19)–(20), marched with the fuel on board.

    All nodes at once (:func:`best_ratios`), sweeping a → f(a) → a until the
    fuel burnt at every node is unchanged to the problem's tolerance; node
    after node (:func:`best_ratio` in :meth:`Problem.march`) where a node
    cannot trim with the fuel of a sweep, the fuel does not converge, or the
    sweeps do not settle.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    max_sweeps : int
        Sweeps before marching.

    Returns
    -------
    numpy.ndarray
        a_i = argmin over [a_min, a_max(M_i, f_i, q)] of mdot_f(M_i, a, f_i, q) / a
        at each node [m/s^2].
    """
    fraction = np.full(problem.path.size, problem.fuel_fraction_start)
    for _ in range(max_sweeps):
        try:
            a = best_ratios(problem, fraction)
            if a is None:
                break
            new = problem.fuel_profile(a).fraction
        except (ConvergenceError, InputError):  # the march says where and why
            break
        if np.max(np.abs(new - fraction)) * problem.capacity <= problem.tolerance:
            return a
        fraction = new
    return problem.march(lambda i, f: best_ratio(problem, i, f))
