r"""An ascent priced with each node's own turn: the normal balance in the solvers.

:class:`~hyperascent.trajectory._optimize_problem.Problem` prices node i at the
map's trim (M_i, a_i, f_i, q), which flies the constant-q climb at constant a
(Eq. 12). A schedule whose a changes turns otherwise (γ̇ = γ̇_q + (ȧ / a) tan γ
at constant q) and needs another lift. :class:`TurningProblem` prices every
node at the map point that holds its own turn (:mod:`~hyperascent.trajectory.normal_balance`),

    mdot_i = mdot_f(M_i, κ_i a_i / ν_i, ν_i f_i + (ν_i − 1) m_e / C, q_i),

ν(a) from :class:`~hyperascent.trajectory._turns.PathTurns` (a function of
a_i−1, a_i, a_i+1 and not of the fuel; κ = 1 at constant q, and on a free path's
fixed q the tangential factor, :mod:`~hyperascent.trajectory._optimize_free_turns`
choosing the q), extended to first order past the map's
axes as :func:`~hyperascent.trajectory.normal_balance.normal_balance` does
(:class:`~hyperascent.trajectory._turn_pricing.Pricing`). The envelope is the
equivalent point's, κ_i a_i / ν_i <= a_max(M_i, f'_i, q_i), and the direct solver also
keeps every equivalent point within the model's reach
(:meth:`TurningProblem.inequalities`).

Its fuel recursion is Eq. (15) as in ``Problem``; the forward sensitivities
are the same with the row α_i (∂r_i/∂a at fixed fuel) no longer on the
diagonal alone:

    S_i (1 + ½ ΔV_i γ_i) = S_i−1 + ½ ΔV_i (R_i−1 + α_i),   R_i = α_i − γ_i S_i,
    α_i = (∂mdot_i/∂a)|_u / a_i − (mdot_i / a_i²) e_i,   γ_i = ν_i (∂mdot/∂f')_i / (a_i C),
    (∂mdot_i/∂a_j)|_u = (∂mdot/∂a')_i (δ_ij / ν_i − a_i ∂ν_i/∂a_j / ν_i²)
                        + (∂mdot/∂f')_i (f_i + m_e / C) ∂ν_i/∂a_j.

A schedule is put on this envelope (:meth:`TurningProblem.project`) by a
semismooth Newton method on min(target_i − a_i, ν_i a_max(f'_i) − a_i) = 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._free_normal import equivalent_fraction
from hyperascent.trajectory._optimize_path import flight_path_angle
from hyperascent.trajectory._optimize_problem import FuelProfile, Problem, sweep_fuel
from hyperascent.trajectory._turn_pricing import Pricing
from hyperascent.trajectory._turns import PathTurns
from hyperascent.trajectory.fuel import node_fuel_history
from hyperascent.trajectory.schedule import trajectory_on_path

__all__ = ["CONCAVITY_TOLERANCE", "LIFT_STEP", "TurningProblem", "forward_sensitivity",
           "turning_trajectory"]

#: Relative step of a node's normal force for the concavity check of its fit [-].
LIFT_STEP = 0.05
#: A node's fit counts as concave in the lift when the second difference of its fuel flow
#: over the normal force P (1 ± ``LIFT_STEP``) is below −this × its flow [-]: it keeps the
#: fit error of a vehicle whose flow is linear in the lift (the force-only one) from
#: counting.
CONCAVITY_TOLERANCE = 1e-6


@dataclass
class TurningProblem:
    """A :class:`Problem` whose nodes are priced with their own turns (module docstring).

    Attributes
    ----------
    problem : Problem
        The constant-q problem (its model, nodes, fuel at the start, a_min).
    empty_mass : float
        m_e [kg], > 0.
    fuel_fraction_reach : float
        How far past the model's fuel fractions f' is priced, to first order [-].
    end_accelerations : tuple of float, optional
        (a_1, a_n) held fixed [m/s^2], and with them the flight-path angles at both
        ends (sin γ = a (dh/dV)_q / V): the direct solver's bounds and
        :meth:`project`'s target there. None: the ends are free.
    turns : PathTurns
        ν(a) of the path's nodes (constant q or free, :meth:`PathTurns.on_path`).
    kappa : numpy.ndarray
        κ_i, a' = κ a / ν [-] (1 at constant q).
    """

    problem: Problem
    empty_mass: float
    fuel_fraction_reach: float = 0.1
    end_accelerations: tuple[float, float] | None = None
    turns: PathTurns = field(init=False, repr=False)
    pricing: Pricing = field(init=False, repr=False)

    def __post_init__(self):
        self.turns = PathTurns.on_path(self.problem.path)
        self.kappa = self.turns.factor
        self.pricing = Pricing(self.problem.model, self.fuel_fraction_reach, self.empty_mass)
        self._key: bytes | None = None

    # the Problem's attributes the direct solver reads
    @property
    def path(self):
        """The nodes (:class:`~hyperascent.trajectory._optimize_path.Path`)."""
        return self.problem.path

    @property
    def capacity(self) -> float:
        """Fuel mass of full tanks C [kg]."""
        return self.problem.capacity

    @property
    def min_acceleration(self) -> float:
        """Lowest acceleration a schedule may use [m/s^2]."""
        return self.problem.min_acceleration

    @property
    def fuel_fraction_start(self) -> float:
        """Fuel on board at the first node over C [-]."""
        return self.problem.fuel_fraction_start

    def acceleration_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Return the Problem's bounds on a_i [m/s^2], the ends held by ``end_accelerations``."""
        low, high = self.problem.acceleration_bounds()
        if self.end_accelerations is not None:
            low[[0, -1]] = high[[0, -1]] = self.end_accelerations
        return low, high

    def ratio(self, acceleration) -> tuple[np.ndarray, np.ndarray]:
        """(ν [-], ∂ν/∂a [s^2/m]) of a schedule [m/s^2], the last one cached."""
        a = np.asarray(acceleration, dtype=float)
        if a.tobytes() != self._key:
            self._ratio = self.turns.ratio(a)
            self._key = a.tobytes()
        return self._ratio

    def equivalent_fraction(self, nu, fraction) -> np.ndarray:
        """Return f' = ν f + (ν − 1) m_e / C [-] (:func:`._free_normal.equivalent_fraction`)."""
        return equivalent_fraction(nu, fraction, self.empty_mass, self.capacity)

    def _flow(self, a, nu, fraction) -> np.ndarray:
        p = self.path
        return np.asarray(self.pricing.flow(p.mach, self.kappa * a / nu,
                                            self.equivalent_fraction(nu, fraction),
                                            p.dynamic_pressure), dtype=float)

    def fuel_profile(self, acceleration, max_sweeps: int = 100) -> FuelProfile:
        """Solve Eq. (15) with each node priced on its own turn, all nodes at once.

        Parameters
        ----------
        acceleration : array_like
            a_i at each node [m/s^2], > 0.
        max_sweeps : int
            Fixed-point sweeps (a contraction with factor ≈ Σ ½ ΔV ν ∂mdot/∂f' / (a C)).

        Returns
        -------
        FuelProfile
            Fuel burnt [kg], the equivalent points' flow [kg/s] and the fuel on board [-].

        Raises
        ------
        InputError
            If the schedule needs negative lift somewhere.
        ConvergenceError
            If the model returns a non-finite flow or the sweeps do not settle.
        """
        a = np.asarray(acceleration, dtype=float)
        nu = self.ratio(a)[0]
        fraction = self.problem.fraction
        burnt = sweep_fuel(lambda u: self._flow(a, nu, fraction(u)) / a, self.problem.steps,
                           self.problem.tolerance, max_sweeps)
        if burnt is None:
            raise ConvergenceError(f"the fuel along the schedule did not settle in "
                                   f"{max_sweeps} sweeps")
        return FuelProfile(burnt, self._flow(a, nu, fraction(burnt)), fraction(burnt))

    def _partials(self, a, profile: FuelProfile):
        """(ν, ∂ν/∂a, f', ∂mdot/∂a', ∂mdot/∂f') along a schedule and its fuel."""
        nu, d_nu = self.ratio(a)
        p = self.path
        f_eq = self.equivalent_fraction(nu, profile.fraction)
        d_a, d_f = self.pricing.flow_gradient(p.mach, self.kappa * a / nu, f_eq,
                                              p.dynamic_pressure)
        return nu, d_nu, f_eq, d_a, d_f

    def rate_partials(self, acceleration, profile: FuelProfile
                      ) -> tuple[np.ndarray, np.ndarray]:
        """(α_ij = ∂r_i/∂a_j at fixed fuel [kg s^3/m^2], γ_i = ∂r_i/∂u_i [s/m]), r = mdot / a.

        As the module docstring's: γ_i = ν_i (∂mdot/∂f')_i / (a_i C).
        """
        a = np.asarray(acceleration, dtype=float)
        nu, d_nu, _f_eq, d_a, d_f = self._partials(a, profile)
        share = self.empty_mass / self.capacity
        kappa = self.kappa
        explicit = (d_f * (profile.fraction + share) - d_a * kappa * a / nu**2)[:, None] * d_nu
        diagonal = np.diag_indices(a.size)
        explicit[diagonal] += d_a * kappa / nu
        alpha = explicit / a[:, None]
        alpha[diagonal] -= profile.flow / a**2
        return alpha, nu * d_f / (a * self.capacity)

    def sensitivity(self, acceleration, profile: FuelProfile) -> np.ndarray:
        """Differentiate the implicit Eq. (15) exactly (module docstring).

        Returns
        -------
        numpy.ndarray
            S[i, j] = ∂u_i/∂a_j [kg s^2/m], shape (n, n).
        """
        alpha, gamma = self.rate_partials(acceleration, profile)
        return forward_sensitivity(alpha, gamma, self.problem.steps)

    def top(self, f_eq) -> np.ndarray:
        """a_max(M, f', q), first order in f past the model's fractions [m/s^2]."""
        p = self.path
        return self.pricing.envelope(p.mach, f_eq, p.dynamic_pressure)

    def margin(self, acceleration, profile: FuelProfile) -> np.ndarray:
        """a_max(M_i, f'_i, q) − κ_i a_i / ν_i [m/s^2] (>= 0 within the envelope)."""
        a = np.asarray(acceleration, dtype=float)
        nu = self.ratio(a)[0]
        return self.top(self.equivalent_fraction(nu, profile.fraction)) - self.kappa * a / nu

    def _equivalent_jacobians(self, a, profile: FuelProfile, sens: np.ndarray):
        """(∂f'_i/∂a_j [s^2/m], ∂(κ_i a_i/ν_i)/∂a_j [-], ∂a_max(f'_i)/∂f' [m/s^2])."""
        nu, d_nu = self.ratio(a)
        f_eq = self.equivalent_fraction(nu, profile.fraction)
        share = self.empty_mass / self.capacity
        d_f_eq = (profile.fraction + share)[:, None] * d_nu - nu[:, None] * sens / self.capacity
        d_x = -(self.kappa * a / nu**2)[:, None] * d_nu
        d_x[np.diag_indices(a.size)] += self.kappa / nu
        p = self.path
        slope = np.nan_to_num(self.pricing.envelope_slope(p.mach, f_eq, p.dynamic_pressure))
        return d_f_eq, d_x, slope

    def margin_jacobian(self, acceleration, profile: FuelProfile, sens: np.ndarray
                        ) -> np.ndarray:
        """∂(margin_i)/∂a_j [-] (``sens``: :meth:`sensitivity` of the same schedule)."""
        d_f_eq, d_x, slope = self._equivalent_jacobians(np.asarray(acceleration, dtype=float),
                                                        profile, sens)
        return slope[:, None] * d_f_eq - d_x

    def _reach_rows(self, a, f_eq):
        """Rows of the coverage constraints: (values, which of f' low/high and a' high)."""
        pricing = self.pricing
        nu = self.ratio(a)[0]
        values = [pricing.high + pricing.reach - f_eq, f_eq - pricing.low]
        if np.isfinite(pricing.a_high):
            values.append(pricing.a_high + pricing.a_reach - self.kappa * a / nu)
        return values

    def inequalities(self, acceleration, profile: FuelProfile) -> np.ndarray:
        """Return the direct solver's constraints g(a) >= 0 [m/s^2 and -].

        The :meth:`margin`, and the equivalent points within the model's reach: f' no
        more than ``fuel_fraction_reach`` above the model's top fraction and not below
        its lowest, a' within ``ACCELERATION_REACH`` above its acceleration axis. Past
        them the first-order extension is not a model of the vehicle, and an optimiser
        would find what it gets wrong (a pull-up into the last node priced at f' = 0.71
        on MAX-1B's map at 90 kPa, 0.17 kg below its envelope). The reach above the top
        fraction is there because a map whose top is the fuel on board holds no pull-up
        at all; below the lowest there is no such need, and a free path used the
        extension's error there (a fuel flow convex in the mass lies above its tangent):
        the synthetic vehicle's ends-free path dived for one node to 52 kPa and was
        priced at f' = −0.1 (ν = 0.56) for 3 kg, 0.18 %, below its true fuel.
        """
        a = np.asarray(acceleration, dtype=float)
        nu = self.ratio(a)[0]
        f_eq = self.equivalent_fraction(nu, profile.fraction)
        return np.concatenate([self.margin(a, profile), *self._reach_rows(a, f_eq)])

    def inequality_jacobian(self, acceleration, profile: FuelProfile, sens: np.ndarray
                            ) -> np.ndarray:
        """∂g/∂a of :meth:`inequalities` [-]."""
        a = np.asarray(acceleration, dtype=float)
        d_f_eq, d_x, _slope = self._equivalent_jacobians(a, profile, sens)
        rows = [self.margin_jacobian(a, profile, sens), -d_f_eq, d_f_eq]
        if np.isfinite(self.pricing.a_high):
            rows.append(-d_x)
        return np.vstack(rows)

    def project(self, acceleration, target=None, max_iterations: int = 40) -> np.ndarray:
        """Put a schedule on this envelope where it lies above it.

        Solves min(target_i − a_i, ν_i a_max(f'_i) − a_i) = 0 for all nodes at
        once by a semismooth Newton method with a backtracking line search on
        the residual's norm, from a = min(target, ``acceleration``).

        Parameters
        ----------
        acceleration : array_like
            The schedule to start from [m/s^2].
        target : array_like, optional
            Wanted a_i [m/s^2] (``numpy.inf``: the envelope); default ``acceleration``.
            With ``end_accelerations`` the ends' are those.
        max_iterations : int
            Newton iterations.

        Returns
        -------
        numpy.ndarray
            The schedule [m/s^2], residual below 1e-12 relative.

        Raises
        ------
        InputError
            If the vehicle cannot fly a_min somewhere with its own turn.
        ConvergenceError
            If the iteration does not converge.
        """
        start = np.array(acceleration, dtype=float)
        target = start.copy() if target is None else np.array(
            np.broadcast_to(np.asarray(target, float), start.shape))
        if self.end_accelerations is not None:
            start[[0, -1]] = target[[0, -1]] = self.end_accelerations
        a = np.minimum(start, target)
        n, kappa = a.size, self.kappa

        def residual(a):
            profile = self.fuel_profile(a)
            nu = self.ratio(a)[0]
            top = self.top(self.equivalent_fraction(nu, profile.fraction))
            return np.minimum(target - a, nu * top / kappa - a), profile, nu, top

        value, profile, nu, top = residual(a)
        for _ in range(max_iterations):
            scale = max(1.0, float(np.max(np.abs(a))))
            if np.all(np.isfinite(value)) and np.max(np.abs(value)) <= 1e-12 * scale:
                break
            if not np.all(np.isfinite(top)):
                raise InputError("dynamic_pressure", float(self.path.dynamic_pressure[0]),
                                 "a flight condition where the vehicle trims at every node")
            d_f_eq, _d_x, slope = self._equivalent_jacobians(a, profile,
                                                             self.sensitivity(a, profile))
            d_nu = self.ratio(a)[1]
            jacobian = (top[:, None] * d_nu + nu[:, None] * slope[:, None] * d_f_eq) \
                / kappa[:, None]
            jacobian[np.diag_indices(n)] -= 1.0
            on_target = (target - a) <= (nu * top / kappa - a)
            jacobian[on_target] = 0.0
            jacobian[on_target, np.flatnonzero(on_target)] = -1.0
            try:
                step = np.linalg.solve(jacobian, -value)
            except np.linalg.LinAlgError:
                raise ConvergenceError("the schedule's own-turn envelope was not found "
                                       "(a singular Newton system)") from None
            norm, length = float(np.linalg.norm(value)), 1.0
            for _ in range(30):
                trial = a + length * step
                try:
                    trial_value, trial_profile, trial_nu, trial_top = residual(trial)
                except (InputError, ConvergenceError):
                    trial_value = None
                if trial_value is not None and np.linalg.norm(trial_value) < norm:
                    break
                length *= 0.5
            else:
                raise ConvergenceError("the schedule's own-turn envelope was not found "
                                       "(no descent along the Newton step)")
            a, value, profile, nu, top = trial, trial_value, trial_profile, trial_nu, trial_top
        else:
            raise ConvergenceError(f"the schedule's own-turn envelope was not found in "
                                   f"{max_iterations} Newton iterations")
        low = self.min_acceleration
        if np.any(a < low * (1.0 - 1e-12)):
            i = int(np.argmin(a))
            raise InputError("dynamic_pressure", float(self.path.dynamic_pressure[i]),
                             f"a flight condition where the vehicle trims at >= min_acceleration "
                             f"= {low:g} m/s^2 with its own turn (at mach = "
                             f"{self.path.mach[i]:.6g} the envelope allows {a[i]:.6g} m/s^2)")
        return a

    def covered(self, acceleration, profile: FuelProfile) -> np.ndarray:
        """Whether the model prices each node's equivalent point within its reach, bool."""
        a = np.asarray(acceleration, dtype=float)
        nu = self.ratio(a)[0]
        return self.pricing.covered(self.equivalent_fraction(nu, profile.fraction),
                                    self.kappa * a / nu)


