"""The runner on the real trim (slow: the full force model; run with --run-slow)."""

from __future__ import annotations

import math

import pytest

import hyperascent as ha
from hyperascent.maps import build_map


@pytest.mark.slow
def test_one_point_map_equals_a_direct_trim(tmp_path):
    try:
        from hyperascent.flight.trim import trim
    except ImportError as error:  # the force model is still being assembled
        pytest.skip(f"the real trim does not import yet: {error}")
    vehicle = ha.Vehicle.from_preset("max1a")
    point = {"mach": 8.0, "dynamic_pressure": 100e3, "acceleration": 0.0, "fuel_fraction": 1.0}
    ds = build_map(vehicle, **point, store=tmp_path / "s.sqlite", executor="serial",
                   progress=False)
    at = ds.isel(dynamic_pressure=0, fuel_fraction=0, mach=0, acceleration=0)
    try:
        direct = trim(vehicle, **point)
    except ha.HyperAscentError as error:  # the map records a raising trim as a failed point
        assert str(at.status.values) == "failed"
        assert str(at.reason.values) == f"failed: {type(error).__name__}: {error}"
        return
    assert bool(at.converged) == direct.converged
    assert str(at.reason.values) == direct.reason
    assert str(at.mode.values) == direct.engine.mode
    assert int(at.evaluations) == direct.evaluations
    for name in ("alpha", "equivalence_ratio", "elevon", "fuel_mass_flow"):
        assert float(at[name]) == getattr(direct, name)
    assert float(at.altitude) == pytest.approx(direct.condition.altitude, rel=1e-9)
    assert math.isfinite(float(at.drag_coefficient))
    again = build_map(vehicle, **point, store=tmp_path / "s.sqlite", executor="serial",
                      progress=False)
    assert again.attrs["points_computed"] == 0


@pytest.mark.slow
def test_refining_a_max1b_line_trims_half_a_step_above_its_top(tmp_path):
    """MAX-1B, 100 kPa, half tanks, Mach 6 (session 16): on the shipped map the line trims
    to a = 7 m/s^2 and fails at 8 (engine limit); one level of refinement, seeded from the
    map, trims only a = 7.5, warm-started from the a = 7 trim, and it converges in ram mode
    (session 15's cold `hyperascent trim` there: ER 1.492). About 2-4 minutes on a core."""
    from pathlib import Path

    from hyperascent.maps import load_map
    from hyperascent.maps.seeding import seed_store_file

    shipped = Path(__file__).resolve().parents[3] / "examples" / "data" / \
        "max1b_q50-100_mach4.5-7.nc"
    vehicle = ha.Vehicle.from_preset("max1b")
    store = tmp_path / "s.sqlite"
    assert seed_store_file(store, vehicle, shipped) > 0
    grid = {"mach": 6.0, "dynamic_pressure": 100e3, "fuel_fraction": 0.5,
            "acceleration": [float(a) for a in range(11)]}
    line = build_map(vehicle, **grid, store=store, executor="serial", progress=False,
                     stop_at_limit=True, refine_envelope=1).squeeze()
    assert line.attrs["points_computed"] == 10  # 7.5 trimmed; nine interior or beyond, untrimmed
    top = line.sel(acceleration=7.5)
    assert bool(top.converged) and str(top.mode.values) == "ram"
    assert 1.45 < float(top.equivalence_ratio) < 1.55
    assert (line["status"].values == "interior").sum() == 7
    coarse = load_map(shipped).sel(dynamic_pressure=100e3, fuel_fraction=0.5, mach=6.0)
    # between its neighbours on the line, and within the surrogate's reach of them
    assert float(coarse.fuel_mass_flow.sel(acceleration=7.0)) < float(top.fuel_mass_flow)
    assert float(top.evaluations) < 40
