r"""The normal balance along a free-altitude path: the map's trim at an equivalent mass.

A map point (M, a, f, q) is a trim on the constant-q climb. With the wings
level its force balance along and normal to the flight path is

    F_t / m = a + g sin γ_q(a)                       (tangential),
    F_n / m = V γ̇_q(a) + n_0(V, h, γ_q(a))           (normal),

with m = m_e + f C (empty mass m_e, tank capacity C), γ_q and γ̇_q the
constant-q climb's angle and rate at a (Eqs. 11 and 12, constant a: what
:func:`hyperascent.flight.trim` targets by default), and n_0 = −V γ̇ of the
same state with no force at all: gravity less the centrifugal, Coriolis and
transport terms of flight due east on the equator (the map's position), from
the equations of motion of :mod:`hyperascent.flight.eom`. F_t and F_n are
the aerodynamic and engine forces along and normal to the velocity; the
vehicle's cg does not move with its fuel (Table 1, ``vehicle.mass``), and
in steady pitch the moment balance does not involve the mass, so a trim is
fixed by (M, q, F_t, F_n, γ, γ̇) up to the body-rate damping of the
aerodynamics.

A free path at the same (M, q) flies its own γ and γ̇ and needs
F_t / m = a + g sin γ and F_n / m = V γ̇ + n_0(γ). The map point with the
same forces has the mass m' = ν m and the acceleration a' with

    m' (a' + g sin γ_q(a')) = m (a + g sin γ)   ⇔   a' = κ a / ν,
    ν = (V γ̇ + n_0(γ)) / (V γ̇_q(a') + n_0(γ_q(a'))),

κ the tangential factor of :mod:`~hyperascent.trajectory._free_gravity`
(sin γ = a s / V on both paths, so a + g sin γ = κ (a + g sin γ_q) at
a' = κ a and ν = 1). ν depends on a' only through the map's own turn
(γ̇_q ∝ a'², γ_q ∝ a'), so the fixed point converges in a few sweeps.
The fuel fraction of the equivalent point is

    f' = (ν m − m_e) / C = ν f + (ν − 1) m_e / C.

A pull-up (ν > 1) needs the map at more fuel than the vehicle has, a
push-over (ν < 1) at less. Where f' leaves the fuel fractions the map
covers, the map does not hold the turn: the MAX-1B maps have f = 0.3 and 0.5,
so at half tanks they hold no pull-up at all (docs/models/trajectory.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hyperascent.atmosphere import us76
from hyperascent.constants import WGS84_ROTATION_RATE, WGS84_SEMI_MAJOR_AXIS
from hyperascent.earth import gravitation_ecef
from hyperascent.errors import ConvergenceError, InputError, require_in_range
from hyperascent.flight.condition import FlightCondition
from hyperascent.flight.constant_q import altitude_derivatives
from hyperascent.flight.eom import derivatives

__all__ = ["MapTurn", "NormalEquivalent", "equivalent_fraction", "free_fall_normal",
           "free_fall_parts", "map_normal", "normal_equivalent"]

_NO_FORCE = np.zeros(3)


class _UnitMass:
    """Mass properties of 1 kg: with no force the rates do not depend on them."""

    mass = 1.0
    inertia_b = np.eye(3)


def free_fall_normal(mach, altitude, path_angle) -> np.ndarray:
    """n_0 = −V dγ/dt with no aerodynamic or engine force [m/s^2].

    Parameters
    ----------
    mach, altitude, path_angle : array_like
        M [-], h [m] and γ [rad] of flight due east on the equator (the map's
        trims), broadcast together.

    Returns
    -------
    numpy.ndarray
        The normal acceleration that lift must supply per unit mass for γ to hold:
        gravity's normal component less the centrifugal, Coriolis and transport
        terms (:func:`hyperascent.flight.eom.derivatives` at zero force).
    """
    mach, altitude, angle = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                                  (mach, altitude, path_angle)))
    out = np.empty(mach.shape)
    for index in np.ndindex(mach.shape):
        condition = FlightCondition(mach=float(mach[index]), altitude=float(altitude[index]),
                                    flight_path_angle=float(angle[index]))
        rates = derivatives(condition, _NO_FORCE, _NO_FORCE, _UnitMass())
        out[index] = -condition.speed * rates.flight_path_rate
    return out


def free_fall_parts(mach, altitude) -> tuple[np.ndarray, np.ndarray]:
    """Return (A, B) with n_0(γ) = A cos γ + B exactly, in closed form [m/s^2].

    For flight due east on the equator at speed V relative to the Earth, the
    velocity and its normal lie in the equatorial plane, and n_0 = −V γ̇ of
    :func:`free_fall_normal` is

        A = g(r) − ω² r − V² / r,    B = −2 ω V,    r = a + h,

    g(r) the WGS84 point mass plus J2 (radial on the equator,
    :func:`hyperascent.earth.gravitation_ecef`), ω the Earth's rotation rate and a
    its semi-major axis: gravity, the Earth's centrifugal term and the path's own
    curvature (the transport rate, the prime-vertical radius being a on the
    equator) scale with cos γ, and the Coriolis term 2 ω × v, normal to the
    velocity in that plane, does not. Checked against the equations of motion
    (:func:`free_fall_normal`) to 1e-11 m/s^2 at any γ
    (tests/unit/trajectory/test_own_turn.py).

    Parameters
    ----------
    mach, altitude : array_like
        M [-] and h [m], broadcast together.
    """
    mach, altitude = np.broadcast_arrays(np.asarray(mach, dtype=float),
                                         np.asarray(altitude, dtype=float))
    speed = mach * us76(altitude).speed_of_sound
    radius = WGS84_SEMI_MAJOR_AXIS + altitude
    position = np.stack([radius, np.zeros_like(radius), np.zeros_like(radius)], axis=-1)
    gravity = -gravitation_ecef(position)[..., 0]
    rotation = WGS84_ROTATION_RATE
    return gravity - rotation**2 * radius - speed**2 / radius, -2.0 * rotation * speed


def equivalent_fraction(mass_ratio, fuel_fraction, empty_mass: float, capacity: float):
    """Return f' = ν f + (ν − 1) m_e / C of the equivalent map point [-] (module docstring)."""
    return mass_ratio * fuel_fraction + (mass_ratio - 1.0) * empty_mass / capacity


