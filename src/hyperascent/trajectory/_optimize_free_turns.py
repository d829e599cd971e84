r"""Free altitude priced on the path's own turns: the normal balance in the (a, q) solver.

:func:`~hyperascent.trajectory._optimize_free.free_schedule` prices node i at the
map's trim (M_i, κ_i a_i, f_i, q_i), which flies the constant-q climb's turn
(Eq. 12). A free path pulls up and pushes over at its own rate, and the lift that
needs costs drag (docs/models/trajectory.md: path A's pull-up at Mach 5.0 needs
ν = 1.95). Here every node is priced at the map point that holds its forces
along and normal to the path (:mod:`~hyperascent.trajectory._free_normal`),

    mdot_i = mdot_f(M_i, κ_i a_i / ν_i, ν_i f_i + (ν_i − 1) m_e / C, q_i),

with the turns of :class:`~hyperascent.trajectory._turns.PathTurns` on the nodes
(sin γ_i = a_i k_i, k_i the constant-q climb's slope plus the chord difference
(s_i − s_q,i) / V_i, γ̇_i = a_i (D γ)_i by the centred chord). ν_i depends on
a_i−1..a_i+1 (analytic, :class:`PathTurns`) and on q_i−2..q_i+2 (through V, h,
the chords, κ and each node's climb); those columns, ∂κ/∂q and the model's
∂mdot/∂q and ∂a_max/∂q at the equivalent point are central differences, each
column moving one node's q (the neighbours' data cached once per iterate). The
fuel gradient is then exact to those differences (:func:`forward_sensitivity`
with the speeds' terms of the free recursion).

Constraints, besides those of ``free_schedule`` (q bounds, |γ| on every segment,
increasing speeds): the equivalent point within the envelope, κ a / ν <= a_max(M,
f', q); within the model's reach (f' within the reach of its top fraction and not
below its lowest, a' within its acceleration axis or ``ACCELERATION_REACH`` above
it), as :meth:`TurningProblem.inequalities`; and the flight-path angles at both ends
bounded by given ones (the map-turn optimum's on its own-turn envelope): sin γ_1 =
a_1 k_1 no larger, sin γ_n = a_n k_n no smaller. With free ends the optimum pushes
over into its last node and out of its first (γ_1 up, γ_n down), a first-order
saving of lift that a continuing flight pays back, as at constant q
(:func:`~hyperascent.trajectory.optimize.optimize_ascent`, ``own_turn``): the nodes'
turn terms sum to ∫ w dγ (:func:`~._turns.turn_stencil`), so the ends' γ carry the whole net
turn. The bounds are one-sided in the direction that closes it; SLSQP met the
equalities less reliably (line searches that stalled at the start). Bounding only
the end nodes' turns (ν_1, ν_n >= 1, no push-over at either end) does not close it:
the optimiser spread the push-over over the last ten nodes (MAX-1B, ends at
100 kPa: γ from 2.2° down to 0.6°, 1889.5 kg, below the map-turn optimum).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._free_climb import (
    climb_jacobian,
    climb_rows,
    segment_climb_violated,
)
from hyperascent.trajectory._free_gravity import level_slope
from hyperascent.trajectory._free_normal import MapTurn
from hyperascent.trajectory._optimize_free import (
    _q_pair,
    best_of_starts,
    free_problem,
)
from hyperascent.trajectory._optimize_path import speed_and_altitude
from hyperascent.trajectory._optimize_problem import Problem
from hyperascent.trajectory._optimize_turns import TurningProblem, forward_sensitivity
from hyperascent.trajectory._turns import PathTurns, free_path_slope, tangential_factor

__all__ = ["end_slopes", "finish_free_turning", "free_turning_schedule"]


@dataclass(frozen=True)
class _Nodes:
    """What each node's own q fixes: V [m/s], h [m], s_q [s] and its climb (MapTurn)."""

    speed: np.ndarray
    altitude: np.ndarray
    level: np.ndarray
    climb: MapTurn

    @classmethod
    def at(cls, mach, dynamic_pressure) -> _Nodes:
        """Return the nodes at Mach numbers ``mach`` [-] and ``dynamic_pressure`` [Pa]."""
        speed, altitude = speed_and_altitude(dynamic_pressure, mach)
        return cls(speed, altitude, level_slope(mach, dynamic_pressure, speed, altitude),
                   MapTurn.at(mach, speed, altitude, dynamic_pressure))

    def substituted(self, other: _Nodes, node: int) -> _Nodes:
        """Return these nodes with node ``node``'s data taken from ``other``."""
        def put(mine, theirs):
            out = mine.copy()
            out[node] = theirs[node]
            return out
        climb = MapTurn(*(put(getattr(self.climb, name), getattr(other.climb, name))
                          for name in ("speed", "slope", "turn", "cosine", "constant")))
        return _Nodes(put(self.speed, other.speed), put(self.altitude, other.altitude),
                      put(self.level, other.level), climb)

    def turns(self) -> PathTurns:
        """Return the nodes' :class:`PathTurns` (as :meth:`PathTurns.on_path`)."""
        slope = free_path_slope(self.speed, self.altitude, self.level, self.climb.slope)
        return PathTurns(self.climb, slope, tangential_factor(self.altitude, slope,
                                                              self.climb.slope), self.altitude)


