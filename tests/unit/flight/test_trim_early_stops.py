"""The trim's early stops on real failing trims (session 21): the same verdict, sooner.

MAX-1A from its 280-point scram map (examples/data), each trim warm-started from the
line's highest trimmed point as the map runner does: one past the engine's limit
(thermal choking), one with ER held at its limit of 3. With the stops off the solver
takes the steps it took before session 21.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hyperascent.flight.forces import ForceSettings
from hyperascent.flight.trim import TrimSettings, trim
from hyperascent.maps import load_map
from hyperascent.vehicle import load_vehicle

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1a_q50-125_scram_280.nc"
UNKNOWNS = ("alpha", "roll_angle", "equivalence_ratio", "elevon", "aileron", "rudder")


def _trim(vehicle, q, fraction, mach, acceleration, below, early: bool):
    ds = load_map(MAP)
    start = ds.sel(dynamic_pressure=q, fuel_fraction=fraction, mach=mach, acceleration=below)
    assert str(start.status.values) == "trimmed"
    return trim(vehicle, mach, q, acceleration, fraction,
                initial=[float(start[k]) for k in UNKNOWNS],
                force_settings=ForceSettings(engine_mode="scram"),
                settings=TrimSettings(stop_at_edge=early, stop_at_bound=early))


@pytest.mark.parametrize(("case", "verdict", "stop"), [
    ((75e3, 0.5, 7.0, 1.0, 0.0), "engine limit", "at the model's edge"),
    ((75e3, 0.5, 10.0, 1.0, 0.0), "at a limit: equivalence_ratio", "held at a bound"),
])
def test_failing_trims_end_with_the_same_verdict_in_fewer_evaluations(case, verdict, stop):
    """Measured: 26 -> 17 evaluations at the engine's limit, 52 -> 21 at ER = 3.

    One vehicle for both: the stopped trim's evaluations are the first of the other's,
    so they come from the vehicle's force cache (the counts are the solver's).
    """
    vehicle = load_vehicle("max1a")
    old = _trim(vehicle, *case, early=False)
    new = _trim(vehicle, *case, early=True)
    assert not new.converged and not old.converged
    assert new.reason.startswith(verdict) and old.reason.startswith(verdict)
    assert stop in new.reason and stop not in old.reason
    assert new.evaluations < 0.75 * old.evaluations
    assert new.residual["speed_rate"] < -1e-3  # short of the target acceleration
