"""Nodes of a constant-dynamic-pressure ascent and their flight-path angle (paper §III.B).

At constant dynamic pressure q the altitude is a function of the Mach number,
h = h(q, M) (:func:`hyperascent.atmosphere.altitude_for_dynamic_pressure`),
and so is the speed V = M c(h). The nodes of a schedule are spaced evenly in
speed (the variable of integration of Eq. 14) or in Mach number. The
flight-path angle that keeps q constant while accelerating at a follows from
Eq. (11), a = −(V² / 2ρ)(dρ/dh) sin γ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76

__all__ = ["Path", "constant_dynamic_pressure_path", "flight_path_angle", "speed_and_altitude"]

#: Altitude step of the central difference of ln ρ(h) in Eq. (11) [m].
_DENSITY_STEP = 5.0


@dataclass(frozen=True)
class Path:
    """The nodes of an ascent at which accelerations are chosen.

    Attributes
    ----------
    mach : numpy.ndarray
        Mach number at each node [-], increasing.
    speed : numpy.ndarray
        Speed V = M c(h) at each node [m/s], increasing.
    altitude : numpy.ndarray
        Geometric altitude at each node [m].
    dynamic_pressure : numpy.ndarray
        Dynamic pressure at each node [Pa].
    density_log_slope : numpy.ndarray
        d ln ρ / dh of the US 1976 atmosphere at each node [1/m].
    acceleration_factor : numpy.ndarray or None
        κ_i, the model's (constant-q climb's) acceleration per unit a at each node
        [-] (free altitude, :mod:`~hyperascent.trajectory._free_gravity`); None: 1,
        the path's γ is the constant-q climb's.
    """

    mach: np.ndarray
    speed: np.ndarray
    altitude: np.ndarray
    dynamic_pressure: np.ndarray
    density_log_slope: np.ndarray
    acceleration_factor: np.ndarray | None = None

    @property
    def size(self) -> int:
        """Number of nodes [-]."""
        return int(self.mach.size)


def speed_and_altitude(dynamic_pressure, mach) -> tuple[np.ndarray, np.ndarray]:
    """(V = M c(h) [m/s], h = h(q, M) [m]) at ``mach`` [-] and ``dynamic_pressure`` [Pa]."""
    altitude = altitude_for_dynamic_pressure(dynamic_pressure, mach)
    return np.asarray(mach, dtype=float) * us76(altitude).speed_of_sound, altitude


def _speed(dynamic_pressure: float, mach) -> np.ndarray:
    """V = M c(h(q, M)) [m/s]."""
    return speed_and_altitude(dynamic_pressure, mach)[0]


def mach_at_speed(dynamic_pressure: float, speed: float) -> float:
    """Return the Mach number of flight at ``speed`` [m/s] and ``dynamic_pressure`` [Pa] [-].

    The root of V = M c(h(q, M)), the US 1976 speed of sound c lying between
    270 and 360 m/s below 86 km.
    """
    q, v = float(dynamic_pressure), float(speed)
    return float(brentq(lambda m: float(_speed(q, m)) - v, v / 360.0, v / 270.0,
                        xtol=1e-13, rtol=1e-15))


def _density_log_slope(altitude: np.ndarray) -> np.ndarray:
    """Return d ln ρ / dh by a central difference of the US 1976 density [1/m]."""
    up = us76(altitude + _DENSITY_STEP).density
    down = us76(altitude - _DENSITY_STEP).density
    return (np.log(up) - np.log(down)) / (2.0 * _DENSITY_STEP)


def constant_dynamic_pressure_path(dynamic_pressure: float, mach_start: float, mach_end: float,
                                   nodes: int, spacing: str = "speed") -> Path:
    """Nodes of a constant-q ascent from ``mach_start`` to ``mach_end``.

    Parameters
    ----------
    dynamic_pressure : float
        Dynamic pressure q of the whole ascent [Pa].
    mach_start, mach_end : float
        Mach numbers of the first and last node [-], ``mach_start < mach_end``.
    nodes : int
        Number of nodes n [-], >= 2.
    spacing : {"speed", "mach"}
        Nodes evenly spaced in speed V (solving V(M) = V_i at constant q for
        M_i) or in Mach number.

    Returns
    -------
    Path
        Nodes on h = h(q, M) with V = M c(h) and d ln ρ/dh for Eq. (11).
    """
    q = float(dynamic_pressure)
    if spacing == "mach":
        mach = np.linspace(mach_start, mach_end, nodes)
    else:
        v_start, v_end = (float(_speed(q, m)) for m in (mach_start, mach_end))
        mach = np.empty(nodes)
        mach[0], mach[-1] = mach_start, mach_end
        for i, v in enumerate(np.linspace(v_start, v_end, nodes)[1:-1], start=1):
            mach[i] = mach_at_speed(q, v)
    speed, altitude = speed_and_altitude(q, mach)
    return Path(mach=mach, speed=speed, altitude=altitude,
                dynamic_pressure=np.full(nodes, q), density_log_slope=_density_log_slope(altitude))


def flight_path_angle(path: Path, acceleration) -> np.ndarray:
    """Flight-path angle that holds q constant while accelerating, Eq. (11).

    Parameters
    ----------
    path : Path
        Constant-q nodes.
    acceleration : array_like
        Acceleration along the flight path at each node [m/s^2].

    Returns
    -------
    numpy.ndarray
        γ = arcsin(−2 a / (V² d ln ρ/dh)) [rad]: Eq. (11), a = −(V²/2ρ)(dρ/dh) sin γ,
        the same as a dh/dV = V sin γ (Eq. 10) on h(V) at constant q.
    """
    a = np.asarray(acceleration, dtype=float)
    sine = -2.0 * a / (path.speed**2 * path.density_log_slope)
    return np.arcsin(np.clip(sine, -1.0, 1.0))