def end_slopes(turns: PathTurns) -> np.ndarray:
    """(k_1, k_n): sin γ = a k at the first and last node [s^2/m]."""
    return turns.slope[[0, -1]]


def _q_columns(center: _Nodes, sides: tuple[_Nodes, _Nodes], width, a):
    """(∂ν/∂q, ∂κ/∂q, ∂k/∂q) [1/Pa, 1/Pa, s^2/(m Pa)], column j moving q_j only.

    ``sides`` are the nodes at q just above and below ``center``'s (:func:`_q_pair`),
    ``width`` [Pa] their difference.
    """
    n = a.size
    d_nu, d_kappa, d_slope = (np.zeros((n, n)) for _ in range(3))
    for j in range(n):
        values = []
        for side in sides:
            turns = center.substituted(side, j).turns()
            values.append((turns.mass_ratio(a), turns.factor, turns.slope))
        d_nu[:, j], d_kappa[:, j], d_slope[:, j] = (
            (values[0][k] - values[1][k]) / width[j] for k in range(3))
    return d_nu, d_kappa, d_slope


def _model_q_slopes(turning: TurningProblem, a_eq, f_eq, covered):
    """(∂mdot/∂q [kg/(s Pa)], ∂a_max/∂q [m/(s^2 Pa)]) at fixed (a', f'): central differences."""
    p = turning.path
    q_up, q_down = _q_pair(p.dynamic_pressure, covered)
    width = q_up - q_down
    flow = (np.asarray(turning.pricing.flow(p.mach, a_eq, f_eq, q_up), dtype=float)
            - np.asarray(turning.pricing.flow(p.mach, a_eq, f_eq, q_down), dtype=float)) / width
    top = (turning.pricing.envelope(p.mach, f_eq, q_up)
           - turning.pricing.envelope(p.mach, f_eq, q_down)) / width
    return flow, top


class _Iterate:
    """Everything the SLSQP callbacks need at one (a, q): fuel, sensitivity, constraint rows."""

    def __init__(self, base: Problem, empty_mass: float, a, q, covered):
        n = a.size
        self.a, self.q = a, q
        problem = free_problem(base, q)
        turning = self.turning = TurningProblem(problem, empty_mass)
        profile = self.profile = turning.fuel_profile(a)
        nu, d_nu_a = turning.ratio(a)
        kappa = turning.kappa
        mach = problem.path.mach
        q_up, q_down = _q_pair(q, covered)
        sides = (_Nodes.at(mach, q_up), _Nodes.at(mach, q_down))
        width = q_up - q_down
        speed_slope = self.speed_slope = (sides[0].speed - sides[1].speed) / width
        self.height_slope = (sides[0].altitude - sides[1].altitude) / width
        d_nu_q, d_kappa_q, self.d_slope_q = _q_columns(_Nodes.at(mach, q), sides, width, a)
        share = empty_mass / turning.capacity
        f_eq = turning.equivalent_fraction(nu, profile.fraction)
        a_eq = kappa * a / nu
        d_a, d_f = turning.pricing.flow_gradient(problem.path.mach, a_eq, f_eq, q)
        flow_q, top_q = _model_q_slopes(turning, a_eq, f_eq, covered)
        # ∂a'/∂q and the explicit ∂r/∂q at fixed fuel
        d_a_eq_q = a[:, None] * (d_kappa_q / nu[:, None]
                                 - (kappa / nu**2)[:, None] * d_nu_q)
        alpha_a, gamma = turning.rate_partials(a, profile)
        alpha_q = (d_a[:, None] * d_a_eq_q + (d_f * (profile.fraction + share))[:, None]
                   * d_nu_q + np.diag(flow_q)) / a[:, None]
        rate = profile.flow / a
        steps = problem.steps
        step_terms = np.zeros((n, 2 * n))
        mean = 0.5 * (rate[:-1] + rate[1:])
        rows = np.arange(1, n)
        step_terms[rows, n + rows] += mean * speed_slope[1:]
        step_terms[rows, n + rows - 1] -= mean * speed_slope[:-1]
        self.sens = forward_sensitivity(np.hstack([alpha_a, alpha_q]), gamma, steps,
                                        step_terms)
        # the equivalent point's derivatives in (a, q)
        d_nu = np.hstack([d_nu_a, d_nu_q])
        d_a_eq_a = -(kappa * a / nu**2)[:, None] * d_nu_a
        d_a_eq_a[np.diag_indices(n)] += kappa / nu
        self.d_a_eq = np.hstack([d_a_eq_a, d_a_eq_q])
        self.d_f_eq = ((profile.fraction + share)[:, None] * d_nu
                       - nu[:, None] * self.sens / turning.capacity)
        slope_f = np.nan_to_num(turning.pricing.envelope_slope(problem.path.mach, f_eq, q))
        d_top = slope_f[:, None] * self.d_f_eq
        d_top[:, n:] += np.diag(np.nan_to_num(top_q))
        self.d_margin = d_top - self.d_a_eq
        self.f_eq, self.a_eq = f_eq, a_eq
        self.margin = turning.top(f_eq) - a_eq
        self.end_slope = end_slopes(turning.turns)

    @property
    def fuel(self) -> float:
        """Fuel burnt [kg]."""
        return float(self.profile.burnt[-1])


