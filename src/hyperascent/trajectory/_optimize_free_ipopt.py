"""Free altitude with Ipopt through CasADi: a, q and the fuel burnt all variables (paper §IV.D).

The problem of :mod:`~hyperascent.trajectory._optimize_free` in the full-space
form of :mod:`~hyperascent.trajectory._optimize_ipopt`. At fixed Mach nodes
M_i the variables are a_i, x_i = q_i / q_ref and w_i = u_i / U; the speed and
altitude of a node follow from its q alone, V_i = M_i c(h_i), h_i = h(q_i, M_i)
(:func:`~hyperascent.trajectory._optimize_free.free_path`):

    minimise    w_n
    subject to  U (w_i − w_i−1) − ½ (V_i − V_i−1)(mdot_i−1 / a_i−1 + mdot_i / a_i) = 0
                a_max(M_i, f_i, q_i) − a_i >= 0,   f_i = f_1 − U w_i / C
                V_e sin γ_max ∓ a_e σ_i >= 0,  e = i−1, i          (Eq. 10, |γ| <= γ_max)
                V_i+1 − V_i >= 1e-6 (V_n − V_1)
                a_min <= a_i <= a_box,i,   q_low,i <= q_i <= q_high,i,   w_1 = 0

σ_i = (h_i − h_i−1) / (V_i − V_i−1) is segment i's slope, bounded at both of its
ends as in :mod:`~hyperascent.trajectory._optimize_free`, in CasADi symbols so
that its derivatives are exact. With
``climb_gravity`` the model is taken at a_eq,i = κ_i a_i and the envelope row
is a_max − κ_i a_i, κ_i = (V_i + g_i s_i) / (V_i + g_i s_q,i)
(:mod:`~hyperascent.trajectory._free_gravity`) in symbols too, with s the
centred chord of the nodes, g_i = g0 (r0 / (r0 + h_i))² and s_q,i (a function
of q_i) a callback. The
model (mdot_f and a_max, functions of node i's a_i, f_i, q_i) and the path
(V_i, h_i of q_i) enter as callbacks on all nodes at once: first partials
of mdot_f are the model's exact gradient, those of a_max, V and h central
differences, and the Hessian blocks (3 × 3 per node for the model, 1 × 1
for the path) central differences of the first partials. Each start's
result is finished as SLSQP's (:func:`finish_free_start`), so the two
solvers are judged alike.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._free_gravity import gravity, level_slope
from hyperascent.trajectory._optimize_free import (
    best_of_starts,
    finish_free_start,
    free_path,
    free_problem,
)
from hyperascent.trajectory._optimize_ipopt import (
    callback_class,
    casadi_module,
    central_difference,
    second_partials,
)
from hyperascent.trajectory._optimize_problem import Problem

__all__ = ["WARM_START", "climb_and_order_rows", "free_ipopt_schedule", "free_nlp"]

#: Ipopt options that keep each start where it is: the starts are feasible schedules (the
#: first the grid optimum), and each is to be polished locally. Ipopt's defaults for a
#: cold start (barrier parameter 0.1, variables pushed 1 % into their box) leave them for
#: other, often worse, stationary points of this many-optimum problem: on MAX-1B (26 nodes,
#: 8 starts, no grid start) 1896.5 kg against SLSQP's 1892.1 (docs/models/trajectory.md).
WARM_START = {"ipopt.bound_push": 1e-9, "ipopt.bound_frac": 1e-9, "ipopt.mu_init": 1e-6}


class _FreeNodeFunctions:
    """The model and the path on fixed Mach nodes as vector functions of (a, f, x = q / q_ref).

    Methods return lists of (n,) arrays; partials are listed output by output,
    the inputs inner (a, f, x).
    """

    def __init__(self, base: Problem, q_ref: float, covered: tuple[float, float]):
        self.model, self.mach, self.q_ref = base.model, base.path.mach, q_ref
        self.fraction_low, self.fraction_high = base.fraction_bounds
        # the model's acceleration: a, or κ a with gravity (which may leave a's box)
        self.acceleration_low, self.acceleration_high = (
            base.equivalent_range if base.climb_gravity
            else (base.acceleration_floor, base.acceleration_ceiling))
        self.x_low, self.x_high = covered[0] / q_ref, covered[1] / q_ref

    @property
    def limits(self) -> list[tuple[float, float]]:
        """Ranges of a [m/s^2], f [-] and x [-] the differences stay within."""
        return [(self.acceleration_low, self.acceleration_high),
                (self.fraction_low, self.fraction_high), (self.x_low, self.x_high)]

    def _fraction(self, f):
        return np.clip(f, self.fraction_low, self.fraction_high)

    def _acceleration(self, a):
        # outside the range the schedule is infeasible (a bound, or κ a's row); not asked
        return np.clip(a, self.acceleration_low, self.acceleration_high)

    def flow(self, a, f, x):
        """[mdot_f] [kg/s]."""
        return [np.asarray(self.model.fuel_mass_flow(self.mach, self._acceleration(a),
                                                     self._fraction(f), x * self.q_ref),
                           dtype=float)]

    def flow_partials(self, a, f, x):
        """[∂mdot/∂a [kg/m], ∂mdot/∂f [kg/s], ∂mdot/∂x [kg/s]] (the model's exact gradient)."""
        grad = self.model.fuel_mass_flow_gradient(self.mach, self._acceleration(a),
                                                  self._fraction(f), x * self.q_ref)
        d_a, d_f, d_q = (np.asarray(grad[k], dtype=float) for k in (1, 2, 3))
        return [d_a, d_f, d_q * self.q_ref]

    def flow_second(self, a, f, x):
        """Return the 3 × 3 second partials of mdot_f (central differences of the gradient)."""
        return second_partials(self.flow_partials, [self._acceleration(a), self._fraction(f), x],
                               self.limits)

    def envelope(self, a, f, x):
        """[a_max] [m/s^2], 0 where nothing trims (so that no a > 0 is feasible there)."""
        top = self.model.max_acceleration(self.mach, self._fraction(f), x * self.q_ref)
        return [np.nan_to_num(np.asarray(top, dtype=float), nan=0.0)]

    def envelope_partials(self, a, f, x):
        """[0, ∂a_max/∂f, ∂a_max/∂x] [m/s^2] (central differences of the envelope)."""
        (d_f,) = central_difference(lambda v: self.envelope(a, v, x), self._fraction(f),
                          self.fraction_low, self.fraction_high)
        (d_x,) = central_difference(lambda v: self.envelope(a, f, v), x, self.x_low, self.x_high)
        return [np.zeros_like(d_f), d_f, d_x]

    def envelope_second(self, a, f, x):
        """Return the 3 × 3 second partials of a_max (central differences of its partials)."""
        return second_partials(self.envelope_partials, [a, self._fraction(f), x], self.limits)

    def path(self, x):
        """[V [m/s], h [m]] of the nodes at q = x q_ref."""
        nodes = free_path(self.mach, x * self.q_ref)
        return [nodes.speed, nodes.altitude]

    def path_partials(self, x):
        """[dV/dx [m/s], dh/dx [m]] (central differences of the atmosphere)."""
        return central_difference(self.path, x, self.x_low, self.x_high)

    def path_second(self, x):
        """[d²V/dx², d²h/dx²] (central differences of the first partials)."""
        return second_partials(self.path_partials, [x], [(self.x_low, self.x_high)])

    def level(self, x):
        """[(dh/dV)_q] [s]: the constant-q slope at each node's q (``level_slope``)."""
        nodes = free_path(self.mach, x * self.q_ref)
        return [level_slope(self.mach, nodes.dynamic_pressure, nodes.speed, nodes.altitude)]

    def level_partials(self, x):
        """[d(dh/dV)_q/dx] [s] (central differences)."""
        return central_difference(self.level, x, self.x_low, self.x_high)

    def level_second(self, x):
        """[d²(dh/dV)_q/dx²] [s] (central differences of the first partial)."""
        return second_partials(self.level_partials, [x], [(self.x_low, self.x_high)])


def _chord(ca, speed, altitude, n: int):
    """dh/dV at the nodes as :func:`~hyperascent.trajectory._free_gravity.node_slope`."""
    first = (altitude[1] - altitude[0]) / (speed[1] - speed[0])
    last = (altitude[n - 1] - altitude[n - 2]) / (speed[n - 1] - speed[n - 2])
    if n == 2:
        return ca.vertcat(first, last)
    inside = (altitude[2:] - altitude[:-2]) / (speed[2:] - speed[:-2])
    return ca.vertcat(first, inside, last)


def climb_and_order_rows(speed, altitude, a, max_angle: float, n: int) -> list:
    """|γ| <= γ_max on every segment at both ends, and increasing speeds, as rows >= 0.

    V_e sin γ_max ∓ a_e σ_j at the segment's start and end (Eq. 10, four rows of n − 1,
    as :func:`~hyperascent.trajectory._free_climb.climb_rows`), then V_j+1 − V_j −
    1e-6 (V_n − V_1) (n − 1), in CasADi symbols of V [m/s], h [m] and a [m/s^2].
    """
    sine = float(np.sin(max_angle))
    segment = (altitude[1:] - altitude[:-1]) / (speed[1:] - speed[:-1])
    start, end = a[:-1] * segment, a[1:] * segment
    return [speed[:-1] * sine - start, speed[:-1] * sine + start, speed[1:] * sine - end,
            speed[1:] * sine + end, speed[1:] - speed[:-1] - 1e-6 * (speed[n - 1] - speed[0])]


def free_ipopt_schedule(base: Problem, q_low: np.ndarray, q_high: np.ndarray, max_angle: float,
                        starts: list[tuple[np.ndarray, np.ndarray]], max_iterations: int = 500,
                        hessian: str = "exact") -> tuple[np.ndarray, np.ndarray, bool, str]:
    """Best Ipopt optimum of (a, q) over ``starts``; a projected onto the envelope.

    Parameters
    ----------
    base, q_low, q_high, max_angle
        As :func:`~hyperascent.trajectory._optimize_free.free_schedule` (model and
        Mach nodes; q bounds per node [Pa]; largest |γ| [rad]).
    starts : list of (numpy.ndarray, numpy.ndarray)
        Starting (a [m/s^2], q [Pa]) schedules.
    max_iterations : int
        Ipopt iterations per start.
    hessian : {"exact", "limited-memory"}
        The module docstring's blocks, or Ipopt's L-BFGS approximation.

    Returns
    -------
    tuple
        As :func:`~hyperascent.trajectory._optimize_free.free_schedule`, with Ipopt's
        success in place of SLSQP's.
    """
    if hessian not in ("exact", "limited-memory"):
        raise InputError("hessian", hessian, "'exact' or 'limited-memory'")
    ca = casadi_module()
    n = base.path.size
    first_q = np.clip(starts[0][1], q_low, q_high)
    scale = max(float(free_problem(base, first_q).fuel_profile(starts[0][0]).burnt[-1]), 1e-12)
    nlp, (lbx, ubx, lbg, ubg), q_ref, _callbacks = free_nlp(base, q_low, q_high, max_angle, scale)
    options = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
               "ipopt.max_iter": int(max_iterations), "ipopt.tol": 1e-10,
               "ipopt.hessian_approximation": hessian, "ipopt.bound_relax_factor": 0.0,
               **WARM_START}
    solver = ca.nlpsol("free_ascent", "ipopt", nlp, options)
    a_low, a_high, w_low, w_high = lbx[:n], ubx[:n], lbx[2 * n:], ubx[2 * n:]
    sine = float(np.sin(max_angle))

    def solve(a0, q0):
        a0 = np.clip(a0, a_low, a_high)
        w0 = np.clip(free_problem(base, q0).fuel_profile(a0).burnt / scale, w_low, w_high)
        found = solver(x0=np.concatenate([a0, q0 / q_ref, w0]), lbx=lbx, ubx=ubx, lbg=lbg,
                       ubg=ubg)
        stats = solver.stats()
        solution = np.asarray(found["x"], dtype=float).ravel()
        return (solution[:n], solution[n:2 * n] * q_ref, bool(stats["success"]),
                int(stats["iter_count"]))

    return best_of_starts(f"Ipopt (CasADi, {hessian} Hessian)", starts, q_low, q_high, solve,
                          lambda a, q: finish_free_start(base, a, q, q_low, q_high, sine),
                          errors=(ConvergenceError, InputError, RuntimeError))


