"""Free altitude: acceleration and dynamic pressure both chosen at every node (paper §IV.D).

The nodes are fixed Mach numbers M_i (evenly spaced; the speed V_i = M_i c(h_i)
moves with the altitude). The decision variables are a_i and q_i, with
h_i = h(q_i, M_i); the fuel is Eq. (15) over the V_i the altitudes give:

    minimise    u_n(a, q)
    subject to  a_min <= a_i <= a_max(M_i, f_i, q_i),   q_low <= q_i <= q_high,
                |a_e σ_i| <= V_e sin γ_max,  e = i−1, i  (Eq. 10, |γ| <= γ_max),
                V_i+1 > V_i,   q_1, q_n fixed or free.

σ_i = (h_i − h_i−1) / (V_i − V_i−1) is segment i's slope: |γ| is bounded on
every segment at both of its ends (which implies the bound on the reported
node γ, :func:`numpy.gradient`'s slope, a positive-weighted mean of a node's
two segments' slopes). A bound on the node slopes alone would let every other
segment be steeper (a zigzag :func:`numpy.gradient` does not see; with the
climb's gravity the descent of MAX-1B's path A flew segments at −7°
between nodes at −4°, session 20). With ``climb_gravity`` (the default of
:func:`~hyperascent.trajectory.optimize.optimize_ascent`) the flow and the
envelope are the model's at κ_i a_i, the constant-q acceleration with the same
thrust minus drag as a_i on the path's own γ
(:mod:`~hyperascent.trajectory._free_gravity`); κ_i depends on q_i−1, q_i and
q_i+1. The fuel gradient is exact (forward sensitivities of the recursion with
the ∂mdot/∂q of the model, ∂κ/∂q and dV_i/dq_i); dV/dq, dh/dq, ∂κ/∂q and
∂a_max/∂q are central differences of the atmosphere and the envelope, the γ
rows' derivatives follow from dV/dq and dh/dq
(:mod:`~hyperascent.trajectory._free_climb`).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

from hyperascent.errors import ConvergenceError
from hyperascent.trajectory._free_climb import (
    climb_jacobian,
    climb_rows,
    segment_climb_violated,
)
from hyperascent.trajectory._free_gravity import gravity_factor, level_slope
from hyperascent.trajectory._optimize_path import Path, _density_log_slope, speed_and_altitude
from hyperascent.trajectory._optimize_problem import Problem

__all__ = ["best_free_start", "best_of_starts", "finish_free_start", "free_path",
           "free_problem", "free_schedule"]

_Q_STEP = 1e-6  # relative step of the central differences in q


def free_path(mach: np.ndarray, dynamic_pressure: np.ndarray, gravity: bool = False) -> Path:
    """Nodes at given Mach numbers and dynamic pressures.

    Parameters
    ----------
    mach : numpy.ndarray
        Mach number of each node [-].
    dynamic_pressure : numpy.ndarray
        Dynamic pressure of each node [Pa].
    gravity : bool
        Also κ_i, the gravity factor of the path's own γ
        (:func:`~hyperascent.trajectory._free_gravity.gravity_factor`; needs >= 2 nodes).

    Returns
    -------
    Path
        h_i = h(q_i, M_i), V_i = M_i c(h_i) and d ln ρ/dh at each node (and κ_i).
    """
    mach = np.asarray(mach, dtype=float)
    q = np.asarray(dynamic_pressure, dtype=float)
    speed, altitude = speed_and_altitude(q, mach)
    factor = (gravity_factor(speed, altitude, level_slope(mach, q, speed, altitude))
              if gravity and mach.size >= 2 else None)
    return Path(mach=mach, speed=speed, altitude=altitude, dynamic_pressure=q,
                density_log_slope=_density_log_slope(altitude), acceleration_factor=factor)



def free_problem(base: Problem, dynamic_pressure: np.ndarray) -> Problem:
    """Return ``base`` (model, Mach nodes, starting fuel, a_min, gravity) on the path of q [Pa]."""
    return Problem(base.model, free_path(base.path.mach, dynamic_pressure, base.climb_gravity),
                   base.fuel_fraction_start, base.min_acceleration, base.tolerance,
                   base.climb_gravity)

def _q_pair(q, covered):
    """Return q just above and below each node's, within the model range ``covered`` [Pa]."""
    return np.minimum(q * (1 + _Q_STEP), covered[1]), np.maximum(q * (1 - _Q_STEP), covered[0])


