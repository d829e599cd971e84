r"""Free altitude on the path's own turns with Ipopt: a, q, the fuel and ν all variables.

The problem of :mod:`~hyperascent.trajectory._optimize_free_turns` (SLSQP, ν
eliminated, its q columns by central differences of whole fixed points) in the
full-space form of :mod:`~hyperascent.trajectory._optimize_turns_ipopt`. At fixed
Mach nodes M_i the variables are a_i, y_i = q_i / q_ref, w_i = u_i / U and ν_i:

    minimise    w_n
    subject to  U (w_i − w_i−1) − ½ (V_i − V_i−1)(mdot_i−1 / a_i−1 + mdot_i / a_i) = 0
                ν_i Q_i(x_i) − P_i(a, y) = 0,           x_i = κ_i a_i / ν_i
                a_max(M_i, f'_i, q_i) − x_i >= 0,       f'_i = ν_i f_i + (ν_i − 1) m_e / C
                f_low <= f'_i <= f_high + reach,         a_low <= x_i <= a_high + a_reach
                V_e sin γ_max ∓ a_e σ_j >= 0, e = j, j+1  (Eq. 10 on every segment)
                V_i+1 − V_i >= 1e-6 (V_n − V_1)
                a_1 k_1 <= sin γ_1,ref,   a_n k_n >= sin γ_n,ref   (the end angles)
                a_min <= a_i <= a_box,i,  q_low,i <= q_i <= q_high,i,  w_1 = 0

with mdot_i = mdot_f(M_i, x_i, f'_i, q_i) priced a little past the model's axes
(:class:`~hyperascent.trajectory._turn_pricing.Pricing`). Everything of the path is
a closed form of the nodes' V_i, h_i (the free path at q_i,
:func:`~hyperascent.trajectory._optimize_free.free_path`), of s_q,i (the chord of node
i's own constant-q path, :func:`~hyperascent.trajectory._free_gravity.level_slope`) and
of node i's constant-q climb (k_q, l, A, B of
:class:`~hyperascent.trajectory._free_normal.MapTurn`), each a function of q_i alone
(callbacks, first partials by central differences):

    σ_j = (h_j+1 − h_j) / (V_j+1 − V_j),   s_i the nodes' chord (one-sided at the ends),
    k_i = k_q,i + (s_i − s_q,i) / V_i,      κ_i = (1 + g_i k_i) / (1 + g_i k_q,i),
    sin γ_i = a_i k_i,   sin Γ_j = ½ (a_j + a_j+1) σ_j / (½ (V_j + V_j+1)),
    P_i = V_i a_i (dγ/dV)_i + A_i cos γ_i + B_i   (the compact stencil over Γ,
          :func:`~hyperascent.trajectory._turns.turn_stencil`, its widths from V),
    Q_i(x) = V_i l_i x² / c + A_i c + B_i,   c = (1 − (x k_q,i)²)^½,

g_i = g0 (r0 / (r0 + h_i))², as :class:`~hyperascent.trajectory._turns.PathTurns` and
:func:`~hyperascent.trajectory._turns.tangential_factor` (the same numbers at the same
(a, q), tested). CasADi differentiates these exactly; the model's ∂/∂x, ∂/∂f' are its
analytic gradient through the pricing, ∂/∂q a central difference. The Hessian is Ipopt's
L-BFGS approximation, as on the constant-q own turns, where the exact one crawled
(:func:`~hyperascent.trajectory._optimize_turns_ipopt.turning_ipopt_schedule`). Each
result is finished as SLSQP's (:func:`~._optimize_free_turns.finish_free_turning`:
q clipped, a projected onto the own-turn envelope with its ends held), so the two
solvers are judged alike.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._free_normal import MapTurn
from hyperascent.trajectory._optimize_free import best_of_starts, free_path, free_problem
from hyperascent.trajectory._optimize_free_ipopt import (
    WARM_START,
    _chord,
    _FreeNodeFunctions,
    climb_and_order_rows,
)
from hyperascent.trajectory._optimize_free_turns import finish_free_turning
from hyperascent.trajectory._optimize_ipopt import (
    callback_class,
    casadi_module,
    central_difference,
)
from hyperascent.trajectory._optimize_problem import Problem
from hyperascent.trajectory._optimize_turns import TurningProblem

__all__ = ["free_turning_ipopt_schedule"]

#: Bounds of ν [-], as on the constant-q own turns (``_optimize_turns_ipopt``).
_RATIO_BOUNDS = (1e-3, 1e3)


class _FreeEquivalentPoint:
    """The model at (x, f', y = q / q_ref) and each node's constant-q climb at y.

    Methods take (n,) arrays and return lists of (n,) arrays; partials are listed
    output by output, the inputs inner (x, f', y).
    """

    def __init__(self, base: Problem, pricing, q_ref: float, covered: tuple[float, float]):
        self.pricing, self.mach, self.q_ref = pricing, base.path.mach, q_ref
        self.y_low, self.y_high = covered[0] / q_ref, covered[1] / q_ref

    def flow(self, x, f, y):
        """[mdot_f(M, x, f', q)] [kg/s], past the axes to first order."""
        return [np.asarray(self.pricing.flow(self.mach, x, f, y * self.q_ref), dtype=float)]

    def flow_partials(self, x, f, y):
        """[∂mdot/∂x [kg/m], ∂mdot/∂f' [kg/s], ∂mdot/∂y [kg/s]]."""
        d_x, d_f = self.pricing.flow_gradient(self.mach, x, f, y * self.q_ref)
        (d_y,) = central_difference(lambda v: self.flow(x, f, v), y, self.y_low, self.y_high)
        return [np.asarray(d_x, dtype=float), np.asarray(d_f, dtype=float), d_y]

    def envelope(self, x, f, y):
        """[a_max(M, f', q)] [m/s^2], 0 where nothing trims."""
        top = self.pricing.envelope(self.mach, f, y * self.q_ref)
        return [np.nan_to_num(np.asarray(top, dtype=float), nan=0.0)]

    def envelope_partials(self, x, f, y):
        """[0, ∂a_max/∂f' [m/s^2], ∂a_max/∂y [m/s^2]]."""
        d_f = np.nan_to_num(self.pricing.envelope_slope(self.mach, f, y * self.q_ref))
        (d_y,) = central_difference(lambda v: self.envelope(x, f, v), y, self.y_low,
                                    self.y_high)
        return [np.zeros_like(d_f), d_f, d_y]

    def climb(self, y):
        """[k_q [s^2/m], l [s^3/m^2], A [m/s^2], B [m/s^2]] of each node's climb at q."""
        nodes = free_path(self.mach, y * self.q_ref)
        turn = MapTurn.at(self.mach, nodes.speed, nodes.altitude, nodes.dynamic_pressure)
        return [turn.slope, turn.turn, turn.cosine, turn.constant]

    def climb_partials(self, y):
        """d/dy of :meth:`climb` (central differences)."""
        return central_difference(self.climb, y, self.y_low, self.y_high)


def _callbacks(ca, functions, n: int) -> dict:
    """CasADi callbacks of the model (x, f', y) and of the path and climbs (y), with partials."""
    node_callback = callback_class(ca)
    made = {}
    for name, outputs, inputs in (("flow", 1, 3), ("envelope", 1, 3), ("climb", 4, 1)):
        owner = functions["point"]
        partials = node_callback(f"{name}_partials", n, getattr(owner, f"{name}_partials"),
                                 outputs * inputs, inputs=inputs)
        made[name] = node_callback(name, n, getattr(owner, name), outputs, partials,
                                   inputs=inputs)
        made[f"{name}_partials"] = partials
    for name, outputs in (("path", 2), ("level", 1)):
        owner = functions["path"]
        partials = node_callback(f"{name}_partials", n, getattr(owner, f"{name}_partials"),
                                 outputs, inputs=1)
        made[name] = node_callback(name, n, getattr(owner, name), outputs, partials, inputs=1)
        made[f"{name}_partials"] = partials
    return made


def _turn_rates(ca, a, speed, altitude, slope, n: int):
    """(γ [rad], dγ/dV at the nodes [rad s/m]): the compact stencil of the module docstring."""
    chord = (altitude[1:] - altitude[:-1]) / (speed[1:] - speed[:-1])
    mid_speed = 0.5 * (speed[1:] + speed[:-1])
    segment = ca.asin(0.5 * (a[1:] + a[:-1]) * chord / mid_speed)
    gamma = ca.asin(a * slope)
    first = (segment[0] - gamma[0]) / (0.5 * (speed[1] - speed[0]))
    last = (gamma[n - 1] - segment[n - 2]) / (0.5 * (speed[n - 1] - speed[n - 2]))
    if n == 2:
        return gamma, ca.vertcat(first, last)
    inside = (segment[1:] - segment[:-1]) / (0.5 * (speed[2:] - speed[:-2]))
    return gamma, ca.vertcat(first, inside, last)


def free_turning_nlp(base: Problem, empty_mass: float, q_low, q_high, max_angle: float,
                     end_sines, scale: float):
    """Build the NLP of the module docstring in CasADi symbols, with its bounds.

    Parameters
    ----------
    base, empty_mass, q_low, q_high, max_angle, end_sines
        As :func:`free_turning_ipopt_schedule`.
    scale : float
        U, the fuel that w = u / U is scaled by [kg].

    Returns
    -------
    nlp : dict
        ``{"x": (a, y, w, ν), "f": w_n, "g": rows}``.
    bounds : tuple of numpy.ndarray
        (lbx, ubx, lbg, ubg).
    q_ref : float
        The dynamic pressure y is scaled by [Pa].
    keep : dict
        The callbacks and the expressions a caller may evaluate (``"balance"``: the
        normal balance; ``"kappa"``, ``"slope"``: κ and k): CasADi holds no Python
        reference to the callbacks, so they must outlive every use of ``nlp``.
    """
    ca = casadi_module()
    n = base.path.size
    q_ref = float(np.max(q_high))
    covered = tuple(float(v) for v in base.model.dynamic_pressure_range)
    pricing = TurningProblem(base, empty_mass).pricing
    functions = {"point": _FreeEquivalentPoint(base, pricing, q_ref, covered),
                 "path": _FreeNodeFunctions(base, q_ref, covered)}
    made = _callbacks(ca, functions, n)

    capacity, f_start = base.capacity, base.fuel_fraction_start
    share = empty_mass / capacity
    a, y, w, nu = (ca.MX.sym(name, n) for name in ("a", "y", "w", "nu"))
    speed, altitude = made["path"](y)
    level = made["level"](y)
    climb_slope, turn, cosine, constant = made["climb"](y)
    g = gravity(altitude)
    slope = climb_slope + (_chord(ca, speed, altitude, n) - level) / speed
    kappa = (1.0 + g * slope) / (1.0 + g * climb_slope)
    gamma, rate = _turn_rates(ca, a, speed, altitude, slope, n)
    path_value = speed * a * rate + cosine * ca.cos(gamma) + constant
    x = kappa * a / nu
    c = ca.sqrt(1.0 - (x * climb_slope) ** 2)
    balance = nu * (speed * turn * x**2 / c + cosine * c + constant) - path_value

    fraction = f_start - scale * w / capacity
    f_eq = nu * fraction + (nu - 1.0) * share
    fuel_rate = made["flow"](x, f_eq, y) / a
    trapezoid = (w[1:] - w[:-1]
                 - 0.5 * (speed[1:] - speed[:-1]) * (fuel_rate[:-1] + fuel_rate[1:]) / scale)
    ends = ca.vertcat(end_sines[0] - a[0] * slope[0], a[n - 1] * slope[n - 1] - end_sines[1])
    rows = [trapezoid, balance, made["envelope"](x, f_eq, y) - x, f_eq, x,
            *climb_and_order_rows(speed, altitude, a, max_angle, n), ends]
    inf = np.inf
    low_g = [np.zeros(n - 1), np.zeros(n), np.zeros(n), np.full(n, pricing.low),
             np.full(n, pricing.a_low), *[np.zeros(n - 1)] * 4, np.zeros(n - 1), np.zeros(2)]
    high_g = [np.zeros(n - 1), np.zeros(n), np.full(n, inf),
              np.full(n, pricing.high + pricing.reach),
              np.full(n, pricing.a_high + pricing.a_reach if np.isfinite(pricing.a_high)
                      else inf), *[np.full(n - 1, inf)] * 4, np.full(n - 1, inf),
              np.full(2, inf)]
    nlp = {"x": ca.vertcat(a, y, w, nu), "f": w[n - 1], "g": ca.vertcat(*rows)}

    w_high = np.full(n, f_start * capacity / scale)  # the vehicle's own fuel stays >= 0
    w_high[0] = 0.0
    lbx = np.concatenate([np.full(n, base.min_acceleration), q_low / q_ref, np.zeros(n),
                          np.full(n, _RATIO_BOUNDS[0])])
    ubx = np.concatenate([base.acceleration_box((q_low, q_high)), q_high / q_ref, w_high,
                          np.full(n, _RATIO_BOUNDS[1])])
    keep = {**made, "balance": balance, "kappa": kappa, "slope": slope,
            "variables": (a, y, w, nu)}
    return nlp, (lbx, ubx, np.concatenate(low_g), np.concatenate(high_g)), q_ref, keep


def free_turning_ipopt_schedule(base: Problem, empty_mass: float, q_low, q_high,
                                max_angle: float, end_sines, starts,
                                max_iterations: int = 500):
    """Best Ipopt optimum of (a, q) priced on the path's own turns (module docstring).

    Parameters
    ----------
    base, empty_mass, q_low, q_high, max_angle, end_sines
        As :func:`~hyperascent.trajectory._optimize_free_turns.free_turning_schedule`
        (model and Mach nodes with ``climb_gravity``; m_e [kg]; q bounds per node [Pa];
        largest |γ| [rad]; the end angles' sines [-]).
    starts : list of (numpy.ndarray, numpy.ndarray)
        Starting (a [m/s^2], q [Pa]) schedules; ν and the fuel of each are its own.
    max_iterations : int
        Ipopt iterations per start.

    Returns
    -------
    acceleration, dynamic_pressure, converged, message
        As :func:`~hyperascent.trajectory._optimize_free_turns.free_turning_schedule`
        (each feasible start also competes as it is), with Ipopt's success in place of
        SLSQP's.
    """
    if not base.climb_gravity:
        raise InputError("climb_gravity", False, "True on a free path's own turns")
    ca = casadi_module()
    n = base.path.size
    a_first = np.asarray(starts[0][0], dtype=float)
    q_first = np.clip(np.asarray(starts[0][1], dtype=float), q_low, q_high)
    first = TurningProblem(free_problem(base, q_first), empty_mass)
    scale = max(float(first.fuel_profile(a_first).burnt[-1]), 1e-12)
    nlp, (lbx, ubx, lbg, ubg), q_ref, _keep = free_turning_nlp(
        base, empty_mass, q_low, q_high, max_angle, end_sines, scale)
    options = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
               "ipopt.max_iter": int(max_iterations), "ipopt.tol": 1e-10,
               "ipopt.hessian_approximation": "limited-memory",
               "ipopt.bound_relax_factor": 0.0, **WARM_START}
    solver = ca.nlpsol("free_own_turn_ascent", "ipopt", nlp, options)
    a_low, a_high = lbx[:n], ubx[:n]
    w_high = ubx[2 * n:3 * n]
    sine = float(np.sin(max_angle))

    def solve(a0, q0):
        a0 = np.clip(a0, a_low, a_high)
        turning = TurningProblem(free_problem(base, q0), empty_mass)
        w0 = np.clip(turning.fuel_profile(a0).burnt / scale, 0.0, w_high)
        nu0 = np.clip(turning.ratio(a0)[0], *_RATIO_BOUNDS)
        found = solver(x0=np.concatenate([a0, q0 / q_ref, w0, nu0]), lbx=lbx, ubx=ubx,
                       lbg=lbg, ubg=ubg)
        stats = solver.stats()
        solution = np.asarray(found["x"], dtype=float).ravel()
        return (solution[:n], solution[n:2 * n] * q_ref, bool(stats["success"]),
                int(stats["iter_count"]))

    return best_of_starts(
        "Ipopt on its own turns (CasADi, full space, limited-memory Hessian)", starts,
        q_low, q_high, solve,
        lambda a, q: finish_free_turning(base, empty_mass, a, q, q_low, q_high, sine,
                                         end_sines),
        errors=(ConvergenceError, InputError, RuntimeError), keep_starts=True)
