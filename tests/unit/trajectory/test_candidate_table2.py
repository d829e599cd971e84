"""Table 2 on the session-30 MAX-1A candidate's scram map (examples/data, docs/studies.md).

``examples/data/max1a_long_nozzle_q50-125_scram_1260.nc`` is the map of
``examples/vehicles/max1a_long_nozzle.toml`` at 50-125 kPa, Mach 7 to 13: the paper's
Table 2 range, which the preset cannot fly. The optimisers must agree on it, the fuel must
fall with q from full tanks, and the numbers docs/studies.md quotes must come out.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import hyperascent as ha
from hyperascent.errors import InputError
from hyperascent.maps import load_map
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.surrogate import Surrogate

ROOT = Path(__file__).resolve().parents[3]
MAP = ROOT / "examples" / "data" / "max1a_long_nozzle_q50-125_scram_1260.nc"
CANDIDATE = ROOT / "examples" / "vehicles" / "max1a_long_nozzle.toml"


@pytest.fixture(scope="module")
def dataset():
    return load_map(MAP)


def _surrogate(dataset, q):
    return Surrogate.from_map(dataset.sel(dynamic_pressure=[q]))


def test_the_map_is_of_the_candidate(dataset):
    assert dataset.attrs["vehicle_file_hash"] == ha.Vehicle.from_file(CANDIDATE).file_hash
    assert dict(dataset.sizes) == {"dynamic_pressure": 4, "fuel_fraction": 5, "mach": 7,
                                   "acceleration": 9}
    assert int(dataset["converged"].sum()) == 392


@pytest.mark.parametrize(("q", "tanks", "optimum_kg", "maximum_kg"), [
    (75e3, 0.7, 15200.8, 15251.6),
    (100e3, 1.0, 16152.0, 16345.1),
    (125e3, 1.0, 14216.1, 14518.0),
])
def test_table_2_from_mach_7_to_13(dataset, q, tanks, optimum_kg, maximum_kg):
    surrogate = _surrogate(dataset, q)
    runs = {method: optimize_ascent(surrogate, 7.0, 13.0, q, tanks, method, nodes=31)
            for method in ("direct", "sequential", "dynamic_programming", "max_acceleration")}
    best = runs["direct"].fuel_used
    assert runs["direct"].converged
    assert best == pytest.approx(optimum_kg, abs=0.1)  # the numbers docs/studies.md quotes
    assert runs["max_acceleration"].fuel_used == pytest.approx(maximum_kg, abs=0.1)
    for method in ("sequential", "dynamic_programming"):
        assert runs[method].fuel_used == pytest.approx(best, rel=1e-4)
    # scram mode: the envelope nearly binds (the paper: within 0.2 %; ours within 2.1 %)
    assert best * (1 - 1e-6) <= runs["max_acceleration"].fuel_used <= best * 1.025
    constant = optimize_ascent(surrogate, 7.0, 13.0, q, tanks, "constant", nodes=31,
                               acceleration=1.0)
    assert constant.fuel_used > best * 1.05  # a low constant acceleration costs more


def test_full_tanks_cannot_start_at_75_kpa_nor_at_50(dataset):
    """At Mach 7 with full tanks the 75 kPa envelope is below the least acceleration, and
    at 50 kPa the candidate does not trim at Mach 7 with 70 % of its fuel."""
    for q, tanks in ((75e3, 1.0), (50e3, 0.7)):
        with pytest.raises(InputError, match="dynamic_pressure"):
            optimize_ascent(_surrogate(dataset, q), 7.0, 13.0, q, tanks, "sequential",
                            nodes=31)