def _q_slopes(mach, q, covered=(0.0, np.inf)):
    """(dV/dq [m/(s Pa)], dh/dq [m/Pa], upper and lower paths): central differences."""
    q_up, q_down = _q_pair(q, covered)
    up, down = free_path(mach, q_up), free_path(mach, q_down)
    width = q_up - q_down
    return (up.speed - down.speed) / width, (up.altitude - down.altitude) / width, up, down


def _factor_jacobian(path: Path, up: Path, down: Path) -> np.ndarray:
    """K[i, j] = ∂κ_i/∂q_j [1/Pa] by central differences (nonzero for |i − j| <= 1).

    ``up`` and ``down`` are the nodes at q just above and below ``path``'s (:func:`_q_pair`).
    """
    n = path.size
    level = [level_slope(p.mach, p.dynamic_pressure, p.speed, p.altitude)
             for p in (path, up, down)]
    jacobian = np.zeros((n, n))
    for j in range(n):
        sides = []
        for side, side_level in ((up, level[1]), (down, level[2])):
            v, h, slope = path.speed.copy(), path.altitude.copy(), level[0].copy()
            v[j], h[j], slope[j] = side.speed[j], side.altitude[j], side_level[j]
            sides.append(gravity_factor(v, h, slope))
        jacobian[:, j] = (sides[0] - sides[1]) / (up.dynamic_pressure[j]
                                                  - down.dynamic_pressure[j])
    return jacobian


def _sensitivity(problem: Problem, a, profile, speed_slope, factor_jacobian=None
                 ) -> np.ndarray:
    """S[i] = ∂u_i/∂(a, q) [n x 2n], exact derivative of Eq. (15) with moving V_i.

    With gravity (``factor_jacobian`` K = ∂κ/∂q) node i's flow mdot(M_i, κ_i a_i, f_i, q_i)
    moves with q_i−1..q_i+1: ∂mdot_i/∂q_j = (∂mdot/∂q)_i δ_ij + (∂mdot/∂a_eq)_i a_i K_ij.
    """
    n, cap = a.size, problem.capacity
    nodes = np.arange(n)
    d_a, d_f, d_q = problem.flow_partials(nodes, a, profile.fraction)
    alpha = d_a * problem.factor(nodes) / a - profile.flow / a**2
    beta = np.diag(d_q / a)  # beta[i, j] = ∂r_i/∂q_j at fixed f_i
    if factor_jacobian is not None:
        beta += d_a[:, None] * factor_jacobian
    gamma, rate = d_f / (a * cap), profile.flow / a
    h = problem.steps
    s, r = np.zeros((n, 2 * n)), np.zeros((n, 2 * n))
    r[0, 0], r[0, n:] = alpha[0], beta[0]
    for i in nodes[1:]:
        rhs = s[i - 1] + 0.5 * h[i - 1] * r[i - 1]
        rhs[i] += 0.5 * h[i - 1] * alpha[i]
        rhs[n:] += 0.5 * h[i - 1] * beta[i]
        mean = 0.5 * (rate[i - 1] + rate[i])
        rhs[n + i] += mean * speed_slope[i]
        rhs[n + i - 1] -= mean * speed_slope[i - 1]
        s[i] = rhs / (1.0 + 0.5 * h[i - 1] * gamma[i])
        r[i] = -gamma[i] * s[i]
        r[i, i] += alpha[i]
        r[i, n:] += beta[i]
    return s


