"""Fuel used along an acceleration schedule, without time (paper §III.C, Eqs. 13–18).

A trajectory is n nodes (V_i, a_i) of speed and acceleration. With dV = a dt
the fuel integral (Eq. 13) becomes one over speed (Eq. 14),

    m_f = ∫ mdot_f(V, a(V), m_f(V)) / a(V) dV,

estimated by the trapezoidal rule (Eq. 15)

    m_f = Σ_i ½ (mdot_f,i / a_i + mdot_f,i+1 / a_i+1) (V_i+1 − V_i).

(The paper prints a minus sign between the two terms; the trapezoidal rule,
and the paper's own Eq. 14, need the plus sign.) With the acceleration linear
in time over each segment (Eqs. 16–17), V(t_i+1) = V_i+1 gives the segment
time (Eq. 18)

    Δt_i = 2 (V_i+1 − V_i) / (a_i + a_i+1).

The fuel flow may depend on the fuel still on board (the vehicle gets lighter
as it burns: less lift needed, less drag, less thrust). :func:`fuel_history`
marches the nodes in order: at node i the fuel used m_f,i is the trapezoid up
to it, which itself contains mdot_f(V_i, a_i, fuel on board at i); the
implicit node equation is solved by fixed-point iteration (the dependence is
weak: a contraction with factor ½ (∂mdot_f/∂m) ΔV / a ≪ 1).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hyperascent.errors import ConvergenceError, InputError, require_in_range

__all__ = ["FuelHistory", "fuel_history", "fuel_used", "node_fuel_history", "segment_times"]


def _nodes(speed, acceleration) -> tuple[np.ndarray, np.ndarray]:
    v = np.atleast_1d(require_in_range("speed", speed, 0.0, low_inclusive=False, unit="m/s"))
    a = np.atleast_1d(require_in_range("acceleration", acceleration, 0.0,
                                       low_inclusive=False, unit="m/s^2"))
    if v.ndim != 1 or v.size < 2:
        raise InputError("speed", speed, "a 1-D array of >= 2 node speeds [m/s]")
    if a.shape != v.shape:
        raise InputError("acceleration", acceleration, f"one value per node ({v.size}) [m/s^2]")
    if np.any(np.diff(v) <= 0.0):
        raise InputError("speed", speed, "strictly increasing node speeds [m/s]")
    return v, a


def segment_times(speed, acceleration) -> np.ndarray:
    """Time spent on each segment, acceleration linear in time, Eq. (18).

    Parameters
    ----------
    speed : array_like
        Node speeds V_1 < ... < V_n [m/s].
    acceleration : array_like
        Node accelerations a_i [m/s^2], > 0.

    Returns
    -------
    numpy.ndarray
        Δt_i = 2 (V_i+1 − V_i) / (a_i + a_i+1) [s], length n − 1.
    """
    v, a = _nodes(speed, acceleration)
    return 2.0 * np.diff(v) / (a[1:] + a[:-1])


def fuel_used(speed, acceleration, fuel_mass_flow) -> float:
    """Fuel burnt along the schedule, trapezoidal rule in speed, Eq. (15).

    Parameters
    ----------
    speed : array_like
        Node speeds [m/s], increasing.
    acceleration : array_like
        Node accelerations [m/s^2], > 0.
    fuel_mass_flow : array_like
        Fuel flow at each node [kg/s], >= 0.

    Returns
    -------
    float
        m_f = Σ ½ (mdot_i/a_i + mdot_i+1/a_i+1)(V_i+1 − V_i) [kg].
    """
    v, a = _nodes(speed, acceleration)
    mdot = np.atleast_1d(require_in_range("fuel_mass_flow", fuel_mass_flow, 0.0, unit="kg/s"))
    if mdot.shape != v.shape:
        raise InputError("fuel_mass_flow", fuel_mass_flow, f"one value per node ({v.size})")
    integrand = mdot / a
    return float(np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(v)))


@dataclass(frozen=True)
class FuelHistory:
    """Fuel along a schedule whose fuel flow depends on the fuel on board.

    Attributes
    ----------
    speed, acceleration : numpy.ndarray
        The nodes [m/s], [m/s^2].
    fuel_mass_flow : numpy.ndarray
        mdot_f at each node [kg/s].
    fuel_used : numpy.ndarray
        Cumulative fuel burnt at each node [kg] (0 at the first).
    fuel_fraction : numpy.ndarray
        Fuel on board over the tank capacity at each node [-].
    time : numpy.ndarray
        Time at each node [s] (0 at the first), from Eq. (18).
    """

    speed: np.ndarray
    acceleration: np.ndarray
    fuel_mass_flow: np.ndarray
    fuel_used: np.ndarray
    fuel_fraction: np.ndarray
    time: np.ndarray

    @property
    def total_fuel(self) -> float:
        """Fuel burnt over the whole schedule [kg]."""
        return float(self.fuel_used[-1])

    @property
    def total_time(self) -> float:
        """Duration of the whole schedule [s]."""
        return float(self.time[-1])


def fuel_history(speed, acceleration, fuel_mass_flow: Callable[[float, float, float], float],
                 *, fuel_fraction_start: float, tank_mass: float, tolerance: float = 1e-10,
                 max_iterations: int = 50) -> FuelHistory:
    """March Eq. (15) node by node with the fuel flow following the fuel on board.

    Parameters
    ----------
    speed : array_like
        Node speeds [m/s], increasing.
    acceleration : array_like
        Node accelerations [m/s^2], > 0.
    fuel_mass_flow : callable
        (V [m/s], a [m/s^2], fuel_fraction [-]) -> mdot_f [kg/s] (a surrogate
        of trimmed operating maps, say).
    fuel_fraction_start : float
        Fuel on board at the first node over the tank capacity [-], in [0, 1].
    tank_mass : float
        Fuel mass of full tanks [kg], > 0.
    tolerance : float
        Convergence of the fixed-point iteration at each node [kg].
    max_iterations : int
        Iterations per node.

    Returns
    -------
    FuelHistory

    Raises
    ------
    InputError
        If the schedule burns more fuel than is on board.
    ConvergenceError
        If a node's implicit equation does not converge.
    """
    v, a = _nodes(speed, acceleration)
    return node_fuel_history(v, a, lambda i, f: fuel_mass_flow(v[i], a[i], f),
                             fuel_fraction_start=fuel_fraction_start, tank_mass=tank_mass,
                             tolerance=tolerance, max_iterations=max_iterations)


def node_fuel_history(speed, acceleration, node_flow: Callable[[int, float], float], *,
                      fuel_fraction_start: float, tank_mass: float, tolerance: float = 1e-10,
                      max_iterations: int = 50) -> FuelHistory:
    """:func:`fuel_history` with the fuel flow given node by node.

    Parameters
    ----------
    speed, acceleration : array_like
        As :func:`fuel_history`.
    node_flow : callable
        (node index i [-], fuel_fraction [-]) -> mdot_f at node i [kg/s]: for a
        flow that depends on more than (V, a, f) at the node (its turn, say).
    fuel_fraction_start, tank_mass, tolerance, max_iterations
        As :func:`fuel_history`.

    Returns
    -------
    FuelHistory
    """
    v, a = _nodes(speed, acceleration)
    f0 = float(require_in_range("fuel_fraction_start", fuel_fraction_start, 0.0, 1.0))
    tank = float(require_in_range("tank_mass", tank_mass, 0.0, low_inclusive=False, unit="kg"))
    n = v.size
    mdot, used = np.zeros(n), np.zeros(n)

    def fraction(burnt: float) -> float:
        left = f0 - burnt / tank
        if left < 0.0:
            raise InputError("fuel_fraction_start", f0, "enough fuel for the schedule "
                             f"(it burns more than {f0 * tank:.6g} kg)")
        return left

    mdot[0] = float(node_flow(0, f0))
    for i in range(1, n):
        dv = v[i] - v[i - 1]
        guess = used[i - 1] + mdot[i - 1] / a[i - 1] * dv  # explicit Euler predictor
        for _ in range(max_iterations):
            rate = float(node_flow(i, fraction(guess)))
            new = used[i - 1] + 0.5 * (mdot[i - 1] / a[i - 1] + rate / a[i]) * dv
            if abs(new - guess) <= tolerance:
                break
            guess = new
        else:
            raise ConvergenceError(f"fuel at node {i} (V = {v[i]:.6g} m/s) did not converge "
                                   f"within {max_iterations} iterations")
        used[i], mdot[i] = new, rate
    fractions = np.array([fraction(u) for u in used])
    time = np.concatenate([[0.0], np.cumsum(2.0 * np.diff(v) / (a[1:] + a[:-1]))])
    return FuelHistory(v, a, mdot, used, fractions, time)