def _concave_nodes(turning: TurningProblem, a, nu, history) -> int:
    """How many nodes' fit is concave in the lift (:meth:`Pricing.lift_curvature`).

    The three ratios are those of the node's normal force P (1 ∓ ``LIFT_STEP``) and P
    at its own tangential force. If some node's turn cannot be moved so (a ratio that
    does not settle, or a lift that turns negative), no node is counted.
    """
    path_value = turning.turns.path_normal(a)[0]
    try:
        low, high = (turning.turns.mass_ratio(a, path_value * (1.0 + sign * LIFT_STEP))
                     for sign in (-1.0, 1.0))
    except (InputError, ConvergenceError):
        return 0
    curvature = turning.pricing.lift_curvature(turning.path.mach, turning.kappa * a,
                                               (low, nu, high), history.fuel_fraction,
                                               turning.path.dynamic_pressure)
    return int(np.count_nonzero(curvature < -CONCAVITY_TOLERANCE * history.fuel_mass_flow))


def forward_sensitivity(alpha, gamma, steps, step_terms=None) -> np.ndarray:
    """S = ∂u/∂x of Eq. (15)'s trapezoid u_i = u_i−1 + ½ ΔV_i−1 (r_i−1 + r_i), exactly.

    S_i (1 + ½ ΔV_i−1 γ_i) = S_i−1 + ½ ΔV_i−1 (R_i−1 + α_i) + T_i,  R_i = α_i − γ_i S_i.

    Parameters
    ----------
    alpha : numpy.ndarray
        ∂r_i/∂x_j at fixed fuel, shape (n, m) [kg s/m per unit of x_j], r = mdot / a.
    gamma : numpy.ndarray
        ∂r_i/∂u_i, shape (n,) [s/m] (r depends on the fuel through f = f_0 − u / C).
    steps : numpy.ndarray
        ΔV_i−1 = V_i − V_i−1, shape (n − 1,) [m/s].
    step_terms : numpy.ndarray, optional
        T_i = ½ (r_i−1 + r_i) ∂ΔV_i−1/∂x, shape (n, m) (row 0 unused): the nodes'
        speeds moving with x (free altitude).

    Returns
    -------
    numpy.ndarray
        S[i, j] = ∂u_i/∂x_j, shape (n, m).
    """
    n, m = alpha.shape
    s, r = np.zeros((n, m)), np.zeros((n, m))
    r[0] = alpha[0]
    for i in range(1, n):
        rhs = s[i - 1] + 0.5 * steps[i - 1] * (r[i - 1] + alpha[i])
        if step_terms is not None:
            rhs = rhs + step_terms[i]
        s[i] = rhs / (1.0 + 0.5 * steps[i - 1] * gamma[i])
        r[i] = alpha[i] - gamma[i] * s[i]
    return s


