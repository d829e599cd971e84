"""Fly a schedule in time with the full vehicle model, trimming along the way (paper §III.C).

An optimised :class:`~hyperascent.trajectory.schedule.Trajectory` comes from
response surfaces fitted to a map and from the time-free fuel integral in
speed (Eq. 15). This module checks it independently of both: it flies the
schedule in time, re-trimming the whole vehicle (:func:`hyperascent.trim`)
at the nodes and between them, and integrates the fuel in time.

On segment i the acceleration is linear in time (Eqs. 16–17),
a(t) = a_i + (a_i+1 − a_i) t / Δt_i with Δt_i from Eq. (18), so that

    V(t) = V_i + a_i t + ½ (a_i+1 − a_i) t² / Δt_i,

and the fuel burnt on the segment is Simpson's rule in time

    Δm_f,i = Δt_i / 6 · (mdot(t_i) + 4 mdot(t_i + Δt_i/2) + mdot(t_i+1)),

each mdot from a fresh trim at that instant's speed, acceleration and fuel
on board. The fuel on board at the midpoint and at the end of a segment is
predicted from the fuel flows already known (explicit Euler, then the
trapezoid): its effect on mdot is weak (the vehicle's mass changes by a few
per cent per segment), so the error of the prediction is second order. At
constant dynamic pressure the Mach number of a speed is the root of
V = M a(h(q, M)) (US 1976, a the speed of sound); for a free-altitude
schedule the altitude and dynamic pressure are interpolated in speed from the
schedule and the flight-path angle is the schedule's.

Each trim flies the schedule's own turn, γ̇ = a dγ/dV of its flight-path
angles (``own_turn``). A schedule whose a changes turns even at constant q:
there sin γ = a (dh/dV)_q / V, so γ̇ = γ̇_q + (ȧ / a) tan γ, and Eq. (12),
which the maps' trims fly, has ȧ = 0. The surrogate's prediction leaves that
lift out; :func:`~hyperascent.trajectory.normal_balance.normal_balance` puts it
back (MAX-1B's optima: +0.3 %).

The result sets the trimmed fuel flows beside the surrogate's at the nodes
and the simulated fuel and time beside the schedule's predictions. Where a
trim fails (a schedule on a surrogate's envelope can ask for more than the
vehicle gives) its sample is NaN, and so is the simulated fuel; the flight
goes on, the fuel on board at the next samples following the schedule's own
flow in place of the failed one, so that every other sample is still trimmed.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hyperascent.errors import InputError
from hyperascent.trajectory._optimize_path import mach_at_speed

__all__ = ["Simulation", "mach_for_speed", "simulate"]


@dataclass(frozen=True)
class Simulation:
    """A schedule flown in time with a trim at every sample.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times [s]: every node and every segment midpoint.
    speed, mach, dynamic_pressure, acceleration : numpy.ndarray
        Flight state at each sample [m/s], [-], [Pa], [m/s^2].
    fuel_fraction : numpy.ndarray
        Fuel on board over the tank capacity at each sample [-].
    fuel_mass_flow : numpy.ndarray
        Trimmed fuel flow at each sample [kg/s] (NaN where the trim failed).
    converged : numpy.ndarray
        Whether the trim at each sample converged.
    reasons : tuple of str
        The trim's reason at each sample.
    is_node : numpy.ndarray
        True at the schedule's nodes, False at segment midpoints.
    fuel_used : float
        Fuel burnt over the schedule, Simpson's rule in time [kg].
    total_time : float
        Duration [s].
    predicted_fuel_used, predicted_total_time : float
        The schedule's own fuel [kg] (Eq. 15 on the surrogate) and time [s] (Eq. 18).
    predicted_fuel_mass_flow : numpy.ndarray
        The schedule's fuel flow at its nodes [kg/s].
    """

    time: np.ndarray
    speed: np.ndarray
    mach: np.ndarray
    dynamic_pressure: np.ndarray
    acceleration: np.ndarray
    fuel_fraction: np.ndarray
    fuel_mass_flow: np.ndarray
    converged: np.ndarray
    reasons: tuple
    is_node: np.ndarray
    fuel_used: float
    total_time: float
    predicted_fuel_used: float
    predicted_total_time: float
    predicted_fuel_mass_flow: np.ndarray

    @property
    def all_converged(self) -> bool:
        """Every trim along the way converged."""
        return bool(np.all(self.converged))

    @property
    def fuel_error(self) -> float:
        """Relative difference of the schedule's fuel from the simulated fuel [-]."""
        return float((self.predicted_fuel_used - self.fuel_used) / self.fuel_used)

    @property
    def node_fuel_flow_error(self) -> np.ndarray:
        """Relative difference of the schedule's node fuel flows from the re-trimmed ones [-]."""
        trimmed = self.fuel_mass_flow[self.is_node]
        return (self.predicted_fuel_mass_flow - trimmed) / trimmed


