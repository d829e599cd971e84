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


def force_only_map(flow, mach, accelerations, fractions, q_lines, empty_mass=None):
    """Surrogate of the map of ``flow(force_t [N], force_n [N], mass [kg]) -> kg/s``."""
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
        records[point] = record
    ds = map_dataset(grid, records, {"vehicle_name": "force-only", "fuel_capacity": CAPACITY,
                                     "vehicle_file_hash": "0" * 16})
    return Surrogate.from_map(ds, empty_mass=empty_mass)


def chord_rate(acceleration, gamma, speed) -> np.ndarray:
    """γ̇ = a dγ/dV by the centred chord, one-sided at the ends [rad/s] (node by node)."""
    rate = np.empty(len(speed))
    for i in range(len(speed)):
        before, after = max(i - 1, 0), min(i + 1, len(speed) - 1)
        rate[i] = acceleration[i] * (gamma[after] - gamma[before]) / (speed[after]
                                                                      - speed[before])
    return rate


def path_fuel(flow, mach, speed, altitude, acceleration, gamma, fuel_fraction_start):
    """The history of Eq. (15) with the schedule's own forces (γ̇: :func:`chord_rate`)."""
    a = np.asarray(acceleration, dtype=float)
    rate = chord_rate(a, gamma, speed)
    normal = speed * rate + free_fall_normal(mach, altitude, gamma)
    tangential = a + gravity(altitude) * np.sin(gamma)
    def truth(i, f):
        mass = EMPTY + f * CAPACITY
        return float(flow(mass * tangential[i], mass * normal[i], mass))

    return node_fuel_history(speed, a, truth, fuel_fraction_start=fuel_fraction_start,
                             tank_mass=CAPACITY)