def free_schedule(base: Problem, q_low: np.ndarray, q_high: np.ndarray, max_angle: float,
                  starts: list[tuple[np.ndarray, np.ndarray]], max_iterations: int = 300
                  ) -> tuple[np.ndarray, np.ndarray, bool, str]:
    """Best SLSQP optimum of (a, q) over ``starts``; a projected onto the envelope.

    Parameters
    ----------
    base : Problem
        Model, Mach nodes, starting fuel and a_min (its path's q is not used).
    q_low, q_high : numpy.ndarray
        Bounds of q at each node [Pa] (equal where an end is fixed).
    max_angle : float
        Largest |γ| [rad].
    starts : list of (numpy.ndarray, numpy.ndarray)
        Starting (a [m/s^2], q [Pa]) schedules.
    max_iterations : int
        SLSQP iterations per start.

    Returns
    -------
    acceleration, dynamic_pressure : numpy.ndarray
        The best schedule [m/s^2], [Pa].
    converged : bool
        SLSQP success for it, or for another start within 1e-8 relative of its fuel.
    message : str
        What the starts gave.
    """
    mach, n = base.path.mach, base.path.size
    q_ref = float(np.max(q_high))
    covered = tuple(float(v) for v in base.model.dynamic_pressure_range)
    sine = np.sin(max_angle)
    floor = base.equivalent_range[0]
    cache: dict = {}

    def at(x):
        key = x.tobytes()
        if cache.get("key") != key:
            a, q = x[:n], x[n:] * q_ref
            problem = free_problem(base, q)
            speed_slope, height_slope, up, down = _q_slopes(mach, q, covered)
            factor_jacobian = (_factor_jacobian(problem.path, up, down) if base.climb_gravity
                               else None)
            profile = problem.fuel_profile(a)
            sens = _sensitivity(problem, a, profile, speed_slope, factor_jacobian)
            cache.update(key=key, problem=problem, profile=profile, sens=sens, a=a, q=q,
                         vq=speed_slope, hq=height_slope, up=up, down=down,
                         kq=factor_jacobian)
        return cache

    def constraints(x):
        c = at(x)
        p, a = c["problem"].path, c["a"]
        envelope = c["problem"].envelope(np.arange(n), c["profile"].fraction) - a
        rows = [envelope, *climb_rows(p.speed, p.altitude, a, sine),
                np.diff(p.speed) - 1e-6 * (p.speed[-1] - p.speed[0])]
        if base.climb_gravity:  # κ a within the model's accelerations
            rows.append(c["problem"].factor(np.arange(n)) * a - floor)
        return np.concatenate(rows)

    def jacobian(x):
        c = at(x)
        problem, p, a, q = c["problem"], c["problem"].path, c["a"], c["q"]
        nodes, eye = np.arange(n), np.eye(n)
        fraction = c["profile"].fraction
        d_env_f = np.nan_to_num(problem.envelope_slope(nodes, fraction))
        q_up, q_down = _q_pair(q, covered)
        on_board = np.clip(fraction, 0.0, 1.0)
        kappa = problem.factor(nodes)
        d_env_q = (problem.model.max_acceleration(mach, on_board, q_up)
                   - problem.model.max_acceleration(mach, on_board, q_down)) / (q_up - q_down)
        env = d_env_f[:, None] * (-c["sens"] / problem.capacity)
        env[:, :n] -= eye
        env[:, n:] += np.diag(np.nan_to_num(d_env_q / kappa))
        if c["kq"] is not None:  # envelope a_max / κ_i: −(a_max / κ_i²) ∂κ_i/∂q_j
            top = np.nan_to_num(problem.envelope(nodes, fraction))
            env[:, n:] -= (top / kappa)[:, None] * c["kq"]
        order = np.zeros((n - 1, 2 * n))
        order[:, n + 1:] += np.diag(c["vq"][1:])
        order[:, n:-1] -= np.diag(c["vq"][:-1])
        rows = [env, *climb_jacobian(p, a, c["vq"], c["hq"], sine), order]
        if c["kq"] is not None:
            rows.append(np.hstack([np.diag(kappa), a[:, None] * c["kq"]]))
        jac = np.vstack(rows)
        jac[:, n:] *= q_ref
        return jac

    ceiling = base.acceleration_box((q_low, q_high))
    bounds = list(zip(np.full(n, base.min_acceleration), ceiling, strict=True)) + list(
        zip(q_low / q_ref, q_high / q_ref, strict=True))
    first = np.concatenate([starts[0][0], np.clip(starts[0][1], q_low, q_high) / q_ref])
    scale = max(float(at(first)["profile"].burnt[-1]), 1e-12) / n
    def solve(a0, q0):
        found = minimize(lambda x: at(x)["profile"].burnt[-1] / scale,
                         np.concatenate([a0, q0 / q_ref]),
                         jac=lambda x: np.concatenate([at(x)["sens"][-1, :n],
                                                       at(x)["sens"][-1, n:] * q_ref]) / scale,
                         method="SLSQP", bounds=bounds,
                         constraints=[{"type": "ineq", "fun": constraints, "jac": jacobian}],
                         options={"maxiter": max_iterations, "ftol": 1e-12})
        return found.x[:n], found.x[n:] * q_ref, bool(found.success), int(found.nit)

    return best_of_starts("SLSQP", starts, q_low, q_high, solve,
                          lambda a, q: finish_free_start(base, a, q, q_low, q_high, sine))