def free_nlp(base: Problem, q_low: np.ndarray, q_high: np.ndarray, max_angle: float,
             scale: float) -> tuple[dict, tuple, float, list]:
    """Build the free-altitude NLP of the module docstring in CasADi symbols, with bounds.

    Parameters
    ----------
    base, q_low, q_high, max_angle
        As :func:`free_ipopt_schedule`.
    scale : float
        U, the fuel that w = u / U is scaled by [kg].

    Returns
    -------
    nlp : dict
        ``{"x": (a, x, w), "f": w_n, "g": (trapezoid, margin, climb up, climb down, order)}``.
    bounds : tuple of numpy.ndarray
        (lbx, ubx, lbg, ubg).
    q_ref : float
        The dynamic pressure x is scaled by [Pa].
    callbacks : list
        The model's and the path's callbacks: CasADi holds no Python reference to
        them, so they must outlive every use of ``nlp``.
    """
    ca = casadi_module()
    node_callback = callback_class(ca)
    n = base.path.size
    q_ref = float(np.max(q_high))
    covered = tuple(float(v) for v in base.model.dynamic_pressure_range)
    functions = _FreeNodeFunctions(base, q_ref, covered)
    model = {}
    for name in ("flow", "envelope"):
        second = node_callback(f"{name}_second", n, getattr(functions, f"{name}_second"), 9,
                               inputs=3)
        partials = node_callback(f"{name}_partials", n, getattr(functions, f"{name}_partials"),
                                 3, second, inputs=3)
        model[name] = node_callback(name, n, getattr(functions, name), 1, partials, inputs=3)
    for name, outputs in (("path", 2), ("level", 1)):
        second = node_callback(f"{name}_second", n, getattr(functions, f"{name}_second"),
                               outputs, inputs=1)
        partials = node_callback(f"{name}_partials", n, getattr(functions, f"{name}_partials"),
                                 outputs, second, inputs=1)
        model[name] = node_callback(name, n, getattr(functions, name), outputs, partials,
                                    inputs=1)

    capacity, f_start = base.capacity, base.fuel_fraction_start
    a, x, w = (ca.MX.sym(name, n) for name in ("a", "x", "w"))
    fraction = f_start - scale * w / capacity
    speed, altitude = model["path"](x)
    equivalent = a
    if base.climb_gravity:
        g = gravity(altitude)
        chord = _chord(ca, speed, altitude, n)
        equivalent = a * (speed + g * chord) / (speed + g * model["level"](x))
    rate = model["flow"](equivalent, fraction, x) / a
    trapezoid = w[1:] - w[:-1] - 0.5 * (speed[1:] - speed[:-1]) * (rate[:-1] + rate[1:]) / scale
    margin = model["envelope"](equivalent, fraction, x) - equivalent
    rows = [trapezoid, margin, *climb_and_order_rows(speed, altitude, a, max_angle, n)]
    if base.climb_gravity:  # κ a within the model's accelerations
        rows.append(equivalent - base.equivalent_range[0])
    nlp = {"x": ca.vertcat(a, x, w), "f": w[-1], "g": ca.vertcat(*rows)}

    w_low = np.full(n, max(0.0, (f_start - functions.fraction_high) * capacity / scale))
    w_high = np.full(n, (f_start - functions.fraction_low) * capacity / scale)
    w_low[0] = w_high[0] = 0.0
    lbx = np.concatenate([np.full(n, base.acceleration_floor), q_low / q_ref, w_low])
    ubx = np.concatenate([base.acceleration_box((q_low, q_high)), q_high / q_ref, w_high])
    inequalities = n + 5 * (n - 1) + (n if base.climb_gravity else 0)
    lbg = np.zeros(n - 1 + inequalities)
    ubg = np.concatenate([np.zeros(n - 1), np.full(inequalities, np.inf)])
    callbacks = list(model.values())  # CasADi keeps no reference: the caller must
    return nlp, (lbx, ubx, lbg, ubg), q_ref, callbacks