def free_turning_schedule(base: Problem, empty_mass: float, q_low, q_high, max_angle: float,
                          end_sines, starts, max_iterations: int = 200):
    """Best SLSQP optimum of (a, q) priced on the path's own turns (module docstring).

    Parameters
    ----------
    base : Problem
        Model, Mach nodes, starting fuel and a_min, with ``climb_gravity``.
    empty_mass : float
        m_e [kg], > 0.
    q_low, q_high : numpy.ndarray
        Bounds of q at each node [Pa].
    max_angle : float
        Largest |γ| [rad].
    end_sines : tuple of float
        sin γ at the first node (its upper bound) and the last (its lower bound) [-].
    starts : list of (numpy.ndarray, numpy.ndarray)
        Starting (a [m/s^2], q [Pa]) schedules.
    max_iterations : int
        SLSQP iterations per start.

    Returns
    -------
    acceleration, dynamic_pressure, converged, message
        As :func:`~hyperascent.trajectory._optimize_free.free_schedule`. Each feasible
        start competes with the optima as it is (after 0 iterations, not converged):
        on MAX-1B with the ends free SLSQP left the feasible constant-q start for
        infeasible points.
    """
    n = base.path.size
    q_ref = float(np.max(q_high))
    covered = tuple(float(v) for v in base.model.dynamic_pressure_range)
    sine = np.sin(max_angle)
    pricing = TurningProblem(base, empty_mass).pricing
    cache: dict = {}

    def at(x) -> _Iterate | None:
        """Return the iterate at x, or None where the schedule has no own-turn price."""
        key = x.tobytes()
        if cache.get("key") != key:
            try:
                value = _Iterate(base, empty_mass, x[:n], x[n:] * q_ref, covered)
            except (InputError, ConvergenceError):
                # a trial step of SLSQP's line search into a turn that needs negative lift
                # (or a ν that does not settle): no price there, so the step is refused by
                # a merit far above any schedule's (`refused`)
                value = None
            cache.update(key=key, value=value)
        return cache["value"]

    def refused(rows: int, jacobian: bool = False):
        """Values at a point without a price: every row violated by far, no slope."""
        return np.zeros((rows, 2 * n)) if jacobian else np.full(rows, -1e3)

    def inequalities(x):
        it = at(x)
        if it is None:
            return refused(counts["rows"])
        p = it.turning.path
        rows = [it.margin, pricing.high + pricing.reach - it.f_eq,
                it.f_eq - pricing.low, it.a_eq - pricing.a_low,
                *climb_rows(p.speed, p.altitude, it.a, sine),
                np.diff(p.speed) - 1e-6 * (p.speed[-1] - p.speed[0])]
        if np.isfinite(pricing.a_high):
            rows.append(pricing.a_high + pricing.a_reach - it.a_eq)
        return np.concatenate(rows)

    def inequality_jacobian(x):
        it = at(x)
        if it is None:
            return refused(counts["rows"], jacobian=True)
        p = it.turning.path
        order = np.zeros((n - 1, 2 * n))
        order[:, n + 1:] += np.diag(it.speed_slope[1:])
        order[:, n:-1] -= np.diag(it.speed_slope[:-1])
        rows = [it.d_margin, -it.d_f_eq, it.d_f_eq, it.d_a_eq,
                *climb_jacobian(p, it.a, it.speed_slope, it.height_slope, sine), order]
        if np.isfinite(pricing.a_high):
            rows.append(-it.d_a_eq)
        jac = np.vstack(rows)
        jac[:, n:] *= q_ref
        return jac

    sides = np.array([-1.0, 1.0])  # sin γ_1 <= its target, sin γ_n >= its target

    def ends(x):
        it = at(x)
        if it is None:
            return refused(2)
        return sides * (it.a[[0, -1]] * it.end_slope - np.asarray(end_sines))

    def ends_jacobian(x):
        it = at(x)
        if it is None:
            return refused(2, jacobian=True)
        jac = np.zeros((2, 2 * n))
        for row, node in enumerate((0, n - 1)):
            jac[row, node] = it.end_slope[row]
            jac[row, n:] = it.a[node] * it.d_slope_q[node] * q_ref
        return sides[:, None] * jac

    ceiling = base.acceleration_box((q_low, q_high))
    bounds = list(zip(np.full(n, base.min_acceleration), ceiling, strict=True)) + list(
        zip(q_low / q_ref, q_high / q_ref, strict=True))
    first = np.concatenate([starts[0][0], np.clip(starts[0][1], q_low, q_high) / q_ref])
    if at(first) is None:
        raise ConvergenceError("the first start of the own-turn free-altitude problem has no "
                               "own-turn price (a turn that needs negative lift)")
    scale = max(at(first).fuel, 1e-12) / n
    counts = {"rows": inequalities(first).size}

    def objective(x):
        it = at(x)
        return 1e6 if it is None else it.fuel / scale

    def gradient(x):
        it = at(x)
        if it is None:
            return np.zeros(2 * n)
        return np.concatenate([it.sens[-1, :n], it.sens[-1, n:] * q_ref]) / scale
    def solve(a0, q0):
        found = minimize(objective, np.concatenate([a0, q0 / q_ref]), jac=gradient,
                         method="SLSQP", bounds=bounds,
                         constraints=[{"type": "ineq", "fun": inequalities,
                                       "jac": inequality_jacobian},
                                      {"type": "ineq", "fun": ends, "jac": ends_jacobian}],
                         options={"maxiter": max_iterations, "ftol": 1e-12})
        return found.x[:n], found.x[n:] * q_ref, bool(found.success), int(found.nit)

    return best_of_starts(
        "SLSQP on its own turns", starts, q_low, q_high, solve,
        lambda a, q: finish_free_turning(base, empty_mass, a, q, q_low, q_high, sine, end_sines),
        keep_starts=True)


