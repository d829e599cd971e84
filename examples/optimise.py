"""Optimise: the minimum-fuel acceleration schedule of MAX-1A from an operating map.

``ha.Surrogate.from_map`` fits response surfaces to a trimmed map (fuel flow
as a polynomial in acceleration on every grid line, splines across Mach
number and fuel fraction, the envelope of trimmed accelerations);
``ha.optimize_ascent`` then finds the schedule a(M) that burns the least fuel
at constant dynamic pressure (Eqs. 13-20 of the paper), beside the maximum-
and constant-acceleration baselines.

The map is the one ``hyperascent demo`` builds (examples/data/CITATION.md):
MAX-1A with the Table 1 cg at q = 100 kPa, Mach 7 to 10, tanks half full at
the start, the envelope this design trims in (docs/vehicle-design.md).

Run: python examples/optimise.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import hyperascent as ha
from hyperascent.maps import load_map

MAP = Path(__file__).with_name("data") / "max1a_q100_mach7-10.nc"
ds = load_map(MAP)
vehicle = ha.Vehicle.from_preset("max1a")
same = ds.attrs["vehicle_file_hash"] == vehicle.file_hash
print(f"map: {int(ds.attrs['points_trimmed'])} of {int(ds.attrs['points_total'])} points "
      f"trimmed, vehicle {ds.attrs['vehicle_name']} "
      f"({'the preset' if same else 'NOT the current preset: regenerate the map'})")

# Response surfaces; scram mode only, as the paper's Mach 7-13 map.
surrogate = ha.Surrogate.from_map(ds, scram_only=True)
fit = surrogate.cross_validation()["fuel_mass_flow"]
print(f"surrogate: leave-one-out RMS of the fuel flow {fit.rms:.3f} kg/s over {fit.points} points")

# Every method, Mach 7 -> 10 at q = 100 kPa, tanks half full at the start, 21 nodes.
fuel = {}
for method in ("direct", "sequential", "dynamic_programming", "max_acceleration"):
    t = ha.optimize_ascent(surrogate, 7.0, 10.0, 100e3, 0.5, method=method, nodes=21)
    fuel[method] = t.fuel_used
    print(f"{method}: {t.fuel_used:.1f} kg in {t.total_time:.1f} s")
steady = ha.optimize_ascent(surrogate, 7.0, 10.0, 100e3, 0.5, method="constant",
                            acceleration=1.0, nodes=21)
print(f"constant a = 1 m/s^2: {steady.fuel_used:.1f} kg in {steady.total_time:.1f} s "
      f"({100 * (steady.fuel_used / fuel['direct'] - 1):+.1f} % against the optimum)")

# The optimum schedule: acceleration and fuel on board at a few nodes.
best = ha.optimize_ascent(surrogate, 7.0, 10.0, 100e3, 0.5, method="direct", nodes=21)
for i in np.linspace(0, best.mach.size - 1, 4).astype(int):
    print(f"  Mach {best.mach[i]:.2f}: a = {best.acceleration[i]:.3f} m/s^2, "
          f"fuel on board {best.fuel_fraction[i]:.3f}, fuel flow {best.fuel_mass_flow[i]:.2f} kg/s")
