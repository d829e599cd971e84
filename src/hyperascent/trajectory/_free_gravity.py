r"""Gravity along a free-altitude path: the model's acceleration at the path's own γ.

A map is trimmed on constant-q climbs: at (M, a, f, q) the trim's flight-path
angle is that of Eq. (10) on the constant-q path, sin γ_q = a (dh/dV)_q / V
(:mod:`hyperascent.flight.constant_q`). Along the flight path the trim holds

    (T − D) / m = a + g sin γ_q                           (tangential balance),

so the surrogate's fuel flow at (M, a, f, q) is that of a vehicle whose thrust
minus drag per unit mass is a (1 + g (dh/dV)_q / V). A free-altitude path at
the same (M, q) flies its own slope s = dh/dV, sin γ = a s / V, and needs
a (1 + g s / V). Its fuel flow is the map's at the *equivalent* constant-q
acceleration a_eq with the same thrust minus drag:

    a_eq = κ a,   κ = (V + g s) / (V + g s_q),

and its envelope is a_eq <= a_max(M, f, q), i.e. a <= a_max / κ. (Linear in a
because sin γ is: Eq. 10 holds on both paths.) g is the US 1976 gravity at the
node's altitude, g = g0 (r0 / (r0 + Z))² (US Standard Atmosphere 1976, Eq. 17).

Both slopes are taken with the same stencil, the centred chord
s_i = (h_i+1 − h_i−1) / (V_i+1 − V_i−1) (one-sided at the ends): s on the
nodes, and s_q on the constant-q path through the node's neighbours' Mach
numbers at the node's own q. So κ = 1 exactly where the path holds q, and κ's
discretisation error is that of the difference s − s_q, not of s alone.

Why the chord and not :func:`numpy.gradient`'s second-order formula (which the
|γ| constraint uses): Eq. (15)'s trapezoid gives node i the weight
½ (V_i+1 − V_i−1), so with the chord the nodes' climb terms sum to
½ (h_n + h_n−1 − h_1 − h_2): no q profile gains height for free. The
second-order formula weights a node's shorter segment more, and at fixed
Mach nodes a zigzag in q makes the segments alternately long and short
(V = M c(h) moves with the altitude), so every node saw a steep descent: on
MAX-1B's refined map (26 nodes) the direct method found q zigzagging between
100 and 77 kPa and 1708–1712 kg, 10 % below every smooth path, a
discretisation artefact (session 20, docs/models/trajectory.md).

What this does not correct: the normal balance. The trim's lift also carries
m V dγ/dt, and a map has the constant-q rate (Eq. 12); a free path that bends
its γ needs another lift and so another drag and thrust. :func:`turn_excess`
measures it; the free-altitude result's message reports its largest value. The trim's other
γ-dependent terms (m g cos γ in the lift, Earth rotation) change by a share
|cos γ − cos γ_q| <= 1 − cos 4° = 2.4e-3 at |γ|, |γ_q| <= 4°.
"""

from __future__ import annotations

import numpy as np

from hyperascent.constants import EARTH_RADIUS_US76, STANDARD_GRAVITY
from hyperascent.flight.constant_q import flight_path_rate
from hyperascent.trajectory._optimize_path import speed_and_altitude

__all__ = ["gravity", "gravity_factor", "level_slope", "node_slope", "turn_excess"]


def gravity(altitude):
    """Gravity of the US 1976 atmosphere, g = g0 (r0 / (r0 + Z))² [m/s^2] (its Eq. 17).

    ``altitude`` Z [m]: a number, an array or a CasADi symbol (the Ipopt form).
    """
    return STANDARD_GRAVITY * (EARTH_RADIUS_US76 / (EARTH_RADIUS_US76 + altitude))**2


