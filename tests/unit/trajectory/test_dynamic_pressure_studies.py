"""Scram ascents at four dynamic pressures on a real MAX-1A map (examples/data, docs/studies.md).

The paper's Table 2 compares constant-q scram ascents at q = 50-125 kPa and
finds the fuel falling as q rises; its §IV.D says free altitude is never worse
than a constant q. This map (q = 50, 75, 100, 125 kPa, Mach 7-10) lets us
check both on the range this vehicle can fly, with the numbers docs/studies.md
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

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1a_q50-125_scram_160.nc"
NODES = 21


@pytest.fixture(scope="module")
def surrogate():
    return Surrogate.from_map(load_map(MAP))


def run(surrogate, q, fuel, method):
    return optimize_ascent(surrogate, 7.0, 10.0, q, fuel, method, nodes=NODES, spacing="mach")


def test_the_map_is_four_dynamic_pressures_of_the_current_preset():
    ds = load_map(MAP)
    assert ds.attrs["vehicle_file_hash"] == ha.Vehicle.from_preset("max1a").file_hash
    assert list(ds["dynamic_pressure"].values) == [50e3, 75e3, 100e3, 125e3]
    assert ds.sizes["mach"] == 5 and ds.sizes["acceleration"] == 4
    assert int(ds["converged"].sum()) == 82


def test_fuel_falls_as_the_dynamic_pressure_rises(surrogate):
    """30 % tanks, Mach 7 -> 10: 6669.2, 5249.4, 4807.3 kg at 75, 100, 125 kPa."""
    quoted = {75e3: 6669.2, 100e3: 5249.4, 125e3: 4807.3}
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


def test_at_50_kpa_the_vehicle_cannot_hold_one_m_s2_even_with_empty_tanks(surrogate):
    """The paper's rule for its 50 kPa column (the highest tank fraction that keeps 1 m/s^2)
    gives no trajectory here: the scram combustor chokes first (docs/studies.md)."""
    line = load_map(MAP).sel(dynamic_pressure=50e3)
    empty, half = line.sel(fuel_fraction=0.0), line.sel(fuel_fraction=0.5)
    assert not bool(half["converged"].any())
    assert not bool(empty["converged"].sel(acceleration=[2.0, 3.0]).any())
    # empty, it holds speed (a = 0) at every Mach number, but from Mach 7 to 8.5 each
    # a = 1 stops where scram mode chokes thermally
    assert bool(empty["converged"].sel(acceleration=0.0).all())
    for mach in (7.0, 7.75, 8.5):
        assert not bool(empty["converged"].sel(mach=mach, acceleration=1.0))
        assert "thermally choked" in str(empty["reason"].sel(mach=mach, acceleration=1.0).values)
    with pytest.raises(InputError, match="dynamic_pressure"):
        run(surrogate, 50e3, 0.3, "direct")


def test_free_altitude_in_the_paper_corridor_rides_its_100_kpa_bound(surrogate):
    """q within 50-100 kPa (paper §IV.D): 5224.8 and 6825.3 kg, just below 100 kPa's."""
    for fuel, kg in ((0.3, 5224.8), (0.5, 6825.3)):
        constant = run(surrogate, 100e3, fuel, "direct").fuel_used
        free = optimize_ascent(surrogate, 7.0, 10.0, "free", fuel, "direct", nodes=NODES,
                               spacing="mach", dynamic_pressure_bounds=(50e3, 100e3))
        assert free.fuel_used == pytest.approx(kg, abs=0.5)
        assert free.fuel_used < constant < 1.005 * free.fuel_used
        q = np.asarray(free.dynamic_pressure)
        assert np.all((q >= 50e3 - 1e-6) & (q <= 100e3 + 1e-6))
        assert 85e3 < q[0] < q[1] < 100e3  # starts a little higher, then the highest q allowed
        assert q[2] == pytest.approx(100e3) and q[-1] == pytest.approx(100e3)
        assert np.all(q >= 85e3)  # the lower bound never binds
    # with half tanks it stays within 0.5 % of the bound after the second node; with 30 %
    # it climbs to about 90 kPa between Mach 8.2 and 9.25 (docs/studies.md)
    assert np.all(np.asarray(free.dynamic_pressure)[2:] > 99.5e3)


def test_free_altitude_beats_every_constant_dynamic_pressure(surrogate):
    """50 % tanks: 5934.0 kg free against 6830.5 (100 kPa) and 5967.4 kg (125 kPa)."""
    constant = [run(surrogate, q, 0.5, "direct").fuel_used for q in (100e3, 125e3)]
    free = optimize_ascent(surrogate, 7.0, 10.0, "free", 0.5, "direct", nodes=NODES,
                           spacing="mach", dynamic_pressure_bounds=(75e3, 125e3))
    assert free.fuel_used == pytest.approx(5934.0, abs=0.5)
    assert free.fuel_used < min(constant)
    q = np.asarray(free.dynamic_pressure)
    assert np.all((q >= 75e3 - 1e-6) & (q <= 125e3 + 1e-6))
    assert q[-1] == pytest.approx(125e3)
