"""Mode boundaries in ER behind the MAX-1A inlet: thermal choking of scram mode, unstart."""

from __future__ import annotations

import math

import pytest

import hyperascent as ha
from hyperascent.chemistry.store import default_table
from hyperascent.errors import InputError
from hyperascent.propulsion.engine import solve_engine
from hyperascent.propulsion.modes import mode_boundaries, mode_boundaries_at_flight

TOLERANCE = 0.05


@pytest.fixture(scope="module")
def flowpath():
    return ha.Vehicle.from_preset("max1a").flowpath


@pytest.fixture(scope="module")
def table():
    return default_table()


@pytest.fixture(scope="module")
def scram_limits(flowpath, table):
    return {mach: mode_boundaries_at_flight(flowpath, mach, 100e3, ram=False, table=table,
                                            tolerance=TOLERANCE)
            for mach in (6.0, 7.0)}


def test_scram_limit_brackets_thermal_choking(flowpath, table, scram_limits):
    """Just below the limit a supersonic solution exists, just above it chokes."""
    b = scram_limits[7.0]
    assert 0.3 < b.scram_limit < 1.5  # measured 0.747 (tolerance 0.02)
    assert math.isnan(b.unstart_limit)  # not searched with ram=False
    assert all(mode in ("scram", "none") for _, mode, _ in b.samples)
    below, above = (solve_engine(flowpath, b.station_2, b.air_mass_flow, er,
                                 reference_pressure=b.reference_pressure, table=table,
                                 mode="scram")
                    for er in (b.scram_limit - TOLERANCE, b.scram_limit + TOLERANCE))
    assert below.feasible
    assert not above.feasible and "thermally choked" in above.reason


def test_scram_limit_rises_with_flight_mach(scram_limits):
    """A hotter, faster isolator entrance takes more heat before it chokes (paper §IV.A)."""
    assert scram_limits[6.0].scram_limit < scram_limits[7.0].scram_limit


def test_unchoked_range_reports_its_top(flowpath, table, scram_limits):
    b = scram_limits[7.0]
    top = mode_boundaries(flowpath, b.station_2, b.air_mass_flow,
                          reference_pressure=b.reference_pressure,
                          equivalence_ratio_range=(0.05, 0.3), ram=False, table=table)
    assert top.scram_limit == 0.3 and len(top.samples) == 2


@pytest.mark.parametrize("kwargs", [{"equivalence_ratio_range": (0.0, 1.0)},
                                    {"equivalence_ratio_range": (1.0, 0.5)},
                                    {"tolerance": 0.0}, {"tolerance": 5.0}])
def test_bad_search_settings_are_refused(flowpath, scram_limits, kwargs):
    b = scram_limits[7.0]
    with pytest.raises(InputError):
        mode_boundaries(flowpath, b.station_2, 10.0, reference_pressure=0.0, **kwargs)


@pytest.mark.slow
def test_unstart_follows_the_scram_limit_closely(flowpath, table):
    """Mach 7: the paper's layout releases the heat at constant area, where a normal shock
    leaves the flow on its Rayleigh line; above the scram limit only weak shock trains
    (supersonic core) hold, within a sliver of ER, then the engine unstarts."""
    b = mode_boundaries_at_flight(flowpath, 7.0, 100e3, table=table, tolerance=0.05)
    assert b.scram_limit < b.unstart_limit <= b.scram_limit + 0.15
    # above it nothing flies: the scram search's "none" (choked) and the ram search's unstart
    assert not {mode for er, mode, _ in b.samples if er > b.unstart_limit} & {"scram", "ram"}
    assert "unstart" in {mode for er, mode, _ in b.samples if er > b.unstart_limit}
