"""Direct optimisation of a_1..a_n (paper §III.D): SLSQP from many starts, exact gradients.

    minimise    m_f(a) = u_n(a)                       (Eq. 15, fuel following the mass)
    subject to  a_min <= a_i,   a_i <= a_max(M_i, f_i(a), q)

The objective gradient ∂u_n/∂a_j and the constraint Jacobian
∂a_max/∂f_i · ∂f_i/∂a_j − δ_ij come from the forward sensitivities of the
fuel recursion (:meth:`Problem.sensitivity`, using the model's
``fuel_mass_flow_gradient``); only ∂a_max/∂f, which the FuelFlowModel
protocol does not provide, is a central difference. Every SLSQP result is
projected onto the envelope by a march (a_i clipped to
[a_min, a_max(M_i, f_i)]), so the schedule returned is feasible at every node.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._optimize_problem import Problem
from hyperascent.trajectory._optimize_turns import TurningProblem

__all__ = ["best_of_starts", "direct_schedule", "fuel_scale", "start_schedules"]


class _Evaluations:
    """Fuel profile and sensitivities of the last schedule, shared by objective and constraints."""

    def __init__(self, problem: Problem):
        self.problem = problem
        self.key: bytes | None = None

    def at(self, a: np.ndarray):
        if a.tobytes() != self.key:
            profile = self.problem.fuel_profile(a)
            self.profile, self.sens = profile, self.problem.sensitivity(a, profile)
            self.key = a.tobytes()
        return self.profile, self.sens


def fuel_scale(problem, starts: list[np.ndarray]) -> float:
    """Return the fuel of the first start the model can price: the objective's scale [kg].

    A start that burns the tanks past the model's fuel fractions (or otherwise asks the
    model for a point it refuses) is skipped here as it is in the solves.

    Parameters
    ----------
    problem : Problem or TurningProblem
        The model on the nodes (its ``fuel_profile``).
    starts : list of numpy.ndarray
        Starting schedules [m/s^2].

    Raises
    ------
    ConvergenceError
        If the model can price none of them.
    """
    failure = None
    for start in starts:
        try:
            return max(float(problem.fuel_profile(start).burnt[-1]), 1e-12)
        except (ConvergenceError, InputError) as error:
            failure = error
    raise ConvergenceError(f"every start failed (last: {failure})")


def start_schedules(problem: Problem, envelope: np.ndarray, count: int, seed: int,
                    given: list[np.ndarray]) -> list[np.ndarray]:
    """``count`` starting schedules: the ``given`` ones, scaled envelopes, then random ones.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    envelope : numpy.ndarray
        a_max at each node with the starting fuel on board [m/s^2].
    count : int
        Number of starts [-].
    seed : int
        Seed of the random starts.
    given : list of numpy.ndarray
        Schedules to start from first [m/s^2].

    Returns
    -------
    list of numpy.ndarray
        Schedules within [a_min, envelope] [m/s^2].
    """
    low = problem.min_acceleration
    starts = [np.clip(g, low, envelope) for g in given]
    for scale in (0.85, 0.6, 0.4):
        starts.append(low + scale * (envelope - low))
    rng = np.random.default_rng(seed)
    while len(starts) < count:
        level = rng.uniform(0.3, 1.0) + 0.2 * np.cumsum(rng.normal(0.0, 0.3, envelope.size)) \
            / np.sqrt(envelope.size)
        starts.append(low + np.clip(level, 0.05, 1.0) * (envelope - low))
    return starts[:count]


def direct_schedule(problem: Problem | TurningProblem, starts: list[np.ndarray],
                    max_iterations: int = 200) -> tuple[np.ndarray, bool, str]:
    """Return the best SLSQP optimum over ``starts``, projected onto the envelope.

    Parameters
    ----------
    problem : Problem or TurningProblem
        The model on the nodes (a ``TurningProblem``: each node priced on its own turn).
    starts : list of numpy.ndarray
        Starting schedules [m/s^2].
    max_iterations : int
        SLSQP iterations per start.

    Returns
    -------
    acceleration : numpy.ndarray
        The best schedule found [m/s^2].
    converged : bool
        Whether SLSQP reported success for it, or for another start within 1e-8
        relative of its fuel (a start that stops on "positive directional derivative"
        at the same optimum has found it too).
    message : str
        Starts, successes and the spread of the optimum among converged starts.
    """
    n = problem.path.size
    bounds = list(zip(*problem.acceleration_bounds(),
                      strict=True))
    cache = _Evaluations(problem)
    scale = fuel_scale(problem, starts) / n

    def fuel(a):
        return cache.at(a)[0].burnt[-1] / scale

    def fuel_gradient(a):
        return cache.at(a)[1][-1] / scale

    def margin(a):
        return problem.inequalities(a, cache.at(a)[0])

    def margin_jacobian(a):
        return problem.inequality_jacobian(a, *cache.at(a))

    results, failure = [], None
    for start in starts:
        try:
            found = minimize(fuel, start, jac=fuel_gradient, method="SLSQP", bounds=bounds,
                             constraints=[{"type": "ineq", "fun": margin,
                                           "jac": margin_jacobian}],
                             options={"maxiter": max_iterations, "ftol": 1e-12})
            projected = problem.project(found.x)
            used = float(problem.fuel_profile(projected).burnt[-1])
        except (ConvergenceError, InputError) as error:  # e.g. a query the model refuses
            failure = error
            continue
        results.append((used, bool(found.success), projected, int(found.nit)))
    return best_of_starts("SLSQP", len(starts), results, failure)


def best_of_starts(solver: str, count: int, results: list[tuple], failure
                   ) -> tuple[np.ndarray, bool, str]:
    """Pick the least fuel among the projected optima of several starts and describe them.

    Parameters
    ----------
    solver : str
        The solver's name for the message.
    count : int
        Number of starts tried.
    results : list of tuple
        (fuel [kg], solver success, projected schedule [m/s^2], iterations) per start
        that gave a schedule.
    failure : Exception or None
        The last error of a start that did not.

    Returns
    -------
    acceleration, converged, message
        As :func:`direct_schedule`.

    Raises
    ------
    ConvergenceError
        If no start gave a schedule.
    """
    if not results:
        raise ConvergenceError(f"every {solver} start failed (last: {failure})")
    results = sorted(results, key=lambda r: r[0])
    best = results[0]
    good = [r[0] for r in results if r[1]]
    converged = bool(best[1] or any(used <= best[0] * (1 + 1e-8) for used in good))
    spread = (max(good) - min(good)) if good else float("nan")
    message = (f"{solver} from {count} starts: {len(good)} converged, best "
               f"{best[0]:.10g} kg after {best[3]} iterations; spread of the converged optima "
               f"{spread:.3g} kg")
    return best[2], converged, message
