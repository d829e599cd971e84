"""A fuel-flow model priced at equivalent map points, a little past its axes.

A node that turns otherwise than the map's constant-q climb is priced at the
map point (a', f') that holds its forces (:mod:`~hyperascent.trajectory._free_normal`);
f' may lie a little past the map's fuel fractions (a pull-up from the top of
them) and a' a little past its acceleration axis. There the fuel flow is the
model's first-order Taylor extension from the nearest point it covers,

    mdot(a', f') = mdot(a_n, f_n) + ∂mdot/∂a (a' − a_n) + ∂mdot/∂f (f' − f_n),

a_n, f_n the nearest covered values (:func:`numpy.clip`). The envelope past
the fractions is the lower of two estimates: the first-order one,
a_max(f_n) + ∂a_max/∂f (f' − f_n), and the thrust-limited scaling

    a_max(f') = a_max(f_n) m_n / m',   m = m_e + f C,

which holds the thrust minus drag of the nearest fraction's limit and so the force
m (a + g sin γ_q(a)) = m a (1 + g k) (sin γ_q = a k, Eq. 10). A heavier vehicle needs
more lift and so more drag, so the scaling is an upper bound past the top fraction;
the first-order one follows the map's own slope, which the envelope's grid resolves
poorly (on MAX-1B's refined map at Mach 4.91 it falls by 0.465 m/s² from f = 0.3 to
0.5, less than the 0.78 m/s² of the scaling: both lines' tops are quantised to half
a step). The flow's derivatives
there need the model's mixed ∂²mdot/∂a∂f, taken by a central difference of
the model's analytic gradient (``MIXED_STEP`` of the axis's span, within it).
A model with ``prices_past_fractions`` (:class:`~hyperascent.trajectory.lift_polar.LiftPolar`,
a parabola in the mass) is evaluated past its fractions as it is.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["ACCELERATION_REACH", "MIXED_STEP", "Pricing"]

#: How far past the model's acceleration axis a' may lie, as a share of the axis's span
#: [-]: priced to first order in a there. A schedule on the axis's top at the map's own
#: turn has ν − 1 of the γ̇ stencil's error only (1e-4 at 21 nodes, a' = a / ν).
ACCELERATION_REACH = 0.01

#: Step of the central difference of the model's gradient for the mixed derivative,
#: as a share of the axis's span [-].
MIXED_STEP = 1e-4


class Pricing:
    """The model at equivalent points, extended linearly in f and a a little past its axes.

    Parameters
    ----------
    model : FuelFlowModel
        The fuel-flow model (``fuel_fraction_range`` and ``acceleration_range`` if it
        has them, else [0, 1] and [0, inf)).
    reach : float
        How far past the model's fuel fractions f' may lie and be priced [-].
    empty_mass : float, optional
        m_e [kg]: with it the envelope past the fractions is also bounded by the
        thrust-limited scaling (module docstring).
    """

    def __init__(self, model, reach: float, empty_mass: float | None = None):
        self.model = model
        self.reach = reach
        self.empty_mass = empty_mass
        self.capacity = float(getattr(model, "fuel_capacity", math.nan))
        self.low, self.high = getattr(model, "fuel_fraction_range", (0.0, 1.0))
        self.a_low, self.a_high = getattr(model, "acceleration_range", (0.0, math.inf))
        self.a_reach = ACCELERATION_REACH * (self.a_high - self.a_low)
        # a model that prices its own fuel flow past its fractions (LiftPolar's polar in the
        # mass) is evaluated there as it is; its envelope is still extended here
        self.flow_past_fractions = bool(getattr(model, "prices_past_fractions", False))

    def _flow_fraction(self, fraction):
        """Return the fraction the model's flow is evaluated at: f' or the nearest it has."""
        if self.flow_past_fractions:
            return np.asarray(fraction, dtype=float)
        return np.clip(fraction, self.low, self.high)

    def extension(self, fraction):
        """Return f' less the nearest fraction the model has [-]."""
        return fraction - np.clip(fraction, self.low, self.high)

    def covered(self, fraction, acceleration) -> np.ndarray:
        """Whether f' and a' lie within reach of the model's axes, bool."""
        past = acceleration - np.clip(acceleration, self.a_low, self.a_high)
        return (np.abs(self.extension(fraction)) <= self.reach) & (np.abs(past) <= self.a_reach)

    def envelope(self, mach, fraction, dynamic_pressure) -> np.ndarray:
        """a_max(M, f', q), past the model's fractions the lower estimate [m/s^2].

        Inside them the model's; past them the lower of a_max(f_n) + ∂a_max/∂f (f' − f_n)
        (the slope one-sided at the axis's end) and, with ``empty_mass``, the
        thrust-limited a_max(f_n) m_n / m' (module docstring).
        """
        return self._envelope_and_slope(mach, fraction, dynamic_pressure, slope=False)[0]

    def envelope_slope(self, mach, fraction, dynamic_pressure) -> np.ndarray:
        """∂a_max/∂f' of :meth:`envelope` [m/s^2].

        Inside the fractions a central difference ``MIXED_STEP`` of their span each side
        (one-sided at their ends); past them the slope of the estimate taken.
        """
        return self._envelope_and_slope(mach, fraction, dynamic_pressure)[1]

    def _envelope_and_slope(self, mach, fraction, dynamic_pressure, slope: bool = True):
        """(envelope, its slope in f' or None when not asked and not needed) [m/s^2]."""
        fraction = np.asarray(fraction, dtype=float)
        nearest = np.clip(fraction, self.low, self.high)
        model = self.model
        top = np.asarray(model.max_acceleration(mach, nearest, dynamic_pressure), dtype=float)
        past = fraction - nearest
        if not slope and not np.any(past != 0.0):
            return top, None
        step = MIXED_STEP * (self.high - self.low)
        up, down = np.minimum(nearest + step, self.high), np.maximum(nearest - step, self.low)
        gradient = (np.asarray(model.max_acceleration(mach, up, dynamic_pressure), dtype=float)
                    - np.asarray(model.max_acceleration(mach, down, dynamic_pressure),
                                 dtype=float)) / (up - down)
        if not np.any(past != 0.0):
            return top, gradient
        linear = top + gradient * past
        if self.empty_mass is None or not math.isfinite(self.capacity):
            return linear, gradient
        mass_near = self.empty_mass + nearest * self.capacity
        mass = self.empty_mass + fraction * self.capacity
        scaled = top * mass_near / mass
        scaled_slope = -top * mass_near * self.capacity / mass**2
        use = (past != 0.0) & (scaled < linear)
        return np.where(use, scaled, linear), np.where(use, scaled_slope, gradient)

    def envelope_margin(self, mach, acceleration, fraction, dynamic_pressure):
        """:meth:`envelope` at f' less a' [m/s^2]."""
        return self.envelope(mach, fraction, dynamic_pressure) - acceleration

    def flow(self, mach, acceleration, fraction, dynamic_pressure):
        """mdot_f at (a', f'), first order past the model's axes [kg/s]."""
        f_near = self._flow_fraction(fraction)
        a_near = np.clip(acceleration, self.a_low, self.a_high)
        flow = self.model.fuel_mass_flow(mach, a_near, f_near, dynamic_pressure)
        past_f, past_a = fraction - f_near, acceleration - a_near
        if np.any(past_f != 0.0) or np.any(past_a != 0.0):
            gradient = self.model.fuel_mass_flow_gradient(mach, a_near, f_near,
                                                          dynamic_pressure)
            flow = flow + gradient[1] * past_a + gradient[2] * past_f
        return flow

    def flow_gradient(self, mach, acceleration, fraction, dynamic_pressure
                      ) -> tuple[np.ndarray, np.ndarray]:
        """(∂mdot/∂a' [kg/m], ∂mdot/∂f' [kg/s]) of :meth:`flow` at (a', f').

        Inside the axes the model's gradient; past one axis, that of the linear
        extension: plus the mixed derivative (a central difference of the model's
        gradient) times the distance past that axis; past both, the corner's gradient.
        """
        mach, acceleration, fraction, dynamic_pressure = np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (mach, acceleration, fraction,
                                                   dynamic_pressure)))
        f_near = self._flow_fraction(fraction)
        a_near = np.clip(acceleration, self.a_low, self.a_high)
        gradient = self.model.fuel_mass_flow_gradient(mach, a_near, f_near, dynamic_pressure)
        d_a, d_f = (np.array(np.broadcast_to(gradient[k], mach.shape), dtype=float)
                    for k in (1, 2))
        past_f, past_a = fraction - f_near, acceleration - a_near
        # past one axis only: the other variable moves the nearest point, and with it the
        # slope of the extension; past both, the nearest point is a corner that stays
        if np.any((past_f != 0.0) & (past_a == 0.0)):
            mixed = self._mixed(mach, a_near, f_near, dynamic_pressure, along="acceleration")
            d_a = d_a + np.where(past_a == 0.0, mixed * past_f, 0.0)
        if np.any((past_a != 0.0) & (past_f == 0.0)):
            mixed = self._mixed(mach, a_near, f_near, dynamic_pressure, along="fraction")
            d_f = d_f + np.where(past_f == 0.0, mixed * past_a, 0.0)
        return d_a, d_f

    def lift_curvature(self, mach, acceleration, ratios, fraction, dynamic_pressure
                       ) -> np.ndarray:
        """Second difference of the fuel flow along the lift at fixed tangential force [kg/s].

        g(ν) = mdot(a / ν, ν f + (ν − 1) m_e / C) is the flow of a node of tangential
        acceleration a (κ a on a free path) priced at the mass ratio ν; the result is
        g(ν_−) − 2 g(ν) + g(ν_+) for the three ratios given, which should be those of
        three equal steps of the node's normal force (:meth:`PathTurns.mass_ratio` of
        P (1 ± δ)). Induced and trim drag grow with the lift's square, so the
        vehicle's is positive (trims of MAX-1B, docs/models/trajectory.md); a negative
        one is the fit's, and there turns that alternate are priced below a smooth
        schedule.

        Parameters
        ----------
        mach, acceleration, fraction, dynamic_pressure : array_like
            M [-], the node's κ a [m/s^2], f [-] and q [Pa].
        ratios : tuple of array_like
            (ν_−, ν, ν_+) [-].

        Returns
        -------
        numpy.ndarray
            The second difference [kg/s]; NaN without ``empty_mass``.
        """
        if self.empty_mass is None or not math.isfinite(self.capacity):
            return np.full(np.shape(acceleration), np.nan)
        share = self.empty_mass / self.capacity
        a, f = (np.asarray(v, dtype=float) for v in (acceleration, fraction))

        def flow(nu):
            nu = np.asarray(nu, dtype=float)
            return np.asarray(self.flow(mach, a / nu, nu * f + (nu - 1.0) * share,
                                        dynamic_pressure), dtype=float)

        low, middle, high = ratios
        return flow(low) - 2.0 * flow(middle) + flow(high)

    def _mixed(self, mach, a, f, q, along: str) -> np.ndarray:
        """∂²mdot/∂a∂f by a central difference of the gradient along one axis, within it."""
        if along == "acceleration":
            low, high, index, value = self.a_low, self.a_high, 2, a
        else:
            low, high, index, value = self.low, self.high, 1, f
        span = (high - low) if math.isfinite(high - low) else 1.0
        up = np.minimum(value + MIXED_STEP * span, high)
        down = np.maximum(value - MIXED_STEP * span, low)
        args_up = (mach, up, f, q) if along == "acceleration" else (mach, a, up, q)
        args_down = (mach, down, f, q) if along == "acceleration" else (mach, a, down, q)
        g_up = np.asarray(self.model.fuel_mass_flow_gradient(*args_up)[index], dtype=float)
        g_down = np.asarray(self.model.fuel_mass_flow_gradient(*args_down)[index], dtype=float)
        return (g_up - g_down) / (up - down)