def node_slope(speed, altitude, speed_before, altitude_before, speed_after, altitude_after
               ) -> np.ndarray:
    """dh/dV at each node: the chord between its two neighbours [s].

    Parameters
    ----------
    speed, altitude : numpy.ndarray
        The nodes' V [m/s] and h [m], shape (n,), n >= 2.
    speed_before, altitude_before, speed_after, altitude_after : numpy.ndarray
        The points each node is differenced with [m/s], [m], shape (n,): at node i
        those at Mach M_i−1 and M_i+1 (entries 0 of ``before`` and n−1 of ``after``
        unused: the ends are one-sided).

    Returns
    -------
    numpy.ndarray
        (h_+ − h_−) / (V_+ − V_−) inside; (h_+ − h)/(V_+ − V) and (h − h_−)/(V − V_−)
        at the first and last node.
    """
    slope = np.empty(speed.size)
    slope[0] = (altitude_after[0] - altitude[0]) / (speed_after[0] - speed[0])
    slope[-1] = (altitude[-1] - altitude_before[-1]) / (speed[-1] - speed_before[-1])
    slope[1:-1] = ((altitude_after[1:-1] - altitude_before[1:-1])
                   / (speed_after[1:-1] - speed_before[1:-1]))
    return slope


def _neighbours(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(values at node i−1, at node i+1) for every node; an end repeats itself (unused)."""
    return (np.concatenate([values[:1], values[:-1]]),
            np.concatenate([values[1:], values[-1:]]))


def level_slope(mach: np.ndarray, dynamic_pressure: np.ndarray, speed: np.ndarray,
                altitude: np.ndarray) -> np.ndarray:
    """(dh/dV)_q: the slope of the constant-q path through each node, the nodes' stencil [s].

    Parameters
    ----------
    mach, dynamic_pressure : numpy.ndarray
        The nodes' M [-] and q [Pa], shape (n,), n >= 2.
    speed, altitude : numpy.ndarray
        Their V [m/s] and h [m] (the path at those q).

    Returns
    -------
    numpy.ndarray
        :func:`node_slope` through (M_i−1, q_i), (M_i, q_i), (M_i+1, q_i): node i's
        neighbours moved onto node i's constant-q path.
    """
    before, after = _neighbours(mach)
    return node_slope(speed, altitude, *speed_and_altitude(dynamic_pressure, before),
                      *speed_and_altitude(dynamic_pressure, after))


def gravity_factor(speed: np.ndarray, altitude: np.ndarray, level: np.ndarray) -> np.ndarray:
    """κ = (V + g s) / (V + g s_q): the equivalent constant-q acceleration per unit a [-].

    Parameters
    ----------
    speed, altitude : numpy.ndarray
        The free path's nodes, V [m/s] and h [m], shape (n,).
    level : numpy.ndarray
        (dh/dV)_q at each node [s] (:func:`level_slope`).

    Returns
    -------
    numpy.ndarray
        κ_i (module docstring), s the nodes' own :func:`node_slope`.
    """
    (speed_before, speed_after), (altitude_before, altitude_after) = (
        _neighbours(speed), _neighbours(altitude))
    slope = node_slope(speed, altitude, speed_before, altitude_before, speed_after,
                       altitude_after)
    g = gravity(altitude)
    return (speed + g * slope) / (speed + g * level)


def turn_excess(speed, acceleration, dynamic_pressure, flight_path_angle, factor
                ) -> np.ndarray:
    """V (dγ/dt − dγ_q/dt) at each node: the normal acceleration the map does not hold [m/s^2].

    Parameters
    ----------
    speed, acceleration, dynamic_pressure, flight_path_angle : numpy.ndarray
        The path's nodes: V [m/s], a [m/s^2], q [Pa], γ [rad] (shape (n,), n >= 2).
    factor : numpy.ndarray or float
        κ at each node [-] (1 without the climb's gravity).

    Returns
    -------
    numpy.ndarray
        V (a dγ/dV − γ_dot_q): dγ/dV by :func:`numpy.gradient` of the nodes' γ, and
        γ_dot_q the constant-q climb's rate at the model's acceleration κ a (Eq. 12 with
        a' = 0, as the map's trims have it). The lift the path needs exceeds the map's
        by m times this.
    """
    rate = acceleration * np.gradient(flight_path_angle, speed)
    level = flight_path_rate(speed, factor * acceleration, dynamic_pressure)
    return speed * (rate - level)

