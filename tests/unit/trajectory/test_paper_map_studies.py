"""Studies on the paper's 1001-point scram map of MAX-1A (examples/data, docs/studies.md).

A real map, not a closed form: the optimisers must agree on it, ride its
envelope in scram mode as the paper finds (Table 2: maximum acceleration
within about 1 % of the optimum) and reproduce the numbers docs/studies.md
quotes.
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

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1a_q100_scram_1001.nc"


@pytest.fixture(scope="module")
def surrogate():
    return Surrogate.from_map(load_map(MAP))


def test_the_map_is_the_paper_grid_of_the_current_preset():
    ds = load_map(MAP)
    assert ds.attrs["vehicle_file_hash"] == ha.Vehicle.from_preset("max1a").file_hash
    assert ds.sizes["mach"] == 13 and ds.sizes["acceleration"] == 7
    assert ds.sizes["fuel_fraction"] == 11
    assert int(ds["converged"].sum()) == 187


@pytest.mark.parametrize(("mach_end", "fuel", "optimum_kg", "constant_kg"), [
    (10.0, 0.5, 7065.2, 7601.9),
    (10.5, 0.4, 8026.9, 8926.7),
    (10.5, 0.5, 9257.5, 9794.9),
])
def test_table_2_findings_on_the_flyable_range(surrogate, mach_end, fuel, optimum_kg,
                                                constant_kg):
    runs = {method: optimize_ascent(surrogate, 7.0, mach_end, 100e3, fuel, method, nodes=21)
            for method in ("direct", "sequential", "dynamic_programming", "max_acceleration")}
    constant = optimize_ascent(surrogate, 7.0, mach_end, 100e3, fuel, "constant", nodes=21,
                               acceleration=1.0)
    best = runs["direct"].fuel_used
    assert best == pytest.approx(optimum_kg, abs=0.1)  # the number docs/studies.md quotes
    assert constant.fuel_used == pytest.approx(constant_kg, abs=0.1)
    for method in ("sequential", "dynamic_programming"):
        assert runs[method].fuel_used == pytest.approx(best, rel=1e-3)
    # scram mode: the envelope binds, so maximum acceleration is within 1 % of the optimum
    assert runs["max_acceleration"].fuel_used <= best * 1.01
    assert runs["max_acceleration"].fuel_used >= best * (1 - 1e-6)
    # and a lower constant acceleration costs much more
    assert constant.fuel_used > best * 1.05
    for traj in runs.values():
        assert np.all(traj.acceleration > 0.0)


def test_mach_11_is_reached_only_from_half_tanks_on_the_envelope(surrogate):
    """Half tanks just suffice (1 % left at Mach 11) on the envelope; 40 % does not, nor
    does a constant 1 m/s^2 from half tanks."""
    best = optimize_ascent(surrogate, 7.0, 11.0, 100e3, 0.5, "direct", nodes=21)
    assert best.fuel_used == pytest.approx(11672.1, abs=0.1)
    assert 0.0 < best.fuel_fraction[-1] < 0.02
    with pytest.raises(InputError, match="enough fuel for the schedule"):
        optimize_ascent(surrogate, 7.0, 11.0, 100e3, 0.5, "constant", nodes=21,
                        acceleration=1.0)
    with pytest.raises(InputError, match="enough fuel for the schedule"):
        optimize_ascent(surrogate, 7.0, 11.0, 100e3, 0.4, "direct", nodes=21)


@pytest.mark.parametrize(("mach_end", "fuel"), [(10.0, 0.5), (11.0, 0.5)])
def test_ipopt_finds_the_slsqp_optimum_on_the_paper_grid(surrogate, mach_end, fuel):
    """The sparse full-space path and SLSQP's dense one meet to 1e-9 (measured 2.6e-10) also
    where half tanks just reach Mach 11 (docs/models/trajectory.md)."""
    pytest.importorskip("casadi")
    runs = [optimize_ascent(surrogate, 7.0, mach_end, 100e3, fuel, "direct", nodes=21,
                            starts=3, solver=solver) for solver in ("slsqp", "ipopt")]
    assert all(run.converged for run in runs)
    assert runs[1].fuel_used == pytest.approx(runs[0].fuel_used, rel=1e-9)
    np.testing.assert_allclose(runs[1].acceleration, runs[0].acceleration, atol=1e-5)