@dataclass(frozen=True)
class MapTurn:
    """The map's constant-q climb at given nodes, in closed form in a.

    sin γ_q = a k (Eq. 10, k = (dh/dV)_q / V), γ̇_q cos γ_q = a² l (Eq. 12 at
    constant a, l = (h'' − h'/V) / V, :func:`hyperascent.flight.constant_q.flight_path_rate`)
    and n_0(γ) = A cos γ + B (:func:`free_fall_parts`): the atmosphere and the
    equations of motion are evaluated once per node, not once per a.

    Attributes
    ----------
    speed : numpy.ndarray
        V [m/s].
    slope : numpy.ndarray
        k [s^2/m].
    turn : numpy.ndarray
        l [s^3/m^2].
    cosine, constant : numpy.ndarray
        A and B of n_0 [m/s^2].
    """

    speed: np.ndarray
    slope: np.ndarray
    turn: np.ndarray
    cosine: np.ndarray
    constant: np.ndarray

    @classmethod
    def at(cls, mach, speed, altitude, dynamic_pressure) -> MapTurn:
        """Return the climb at nodes (M [-], V [m/s], h [m], q [Pa])."""
        v = np.asarray(speed, dtype=float)
        _h, dh, d2h = altitude_derivatives(v, dynamic_pressure)
        cosine, constant = free_fall_parts(mach, altitude)
        return cls(v, dh / v, (d2h - dh / v) / v, cosine, constant)

    def angle(self, acceleration) -> np.ndarray:
        """γ_q(a) = arcsin(a k) [rad], Eq. (10).

        Raises
        ------
        InputError
            If |a k| >= 1 (no such climb).
        """
        sine = np.asarray(acceleration, dtype=float) * self.slope
        if np.any(np.abs(sine) >= 1.0):
            raise InputError("acceleration", float(np.max(np.abs(acceleration))),
                             "|a (dh/dV)_q / V| < 1 (sin γ of Eq. 10)")
        return np.arcsin(sine)

    def free_fall(self, angle) -> np.ndarray:
        """n_0 = A cos γ + B [m/s^2] at γ ``angle`` [rad]."""
        return self.cosine * np.cos(angle) + self.constant

    def node(self, index: int) -> MapTurn:
        """Return node ``index``'s climb alone (scalars that broadcast with any a)."""
        return MapTurn(*(np.asarray(getattr(self, name))[index]
                         for name in ("speed", "slope", "turn", "cosine", "constant")))

    def normal_value(self, acceleration) -> np.ndarray:
        """Q(a) = V γ̇_q(a) + n_0(γ_q(a)) [m/s^2], NaN where |a k| >= 1 (no such climb)."""
        x = np.asarray(acceleration, dtype=float)
        with np.errstate(invalid="ignore"):
            c = np.sqrt(1.0 - (x * self.slope) ** 2)
        return self.speed * self.turn * x**2 / c + self.cosine * c + self.constant

    def normal(self, acceleration) -> tuple[np.ndarray, np.ndarray]:
        """(Q(a) = V γ̇_q(a) + n_0(γ_q(a)) [m/s^2], dQ/da [-]): F_n / m of the map's trim.

        Raises
        ------
        InputError
            If |a k| >= 1 (no such climb).
        """
        x = np.asarray(acceleration, dtype=float)
        c = np.cos(self.angle(x))
        k2 = self.slope**2
        value = self.normal_value(x)
        derivative = (self.speed * self.turn * (2.0 * x / c + x**3 * k2 / c**3)
                      - self.cosine * x * k2 / c)
        return value, derivative


