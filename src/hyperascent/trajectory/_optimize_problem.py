"""A fuel-flow model bound to the nodes of an ascent: flow, envelope, fuel and its gradient.

The fuel used along a schedule a_1..a_n is Eq. (15) with the fuel flow at
node i evaluated at the fuel on board there, f_i = f_1 − u_i / C (u_i the fuel
burnt up to node i, C the tank capacity):

    u_1 = 0,   u_i = u_i−1 + ½ (r_i−1 + r_i) ΔV_i,   r_i = mdot_f(M_i, a_i, f_i, q_i) / a_i.

:meth:`Problem.fuel_profile` solves these implicit equations for all nodes at
once by fixed-point iteration (one vectorised model call per sweep; the
iteration contracts with factor ≈ Σ ½ ΔV (∂mdot/∂f) / (a C) ≪ 1; when it is
slow, node after node with a bracketed root at each), and
:meth:`Problem.sensitivity` differentiates them exactly (forward mode):

    S_i (1 + ½ ΔV_i γ_i) = S_i−1 + ½ ΔV_i (R_i−1 + α_i e_i),   R_i = α_i e_i − γ_i S_i,

with S_i = ∂u_i/∂a, R_i = ∂r_i/∂a, α_i = (∂mdot/∂a)_i / a_i − mdot_i / a_i² and
γ_i = (∂mdot/∂f)_i / (a_i C).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory._optimize_path import Path

__all__ = ["FuelProfile", "Problem", "sweep_fuel"]

#: Fuel-fraction step of the central difference of the envelope [-].
_ENVELOPE_STEP = 1e-4


def sweep_fuel(rate_of: Callable[[np.ndarray], np.ndarray], steps: np.ndarray,
               tolerance: float, max_sweeps: int) -> np.ndarray | None:
    """Solve u = T(u) for all nodes at once by fixed-point sweeps; None if they do not settle.

    T(u)_i = Σ_k<i ½ (r_k + r_k+1) ΔV_k with r = ``rate_of(u)`` = mdot_f / a [kg s/m]
    at the fuel burnt u [kg]: Eq. (15)'s trapezoid; ``steps`` ΔV [m/s], ``tolerance`` [kg].

    Raises
    ------
    ConvergenceError
        If the model returns a non-finite flow.
    """
    burnt = np.zeros(steps.size + 1)
    for _ in range(max_sweeps):
        rate = rate_of(burnt)
        new = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * steps)])
        if not np.all(np.isfinite(new)):
            raise ConvergenceError("the fuel flow model returned a non-finite value")
        if np.max(np.abs(new - burnt)) <= tolerance:
            return new
        burnt = new
    return None


@dataclass(frozen=True)
class FuelProfile:
    """Fuel along one schedule: burnt u_i [kg], flow mdot_i [kg/s], on board f_i [-]."""

    burnt: np.ndarray
    flow: np.ndarray
    fraction: np.ndarray


@dataclass(frozen=True)
class Problem:
    """A :class:`~hyperascent.trajectory.protocol.FuelFlowModel` on the nodes of a path.

    Attributes
    ----------
    model : FuelFlowModel
        Fuel flow and envelope of the trimmed vehicle.
    path : Path
        The nodes.
    fuel_fraction_start : float
        Fuel on board at the first node over the tank capacity [-].
    min_acceleration : float
        Lowest acceleration a schedule may use [m/s^2], > 0.
    tolerance : float
        Convergence of the fuel burnt at every node [kg].
    climb_gravity : bool
        Free altitude: evaluate the model at the equivalent constant-q acceleration
        κ_i a_i of the path's own flight-path angle (the path's
        ``acceleration_factor``, :mod:`~hyperascent.trajectory._free_gravity`), so
        that the flow is mdot_f(M_i, κ_i a_i, f_i, q_i) and the envelope
        a_i <= a_max / κ_i. The free-altitude solvers build their paths' κ when it
        is set; a path without κ has κ = 1.
    """

    model: object
    path: Path
    fuel_fraction_start: float
    min_acceleration: float
    tolerance: float = 1e-10
    climb_gravity: bool = False

    @property
    def capacity(self) -> float:
        """Fuel mass of full tanks C [kg]."""
        return float(self.model.fuel_capacity)

    @property
    def steps(self) -> np.ndarray:
        """ΔV_i = V_i+1 − V_i [m/s], length n − 1."""
        return np.diff(self.path.speed)

    @property
    def acceleration_floor(self) -> float:
        """Lowest acceleration a solver may move to [m/s^2].

        a_min, or the model's lowest covered acceleration (``model.acceleration_range``)
        if that is higher.
        """
        covered = getattr(self.model, "acceleration_range", None)
        return self.min_acceleration if covered is None \
            else max(self.min_acceleration, float(covered[0]))

    @property
    def acceleration_ceiling(self) -> float:
        """Highest acceleration the model covers [m/s^2] (``model.acceleration_range`` if any)."""
        covered = getattr(self.model, "acceleration_range", None)
        return float(covered[1]) if covered is not None else np.inf

    @property
    def fraction_samples(self) -> tuple[float, float, float]:
        """Fuel fractions spanning the ascent, for bounding the envelope [-].

        The lowest fuel fraction the model covers (0, or ``model.fuel_fraction_range``'s
        lower end), the starting one and their mean.
        """
        low = min(self.fraction_bounds[0], self.fuel_fraction_start)
        return low, 0.5 * (low + self.fuel_fraction_start), self.fuel_fraction_start

    @property
    def fraction_bounds(self) -> tuple[float, float]:
        """Fuel fractions the model covers [-]: ``model.fuel_fraction_range``, else [0, 1]."""
        covered = getattr(self.model, "fuel_fraction_range", None)
        if covered is None:
            return 0.0, 1.0
        return max(0.0, float(covered[0])), min(1.0, float(covered[1]))

    def acceleration_box(self, dynamic_pressures=None) -> np.ndarray:
        """Upper bound of a_i for the direct solvers [m/s^2], per node.

        Twice the highest envelope over :attr:`fraction_samples` (above the
        envelope, not on it, so that one constraint does not appear twice in a
        solver's subproblem), within the accelerations the model covers.
        ``dynamic_pressures``: q profiles [Pa] (each (n,)) to take the envelope at
        instead of the path's (free altitude: its two bounds).
        """
        nodes = np.arange(self.path.size)
        if dynamic_pressures is None:
            box = [np.nan_to_num(self.envelope(nodes, f), nan=0.0) for f in self.fraction_samples]
        else:
            box = [np.nan_to_num(self.model.max_acceleration(self.path.mach, f, q), nan=0.0)
                   for f in self.fraction_samples for q in dynamic_pressures]
        return np.minimum(2.0 * np.maximum(np.max(box, axis=0), self.min_acceleration),
                          max(self.acceleration_ceiling, self.min_acceleration))

    def acceleration_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(a_min, :meth:`acceleration_box`) per node: the direct solvers' bounds [m/s^2]."""
        return np.full(self.path.size, self.min_acceleration), self.acceleration_box()

    def fraction(self, burnt) -> np.ndarray:
        """Fuel on board f = f_1 − u / C [-] after burning ``burnt`` [kg]."""
        return self.fuel_fraction_start - np.asarray(burnt, dtype=float) / self.capacity

    @property
    def equivalent_range(self) -> tuple[float, float]:
        """Accelerations κ a the model may be asked for [m/s^2].

        ``model.acceleration_range``, else [0, inf): thrust at least the drag.
        """
        covered = getattr(self.model, "acceleration_range", None)
        return (0.0, np.inf) if covered is None else (float(covered[0]), float(covered[1]))

    def factor(self, node) -> np.ndarray | float:
        """κ at node(s) ``node``: the path's ``acceleration_factor``, or 1 [-]."""
        kappa = self.path.acceleration_factor
        return 1.0 if kappa is None else kappa[node]

    def equivalent(self, node, acceleration) -> np.ndarray:
        """Return the model's acceleration κ a at node(s) ``node`` [m/s^2].

        With κ it is kept within :attr:`equivalent_range`: outside it the schedule
        is infeasible (the solvers bound κ a below), and the model is not asked.
        """
        a = np.asarray(acceleration, dtype=float)
        if self.path.acceleration_factor is None:
            return a
        return np.clip(self.factor(node) * a, *self.equivalent_range)

    def flow(self, node, acceleration, fraction) -> np.ndarray:
        """mdot_f(M, κ a, f, q) at node(s) ``node`` [kg/s]; the fraction is clipped to [0, 1]."""
        p = self.path
        return np.asarray(self.model.fuel_mass_flow(
            p.mach[node], self.equivalent(node, acceleration),
            np.clip(fraction, 0.0, 1.0), p.dynamic_pressure[node]), dtype=float)

    def flow_gradient(self, node, acceleration, fraction) -> tuple[np.ndarray, np.ndarray]:
        """(∂mdot/∂a [kg/m], ∂mdot/∂f [kg/s]) at node(s) ``node`` (∂/∂a includes κ)."""
        d_a, d_f, _ = self.flow_partials(node, acceleration, fraction)
        return d_a * self.factor(node), d_f

    def flow_partials(self, node, acceleration, fraction) -> tuple[np.ndarray, ...]:
        """Return the model's (∂mdot/∂a_eq [kg/m], ∂mdot/∂f [kg/s], ∂mdot/∂q [kg/(s Pa)]) at κ a."""
        p = self.path
        grad = self.model.fuel_mass_flow_gradient(
            p.mach[node], self.equivalent(node, acceleration),
            np.clip(fraction, 0.0, 1.0), p.dynamic_pressure[node])
        return tuple(np.asarray(grad[k], dtype=float) for k in (1, 2, 3))

    def envelope(self, node, fraction) -> np.ndarray:
        """Largest acceleration a at node(s) ``node``, a_max / κ [m/s^2] (NaN: never trims)."""
        p = self.path
        top = np.asarray(self.model.max_acceleration(
            p.mach[node], np.clip(fraction, 0.0, 1.0), p.dynamic_pressure[node]), dtype=float)
        if self.path.acceleration_factor is None:
            return top
        kappa = self.factor(node)  # κ <= 0: a dive steeper than the map's accelerations
        return np.where(kappa > 0.0, top / np.where(kappa > 0.0, kappa, 1.0), np.nan)

    def envelope_slope(self, node, fraction) -> np.ndarray:
        """∂(max acceleration)/∂f by a central difference within :attr:`fraction_bounds` [m/s^2]."""
        low, high = self.fraction_bounds
        f = np.clip(fraction, low, high)
        up = np.minimum(f + _ENVELOPE_STEP, high)
        down = np.maximum(f - _ENVELOPE_STEP, low)
        return (self.envelope(node, up) - self.envelope(node, down)) / (up - down)

    def inequalities(self, acceleration, profile: FuelProfile) -> np.ndarray:
        """Return the direct solver's constraints g(a) >= 0: a_max(M_i, f_i, q_i) − a_i [m/s^2]."""
        return self.envelope(np.arange(self.path.size), profile.fraction) \
            - np.asarray(acceleration, dtype=float)

    def inequality_jacobian(self, acceleration, profile: FuelProfile, sens: np.ndarray
                            ) -> np.ndarray:
        """∂g_i/∂a_j = ∂a_max/∂f_i (−S_ij / C) − δ_ij [-] (``sens``: :meth:`sensitivity`)."""
        slope = np.nan_to_num(self.envelope_slope(np.arange(self.path.size), profile.fraction))
        return slope[:, None] * (-sens / self.capacity) - np.eye(self.path.size)

    def project(self, acceleration) -> np.ndarray:
        """Put a schedule on the envelope where it lies above it (:meth:`follow_envelope`)."""
        return self.follow_envelope(acceleration, self.min_acceleration)

    def checked_envelope(self, node: int, fraction: float) -> float:
        """Return the envelope at one node, refusing a node where no schedule is feasible."""
        top = float(self.envelope(node, fraction))
        if not np.isfinite(top) or top < self.min_acceleration:
            p = self.path
            raise InputError(
                "dynamic_pressure", float(p.dynamic_pressure[node]),
                f"a flight condition where the vehicle trims at >= min_acceleration = "
                f"{self.min_acceleration:g} m/s^2 (at mach = {p.mach[node]:.6g}, fuel_fraction = "
                f"{fraction:.6g} the largest trimmed acceleration is {top:.6g} m/s^2)")
        return top

    def fuel_profile(self, acceleration, max_sweeps: int = 50) -> FuelProfile:
        """Solve Eq. (15) with the fuel on board at every node, all nodes at once.

        Parameters
        ----------
        acceleration : array_like
            a_i at each node [m/s^2], > 0.
        max_sweeps : int
            Fixed-point sweeps over all nodes before solving node after node.

        Returns
        -------
        FuelProfile
            Fuel burnt u_i [kg], flow [kg/s] and fuel on board [-] at each node.

        Raises
        ------
        ConvergenceError
            If the model returns a non-finite flow or a node does not converge.
        """
        a = np.asarray(acceleration, dtype=float)
        nodes = np.arange(a.size)
        # the sweeps' iterates held within the model's fractions: the first, at the starting
        # fuel everywhere, overestimates the burn (a heavier vehicle) and can ask for less
        # fuel on board than the model covers where the profile itself stays within it; a
        # fixed point inside is the same, and one outside is refused below
        low = self.fraction_bounds[0]
        burnt = sweep_fuel(lambda u: self.flow(nodes, a, np.maximum(self.fraction(u), low)) / a,
                           self.steps, self.tolerance, max_sweeps)
        if burnt is not None:
            return FuelProfile(burnt, self.flow(nodes, a, self.fraction(burnt)),
                               self.fraction(burnt))
        # slow sweeps (tiny a, strong mass effect): node after node, each node bracketed
        burnt = np.zeros(a.size)
        for i in nodes[1:]:
            rate = float(self.flow(i - 1, a[i - 1], self.fraction(burnt[i - 1]))) / a[i - 1]
            burnt[i] = self._node_fuel(i, a[i], burnt[i - 1], rate, self.steps[i - 1])
        return FuelProfile(burnt, self.flow(nodes, a, self.fraction(burnt)),
                           self.fraction(burnt))

    def sensitivity(self, acceleration, profile: FuelProfile) -> np.ndarray:
        """Differentiate the implicit Eq. (15) exactly (forward sensitivities, module docstring).

        Parameters
        ----------
        acceleration : array_like
            a_i at each node [m/s^2].
        profile : FuelProfile
            The converged fuel along that schedule (:meth:`fuel_profile`).

        Returns
        -------
        numpy.ndarray
            S[i, j] = ∂u_i/∂a_j [kg s^2/m], shape (n, n), lower triangular.
        """
        a = np.asarray(acceleration, dtype=float)
        n = a.size
        d_a, d_f = self.flow_gradient(np.arange(n), a, profile.fraction)
        low, high = self.fraction_bounds
        d_f = np.where((profile.fraction > low) & (profile.fraction < high), d_f, 0.0)
        alpha = d_a / a - profile.flow / a**2
        gamma = d_f / (a * self.capacity)
        h = self.steps
        s, r = np.zeros((n, n)), np.zeros((n, n))
        r[0, 0] = alpha[0]
        for i in range(1, n):
            rhs = s[i - 1] + 0.5 * h[i - 1] * r[i - 1]
            rhs[i] += 0.5 * h[i - 1] * alpha[i]
            s[i] = rhs / (1.0 + 0.5 * h[i - 1] * gamma[i])
            r[i] = -gamma[i] * s[i]
            r[i, i] += alpha[i]
        return s

    def march(self, choose: Callable[[int, float], float], max_iterations: int = 50
              ) -> np.ndarray:
        """Pick a_i node after node with ``choose(i, fuel_fraction_i)``, the fuel following.

        At each node the acceleration and the fuel on board there are solved
        together (fixed point: a_i = choose(i, f_i), f_i from Eq. 15 with a_i).

        Returns
        -------
        numpy.ndarray
            The accelerations a_1..a_n [m/s^2].
        """
        n, h = self.path.size, self.steps
        a = np.empty(n)
        a[0] = choose(0, self.fuel_fraction_start)
        burnt, rate = 0.0, float(self.flow(0, a[0], self.fuel_fraction_start)) / a[0]
        for i in range(1, n):
            fraction = float(self.fraction(burnt))
            for _ in range(max_iterations):
                a[i] = choose(i, fraction)
                new_burnt = self._node_fuel(i, a[i], burnt, rate, h[i - 1])
                new_fraction = float(self.fraction(new_burnt))
                if abs(new_fraction - fraction) * self.capacity <= self.tolerance:
                    break
                fraction = new_fraction
            burnt = new_burnt
            rate = float(self.flow(i, a[i], self.fraction(burnt))) / a[i]
        return a

    def follow_envelope(self, target, lowest: float = -np.inf, max_sweeps: int = 50
                        ) -> np.ndarray:
        """a_i = max(lowest, min(target_i, a_max(M_i, f_i))) at every node, the fuel following.

        The same schedule as :meth:`march` with that rule (and with
        :meth:`checked_envelope`), found for all nodes at once: fixed-point
        sweeps a → f(a) (:meth:`fuel_profile`) → a, which contract because the
        envelope changes little with the fuel burnt; until a is unchanged to
        1e-13 relative. Where a sweep meets a node with no feasible envelope
        (NaN or below ``min_acceleration``) or a fuel that does not converge or
        that the model refuses, or the sweeps do not settle, it marches node after
        node instead (which raises the march's InputError
        if the vehicle cannot trim there with the fuel it has).

        Parameters
        ----------
        target : array_like
            Wanted a_i [m/s^2] (``numpy.inf``: the envelope).
        lowest : float
            Lower bound of a_i [m/s^2] (``min_acceleration`` for a projected optimum).
        max_sweeps : int
            Sweeps before marching.

        Returns
        -------
        numpy.ndarray
            The accelerations a_1..a_n [m/s^2].
        """
        target = np.broadcast_to(np.asarray(target, dtype=float), (self.path.size,))
        nodes = np.arange(self.path.size)
        top = self.envelope(nodes, np.full(self.path.size, self.fuel_fraction_start))
        if np.all(np.isfinite(top)) and np.all(top >= self.min_acceleration):
            a = np.maximum(lowest, np.minimum(target, top))
            for _ in range(max_sweeps):
                try:
                    top = self.envelope(nodes, self.fuel_profile(a).fraction)
                except (ConvergenceError, InputError):  # the march says where and why
                    break
                if not (np.all(np.isfinite(top)) and np.all(top >= self.min_acceleration)):
                    break
                new = np.maximum(lowest, np.minimum(target, top))
                if np.all(np.abs(new - a) <= 1e-13 * np.maximum(1.0, np.abs(a))):
                    return new
                a = new
        return self.march(lambda i, f: max(lowest, min(float(target[i]),
                                                       self.checked_envelope(i, f))))

    def _node_fuel(self, i: int, a: float, burnt: float, rate: float, step: float) -> float:
        """u_i from u_i−1 and r_i−1 with a_i given: the implicit trapezoid of Eq. (15).

        Fixed-point iteration (a fast contraction whenever ½ ΔV (∂mdot/∂f) / (a C) ≪ 1),
        then Brent's method on the residual if it is slow (tiny a, strong mass effect).
        """

        def image(u: float) -> float:
            return burnt + 0.5 * (rate + float(self.flow(i, a, self.fraction(u))) / a) * step

        guess = burnt + rate * step
        for _ in range(30):
            new = image(guess)
            if abs(new - guess) <= self.tolerance:
                return new
            guess = new
        low, high = burnt, max(guess, burnt + rate * step, burnt + 1.0)
        for _ in range(60):  # residual u − image(u) < 0 at u_i−1; find where it is >= 0
            if high - image(high) >= 0.0:
                break
            high = burnt + 2.0 * (high - burnt)
        else:
            raise ConvergenceError(f"fuel at node {i} did not converge")
        return float(brentq(lambda u: u - image(u), low, high, xtol=self.tolerance, rtol=1e-15))
