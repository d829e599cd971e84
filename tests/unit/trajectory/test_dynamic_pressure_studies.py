"""Scram ascents at four dynamic pressures on a real MAX-1A map (examples/data, docs/studies.md).

The paper's Table 2 compares constant-q scram ascents at q = 50-125 kPa and
finds the fuel falling as q rises; its §IV.D says free altitude is never worse
than a constant q. This map (q = 50 to 125 kPa in steps of 12.5, Mach 7-10)
lets us check both on the range this vehicle can fly, with the numbers
docs/studies.md quotes (21 nodes evenly spaced in Mach number).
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

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1a_q50-125_scram_280.nc"
NODES = 21


@pytest.fixture(scope="module")
def surrogate():
    return Surrogate.from_map(load_map(MAP))


def run(surrogate, q, fuel, method):
    return optimize_ascent(surrogate, 7.0, 10.0, q, fuel, method, nodes=NODES, spacing="mach")


def test_the_map_is_seven_dynamic_pressures_of_the_current_preset():
    ds = load_map(MAP)
    assert ds.attrs["vehicle_file_hash"] == ha.Vehicle.from_preset("max1a").file_hash
    assert list(ds["dynamic_pressure"].values) == [50e3, 62.5e3, 75e3, 87.5e3, 100e3, 112.5e3,
                                                   125e3]
    assert ds.sizes["mach"] == 5 and ds.sizes["acceleration"] == 4
    assert int(ds["converged"].sum()) == 147


def test_fuel_falls_as_the_dynamic_pressure_rises(surrogate):
    """30 % tanks, Mach 7 -> 10: 6669.2, 5997.7, 5249.4, 5153.6, 4807.3 kg at 75-125 kPa."""
    quoted = {75e3: 6669.2, 87.5e3: 5997.7, 100e3: 5249.4, 112.5e3: 5153.6, 125e3: 4807.3}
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
    assert np.all(np.diff(list(fuel.values())) < 0.0)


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
    """q within 50-100 kPa (paper §IV.D): on this 12.5 kPa grid the free path flies at
    the upper bound, and without the climb's gravity its fuel is the constant 100 kPa's
    (5249.4 and 6830.5 kg). With it (the default) the open first node may start higher:
    at the same Mach number a higher start has more energy (30 % tanks: 73.9 kPa, 0.095 %
    less fuel; 50 %: 99.6 kPa, 0.002 %); from the second node on it rides the bound. On
    the 25 kPa grid of session 8's first map the spline across q let it dip to 90 kPa and
    save a spurious 0.47 % (docs/studies.md)."""
    for fuel, start, gain in ((0.3, 73.9e3, 9.5e-4), (0.5, 99.6e3, 1.9e-5)):
        constant = run(surrogate, 100e3, fuel, "direct").fuel_used
        common = dict(nodes=NODES, spacing="mach", dynamic_pressure_bounds=(50e3, 100e3))
        free = optimize_ascent(surrogate, 7.0, 10.0, "free", fuel, "direct", **common)
        level = optimize_ascent(surrogate, 7.0, 10.0, "free", fuel, "direct",
                                climb_gravity=False, **common)
        assert level.fuel_used == pytest.approx(constant, rel=2e-4)
        assert free.fuel_used <= level.fuel_used * (1.0 + 1e-9)
        assert 1.0 - free.fuel_used / constant == pytest.approx(gain, rel=0.05)
        for path in (free, level):
            q = np.asarray(path.dynamic_pressure)
            assert np.all(q[1:] > 99e3) and np.all(q <= 100e3 + 1e-6)
        assert free.dynamic_pressure[0] == pytest.approx(start, abs=0.1e3)
        assert level.dynamic_pressure[0] > 99e3


def test_free_altitude_beats_every_constant_dynamic_pressure(surrogate):
    """50 % tanks: 5916.9 kg free (5940.0 without the climb's gravity) against 6830.5
    (100 kPa) and 5967.4 kg (125 kPa)."""
    constant = [run(surrogate, q, 0.5, "direct").fuel_used for q in (100e3, 112.5e3, 125e3)]
    free = optimize_ascent(surrogate, 7.0, 10.0, "free", 0.5, "direct", nodes=NODES,
                           spacing="mach", dynamic_pressure_bounds=(75e3, 125e3))
    level = optimize_ascent(surrogate, 7.0, 10.0, "free", 0.5, "direct", nodes=NODES,
                            spacing="mach", dynamic_pressure_bounds=(75e3, 125e3),
                            climb_gravity=False)
    assert free.fuel_used == pytest.approx(5916.9, abs=0.5)
    assert level.fuel_used == pytest.approx(5940.0, abs=0.5)
    assert free.fuel_used < min(constant)
    q = np.asarray(free.dynamic_pressure)
    assert np.all((q >= 75e3 - 1e-6) & (q <= 125e3 + 1e-6))
    assert q[-1] == pytest.approx(125e3)