def mach_for_speed(speed: float, dynamic_pressure: float) -> float:
    """Mach number at which flight at ``speed`` has dynamic pressure ``dynamic_pressure``.

    Solves V = M a(h(q, M)) for M (US 1976 speed of sound a at the constant-q
    altitude h; the same root as the optimisers' constant-q nodes,
    ``_optimize_path.mach_at_speed``).

    Parameters
    ----------
    speed : float
        Flight speed V [m/s], > 0.
    dynamic_pressure : float
        Dynamic pressure q [Pa], > 0.

    Returns
    -------
    float
        Mach number [-].
    """
    return mach_at_speed(dynamic_pressure, speed)


def _check(trajectory) -> None:
    for name in ("speed", "acceleration", "dynamic_pressure", "altitude", "fuel_fraction",
                 "fuel_mass_flow", "flight_path_angle"):
        if not hasattr(trajectory, name):
            raise InputError("trajectory", type(trajectory).__name__,
                             f"a Trajectory (it has no {name!r})")
    if np.any(np.asarray(trajectory.acceleration) <= 0.0):
        raise InputError("trajectory.acceleration", np.asarray(trajectory.acceleration).min(),
                         "> 0 m/s^2 at every node (the schedule must accelerate)")


def simulate(vehicle, trajectory, *, trim_function: Callable | None = None,
             constant_dynamic_pressure: bool | None = None, own_turn: bool = True,
             progress: bool = False, **trim_options) -> Simulation:
    """Fly ``trajectory`` in time with the full vehicle model, trimming at every sample.

    Parameters
    ----------
    vehicle : hyperascent.Vehicle
        The vehicle the schedule was made for.
    trajectory : hyperascent.trajectory.schedule.Trajectory
        The schedule: node speeds [m/s], accelerations [m/s^2], dynamic
        pressures [Pa], altitudes [m], flight-path angles [rad] and the
        starting fuel fraction [-].
    trim_function : callable, optional
        The trim, default :func:`hyperascent.trim`; called as
        ``trim_function(vehicle, mach=, dynamic_pressure=, acceleration=,
        fuel_fraction=, initial=, **options)``.
    constant_dynamic_pressure : bool, optional
        Fly at the schedule's one dynamic pressure (the flight-path angle then
        follows Eq. 11 inside the trim); default: True when every node has the
        same dynamic pressure. Otherwise q, h and γ are interpolated in speed.
    own_turn : bool, optional
        Trim on the schedule's own turn (default): γ̇ = a dγ/dV of its
        flight-path angles (:func:`numpy.gradient`, second order at the nodes; the
        segment's chord at its midpoint). ``normal_balance`` and
        ``optimize_ascent(own_turn=True)`` price the nodes with the compact stencil
        of the segments' angles (:func:`~hyperascent.trajectory._turns.turn_stencil`):
        the two agree to second order in the node spacing where the path is smooth
        (at a corner of a free path, where it meets a q bound, they spread its turn
        differently; docs/models/trajectory.md).
        A schedule whose a changes turns even at constant q
        (sin γ = a (dh/dV)_q / V), and its lift is drag the engine must
        overcome. False: the map's turn, Eq. (12) at constant a, as
        the surrogate's trims have it (the check before session 22).
    progress : bool
        Print one line per trim to stderr.
    **trim_options
        Passed to the trim (e.g. ``settings=``, ``force_settings=``).

    Returns
    -------
    Simulation
        The samples, the simulated fuel (Simpson's rule in time) and time,
        and the schedule's predictions beside them.
    """
    _check(trajectory)
    if trim_function is None:
        from hyperascent.flight import trim as trim_function
    speed = np.asarray(trajectory.speed, dtype=float)
    acceleration = np.asarray(trajectory.acceleration, dtype=float)
    q_nodes = np.asarray(trajectory.dynamic_pressure, dtype=float)
    if constant_dynamic_pressure is None:
        constant_dynamic_pressure = bool(np.ptp(q_nodes) <= 1e-9 * q_nodes.max())
    capacity = float(vehicle.mass_properties(1.0).fuel_mass)

    samples = []
    previous = None
    angle = np.asarray(trajectory.flight_path_angle, dtype=float)
    node_slope = np.gradient(angle, speed, edge_order=2 if speed.size > 2 else 1)  # dγ/dV

    def fly(t, v, a, fuel_fraction, node, slope):
        nonlocal previous
        q = float(q_nodes[0]) if constant_dynamic_pressure else float(np.interp(v, speed, q_nodes))
        options = dict(trim_options)
        if not constant_dynamic_pressure:
            options["flight_path_angle"] = float(np.interp(v, speed, angle))
        if own_turn:
            options.setdefault("flight_path_rate", float(a * slope))
        mach = mach_for_speed(v, q)
        result = trim_function(vehicle, mach=mach, dynamic_pressure=q, acceleration=a,
                               fuel_fraction=float(np.clip(fuel_fraction, 0.0, 1.0)),
                               initial=previous if previous is not None and previous.converged
                               else None, **options)
        previous = result
        mdot = float(result.fuel_mass_flow) if result.converged else float("nan")
        samples.append((t, v, mach, q, a, fuel_fraction, mdot, bool(result.converged),
                        str(result.reason), node))
        if progress:
            print(f"simulate: t {t:8.1f} s  M {mach:6.3f}  a {a:5.2f} m/s^2  f {fuel_fraction:.4f}"
                  f"  mdot {mdot:7.3f} kg/s  {result.reason}", file=sys.stderr, flush=True)
        return mdot

    scheduled = np.asarray(trajectory.fuel_mass_flow, dtype=float)

    def known(mdot, v):
        # a failed trim (NaN) leaves its sample NaN and the simulated fuel NaN; the fuel on
        # board at the next samples follows the schedule's own flow there instead
        return mdot if np.isfinite(mdot) else float(np.interp(v, speed, scheduled))

    fuel = float(np.asarray(trajectory.fuel_fraction, dtype=float)[0]) * capacity
    t = 0.0
    mdot_start = fly(t, speed[0], acceleration[0], fuel / capacity, True, node_slope[0])
    burnt, on_board = 0.0, fuel
    for i in range(speed.size - 1):
        dt = 2.0 * (speed[i + 1] - speed[i]) / (acceleration[i] + acceleration[i + 1])
        a_mid = 0.5 * (acceleration[i] + acceleration[i + 1])
        v_mid = speed[i] + acceleration[i] * 0.5 * dt + 0.125 * (acceleration[i + 1]
                                                                 - acceleration[i]) * dt
        start = known(mdot_start, speed[i])
        chord = (angle[i + 1] - angle[i]) / (speed[i + 1] - speed[i])
        mdot_mid = fly(t + 0.5 * dt, v_mid, a_mid, (on_board - 0.5 * dt * start) / capacity,
                       False, chord)
        middle = known(mdot_mid, v_mid)
        predicted_end = on_board - 0.5 * dt * (start + middle)
        mdot_end = fly(t + dt, speed[i + 1], acceleration[i + 1], predicted_end / capacity, True,
                       node_slope[i + 1])
        burnt += dt / 6.0 * (mdot_start + 4.0 * mdot_mid + mdot_end)
        on_board -= dt / 6.0 * (start + 4.0 * middle + known(mdot_end, speed[i + 1]))
        t += dt
        mdot_start = mdot_end

    columns = list(zip(*samples, strict=True))
    return Simulation(
        time=np.asarray(columns[0]), speed=np.asarray(columns[1]), mach=np.asarray(columns[2]),
        dynamic_pressure=np.asarray(columns[3]), acceleration=np.asarray(columns[4]),
        fuel_fraction=np.asarray(columns[5]), fuel_mass_flow=np.asarray(columns[6]),
        converged=np.asarray(columns[7]), reasons=tuple(columns[8]),
        is_node=np.asarray(columns[9]), fuel_used=float(burnt), total_time=float(t),
        predicted_fuel_used=float(trajectory.fuel_used),
        predicted_total_time=float(np.asarray(trajectory.time, dtype=float)[-1]),
        predicted_fuel_mass_flow=np.asarray(trajectory.fuel_mass_flow, dtype=float))
