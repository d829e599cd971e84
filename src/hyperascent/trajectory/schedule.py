"""An ascent schedule with everything along it: the result of every optimiser (paper §III.B–D).

A :class:`Trajectory` holds, per node, the flight condition (Mach number,
speed, altitude, dynamic pressure), the chosen acceleration, the flight-path
angle that goes with it (Eq. 11 at constant q), the fuel flow and the fuel on
board (Eq. 15 with the mass following the fuel burnt,
:func:`hyperascent.trajectory.fuel.fuel_history`) and the time (Eq. 18).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from hyperascent.trajectory._optimize_path import flight_path_angle
from hyperascent.trajectory._optimize_problem import Problem
from hyperascent.trajectory.fuel import node_fuel_history

__all__ = ["Trajectory", "build_trajectory", "trajectory_on_path"]

_UNITS = {
    "mach": ("1", "flight Mach number"),
    "speed": ("m/s", "flight speed V"),
    "altitude": ("m", "geometric altitude"),
    "dynamic_pressure": ("Pa", "dynamic pressure q"),
    "acceleration": ("m/s^2", "acceleration along the flight path a"),
    "max_acceleration": ("m/s^2", "largest trimmed acceleration (envelope)"),
    "flight_path_angle": ("rad", "flight-path angle gamma, Eq. (11)"),
    "fuel_mass_flow": ("kg/s", "fuel mass flow of the trimmed vehicle"),
    "fuel_fraction": ("1", "fuel on board over the tank capacity"),
    "cumulative_fuel": ("kg", "fuel burnt since the first node, Eq. (15)"),
    "time": ("s", "time since the first node, Eq. (18)"),
}


@dataclass(frozen=True)
class Trajectory:
    """An acceleration schedule at n nodes and the fuel it burns.

    Attributes
    ----------
    mach : numpy.ndarray
        Mach number at each node [-].
    speed : numpy.ndarray
        Speed at each node [m/s].
    altitude : numpy.ndarray
        Geometric altitude at each node [m].
    dynamic_pressure : numpy.ndarray
        Dynamic pressure at each node [Pa].
    acceleration : numpy.ndarray
        Acceleration along the flight path at each node [m/s^2].
    max_acceleration : numpy.ndarray
        Largest trimmed acceleration at each node with the fuel on board there [m/s^2]
        (free altitude with the climb's gravity: a_max / κ, the largest a on the path's
        own γ, :mod:`~hyperascent.trajectory._free_gravity`).
    flight_path_angle : numpy.ndarray
        Flight-path angle at each node [rad], Eq. (11) (a dh/dV = V sin γ).
    fuel_mass_flow : numpy.ndarray
        Fuel mass flow at each node [kg/s] (free altitude with the climb's gravity: the
        model's at κ a).
    fuel_fraction : numpy.ndarray
        Fuel on board over the tank capacity at each node [-].
    cumulative_fuel : numpy.ndarray
        Fuel burnt from the first node to each node [kg], Eq. (15).
    time : numpy.ndarray
        Time from the first node to each node [s], Eq. (18).
    fuel_used : float
        Fuel burnt over the whole ascent [kg].
    total_time : float
        Duration of the whole ascent [s].
    method : str
        The optimiser that chose the schedule.
    converged : bool
        Whether the optimiser reported success.
    message : str
        What the optimiser did (starts, iterations, resolution).
    own_turn : bool
        Whether each node is priced on the schedule's own turn (the normal balance,
        ``optimize_ascent(own_turn=True)``): then ``fuel_mass_flow`` is the map's at
        the point that holds the node's turn, and ``max_acceleration`` is ν a_max
        there (:mod:`~hyperascent.trajectory._optimize_turns`). False: the map's
        constant-q turn.
    """

    mach: np.ndarray
    speed: np.ndarray
    altitude: np.ndarray
    dynamic_pressure: np.ndarray
    acceleration: np.ndarray
    max_acceleration: np.ndarray
    flight_path_angle: np.ndarray
    fuel_mass_flow: np.ndarray
    fuel_fraction: np.ndarray
    cumulative_fuel: np.ndarray
    time: np.ndarray
    fuel_used: float
    total_time: float
    method: str
    converged: bool
    message: str
    own_turn: bool = False

    @property
    def nodes(self) -> int:
        """Number of nodes n [-]."""
        return int(self.mach.size)

    def to_dataset(self) -> xr.Dataset:
        """Return the trajectory as an :class:`xarray.Dataset` on a ``node`` dimension.

        Returns
        -------
        xarray.Dataset
            One variable per node array, each with ``units`` and
            ``long_name`` attributes; the scalars (``fuel_used`` [kg],
            ``total_time`` [s], ``method``, ``converged``, ``message``, ``own_turn``) are
            dataset attributes.
        """
        data = {name: ("node", np.asarray(getattr(self, name)),
                       {"units": unit, "long_name": words})
                for name, (unit, words) in _UNITS.items()}
        attrs = {"fuel_used": self.fuel_used, "fuel_used_units": "kg",
                 "total_time": self.total_time, "total_time_units": "s",
                 "method": self.method, "converged": int(self.converged),
                 "message": self.message, "own_turn": int(self.own_turn)}
        return xr.Dataset(data, coords={"node": np.arange(self.nodes)}, attrs=attrs)


def build_trajectory(problem: Problem, acceleration, *, method: str, converged: bool,
                     message: str, free_altitude: bool = False) -> Trajectory:
    """Evaluate a schedule on its nodes: fuel history (Eq. 15), times (Eq. 18), γ (Eq. 11).

    Parameters
    ----------
    problem : Problem
        The model on the nodes.
    acceleration : array_like
        a_i at each node [m/s^2], > 0.
    method, message : str
        Name of the optimiser and what it did.
    converged : bool
        Whether it reported success.
    free_altitude : bool
        Whether q varies along the path: γ then follows Eq. (10),
        sin γ = a (dh/dV) / V with dh/dV the second-order finite difference of
        the nodes, instead of Eq. (11).

    Returns
    -------
    Trajectory
    """
    path = problem.path
    a = np.asarray(acceleration, dtype=float)

    history = node_fuel_history(path.speed, a, lambda i, f: problem.flow(i, a[i], f),
                                fuel_fraction_start=problem.fuel_fraction_start,
                                tank_mass=problem.capacity, tolerance=problem.tolerance)
    envelope = problem.envelope(np.arange(path.size), history.fuel_fraction)
    if free_altitude:
        sine = a * np.gradient(path.altitude, path.speed) / path.speed
        angle = np.arcsin(np.clip(sine, -1.0, 1.0))
    else:
        angle = flight_path_angle(path, a)
    return trajectory_on_path(path, a, history, envelope, angle, method=method,
                              converged=converged, message=message)


def trajectory_on_path(path, acceleration, history, max_acceleration, flight_path_angle, *,
                       method: str, converged: bool, message: str, own_turn: bool = False
                       ) -> Trajectory:
    """Assemble a :class:`Trajectory` from its nodes, schedule and marched fuel history.

    Parameters
    ----------
    path : Path
        The nodes.
    acceleration : numpy.ndarray
        a_i [m/s^2].
    history : FuelHistory
        Eq. (15) marched along the schedule (:func:`~hyperascent.trajectory.fuel.fuel_history`).
    max_acceleration, flight_path_angle : numpy.ndarray
        The envelope [m/s^2] and γ [rad] at the nodes.
    method, message : str
        Name of the optimiser and what it did.
    converged, own_turn : bool
        As the attributes of :class:`Trajectory`.

    Returns
    -------
    Trajectory
    """
    return Trajectory(
        mach=path.mach.copy(), speed=path.speed.copy(), altitude=path.altitude.copy(),
        dynamic_pressure=path.dynamic_pressure.copy(), acceleration=acceleration.copy(),
        max_acceleration=max_acceleration, flight_path_angle=flight_path_angle,
        fuel_mass_flow=history.fuel_mass_flow, fuel_fraction=history.fuel_fraction,
        cumulative_fuel=history.fuel_used, time=history.time, fuel_used=history.total_fuel,
        total_time=history.total_time, method=method, converged=bool(converged),
        message=message, own_turn=own_turn)
