"""A fuel-flow model whose dependence on the lift is a drag polar with a physical curvature.

Own-turn pricing (:mod:`~hyperascent.trajectory._turn_pricing`) holds a node's forces by
pricing it at the map point of the same tangential and normal force: mass ν m at
a' = κ a / ν. Along that line the tangential force X = a m is fixed and the normal force
grows with the mass Y = m, so the cost of a turn is the fuel flow's dependence on Y at
fixed X. A surrogate fitted across a few fuel fractions carries that dependence with an
error of 1–2 % (MAX-1B, 90 kPa), ten times the vehicle's own curvature there (0.2 % of
the flow over ±15 % of lift): its second difference in ν is noise, often negative, and an
optimiser that chooses its turns finds it (docs/models/trajectory.md, "Free altitude on
its own turns").

:class:`LiftPolar` writes the model's fuel flow at fixed (M, q, X) as a polar in Y,

    mdot(X, Y) = b_0(X) + b_1(X) (Y − Ȳ) + ½ K(X) (Y − Ȳ)²,

with the curvature from the physics of drag due to lift and the first order from the
map:

- **K**, the curvature in the mass at fixed tangential force. The lift is L = Y Q,
  Q = F_n / m the normal force per unit mass of the map's constant-q climb
  (:class:`~._free_normal.MapTurn`). A body whose pressure resultant is normal to it has
  D = L tan α (the flat plate of Newtonian theory, Anderson, *Hypersonic and
  High-Temperature Gas Dynamics*, ch. 3), so d²D/dL² = 2 dα/dL + L d²α/dL² (small α),
  and with α linear in L the drag due to lift of linear theory, D_i = L² / (C_Lα q S),
  d²D/dL² = 2 dα/dL. MAX-1B's trimmed α is linear in the lift at fixed X: across the
  map's fractions its second difference is 1–3 % of its first at Mach 5–6 (Newtonian
  α ∝ √L would give −7.6 %, and L α'' / 2α' = −1/4). The extra drag is extra tangential force,
  paid at the engine's marginal cost ∂mdot/∂F_t = (∂mdot/∂a) / (m (1 + g k)), k the
  climb's slope (sin γ_q = a k, Eq. 10) and g the US 1976 gravity at its altitude
  (:func:`~._free_gravity.gravity`). So

      K = (∂mdot/∂a) / (m (1 + g k)) · 2 (dα/dL) · (dL/dY)²,

  evaluated at the mean of the map's fraction masses Ȳ, a = X / Ȳ, from the model's
  fitted ``alpha`` and fuel flow: first derivatives only, which a map resolves (dα/dL
  of MAX-1B's two maps agree to 0.6 %). It is clipped at 0 (a heavier vehicle never
  needs less drag to hold the same forces). The fuel flow's own curvature in the thrust
  (∂²mdot/∂F_t² (dD/dν)², 1–10 % of K at five points of MAX-1B's map) is left out.
- **b_0, b_1**, the least-squares line through the model's flows at the map's fractions
  f_j at the same X (a_j = X / Y_j, linear past the acceleration axis) less the polar's
  ½ K (Y_j − Ȳ)²: the map's own level and slope in the lift, its curvature replaced.

Checked against the full MAX-1B trimmed on three turns (ν = 0.85, 1, 1.15 at constant
tangential force) at nine points across its map: the polar's second difference is 0.54–1.42
of the trims' (median 0.68; drag due to lift alone leaves out the elevon's trim drag and
the engine's response to α) and always positive, where the surrogate's is −11.5 to +3.4
times it (``tests/unit/trajectory/test_lift_polar.py``).

Along a node's equivalent points, Y = ν m at fixed X, so the priced flow is convex in ν
with d²mdot/dν² = m² K >= 0: an optimiser gains nothing by alternating turns. At ν = 1
the flow departs from the model's by the line's residual at the node's fraction (the
map's noise in Y: 0.67 % RMS at the fractions over MAX-1B's map). The envelope, modes and
everything else are the model's.
"""

from __future__ import annotations

