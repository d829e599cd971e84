"""A synthetic vehicle whose fuel flow depends only on its forces along and normal to the path.

    mdot = flow(F_t, F_n, m),   F_t = m (a + g sin γ),   F_n = m (V γ̇ + n_0(γ)),

its map trimmed on constant-q climbs (γ_q and γ̇_q of Eqs. 11–12, as every map
trim): a path that turns otherwise burns what the map holds at another point
(:mod:`hyperascent.trajectory._free_normal`), and its true fuel is that of its
own forces (:func:`path_fuel`).
"""

from __future__ import annotations

import math

import numpy as np

from hyperascent.flight.constant_q import flight_path_angle
from hyperascent.trajectory import Surrogate
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._free_normal import free_fall_normal, map_normal
from hyperascent.trajectory._optimize_path import speed_and_altitude
from hyperascent.trajectory.fuel import node_fuel_history

EMPTY, CAPACITY = 19300.0, 23800.0  # MAX-1A's masses [kg] (Table 1)

# an interior optimum: mdot = c0 + c_t F_t + c_q F_t² / m_ref + c_n F_n (forces only, as a
# trim is), so a* ~ sqrt((c0 + c_n m n_0) m_ref / (c_q m² (1 + g k)²)) ~ 2.5 m/s²
C0, C_T, C_Q, C_N = 0.5, 1.0e-5, 1.6e-5, 1.0e-5  # [kg/s], [kg/(s N)], [kg²/(s N²)], [kg/(s N)]
MASS_REFERENCE = 31200.0  # [kg]


def interior_flow(force_t, force_n, _mass):
    """mdot [kg/s] of forces F_t, F_n [N] whose optimum a lies inside the map (~2.5 m/s²)."""
    return C0 + C_T * force_t + C_Q * force_t**2 / MASS_REFERENCE + C_N * force_n


def force_only_map(flow, mach, accelerations, fractions, q_lines, empty_mass=None,
                   alpha=None):
    """Surrogate of the map of ``flow(force_t [N], force_n [N], mass [kg]) -> kg/s``."""
    return Surrogate.from_map(force_only_dataset(flow, mach, accelerations, fractions, q_lines,
                                                 alpha=alpha), empty_mass=empty_mass)


def force_only_dataset(flow, mach, accelerations, fractions, q_lines, alpha=None):
    """The map (an xarray Dataset) of :func:`force_only_map`.

    ``alpha(force_n [N], q [Pa]) -> rad``, if given, is recorded as the trims' α.
    """
    from hyperascent.maps.grid import MapGrid
    from hyperascent.maps.runner import map_dataset
    from hyperascent.maps.variables import empty_record

    grid = MapGrid.from_axes(mach=mach, acceleration=accelerations, fuel_fraction=fractions,
                             dynamic_pressure=q_lines)
    records = {}
    for point in grid.points():
        q, f, m, a = point
        speed, altitude = speed_and_altitude(q, m)
        mass = EMPTY + f * CAPACITY
        gamma = flight_path_angle(speed, a, q)
        force_t = mass * (a + gravity(altitude) * math.sin(gamma))
        force_n = mass * float(map_normal(m, speed, altitude, a, q))
        record = empty_record()
        record.update(status="trimmed", converged=True, reason="converged", mode="scram",
                      fuel_mass_flow=float(flow(force_t, force_n, mass)), evaluations=1)
        if alpha is not None:
            record.update(alpha=float(alpha(force_n, q)))
        records[point] = record
    return map_dataset(grid, records, {"vehicle_name": "force-only", "fuel_capacity": CAPACITY,
                                       "vehicle_file_hash": "0" * 16})


def segment_rate(acceleration, gamma, speed, altitude) -> np.ndarray:
    """γ̇ = a dγ/dV from the segments' angles, node by node [rad/s].

    Each segment's angle is sin Γ = (mean a) (its chord dh/dV) / (mean V); a node's rate
    is its later segment's angle less its earlier one's over half the span of the two,
    and at an end the segment's angle less the node's own over half the segment.
    """
    n = len(speed)

    def segment(j):
        chord = (altitude[j + 1] - altitude[j]) / (speed[j + 1] - speed[j])
        mean_a = 0.5 * (acceleration[j] + acceleration[j + 1])
        return math.asin(mean_a * chord / (0.5 * (speed[j] + speed[j + 1])))

    rate = np.empty(n)
    for i in range(n):
        later = segment(i) if i < n - 1 else gamma[i]
        earlier = segment(i - 1) if i > 0 else gamma[i]
        span = speed[min(i + 1, n - 1)] - speed[max(i - 1, 0)]
        rate[i] = acceleration[i] * (later - earlier) / (0.5 * span)
    return rate


def path_fuel(flow, mach, speed, altitude, acceleration, gamma, fuel_fraction_start):
    """The history of Eq. (15) with the schedule's own forces (γ̇: :func:`segment_rate`)."""
    a = np.asarray(acceleration, dtype=float)
    rate = segment_rate(a, gamma, speed, altitude)
    normal = speed * rate + free_fall_normal(mach, altitude, gamma)
    tangential = a + gravity(altitude) * np.sin(gamma)
    def truth(i, f):
        mass = EMPTY + f * CAPACITY
        return float(flow(mass * tangential[i], mass * normal[i], mass))

    return node_fuel_history(speed, a, truth, fuel_fraction_start=fuel_fraction_start,
                             tank_mass=CAPACITY)