def best_of_starts(solver: str, starts, q_low, q_high, solve, finish,
                   errors=(ConvergenceError, ValueError), keep_starts: bool = False) -> tuple:
    """Run a free-altitude solver from each start and return the best result.

    Parameters
    ----------
    solver : str
        The solver's name, for the message.
    starts : list of (numpy.ndarray, numpy.ndarray)
        Starting (a [m/s^2], q [Pa]) schedules; q is clipped to [q_low, q_high].
    q_low, q_high : numpy.ndarray
        Bounds of q [Pa].
    solve : callable
        solve(a0, q0) -> (a, q, success, iterations).
    finish : callable
        finish(a, q) -> (violated, fuel [kg], a, q) or None (:func:`finish_free_start`).
    errors : tuple of type
        Errors that end one start (the last is reported if none finishes); InputError is
        a ValueError.
    keep_starts : bool
        Also let each start compete as it is (0 iterations, not converged) where it is
        feasible: a solver may leave a feasible start for infeasible points.

    Returns
    -------
    acceleration, dynamic_pressure, converged, message
        As :func:`best_free_start`.
    """
    results, failure = [], None
    for a0, q0 in starts:
        a0 = np.asarray(a0, dtype=float)
        q0 = np.clip(np.asarray(q0, dtype=float), q_low, q_high)
        if keep_starts:
            try:
                kept = finish(a0, q0)
            except errors:
                kept = None
            if kept is not None and not kept[0]:
                results.append((*kept, False, 0))
        try:
            a, q, success, iterations = solve(a0, q0)
            finished = finish(a, q)
        except errors as error:
            failure = error
            continue
        if finished is not None:
            results.append((*finished, success, iterations))
    return best_free_start(solver, len(starts), results, failure)


def finish_free_start(base: Problem, acceleration: np.ndarray, dynamic_pressure: np.ndarray,
                      q_low: np.ndarray, q_high: np.ndarray, sine: float):
    """Put a solver's free-altitude result on its path and onto the envelope.

    q is clipped to its bounds and a projected onto the envelope along the fuel
    actually on board (:meth:`Problem.follow_envelope`), so that every solver's
    result is judged alike.

    Returns
    -------
    tuple or None
        (|γ| bound violated, fuel [kg], a [m/s^2], q [Pa]); None if the speeds do
        not increase along the path.
    """
    q = np.clip(dynamic_pressure, q_low, q_high)
    problem = free_problem(base, q)
    if np.any(np.diff(problem.path.speed) <= 0.0):
        return None
    a = problem.follow_envelope(acceleration, problem.min_acceleration)
    used = float(problem.fuel_profile(a).burnt[-1])
    return segment_climb_violated(problem.path, a, sine), used, a, q


def best_free_start(solver: str, count: int, results: list, failure) -> tuple:
    """Return the best of the starts' results (feasible first, then least fuel).

    Parameters
    ----------
    solver : str
        The solver's name, for the message.
    count : int
        Starts tried [-].
    results : list of tuple
        (violated, fuel [kg], a, q, success, iterations) of each start that finished.
    failure : Exception or None
        The last start's error, for the message when none finished.

    Returns
    -------
    acceleration, dynamic_pressure, converged, message
        As :func:`free_schedule`.
    """
    if not results:
        raise ConvergenceError(f"no {solver} start of the free-altitude problem gave a schedule"
                               f" (last failure: {failure})")
    results.sort(key=lambda r: (r[0], r[1]))
    infeasible, used, a, q, success, iterations = results[0]
    good = sum(r[4] and not r[0] for r in results)
    # a start that stopped short (SLSQP's "positive directional derivative") at the optimum
    # another start converged to (within 1e-8 relative) has found it too
    success = success or any(r[4] and not r[0] and r[1] <= used * (1 + 1e-8) for r in results)
    message = (f"free altitude, {solver} from {count} starts: {good} converged and feasible, "
               f"best {used:.10g} kg after {iterations} iterations"
               + ("; |flight_path_angle| bound violated" if infeasible else ""))
    return a, q, success and not infeasible, message
