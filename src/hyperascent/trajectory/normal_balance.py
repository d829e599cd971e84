r"""The normal balance of a trajectory: the fuel it burns with the lift its turns need.

Every solver prices a node by the map's trim at (M, a, f, q), and a map's trim
flies the constant-q climb's turn (Eq. 12 at constant a). A path that turns
otherwise (a free-altitude path's pull-up or push-over, or an acceleration that
changes along a constant-q path) needs another lift, and so another drag and
thrust. :func:`normal_balance` prices each node at the map point whose forces
per unit mass are the node's along *and* normal to its flight path
(:mod:`~hyperascent.trajectory._free_normal`):

    a' = κ a / ν,   f' = ν f + (ν − 1) m_e / C,
    ν = (V γ̇ + n_0(γ)) / (V γ̇_q(a') + n_0(γ_q(a'))),
    κ = (a + g sin γ) / (a + g sin γ_q(a)),

with the path's γ (``Trajectory.flight_path_angle``), γ̇ = a dγ/dV from the
difference of the segments' angles, sin Γ = ā σ / V̄ with σ the segment's chord
of h(V) (:func:`~hyperascent.trajectory._turns.path_turn_rate`): the compact
stencil consistent with Eq. (15)'s trapezoid (session 24; in session 23 the
centred chord of the node angles, which is blind to an odd–even zigzag; before it
:func:`numpy.gradient`, whose end weights a direct optimiser exploited), g the US 1976
gravity at the node, γ_q and γ̇_q the constant-q climb's at the
node's q (Eqs. 11 and 12) and m_e the empty mass. The same forces give the same
trim, so that map point's fuel flow is the node's. Checked against full MAX-1B
trims in session 21: 0.015 % on turns of ±1–2 m/s² (ν 0.84–1.21), where the
tangential balance alone misses by 2.1–2.7 % (tests/unit/trajectory/test_free_normal.py).

Where f' lies a little past the map's fuel fractions (any pull-up from the top of
them), the fuel flow is extended to first order in f (``fuel_fraction_reach``);
a' a little past its acceleration axis (``ACCELERATION_REACH`` of its span), to
first order in a. Further out the map does not hold that node's turn: the node
is reported as not covered, and the fuel is not integrated. Otherwise Eq. (15)
is marched again with the normal-balanced fuel flow
(:func:`~hyperascent.trajectory.fuel.fuel_history`). Where a' lies past the
envelope (a schedule on it that pulls up: the extra lift costs drag the engine
has no thrust left for), the model's fit is still priced there and the excess is
reported (``envelope_margin``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hyperascent.errors import ConvergenceError, HyperAscentError, InputError, require_in_range
from hyperascent.flight.constant_q import flight_path_angle
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._free_normal import equivalent_fraction, normal_equivalent
from hyperascent.trajectory._turn_pricing import ACCELERATION_REACH, Pricing
from hyperascent.trajectory._turns import path_turn_rate
from hyperascent.trajectory.fuel import node_fuel_history

__all__ = ["ACCELERATION_REACH", "NormalBalance", "normal_balance", "turn_summary"]


@dataclass(frozen=True)
class NormalBalance:
    """A trajectory's nodes priced with their normal balance (module docstring).

    Attributes
    ----------
    mass_ratio : numpy.ndarray
        ν at each node [-]: 1 on the map's own turn, > 1 a pull-up beyond it;
        NaN where the path pushes over past weightlessness (V γ̇ + n_0 <= 0: it
        needs negative lift, which no map point has) or where the fixed point for ν
        does not settle; such a node is not covered.
    flight_path_rate : numpy.ndarray
        The path's γ̇ = a dγ/dV [rad/s] (the segments' angles, module docstring).
    acceleration : numpy.ndarray
        a' of the equivalent map point [m/s^2] (NaN where ν is).
    fuel_fraction : numpy.ndarray
        f' of the equivalent map point [-], with the fuel on board of the
        re-marched history if every node is covered with the trajectory's own fuel
        on board, else of the trajectory.
    fuel_fraction_extension : numpy.ndarray
        Its f' less the nearest fuel fraction the model has [-] (0 inside it).
    covered : numpy.ndarray
        Whether the model prices the equivalent point: f' within
        ``fuel_fraction_reach`` of its fuel fractions and a' within
        ``ACCELERATION_REACH`` of its acceleration axis, bool.
    envelope_margin : numpy.ndarray
        a_max(M, f', q) − a' [m/s^2], a_max to first order in f past the
        fractions the model has: negative where the turn needs more thrust than the map's trims
        reached (a schedule on the envelope that pulls up), within the map's
        envelope resolution or beyond it.
    fuel_mass_flow : numpy.ndarray
        The model's fuel flow at the equivalent point [kg/s] (NaN where not covered).
    fuel_used : float
        Fuel burnt over the schedule with these fuel flows [kg], Eq. (15);
        NaN unless every node is covered.
    tangential_fuel_used : float
        The fuel of the tangential balance only, each node at the map's own turn [kg]:
        the trajectory's ``fuel_used``, or, for a trajectory priced on its own turns
        (``Trajectory.own_turn``), Eq. (15) marched with the model at (κ a, f).
    """

    mass_ratio: np.ndarray
    flight_path_rate: np.ndarray
    acceleration: np.ndarray
    fuel_fraction: np.ndarray
    fuel_fraction_extension: np.ndarray
    covered: np.ndarray
    envelope_margin: np.ndarray
    fuel_mass_flow: np.ndarray
    fuel_used: float
    tangential_fuel_used: float

    @property
    def change(self) -> float:
        """Fuel with the normal balance over that without, less 1 [-] (NaN if not covered)."""
        return self.fuel_used / self.tangential_fuel_used - 1.0

    @property
    def mass_ratio_range(self) -> tuple[float, float] | None:
        """(least, largest) finite ν [-]; None if no node has one."""
        finite = self.mass_ratio[np.isfinite(self.mass_ratio)]
        return (float(finite.min()), float(finite.max())) if finite.size else None

    @property
    def nodes_off_the_map(self) -> int:
        """Nodes the model does not price (not ``covered``) [-]."""
        return int(np.count_nonzero(~self.covered))


def normal_balance(trajectory, model, *, empty_mass: float | None = None,
                   fuel_fraction_reach: float = 0.1) -> NormalBalance:
    """Price a trajectory's nodes at the map points that hold their turns.

    Parameters
    ----------
    trajectory : Trajectory
        A schedule of :func:`~hyperascent.trajectory.optimize_ascent` (constant or
        free dynamic pressure) or :func:`~hyperascent.trajectory.schedule.build_trajectory`.
    model : FuelFlowModel
        The fuel-flow model it was priced with (a :class:`~hyperascent.Surrogate`).
    empty_mass : float, optional
        m_e, the vehicle's mass with empty tanks [kg], > 0 (MAX-1A and MAX-1B:
        19 300 kg, ``vehicle.mass_properties(0).mass``). Default the model's
        ``empty_mass`` (:attr:`Surrogate.empty_mass`).
    fuel_fraction_reach : float
        How far past the model's fuel fractions f' may lie [-], in [0, 1]: there
        the fuel flow is extended to first order in f (the model's ∂mdot/∂f at
        its nearest fraction), and so is the envelope (its one-sided slope there). A
        start at the top of a map's fractions needs it for any pull-up at all
        (f' = ν f + (ν − 1) m_e / C > f). The default 0.1 is 2380 kg of MAX-1B's
        fuel, 7.6 % of its mass at half tanks; with a fuel flow quadratic in the
        mass (induced drag ∝ lift² ∝ m²) the first-order extension is off by at most
        about that share squared of the extended part, 0.6 %. Beyond it a node
        is not covered.

    Returns
    -------
    NormalBalance

    Raises
    ------
    InputError
        If ``empty_mass`` is not positive (or not given and the model has none),
        or the trajectory has fewer than two nodes or an acceleration that is
        not positive.
    """
    if empty_mass is None:
        empty_mass = getattr(model, "empty_mass", None)
        if empty_mass is None or not np.isfinite(empty_mass):
            raise InputError("empty_mass", empty_mass, "a mass > 0 kg (the model has none: "
                             "pass the vehicle's, vehicle.mass_properties(0).mass)")
    m_e = float(require_in_range("empty_mass", empty_mass, 0.0, low_inclusive=False,
                                 unit="kg"))
    pricing = Pricing(model, float(require_in_range("fuel_fraction_reach",
                                                     fuel_fraction_reach, 0.0, 1.0)), m_e)
    t = trajectory
    speed, altitude = np.asarray(t.speed, dtype=float), np.asarray(t.altitude, dtype=float)
    if speed.size < 2:
        raise InputError("trajectory.speed", speed.size, "at least 2 nodes")
    a = np.asarray(require_in_range("trajectory.acceleration", t.acceleration, 0.0,
                                    low_inclusive=False, unit="m/s^2"), dtype=float)
    mach, q = np.asarray(t.mach, dtype=float), np.asarray(t.dynamic_pressure, dtype=float)
    gamma = np.asarray(t.flight_path_angle, dtype=float)
    rate = a * path_turn_rate(speed, altitude, a, gamma)
    g = gravity(altitude)
    factor = (a + g * np.sin(gamma)) / (a + g * np.sin(flight_path_angle(speed, a, q)))
    capacity = float(model.fuel_capacity)

    lifting = np.ones(mach.shape, dtype=bool)
    ratio, a_eq = np.full(mach.shape, np.nan), np.full(mach.shape, np.nan)
    for i in range(mach.size):
        try:
            eq = normal_equivalent(mach[i], speed[i], altitude[i], q[i], a[i], factor[i],
                                   gamma[i], rate[i], 0.0, m_e, capacity)
        except InputError as error:
            if error.name != "flight_path_rate":
                raise
            lifting[i] = False  # a push-over past weightlessness needs negative lift
            continue
        except ConvergenceError:  # a turn so sharp that ν has no settled value
            lifting[i] = False
            continue
        ratio[i], a_eq[i] = float(eq.mass_ratio), float(eq.acceleration)

    def equivalent(f, node=slice(None)):
        """Return f' at node(s) ``node`` [-] (:func:`equivalent_fraction`)."""
        return equivalent_fraction(ratio[node], f, m_e, capacity)

    fraction, total = equivalent(np.asarray(t.fuel_fraction, dtype=float)), math.nan
    covered = lifting & pricing.covered(fraction, a_eq)
    flow = np.full(mach.shape, np.nan)
    if covered.all():
        history = node_fuel_history(
            speed, a, lambda i, f: pricing.flow(mach[i], a_eq[i], equivalent(f, i), q[i]),
            fuel_fraction_start=float(t.fuel_fraction[0]), tank_mass=capacity)
        fraction = equivalent(history.fuel_fraction)
        covered = pricing.covered(fraction, a_eq)
        flow[covered] = history.fuel_mass_flow[covered]
        if covered.all():
            total = history.total_fuel
    elif covered.any():
        flow[covered] = pricing.flow(mach[covered], a_eq[covered], fraction[covered],
                                     q[covered])
    margin = np.full(mach.shape, np.nan)
    if lifting.any():
        margin[lifting] = pricing.envelope_margin(mach[lifting], a_eq[lifting],
                                                  fraction[lifting], q[lifting])
    tangential = float(t.fuel_used)
    if getattr(t, "own_turn", False):  # priced on its own turn already: the map's turn here
        tangential = node_fuel_history(
            speed, a, lambda i, f: pricing.flow(mach[i], factor[i] * a[i], f, q[i]),
            fuel_fraction_start=float(t.fuel_fraction[0]), tank_mass=capacity).total_fuel
    return NormalBalance(mass_ratio=ratio, flight_path_rate=rate,
                         acceleration=a_eq, fuel_fraction=fraction,
                         fuel_fraction_extension=pricing.extension(fraction),
                         covered=covered, envelope_margin=margin,
                         fuel_mass_flow=flow, fuel_used=total,
                         tangential_fuel_used=tangential)


def turn_summary(trajectory, model, *, empty_mass: float | None = None) -> dict:
    """Return a schedule's :func:`normal_balance` as a JSON-ready summary, never raising.

    Parameters
    ----------
    trajectory, model, empty_mass
        As :func:`normal_balance`.

    Returns
    -------
    dict
        ``fuel_kg`` (the fuel with the turns' lift [kg], None if a node is off the map),
        ``mass_ratio_range`` ([least, largest] ν [-] or None) and ``nodes_off_the_map``;
        or, where the library refuses the schedule, ``fuel_kg`` None and ``error``.
    """
    try:
        balance = normal_balance(trajectory, model, empty_mass=empty_mass)
    except HyperAscentError as error:
        return {"fuel_kg": None, "error": str(error)}
    fuel, span = balance.fuel_used, balance.mass_ratio_range
    return {"fuel_kg": float(fuel) if math.isfinite(fuel) else None,
            "mass_ratio_range": list(span) if span else None,
            "nodes_off_the_map": balance.nodes_off_the_map}
