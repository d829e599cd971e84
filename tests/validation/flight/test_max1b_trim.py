"""MAX-1B (the ram-capable preset) trims in ram and in scram mode with the Table 1 cg.

PHYSICS.md asks of the vehicles a trim angle of attack within a few degrees; the
MAX-1B preset is designed for Mach 5-7 with a ram-capable combustor
(docs/vehicle-design.md, session 9). Half-full tanks, q = 75 kPa, a = 1 m/s^2:
at Mach 4.5 the engine runs in ram mode (a shock train and a supersonic core), at
Mach 5.5 in scram mode. The trims start from the default guess (at Mach 4.5 it has
no engine solution, so the trim's start search is exercised too). Each converged
trim is re-evaluated against the six equations.
"""

from __future__ import annotations

import math

import pytest

import hyperascent as ha
from hyperascent.flight.eom import derivatives
from hyperascent.flight.forces import vehicle_forces
from hyperascent.flight.trim import EQUATIONS, TrimSettings, trim

VEHICLE = ha.Vehicle.from_preset("max1b")
FUEL = 0.5


@pytest.mark.parametrize(("mach", "mode"), [(4.5, "ram"), (5.5, "scram")])
def test_max1b_trims_with_the_table_1_cg(mach, mode):
    result = trim(VEHICLE, mach=mach, dynamic_pressure=75e3, acceleration=1.0,
                  fuel_fraction=FUEL)
    print(mach, result.reason, result.evaluations, math.degrees(result.alpha),
          result.equivalence_ratio, math.degrees(result.elevon), result.engine.mode,
          result.engine.specific_impulse)
    assert result.converged, result.reason
    assert result.engine.mode == mode
    assert 0.0 < result.alpha < math.radians(4.0)
    assert abs(result.elevon) < math.radians(20.0)  # inside the 32 deg travel with margin
    assert result.engine.specific_impulse > 1000.0
    forces = vehicle_forces(VEHICLE, result.condition, result.controls, FUEL)
    rates = derivatives(result.condition, forces.force_b, forces.moment_b,
                        VEHICLE.mass_properties(FUEL))
    targets = [1.0, result.targets["flight_path_rate"], 0.0, 0.0, 0.0, 0.0]
    for name, target, tol in zip(EQUATIONS, targets, TrimSettings().tolerance, strict=True):
        assert getattr(rates, name) == pytest.approx(target, abs=tol), name
