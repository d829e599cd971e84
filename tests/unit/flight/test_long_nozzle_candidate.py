"""The session-30 MAX-1A candidate, ``examples/vehicles/max1a_long_nozzle.toml``.

Its internal nozzle is 7 m long with the body wall at 6 deg and the cowl at 4 deg (the
preset: 2.5 m, 12 deg, 6 deg). Where the preset's exhaust expands against the afterbody,
11-13 m behind the centre of mass, and lifts it (a nose-down moment the elevons pay for
in trim drag), the candidate's expands between two walls that nearly face each other:
their normal forces cancel and the exhaust leaves closer to the axis
(docs/vehicle-design.md, "Session 30").
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hyperascent import Vehicle
from hyperascent.flight.condition import Controls, FlightCondition
from hyperascent.flight.forces import ForceSettings, vehicle_forces
from hyperascent.flight.trim import trim

CANDIDATE = Path(__file__).resolve().parents[3] / "examples" / "vehicles" / "max1a_long_nozzle.toml"
SCRAM = ForceSettings(engine_mode="scram")


@pytest.fixture(scope="module")
def forces_at_mach_12():
    """Both vehicles at the preset's Mach 12 trim (q 100 kPa, alpha 1.08 deg, ER 2.05, empty
    tanks), elevons undeflected."""
    condition = FlightCondition.from_dynamic_pressure(mach=12.0, dynamic_pressure=1e5,
                                                      alpha=math.radians(1.08))
    controls = Controls(equivalence_ratio=2.05)
    return {name: vehicle_forces(vehicle, condition, controls, fuel_fraction=0.0,
                                 settings=SCRAM)
            for name, vehicle in (("preset", Vehicle.from_preset("max1a")),
                                  ("candidate", Vehicle.from_file(CANDIDATE)))}


def test_the_long_nozzle_moves_the_exhaust_lift_off_the_afterbody(forces_at_mach_12):
    preset, candidate = forces_at_mach_12["preset"], forces_at_mach_12["candidate"]
    (preset_force, preset_moment), (force, moment) = (preset.components["nozzle"],
                                                      candidate.components["nozzle"])
    # the same inlet and combustor: the engine's air and fuel are the same
    assert candidate.engine.air_mass_flow == pytest.approx(preset.engine.air_mass_flow,
                                                           rel=1e-9)
    np.testing.assert_allclose(candidate.components["combustor"][0],
                               preset.components["combustor"][0], rtol=1e-9, atol=1.0)
    # the nozzle's lift (-Fz) and its nose-down moment fall to a fraction of the preset's
    assert preset_force[2] < -1.0e5 and preset_moment[1] < -1.5e6
    assert abs(force[2]) < 0.25 * abs(preset_force[2])
    assert abs(moment[1]) < 0.3 * abs(preset_moment[1])
    # so the whole vehicle's untrimmed moment is a third of the preset's or less, at a
    # nozzle thrust within 5 % of it (longer walls: more friction, less angularity)
    assert abs(candidate.moment_b[1]) < abs(preset.moment_b[1]) / 3.0
    assert force[0] == pytest.approx(preset_force[0], rel=0.05)


@pytest.mark.slow
def test_the_candidate_trims_where_the_preset_runs_out_of_fuel():
    """Mach 12, a = 1 m/s^2, half tanks: the preset's trim stops at the elevon limit (its
    Newton step asks for -38.6 deg, the limit is 30 deg: session 30); the candidate's
    converges with the elevons within 15 deg and ER below 2.5 (measured: 1.94, -11.0 deg)."""
    result = trim(Vehicle.from_file(CANDIDATE), 12.0, 1e5, acceleration=1.0,
                  fuel_fraction=0.5, force_settings=SCRAM)
    assert result.converged, result.reason
    assert result.equivalence_ratio < 2.5
    assert abs(math.degrees(result.controls.elevon)) < 15.0