def finish_free_turning(base: Problem, empty_mass: float, acceleration, dynamic_pressure,
                        q_low, q_high, sine: float, end_sines, tolerance: float = 1e-6):
    """Put an own-turn free-altitude result on its path and onto its own-turn envelope.

    q is clipped to its bounds and a projected onto the own-turn envelope at those q
    with its end accelerations held (:meth:`TurningProblem.project`).

    Returns
    -------
    tuple or None
        (infeasible, fuel [kg], a [m/s^2], q [Pa]): infeasible if the |γ| bound, the
        model's reach or the end angles' bounds (by more than ``tolerance`` in sin γ) are
        violated; None if the speeds do not increase along the path.
    """
    q = np.clip(dynamic_pressure, q_low, q_high)
    problem = free_problem(base, q)
    if np.any(np.diff(problem.path.speed) <= 0.0):
        return None
    a = np.asarray(acceleration, dtype=float)
    turning = TurningProblem(problem, empty_mass,
                             end_accelerations=(float(a[0]), float(a[-1])))
    a = turning.project(a)
    profile = turning.fuel_profile(a)
    ends = np.array([-1.0, 1.0]) * (a[[0, -1]] * end_slopes(turning.turns)
                                    - np.asarray(end_sines))
    infeasible = (segment_climb_violated(problem.path, a, sine)
                  or not bool(turning.covered(a, profile).all())
                  or bool(np.any(ends < -tolerance)))
    return infeasible, float(profile.burnt[-1]), a, q
