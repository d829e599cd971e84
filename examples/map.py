"""Operating map: trim the vehicle over a (tiny) grid into a resumable SQLite store.

``ha.build_map`` trims the vehicle at every point of a (dynamic pressure, fuel
fraction, Mach, acceleration) grid, commits each finished trim to the store at
once, and returns the map as an ``xarray.Dataset``. A second call on the same
store recomputes nothing. Real studies use grids like Mach 7:13:13 x
acceleration 0:6:7 x fuel 0:1:11 and a process pool or a Dask cluster
(``hyperascent map``); this example trims two points in this process.

As in examples/trim.py: MAX-1A with the Table 1 cg and half-full tanks.

Run: python examples/map.py
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import hyperascent as ha
from hyperascent.maps import format_summary, summarize

vehicle = ha.Vehicle.from_preset("max1a")

# Two points: Mach 8, q = 100 kPa, half-full tanks, accelerating at 0 and 1 m/s^2. The two
# accelerations form one warm-started line: the second trim starts from the first.
grid = {"mach": 8.0, "dynamic_pressure": 100e3, "fuel_fraction": 0.5,
        "acceleration": [0.0, 1.0]}
with tempfile.TemporaryDirectory() as folder:
    store = Path(folder) / "study.sqlite"
    ds = ha.build_map(vehicle, **grid, store=store, executor="serial", progress=False)
    print(format_summary(summarize(ds)))

    # The map: one variable per trimmed quantity over (q, fuel, Mach, acceleration).
    line = ds.isel(dynamic_pressure=0, fuel_fraction=0, mach=0)
    for i, acceleration in enumerate(line.acceleration.values):
        point = line.isel(acceleration=i)
        print(f"  a = {acceleration:g} m/s^2: {point.status.values}, "
              f"alpha {math.degrees(float(point.alpha)):.3f} deg, "
              f"ER {float(point.equivalence_ratio):.4f}, "
              f"elevon {math.degrees(float(point.elevon)):.3f} deg, "
              f"fuel flow {float(point.fuel_mass_flow):.3f} kg/s, "
              f"{int(point.evaluations)} evaluations")

    # Resume: the same call again reads every point back from the store.
    again = ha.build_map(vehicle, **grid, store=store, executor="serial", progress=False)
    print(f"second run: {again.attrs['points_computed']} computed, "
          f"{again.attrs['points_from_store']} from the store")