def turning_trajectory(turning: TurningProblem, acceleration, *, method: str, converged: bool,
                       message: str):
    """Evaluate a schedule priced on its own turns: fuel (Eq. 15), times (Eq. 18), γ (Eq. 11).

    Parameters
    ----------
    turning : TurningProblem
        The problem the schedule was chosen in.
    acceleration : array_like
        a_i [m/s^2], > 0.
    method, message : str
        Name of the optimiser and what it did; the message gains ν's range and, if any,
        the nodes priced past the model's reach (then ``converged`` is False).
    converged : bool
        Whether the optimiser reported success.

    Returns
    -------
    Trajectory
        With ``own_turn`` True: ``fuel_mass_flow`` at the equivalent points, the fuel on
        board and burnt of the vehicle itself, ``max_acceleration`` ν a_max(M, f', q) / κ;
        on a free path ``flight_path_angle`` is the priced γ, sin γ = a k
        (:class:`~hyperascent.trajectory._turns.PathTurns`), not the second-order
        slope of :func:`~hyperascent.trajectory.schedule.build_trajectory`.
    """
    path = turning.path
    a = np.asarray(acceleration, dtype=float)
    nu, kappa = turning.ratio(a)[0], turning.kappa
    history = node_fuel_history(
        path.speed, a, lambda i, fraction: turning.pricing.flow(
            path.mach[i], kappa[i] * a[i] / nu[i], turning.equivalent_fraction(nu[i], fraction),
            path.dynamic_pressure[i]),
        fuel_fraction_start=turning.fuel_fraction_start, tank_mass=turning.capacity,
        tolerance=turning.problem.tolerance)
    f_eq = turning.equivalent_fraction(nu, history.fuel_fraction)
    covered = turning.pricing.covered(f_eq, kappa * a / nu)
    message = f"{message}; own turns: ν {nu.min():.4f}–{nu.max():.4f}"
    concave = _concave_nodes(turning, a, nu, history)
    if concave:
        message += (f"; the fit's fuel flow is concave in the lift at {concave} of {a.size} "
                    f"nodes, where the vehicle's is convex: alternating turns are priced low "
                    f"there (docs/models/trajectory.md)")
    if not covered.all():
        converged = False
        message += (f"; {int(np.count_nonzero(~covered))} nodes priced past the map's reach "
                    f"(f' up to {f_eq.max():.3g})")
    # a free path reports the γ it was priced with (sin γ = a k of PathTurns), so that
    # normal_balance prices the same turns; at constant q that is Eq. (11)
    angle = flight_path_angle(path, a) if path.acceleration_factor is None \
        else turning.turns.angle(a)
    return trajectory_on_path(path, a, history, nu * turning.top(f_eq) / kappa, angle,
                              method=method, converged=converged, message=message,
                              own_turn=True)
