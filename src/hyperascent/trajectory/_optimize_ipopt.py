"""Direct optimisation of a_1..a_n with Ipopt through CasADi: the full-space (simultaneous) form.

The SLSQP path (:mod:`~hyperascent.trajectory._optimize_direct`) eliminates
the fuel burnt u_i and works with the dense n × n sensitivities ∂u_i/∂a_j:
its subproblems cost O(n^3). Here both a_i and u_i are variables and Eq. (15)
is kept as n − 1 equality constraints, so every Jacobian is banded:

    minimise    u_n / U
    subject to  u_i − u_i−1 − ½ ΔV_i (mdot_i−1 / a_i−1 + mdot_i / a_i) = 0,   i = 2..n
                a_max(M_i, f_i, q_i) − a_i >= 0,   f_i = f_1 − u_i / C
                u_1 = 0,   a_min <= a_i <= a_box,i,   f_i within the model's fuel fractions

(U the fuel of the first start, a scale). Ipopt (Wächter & Biegler, Math.
Program. 106, 2006), the interior-point solver CasADi bundles in its wheel,
solves it with the exact first derivatives of the model
(``fuel_mass_flow_gradient``) and a Hessian of the Lagrangian whose blocks
are 2 × 2 per node (the model at node i depends on a_i and f_i only):
∂²mdot/∂a², ∂²mdot/∂a∂f, ∂²mdot/∂f² by central differences of the exact
gradient, and ∂a_max/∂f, ∂²a_max/∂f² by central differences of the envelope
(the FuelFlowModel protocol provides neither). The model enters CasADi as
callbacks evaluated on all nodes at once (:class:`_NodeCallback`), so any
:class:`~hyperascent.trajectory.protocol.FuelFlowModel` works.

Every result is projected onto the envelope as the SLSQP path's is
(:meth:`Problem.follow_envelope`), so the two are compared on the same footing.
"""

from __future__ import annotations

import functools

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._optimize_direct import best_of_starts, fuel_scale
from hyperascent.trajectory._optimize_problem import Problem

__all__ = ["callback_class", "casadi_module", "central_difference", "ipopt_schedule",
           "second_partials"]

#: Relative step of the central differences of the second derivatives [-].
_RELATIVE_STEP = 1e-5
#: Points each callback remembers (oldest forgotten first).
_MEMORY = 8


def casadi_module():
    """Import CasADi or say how to install it."""
    try:
        import casadi
    except ImportError:  # pragma: no cover - casadi is a test dependency
        raise InputError("solver", "ipopt", "'slsqp', or 'ipopt' once CasADi is installed "
                         "(pip install 'hyperascent[ipopt]')") from None
    return casadi


def central_difference(function, x: np.ndarray, low: float, high: float) -> list[np.ndarray]:
    """d(function)/dx by a central difference kept within [low, high] (one-sided at a bound).

    ``function`` maps x (n,) to a list of arrays (n,); the result is the list of their
    derivatives, node by node.
    """
    step = _RELATIVE_STEP * np.maximum(1.0, np.abs(x))
    up, down = np.minimum(x + step, high), np.maximum(x - step, low)
    return [(u - d) / (up - down) for u, d in zip(function(up), function(down), strict=True)]


def second_partials(partials, args: list[np.ndarray], limits: list[tuple[float, float]]
                    ) -> list[np.ndarray]:
    """Second partials of node functions: central differences of their first partials.

    Parameters
    ----------
    partials : callable
        ``partials(*args)`` returns the list of first partials (n,) of the outputs.
    args : list of numpy.ndarray
        The inputs (n,) at which to differentiate.
    limits : list of (float, float)
        The range each input may be moved within (one-sided differences at its ends).

    Returns
    -------
    list of numpy.ndarray
        ∂(partial k)/∂(input j), listed partial by partial, the inputs inner (the order
        of the outputs of a CasADi Jacobian, ``jac_o0_i0, jac_o0_i1, ...``).
    """
    along = [central_difference(lambda x, j=j: partials(*args[:j], x, *args[j + 1:]), args[j],
                                *limits[j]) for j in range(len(args))]
    return [along[j][k] for k in range(len(along[0])) for j in range(len(args))]