import math
from collections import OrderedDict

import numpy as np

from hyperascent.errors import InputError
from hyperascent.trajectory._delegate import Delegating
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._free_normal import MapTurn
from hyperascent.trajectory._optimize_path import speed_and_altitude
from hyperascent.trajectory.protocol import FuelFlowModel

__all__ = ["LiftPolar"]

#: How many (M, q) arrays' constant-q climbs are kept (:meth:`LiftPolar._climb`).
CLIMB_CACHE = 32

#: Step of the central differences of K in X and of the flow in M and q, as a share of
#: the axis's span (X: the mean fraction mass times the acceleration axis) [-].
DIFFERENCE_STEP = 1e-5


def _broadcast(*values) -> list[np.ndarray]:
    return [np.array(v, dtype=float) for v in np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in values))]


class LiftPolar(Delegating):
    """``model`` with its fuel flow across fuel fractions a drag polar in the lift.

    Parameters
    ----------
    model : Surrogate
        A fuel-flow model fitted on at least two fuel fractions, with a fitted
        ``alpha`` [rad] (``variables``, ``derivative`` and ``derivatives`` of
        :class:`~hyperascent.trajectory.surrogate.Surrogate`), ``fuel_fractions`` and a
        finite ``empty_mass`` [kg] and ``fuel_capacity`` [kg].

    Notes
    -----
    The fuel flow and its gradient are the polar of the module notes: ∂/∂a and ∂/∂f
    analytic except K's slope in X, ∂/∂M and ∂/∂q central differences (relative step
    ``DIFFERENCE_STEP``). The envelope (``max_acceleration``, ``feasible``), modes,
    ranges and every other attribute are the model's (delegated).
    """

    #: The polar holds past the model's fractions (a parabola in the mass), so own-turn
    #: pricing evaluates it there instead of extending it to first order (the envelope
    #: past them is still the pricing's estimate).
    prices_past_fractions = True

    def __init__(self, model: FuelFlowModel):
        if not isinstance(model, FuelFlowModel):
            raise InputError("model", type(model).__name__,
                             "an object with the FuelFlowModel attributes and methods")
        if "alpha" not in getattr(model, "variables", ()) or not all(
                hasattr(model, name) for name in ("derivative", "derivatives")):
            raise InputError("model", type(model).__name__,
                             "a surrogate with a fitted alpha (variables)")
        fractions = np.asarray(getattr(model, "fuel_fractions", ()), dtype=float)
        if fractions.size < 2:
            raise InputError("model.fuel_fractions", fractions.tolist(),
                             "at least two fuel fractions")
        empty = float(getattr(model, "empty_mass", math.nan))
        capacity = float(model.fuel_capacity)
        if not (math.isfinite(empty) and empty > 0.0):
            raise InputError("model.empty_mass", empty, "> 0 kg (finite)")
        if not (math.isfinite(capacity) and capacity > 0.0):
            raise InputError("model.fuel_capacity", capacity, "> 0 kg (finite)")
        self.model = model
        self._fractions = fractions
        self._masses = empty + fractions * capacity
        self._mean_mass = float(self._masses.mean())
        # the least-squares line over the fractions' masses: fixed by them
        self._deviation = self._masses - self._mean_mass
        self._weight_slope = self._deviation / float(np.sum(self._deviation**2))
        self._half_square = 0.5 * self._deviation**2
        self._empty, self._capacity = empty, capacity
        self._a_low, self._a_high = model.acceleration_range
        self._climbs: OrderedDict = OrderedDict()

    # --- the polar's parts ------------------------------------------------------------
    def _node_flows(self, mach, force, q, slopes: bool = True):
        """(s_j, ds_j/dX or None) at the map's fractions, shape (..., n_f) [kg/s, kg/(s N)].

        Past the acceleration axis s_j is the model's first-order extension in a.
        """
        a = force[..., None] / self._masses
        near = np.clip(a, self._a_low, self._a_high)
        args = (mach[..., None], near, self._fractions, q[..., None])
        flow = np.asarray(self.model.fuel_mass_flow(*args), dtype=float)
        past = a - near
        if not slopes and not np.any(past != 0.0):
            return flow, None
        slope = self._partial("fuel_mass_flow", "acceleration", *args)
        return flow + slope * past, slope / self._masses

    def _partial(self, name: str, along: str, *point) -> np.ndarray:
        """One analytic partial of the model's ``name`` (its ``derivative``)."""
        return np.asarray(self.model.derivative(name, along, *point), dtype=float)

    def mass_curvature(self, mach, force, dynamic_pressure) -> np.ndarray:
        """K = ∂²mdot/∂m² at fixed tangential force X = a m [kg/s per kg²] (module notes).

        Parameters
        ----------
        mach : array_like
            M [-].
        force : array_like
            X = a m [N].
        dynamic_pressure : array_like
            q [Pa].
        """
        mach, force, q = _broadcast(mach, force, dynamic_pressure)
        mass = self._mean_mass
        a = np.clip(force / mass, self._a_low, self._a_high)
        fraction = (mass - self._empty) / self._capacity
        climb, gravity_here = self._climb(mach, q)
        normal, normal_slope = climb.normal(a)
        lift_per_mass = normal - a * normal_slope  # dL/dY at fixed X [m/s^2]
        flow_slope, alpha_slope, alpha_fraction_slope = self.model.derivatives(
            (("fuel_mass_flow", "acceleration"), ("alpha", "acceleration"),
             ("alpha", "fuel_fraction")), mach, a, fraction, q)
        alpha_per_mass = -(a / mass) * alpha_slope + alpha_fraction_slope / self._capacity
        marginal = flow_slope / (mass * (1.0 + gravity_here * climb.slope))
        curvature = marginal * 2.0 * alpha_per_mass * lift_per_mass
        return np.maximum(curvature, 0.0)

    def _climb(self, mach, q) -> tuple[MapTurn, np.ndarray]:
        """Return the map's constant-q climb at (M, q) and g there [m/s^2], cached.

        Both depend on (M, q) alone, and solvers ask at the same nodes again and again:
        the last ``CLIMB_CACHE`` arrays are kept.
        """
        key = (mach.shape, mach.tobytes(), q.tobytes())
        climb = self._climbs.get(key)
        if climb is None:
            speed, altitude = speed_and_altitude(q, mach)
            climb = (MapTurn.at(mach, speed, altitude, q), gravity(altitude))
            self._climbs[key] = climb
            if len(self._climbs) > CLIMB_CACHE:
                self._climbs.popitem(last=False)
        else:
            self._climbs.move_to_end(key)
        return climb

    def _weights(self, mass):
        """Least-squares line weights w_j(Y) and the polar's c(Y), with d/dY of both."""
        offset = mass[..., None] - self._mean_mass
        weights = 1.0 / self._deviation.size + self._weight_slope * offset
        weight_slope = np.broadcast_to(self._weight_slope, weights.shape)
        polar = 0.5 * offset[..., 0] ** 2 - np.sum(weights * self._half_square, axis=-1)
        polar_slope = offset[..., 0] - np.sum(weight_slope * self._half_square, axis=-1)
        return weights, weight_slope, polar, polar_slope

    def _partials(self, mach, acceleration, fraction, q):
        """(∂mdot/∂X, ∂mdot/∂Y) at fixed M, q [kg/(s N), 1/s]."""
        mass = self._empty + fraction * self._capacity
        force = acceleration * mass
        flows, slopes = self._node_flows(mach, force, q)
        weights, weight_slope, polar, polar_slope = self._weights(mass)
        step = DIFFERENCE_STEP * self._mean_mass * (self._a_high - self._a_low)  # [N]
        # K at X and X -+ step in one evaluation of the stacked points
        curvature, above, below = self.mass_curvature(
            np.stack([mach] * 3), np.stack([force, force + step, force - step]),
            np.stack([q] * 3))
        curvature_slope = (above - below) / (2.0 * step)
        along_force = np.sum(weights * slopes, axis=-1) + curvature_slope * polar
        along_mass = np.sum(weight_slope * flows, axis=-1) + curvature * polar_slope
        return along_force, along_mass

    # --- the FuelFlowModel contract ---------------------------------------------------
    def fuel_mass_flow(self, mach, acceleration, fuel_fraction, dynamic_pressure
                       ) -> np.ndarray:
        """Fuel mass flow on the polar, mdot(X = a m, Y = m) [kg/s] (module notes)."""
        mach, a, f, q = _broadcast(mach, acceleration, fuel_fraction, dynamic_pressure)
        mass = self._empty + f * self._capacity
        force = a * mass
        flows, _slopes = self._node_flows(mach, force, q, slopes=False)
        weights, _ws, polar, _ps = self._weights(mass)
        return np.sum(weights * flows, axis=-1) + self.mass_curvature(mach, force, q) * polar

    def fuel_mass_flow_gradient(self, mach, acceleration, fuel_fraction, dynamic_pressure
                                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Return the partials (d/dM, d/da, d/df, d/dq) of :meth:`fuel_mass_flow`.

        Units [kg/s, kg/m, kg/s, kg/(s Pa)]. d/da = m ∂/∂X and d/df = C (∂/∂Y + a ∂/∂X)
        from the polar's parts; d/dM and d/dq central differences (``DIFFERENCE_STEP``).
        """
        mach, a, f, q = _broadcast(mach, acceleration, fuel_fraction, dynamic_pressure)
        mass = self._empty + f * self._capacity
        along_force, along_mass = self._partials(mach, a, f, q)
        d_a = mass * along_force
        d_f = self._capacity * (along_mass + a * along_force)
        d_mach, d_q = self._differences(mach, a, f, q)
        return d_mach, d_a, d_f, d_q

    def _differences(self, mach, a, f, q) -> tuple[np.ndarray, np.ndarray]:
        """Central differences of the flow along M and along q, within the model's ranges.

        The four stepped points go to :meth:`fuel_mass_flow` stacked, in one evaluation.
        """
        steps = []
        for value, (low, high) in ((mach, self.model.mach_range),
                                   (q, self.model.dynamic_pressure_range)):
            step = DIFFERENCE_STEP * (high - low)
            steps.append((np.minimum(value + step, high), np.maximum(value - step, low),
                          high > low))
        (mach_up, mach_down, mach_varies), (q_up, q_down, q_varies) = steps
        flows = self.fuel_mass_flow(np.stack([mach_up, mach_down, mach, mach]), a, f,
                                    np.stack([q, q, q_up, q_down]))
        d_mach = ((flows[0] - flows[1]) / (mach_up - mach_down) if mach_varies
                  else np.zeros_like(a))
        d_q = (flows[2] - flows[3]) / (q_up - q_down) if q_varies else np.zeros_like(a)
        return d_mach, d_q

    def turn_curvature(self, mach, acceleration, fuel_fraction, dynamic_pressure
                       ) -> np.ndarray:
        """d²mdot/dν² = m² K of a node's equivalent points at ν = 1 [kg/s].

        The flow of a node of tangential acceleration a at mass ratio ν (mass ν m at a / ν)
        is a parabola in ν with this curvature: the polar's, never negative.
        """
        mach, a, f, q = _broadcast(mach, acceleration, fuel_fraction, dynamic_pressure)
        mass = self._empty + f * self._capacity
        return mass**2 * self.mass_curvature(mach, a * mass, q)

    def fraction_residuals(self, mach, acceleration, dynamic_pressure) -> np.ndarray:
        """Return the polar less the model at each of the model's fractions, same a [kg/s].

        Shape (..., n_f): how far the polar's line departs from the map where the map has
        data.
        """
        mach, a, q = _broadcast(mach, acceleration, dynamic_pressure)
        point = (mach[..., None], a[..., None], self._fractions, q[..., None])
        return self.fuel_mass_flow(*point) - np.asarray(self.model.fuel_mass_flow(*point),
                                                        dtype=float)

    def __repr__(self) -> str:
        return f"LiftPolar({self.model!r})"