def map_normal(mach, speed, altitude, acceleration, dynamic_pressure) -> np.ndarray:
    """F_n / m of the map's trim at (M, a, q): V γ̇_q(a) + n_0(γ_q(a)) [m/s^2].

    Parameters
    ----------
    mach, speed, altitude : array_like
        M [-], V [m/s], h [m] of the constant-q path at q.
    acceleration : array_like
        The map's a [m/s^2].
    dynamic_pressure : array_like
        q [Pa].

    Returns
    -------
    numpy.ndarray
        With γ_q and γ̇_q of Eqs. (11) and (12) at constant a, as the map's trims
        (:class:`MapTurn`).
    """
    return MapTurn.at(mach, speed, altitude, dynamic_pressure).normal(acceleration)[0]


@dataclass(frozen=True)
class NormalEquivalent:
    """The map point that holds a free path's node: a', f' and ν = m' / m.

    Attributes
    ----------
    acceleration : numpy.ndarray
        a' = κ a / ν [m/s^2].
    fuel_fraction : numpy.ndarray
        f' = ν f + (ν − 1) m_e / C [-] (may lie outside [0, 1]).
    mass_ratio : numpy.ndarray
        ν [-]: > 1 a pull-up beyond the map's turn, < 1 a push-over.
    """

    acceleration: np.ndarray
    fuel_fraction: np.ndarray
    mass_ratio: np.ndarray


def normal_equivalent(mach, speed, altitude, dynamic_pressure, acceleration, factor,
                      path_angle, path_angle_rate, fuel_fraction, empty_mass: float,
                      capacity: float, tolerance: float = 1e-12, max_sweeps: int = 50
                      ) -> NormalEquivalent:
    """Solve the module docstring's fixed point for the map point with the path's forces.

    Parameters
    ----------
    mach, speed, altitude, dynamic_pressure : array_like
        The path's nodes: M [-], V [m/s], h [m], q [Pa].
    acceleration : array_like
        The path's a = dV/dt [m/s^2].
    factor : array_like
        κ, the tangential factor [-] (1: the path's γ is the constant-q climb's).
    path_angle, path_angle_rate : array_like
        The path's γ [rad] and dγ/dt [rad/s].
    fuel_fraction : array_like
        f on board [-].
    empty_mass, capacity : float
        m_e and C [kg], > 0.
    tolerance : float
        Convergence of ν [-].
    max_sweeps : int
        Fixed-point sweeps.

    Returns
    -------
    NormalEquivalent

    Raises
    ------
    InputError
        If ``empty_mass`` or ``capacity`` is not positive, or the path's normal
        force per unit mass is not positive (a push-over beyond weightlessness).
    ConvergenceError
        If ν does not settle within ``max_sweeps``, or diverges (a' past any
        constant-q climb's |sin γ| <= 1).
    """
    for name, value in (("empty_mass", empty_mass), ("capacity", capacity)):
        require_in_range(name, value, 0.0, low_inclusive=False, unit="kg")
    speed = np.asarray(speed, dtype=float)
    tangential = np.asarray(factor, dtype=float) * np.asarray(acceleration, dtype=float)
    climb = MapTurn.at(mach, speed, altitude, dynamic_pressure)  # once; sweeps closed form
    path = speed * np.asarray(path_angle_rate, dtype=float) + climb.free_fall(path_angle)
    if np.any(path <= 0.0):
        raise InputError("flight_path_rate", float(np.min(path)),
                         "a turn that leaves the lift positive (V dγ/dt + n_0 > 0 m/s^2)")
    ratio = np.ones(np.broadcast(speed, tangential, path).shape)
    for _ in range(max_sweeps):
        try:
            new = path / climb.normal(tangential / ratio)[0]
        except InputError as error:  # a' = κ a / ν left every constant-q climb: diverged
            raise ConvergenceError(f"the mass ratio ν diverged (a' = κ a / ν reached "
                                   f"{error.value}, beyond any constant-q climb)") from None
        settled = bool(np.all(np.abs(new - ratio) <= tolerance))
        ratio = new
        if settled:
            break
    else:
        raise ConvergenceError(f"the mass ratio ν did not settle to {tolerance:g} in "
                               f"{max_sweeps} sweeps")
    fraction = np.asarray(fuel_fraction, dtype=float)
    return NormalEquivalent(tangential / ratio,
                            equivalent_fraction(ratio, fraction, empty_mass, capacity), ratio)