class _NodeFunctions:
    """The model on the nodes as vector functions of (a, f): values, first and second partials.

    Each method takes a (n,) [m/s^2] and f (n,) [-] and returns a list of (n,)
    arrays; the partials are listed output by output, a before f.
    """

    def __init__(self, problem: Problem):
        self.problem = problem
        self.nodes = np.arange(problem.path.size)
        self.fraction_low, self.fraction_high = problem.fraction_bounds
        self.acceleration_low = problem.acceleration_floor
        self.acceleration_high = problem.acceleration_ceiling

    def _fraction(self, f: np.ndarray) -> np.ndarray:
        return np.clip(f, self.fraction_low, self.fraction_high)

    def flow(self, a, f):
        """[mdot_f] [kg/s]."""
        return [self.problem.flow(self.nodes, a, self._fraction(f))]

    def flow_partials(self, a, f):
        """[∂mdot/∂a [kg/m], ∂mdot/∂f [kg/s]] (the model's exact gradient)."""
        return list(self.problem.flow_gradient(self.nodes, a, self._fraction(f)))

    def flow_second(self, a, f):
        """[∂²/∂a², ∂²/∂a∂f, ∂²/∂f∂a, ∂²/∂f²] of mdot_f, central differences of the gradient."""
        return second_partials(self.flow_partials, [a, self._fraction(f)], self.limits)

    @property
    def limits(self) -> list[tuple[float, float]]:
        """The ranges of a [m/s^2] and f [-] the differences stay within."""
        return [(self.acceleration_low, self.acceleration_high),
                (self.fraction_low, self.fraction_high)]

    def envelope(self, a, f):
        """[a_max] [m/s^2], 0 where nothing trims (so that no a > 0 is feasible there)."""
        return [np.nan_to_num(self.problem.envelope(self.nodes, self._fraction(f)), nan=0.0)]

    def envelope_partials(self, a, f):
        """[∂a_max/∂a = 0, ∂a_max/∂f [m/s^2]] (central difference of the envelope)."""
        slope = np.nan_to_num(self.problem.envelope_slope(self.nodes, self._fraction(f)))
        return [np.zeros_like(slope), slope]

    def envelope_second(self, a, f):
        """[0, 0, 0, ∂²a_max/∂f²] [m/s^2], a central difference of the slope."""
        curvature = central_difference(lambda x: self.envelope_partials(a, x)[1:],
                                       self._fraction(f), self.fraction_low,
                                       self.fraction_high)[0]
        zero = np.zeros_like(curvature)
        return [zero, zero, zero, curvature]


