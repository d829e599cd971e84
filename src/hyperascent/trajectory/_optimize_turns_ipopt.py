r"""Direct optimisation on the schedule's own turns with Ipopt: the full-space form.

The SLSQP path prices a schedule on its own turns (:class:`TurningProblem`)
with the mass ratio ν(a) eliminated: every iterate solves ν's fixed point and
carries the dense n × n sensitivities ∂u_i/∂a_j, O(n^3) per subproblem. Here
a_i, the fuel burnt u_i and ν_i are all variables, and the normal balance of
:mod:`~hyperascent.trajectory._turns` is kept as n equality constraints beside
Eq. (15)'s n − 1, so every Jacobian is banded:

    minimise    u_n / U
    subject to  u_i − u_i−1 − ½ ΔV_i (mdot_i−1 / a_i−1 + mdot_i / a_i) = 0,   i = 2..n
                ν_i Q_i(x_i) − P_i(a) = 0,        x_i = κ_i a_i / ν_i
                a_max(M_i, f'_i, q) − x_i >= 0,   f'_i = ν_i f_i + (ν_i − 1) m_e / C
                f_low <= f'_i <= f_high + reach,   x_i <= a_high + a_reach
                u_1 = 0,   a_min <= a_i <= a_box,i,   a_1, a_n held (the end rule)

with mdot_i = mdot_f(M_i, x_i, f'_i, q) priced a little past the model's axes
(:class:`~hyperascent.trajectory._turn_pricing.Pricing`), f_i = f_1 − u_i / C,
P_i(a) = V_i a_i (dγ/dV)_i + A_i cos γ_i + B_i the path's normal force per unit
mass (sin γ_i = a_i k_i, the compact turn stencil over the segments' angles
sin Γ_j = ā_j σ_j / V̄_j, :func:`~hyperascent.trajectory._turns.turn_stencil`) and
Q_i(x) = V_i l_i x² / cos γ_q(x) + A_i cos γ_q(x) + B_i the map's trim's
(sin γ_q = x k_i; :class:`~hyperascent.trajectory._free_normal.MapTurn`). Both are
closed forms in a and x, so CasADi differentiates them exactly to second order;
the model enters through callbacks with 2 × 2 Hessian blocks per node in
(x_i, f'_i), central differences of its exact gradient
(:func:`~hyperascent.trajectory._optimize_ipopt.second_partials`).

Each result is put on the own-turn envelope where it lies above it
(:meth:`TurningProblem.project`) and its fuel re-solved by the fixed points,
so the SLSQP and Ipopt optima are compared on the same footing.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._optimize_direct import best_of_starts, fuel_scale
from hyperascent.trajectory._optimize_ipopt import (
    callback_class,
    casadi_module,
    central_difference,
    second_partials,
)
from hyperascent.trajectory._optimize_turns import TurningProblem

__all__ = ["turning_ipopt_schedule"]

#: Bounds of the mass ratio ν [-]: ν > 0 is the lift staying positive (P > 0 with Q > 0);
#: the upper bound only keeps the interior-point iterates finite (a' = κ a / ν stays
#: within the model's reach long before, :meth:`TurningProblem.inequalities`).
_RATIO_BOUNDS = (1e-3, 1e3)


class _EquivalentPoint:
    """The model at the nodes' equivalent points (x, f'): values, first and second partials.

    Each method takes x (n,) [m/s^2] and f' (n,) [-] and returns a list of (n,)
    arrays, partials listed output by output with x before f' (as
    :class:`~hyperascent.trajectory._optimize_ipopt._NodeFunctions`, but through
    :class:`~hyperascent.trajectory._turn_pricing.Pricing`, past the axes to first order).
    """

    def __init__(self, turning: TurningProblem):
        self.pricing = turning.pricing
        self.mach = turning.path.mach
        self.dynamic_pressure = turning.path.dynamic_pressure
        # the differences may cross the axes' ends: the extension there is linear
        self.limits = [(-np.inf, np.inf), (-np.inf, np.inf)]

    def flow(self, x, f):
        """[mdot_f(M, x, f', q)] [kg/s]."""
        return [np.asarray(self.pricing.flow(self.mach, x, f, self.dynamic_pressure),
                           dtype=float)]

    def flow_partials(self, x, f):
        """[∂mdot/∂x [kg/m], ∂mdot/∂f' [kg/s]]."""
        return list(self.pricing.flow_gradient(self.mach, x, f, self.dynamic_pressure))

    def flow_second(self, x, f):
        """[∂²/∂x², ∂²/∂x∂f', ∂²/∂f'∂x, ∂²/∂f'²] of mdot_f, differences of the gradient."""
        return second_partials(self.flow_partials, [x, f], self.limits)

    def envelope(self, x, f):
        """[a_max(M, f', q)] [m/s^2], 0 where nothing trims."""
        return [np.nan_to_num(self.pricing.envelope(self.mach, f, self.dynamic_pressure),
                              nan=0.0)]

    def envelope_partials(self, x, f):
        """[0, ∂a_max/∂f' [m/s^2]]."""
        slope = np.nan_to_num(self.pricing.envelope_slope(self.mach, f,
                                                          self.dynamic_pressure))
        return [np.zeros_like(slope), slope]

    def envelope_second(self, x, f):
        """[0, 0, 0, ∂²a_max/∂f'²] [m/s^2]: a central difference of the slope."""
        curvature = central_difference(lambda v: self.envelope_partials(x, v)[1:], f,
                                       *self.limits[1])[0]
        zero = np.zeros_like(curvature)
        return [zero, zero, zero, curvature]


def _node_callbacks(ca, turning: TurningProblem):
    """(flow, envelope) CasADi callbacks of (x, f') with their partials and Hessian blocks."""
    node_callback = callback_class(ca)
    n = turning.path.size
    point = _EquivalentPoint(turning)
    made = []
    for name in ("flow", "envelope"):
        second = node_callback(f"{name}_second", n, getattr(point, f"{name}_second"), 4)
        partials = node_callback(f"{name}_partials", n, getattr(point, f"{name}_partials"), 2,
                                 second)
        made.append((node_callback(name, n, getattr(point, name), 1, partials),
                     partials, second))
    return made


def _normal_balance(ca, turning: TurningProblem, a, nu):
    """ν Q(κ a / ν) − P(a) [m/s^2] as a CasADi expression (module docstring)."""
    turns, climb = turning.turns, turning.turns.climb
    speed, altitude = turns.speed, turns.altitude
    chord = np.diff(altitude) / np.diff(speed)
    mid_speed = 0.5 * (speed[1:] + speed[:-1])
    segment = ca.asin(0.5 * (a[1:] + a[:-1]) * ca.DM(chord / mid_speed))
    angle = ca.asin(a * ca.DM(turns.slope))
    segments, nodes = turns.segments, turns.nodes
    rate = ca.mtimes(ca.sparsify(ca.DM(segments)), segment) \
        + ca.mtimes(ca.sparsify(ca.DM(nodes)), angle)
    v, cosine, constant = ca.DM(speed), ca.DM(climb.cosine), ca.DM(climb.constant)
    path_value = v * a * rate + cosine * ca.cos(angle) + constant
    x = ca.DM(turning.kappa) * a / nu
    c = ca.sqrt(1.0 - (x * ca.DM(climb.slope)) ** 2)
    map_value = v * ca.DM(climb.turn) * x**2 / c + cosine * c + constant
    return nu * map_value - path_value


def turning_ipopt_schedule(turning: TurningProblem, starts: list[np.ndarray],
                           max_iterations: int = 500, hessian: str = "limited-memory"
                           ) -> tuple[np.ndarray, bool, str]:
    """Return the best Ipopt optimum on the schedules' own turns over ``starts``.

    Parameters
    ----------
    turning : TurningProblem
        The nodes, the model and the end rule (``end_accelerations``); q fixed at each
        node (a constant-q path, or a free path's nodes at given q: its slope k and κ
        are :class:`~hyperascent.trajectory._turns.PathTurns`' on that path).
    starts : list of numpy.ndarray
        Starting schedules [m/s^2]; ν and the fuel of each start are its own
        (:meth:`TurningProblem.ratio`, :meth:`TurningProblem.fuel_profile`).
    max_iterations : int
        Ipopt iterations per start.
    hessian : {"limited-memory", "exact"}
        Ipopt's L-BFGS approximation of the Lagrangian's Hessian, or the exact one
        (CasADi's second derivatives of the normal balance, the model's 2 × 2 blocks).
        L-BFGS by default: the problem is not convex in the schedule's short waves
        (ν follows da/dV), and with the exact, indefinite Hessian Ipopt's inertia
        correction crawled. On MAX-1B's refined map at 100 kPa and 201 nodes it had
        not converged after 300 iterations from either start (1897.75–1897.80 kg),
        where L-BFGS converged in 38 and 63 iterations to SLSQP's 1897.388 kg.

    Returns
    -------
    acceleration : numpy.ndarray
        The best schedule found, on the own-turn envelope where it was above it [m/s^2].
    converged : bool
        Whether Ipopt reported success for it, or for another start within 1e-8
        relative of its fuel.
    message : str
        Starts, successes, iterations and the spread of the converged optima.

    Raises
    ------
    ConvergenceError
        If no start gives a schedule.
    """
    if hessian not in ("exact", "limited-memory"):
        raise InputError("hessian", hessian, "'limited-memory' or 'exact'")
    ca = casadi_module()
    n = turning.path.size
    # the partials' and Hessians' callbacks stay referenced while the solver lives
    (flow, *_flow_derivatives), (envelope, *_envelope_derivatives) = _node_callbacks(ca,
                                                                                      turning)
    pricing, capacity = turning.pricing, turning.capacity
    f_start, share = turning.fuel_fraction_start, turning.empty_mass / capacity
    scale = fuel_scale(turning, starts)

    a, w, nu = ca.MX.sym("a", n), ca.MX.sym("w", n), ca.MX.sym("nu", n)  # w = u / scale
    fraction = f_start - scale * w / capacity
    f_eq = nu * fraction + (nu - 1.0) * share
    x = ca.DM(turning.kappa) * a / nu
    rate = flow(x, f_eq) / a
    steps = ca.DM(turning.problem.steps)
    trapezoid = w[1:] - w[:-1] - 0.5 * steps * (rate[:-1] + rate[1:]) / scale
    rows = [trapezoid, _normal_balance(ca, turning, a, nu), envelope(x, f_eq) - x, f_eq]
    low_g = [np.zeros(n - 1), np.zeros(n), np.zeros(n), np.full(n, pricing.low)]
    high_g = [np.zeros(n - 1), np.zeros(n), np.full(n, np.inf),
              np.full(n, pricing.high + pricing.reach)]
    if np.isfinite(pricing.a_high):
        rows.append(x)
        low_g.append(np.full(n, -np.inf))
        high_g.append(np.full(n, pricing.a_high + pricing.a_reach))
    nlp = {"x": ca.vertcat(a, w, nu), "f": w[-1], "g": ca.vertcat(*rows)}
    options = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
               "ipopt.max_iter": int(max_iterations), "ipopt.tol": 1e-10,
               "ipopt.bound_relax_factor": 0.0, "ipopt.hessian_approximation": hessian}
    solver = ca.nlpsol("own_turn_ascent", "ipopt", nlp, options)

    a_low, a_high = turning.acceleration_bounds()
    w_high = np.full(n, f_start * capacity / scale)  # the vehicle's own fuel stays >= 0
    w_high[0] = 0.0
    lbx = np.concatenate([a_low, np.zeros(n), np.full(n, _RATIO_BOUNDS[0])])
    ubx = np.concatenate([a_high, w_high, np.full(n, _RATIO_BOUNDS[1])])
    lbg, ubg = np.concatenate(low_g), np.concatenate(high_g)

    results, failure = [], None
    for start in starts:
        x0 = np.clip(np.asarray(start, dtype=float), a_low, a_high)
        try:
            w0 = np.clip(turning.fuel_profile(x0).burnt / scale, 0.0, w_high)
            nu0 = np.clip(turning.ratio(x0)[0], *_RATIO_BOUNDS)
            found = solver(x0=np.concatenate([x0, w0, nu0]), lbx=lbx, ubx=ubx, lbg=lbg,
                           ubg=ubg)
            stats = solver.stats()
            chosen = np.asarray(found["x"], dtype=float).ravel()[:n]
            projected = turning.project(chosen)
            used = float(turning.fuel_profile(projected).burnt[-1])
        except (ConvergenceError, InputError, RuntimeError) as error:
            failure = error
            continue
        results.append((used, bool(stats["success"]), projected, int(stats["iter_count"])))
    return best_of_starts(f"Ipopt (CasADi, own turns, full space, {hessian} Hessian)",
                          len(starts), results, failure)
