"""Scram ascents at three dynamic pressures on a real MAX-1A map (examples/data, docs/studies.md).

The paper's Table 2 compares constant-q scram ascents at q = 50-125 kPa and
finds the fuel falling as q rises; its §IV.D says free altitude is never worse
than a constant q. This map (q = 75, 100, 125 kPa, Mach 7-10) lets us check
both on the range this vehicle can fly, with the numbers docs/studies.md
quotes (21 nodes evenly spaced in Mach number).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hyperascent as ha
from hyperascent.errors import InputError
from hyperascent.maps import load_map
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.surrogate import Surrogate

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1a_q75-125_scram_120.nc"
NODES = 21


@pytest.fixture(scope="module")
def surrogate():
    return Surrogate.from_map(load_map(MAP))


def run(surrogate, q, fuel, method):
    return optimize_ascent(surrogate, 7.0, 10.0, q, fuel, method, nodes=NODES, spacing="mach")


def test_the_map_is_three_dynamic_pressures_of_the_current_preset():
    ds = load_map(MAP)
    assert ds.attrs["vehicle_file_hash"] == ha.Vehicle.from_preset("max1a").file_hash
    assert list(ds["dynamic_pressure"].values) == [75e3, 100e3, 125e3]
    assert ds.sizes["mach"] == 5 and ds.sizes["acceleration"] == 4
    assert int(ds["converged"].sum()) == 76


def test_fuel_falls_as_the_dynamic_pressure_rises(surrogate):
    """30 % tanks, Mach 7 -> 10: 6695.8, 5269.2, 4827.6 kg at 75, 100, 125 kPa."""
    quoted = {75e3: 6695.8, 100e3: 5269.2, 125e3: 4827.6}
    fuel = {}
    for q, kg in quoted.items():
        best = run(surrogate, q, 0.3, "direct")
        assert best.fuel_used == pytest.approx(kg, abs=0.1)
        assert run(surrogate, q, 0.3, "dynamic_programming").fuel_used == pytest.approx(
            best.fuel_used, rel=1e-3)
        # scram mode: maximum acceleration within 1 % of the optimum (the paper's Table 2)
        envelope = run(surrogate, q, 0.3, "max_acceleration").fuel_used
        assert best.fuel_used * (1 - 1e-9) <= envelope <= 1.01 * best.fuel_used
        fuel[q] = best.fuel_used
    assert fuel[75e3] > fuel[100e3] > fuel[125e3]


def test_with_half_tanks_the_vehicle_cannot_accelerate_at_75_kpa(surrogate):
    with pytest.raises(InputError, match="dynamic_pressure"):
        run(surrogate, 75e3, 0.5, "direct")


def test_free_altitude_beats_every_constant_dynamic_pressure(surrogate):
    """50 % tanks: 5959.8 kg free against 6854.9 (100 kPa) and 5990.8 kg (125 kPa)."""
    constant = [run(surrogate, q, 0.5, "direct").fuel_used for q in (100e3, 125e3)]
    free = optimize_ascent(surrogate, 7.0, 10.0, "free", 0.5, "direct", nodes=NODES,
                           spacing="mach", dynamic_pressure_bounds=(75e3, 125e3))
    assert free.fuel_used == pytest.approx(5959.8, abs=0.5)
    assert free.fuel_used < min(constant)
    q = np.asarray(free.dynamic_pressure)
    assert np.all((q >= 75e3 - 1e-6) & (q <= 125e3 + 1e-6))
    assert q[-1] == pytest.approx(125e3)