@functools.cache
def callback_class(ca):
    """Return the CasADi callback class (defined once CasADi is imported)."""

    class _NodeCallback(ca.Callback):
        """Vector function of ``inputs`` node vectors (a, f by default) on all nodes at once.

        Node i's outputs depend on node i's inputs only: the Jacobians are diagonal.
        ``derivative`` is the callback of the partials (listed output by output, the
        inputs inner); without one the function has no derivatives.
        """

        def __init__(self, name: str, size: int, function, outputs: int, derivative=None,
                     inputs: int = 2):
            ca.Callback.__init__(self)
            self.size, self.function, self.outputs = size, function, outputs
            self.derivative, self.inputs = derivative, inputs
            self.memory: dict[bytes, list] = {}  # CasADi asks again for the same point
            self.construct(name, {})

        def get_n_in(self):
            return self.inputs

        def get_n_out(self):
            return self.outputs

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(self.size, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(self.size, 1)

        def eval(self, arg):
            args = [np.asarray(x, dtype=float).ravel() for x in arg]
            key = b"".join(x.tobytes() for x in args)
            if key not in self.memory:
                if len(self.memory) >= _MEMORY:
                    self.memory.pop(next(iter(self.memory)))
                self.memory[key] = [ca.DM(value) for value in self.function(*args)]
            return self.memory[key]

        def has_jac_sparsity(self, output, input):
            return True

        def get_jac_sparsity(self, output, input, symmetric):
            return ca.Sparsity.diag(self.size)  # node i depends on a_i and f_i only

        def has_jacobian(self):
            return self.derivative is not None

        def get_jacobian(self, name, inames, onames, opts):
            args = [ca.MX.sym(f"in{j}", self.size) for j in range(self.inputs)]
            nominal = [ca.MX.sym(f"out{k}", self.size) for k in range(self.outputs)]
            partials = self.derivative(*args)
            partials = partials if isinstance(partials, (list, tuple)) else [partials]
            blocks = [ca.diag(p) for p in partials]  # jac_o0_i0, jac_o0_i1, jac_o1_i0, ...
            return ca.Function(name, [*args, *nominal], blocks, inames, onames, opts)

    return _NodeCallback


def _bounds(problem: Problem, functions: _NodeFunctions, scale: float):
    """Bounds of x = (a, u / scale) and of g = (trapezoid residuals, envelope margins).

    a within [a_min, :meth:`Problem.acceleration_box`] (as the SLSQP path), the fuel burnt
    keeping the fraction inside what the model covers, u_1 = 0; the residuals zero and
    the margins >= 0.
    """
    n = problem.path.size
    capacity, f_start = problem.capacity, problem.fuel_fraction_start
    w_low = np.full(n, max(0.0, (f_start - functions.fraction_high) * capacity / scale))
    w_high = np.full(n, (f_start - functions.fraction_low) * capacity / scale)
    w_low[0] = w_high[0] = 0.0
    lbx = np.concatenate([np.full(n, functions.acceleration_low), w_low])
    ubx = np.concatenate([problem.acceleration_box(), w_high])
    lbg = np.zeros(2 * n - 1)
    ubg = np.concatenate([np.zeros(n - 1), np.full(n, np.inf)])
    return lbx, ubx, lbg, ubg


def ipopt_schedule(problem: Problem, starts: list[np.ndarray], max_iterations: int = 500,
                   hessian: str = "exact") -> tuple[np.ndarray, bool, str]:
    """Return the best Ipopt optimum over ``starts``, projected onto the envelope.

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    starts : list of numpy.ndarray
        Starting schedules [m/s^2]; the fuel of each start is its starting u.
    max_iterations : int
        Ipopt iterations per start.
    hessian : {"exact", "limited-memory"}
        The module docstring's 2 × 2 blocks per node, or Ipopt's L-BFGS approximation.

    Returns
    -------
    acceleration : numpy.ndarray
        The best schedule found [m/s^2].
    converged : bool
        Whether Ipopt reported success for it, or for another start within 1e-8
        relative of its fuel.
    message : str
        Starts, successes, iterations and the spread of the converged optima.
    """
    if hessian not in ("exact", "limited-memory"):
        raise InputError("hessian", hessian, "'exact' or 'limited-memory'")
    ca = casadi_module()
    node_callback = callback_class(ca)
    n = problem.path.size
    functions = _NodeFunctions(problem)
    flow_second = node_callback("flow_second", n, functions.flow_second, 4)
    flow_partials = node_callback("flow_partials", n, functions.flow_partials, 2, flow_second)
    flow = node_callback("flow", n, functions.flow, 1, flow_partials)
    envelope_second = node_callback("envelope_second", n, functions.envelope_second, 4)
    envelope_partials = node_callback("envelope_partials", n, functions.envelope_partials, 2,
                                      envelope_second)
    envelope = node_callback("envelope", n, functions.envelope, 1, envelope_partials)

    capacity, f_start = problem.capacity, problem.fuel_fraction_start
    scale = fuel_scale(problem, starts)
    a, w = ca.MX.sym("a", n), ca.MX.sym("w", n)  # w = u / scale
    fraction = f_start - scale * w / capacity
    rate = flow(a, fraction) / a
    steps = ca.DM(problem.steps)
    trapezoid = w[1:] - w[:-1] - 0.5 * steps * (rate[:-1] + rate[1:]) / scale
    margin = envelope(a, fraction) - a
    nlp = {"x": ca.vertcat(a, w), "f": w[-1], "g": ca.vertcat(trapezoid, margin)}
    options = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False,
               "ipopt.max_iter": int(max_iterations), "ipopt.tol": 1e-10,
               "ipopt.hessian_approximation": hessian, "ipopt.bound_relax_factor": 0.0}
    solver = ca.nlpsol("ascent", "ipopt", nlp, options)

    lbx, ubx, lbg, ubg = _bounds(problem, functions, scale)
    w_low, w_high = lbx[n:], ubx[n:]

    results, failure = [], None
    for start in starts:
        x0 = np.clip(np.asarray(start, dtype=float), lbx[:n], ubx[:n])
        try:
            w0 = np.clip(problem.fuel_profile(x0).burnt / scale, w_low, w_high)
            found = solver(x0=np.concatenate([x0, w0]), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
            stats = solver.stats()
            x = np.asarray(found["x"], dtype=float).ravel()[:n]
            projected = problem.follow_envelope(x, problem.min_acceleration)
            used = float(problem.fuel_profile(projected).burnt[-1])
        except (ConvergenceError, InputError, RuntimeError) as error:
            failure = error
            continue
        results.append((used, bool(stats["success"]), projected, int(stats["iter_count"])))
    return best_of_starts(f"Ipopt (CasADi, {hessian} Hessian)", len(starts), results, failure)
