"""build_map(refine_envelope=L): the envelope between a map's accelerations, by bisection.

Trims come from ``map_toy_trim.toy_trim``, an analytic test double (not the
physics) that refuses ER > 1.5 ("at a limit"), so each line's true limit is
known in closed form: a* = (1.5 / (0.8 + 0.2 f) - 0.2 - 0.05 (M - 7)) / 0.15.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from map_toy_trim import solution, toy_trim

from hyperascent.errors import InputError
from hyperascent.maps import build_map, summarize
from hyperascent.maps.grid import MAX_ENVELOPE_LEVELS, refine_axis

COARSE = {"mach": [7.0, 8.0, 8.5], "acceleration": [0.0, 2.0, 4.0, 6.0, 8.0, 10.0],
          "fuel_fraction": [0.5, 1.0], "dynamic_pressure": [100e3]}


def build(vehicle, **kwargs):
    options = {"executor": "serial", "progress": False, "trim_function": toy_trim,
               "stop_at_limit": True, **COARSE}
    options.update(kwargs)
    return build_map(vehicle, **options)


def toy_limit(mach, fuel):
    """The toy's largest trimmable acceleration [m/s^2] (its ER <= 1.5)."""
    return (1.5 / (0.8 + 0.2 * fuel) - 0.2 - 0.05 * (mach - 7.0)) / 0.15


def envelope(ds):
    """Largest trimmed acceleration of each (f, M) line [m/s^2]."""
    trimmed = (ds["status"] == "trimmed").squeeze("dynamic_pressure")
    a = ds["acceleration"].broadcast_like(trimmed)
    return a.where(trimmed).max("acceleration")


@given(values=st.lists(st.floats(-20.0, 20.0), min_size=2, max_size=8, unique=True),
       levels=st.integers(0, MAX_ENVELOPE_LEVELS))
@settings(max_examples=60, deadline=None)
def test_the_refined_axis_keeps_the_axis_and_splits_every_interval_evenly(values, levels):
    axis = sorted(values)
    if np.min(np.diff(axis)) < 1e-6:
        return
    refined, inserted = refine_axis(axis, levels)
    assert len(refined) == (len(axis) - 1) * 2**levels + 1
    assert np.all(np.diff(refined) > 0)
    assert len(inserted) == len(refined) - len(axis)
    np.testing.assert_allclose([v for v in refined if v not in inserted], axis, rtol=1e-11,
                               atol=1e-11)
    steps = np.diff(refined).reshape(len(axis) - 1, 2**levels)
    np.testing.assert_allclose(steps, np.diff(axis)[:, None] / 2**levels * np.ones_like(steps),
                               rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("levels", [1, 2, 3])
def test_bisection_finds_the_envelope_of_a_fine_grid_with_levels_trims_per_line(
        vehicle, calls, levels):
    coarse = build(vehicle)
    coarse_calls = len(calls())
    refined = build(vehicle, refine_envelope=levels)
    refined_calls = calls()
    step = 2.0 / 2**levels
    lines = coarse.sizes["mach"] * coarse.sizes["fuel_fraction"]
    # the refined envelope is the largest refined-axis value below the toy's true limit
    for f in COARSE["fuel_fraction"]:
        for m in COARSE["mach"]:
            top = float(envelope(refined).sel(mach=m, fuel_fraction=f))
            assert top <= toy_limit(m, f) < top + step
            assert float(envelope(coarse).sel(mach=m, fuel_fraction=f)) <= top
    # L more trims per line than the coarse map (all of these lines end below a = 10)
    assert len(refined_calls) == coarse_calls + levels * lines
    # the same envelope and fuel flows as trimming every point of the fine grid
    fine_axis = refine_axis(COARSE["acceleration"], levels)[0]
    fine = build(vehicle, acceleration=list(fine_axis))
    assert len(calls()) > len(refined_calls)
    xr_equal = envelope(fine) == envelope(refined)
    assert bool(xr_equal.all())
    trimmed = refined["status"].values == "trimmed"
    np.testing.assert_array_equal(refined["fuel_mass_flow"].values[trimmed],
                                  fine["fuel_mass_flow"].values[trimmed])
    # the rest: interior below the top (not trimmed), beyond the limit above it
    status = refined["status"].values
    a = np.broadcast_to(refined["acceleration"].values, status.shape)
    top = envelope(refined).values[None, :, :, None]
    assert np.all((status == "interior") == ((a < top) & (status != "trimmed")))
    assert np.all(refined["evaluations"].values[status == "interior"] == 0)
    assert np.all(status[a > top] == "infeasible")
    assert summarize(refined).interior == int(np.sum(status == "interior")) > 0
    assert refined.attrs["points_interior"] == summarize(refined).interior
    assert refined.attrs["refine_envelope"] == levels


def test_a_coarse_store_keeps_its_trims_and_a_rerun_trims_nothing(vehicle, calls, tmp_path):
    store = tmp_path / "map.sqlite"
    build(vehicle, store=store)
    coarse_calls = calls()
    refined = build(vehicle, store=store, refine_envelope=2)
    new = calls()
    inserted = refine_axis(COARSE["acceleration"], 2)[1]
    assert len(new) == 2 * 6 and all(point[3] in inserted for point, _ in new)
    # each bisection trim starts from the line's highest trim below it so far
    done = {}
    for (q, f, m, a), start in new:
        line = refined.sel(dynamic_pressure=q, fuel_fraction=f, mach=m)
        trimmed = line["acceleration"].values[line["status"].values == "trimmed"]
        so_far = [x for x in trimmed if x in COARSE["acceleration"] or x in done.get((f, m), ())]
        assert start == pytest.approx(solution(m, q, max(x for x in so_far if x < a), f))
        done.setdefault((f, m), set()).add(a)
    fresh = build(vehicle, refine_envelope=2)
    calls()
    for name in ("status", "reason", "fuel_mass_flow", "evaluations"):
        np.testing.assert_array_equal(refined[name].values, fresh[name].values)
    again = build(vehicle, store=store, refine_envelope=2)
    assert calls() == []
    np.testing.assert_array_equal(again["status"].values, refined["status"].values)
    assert coarse_calls  # the coarse map was trimmed first
    assert int(np.sum(again["status"].values == "interior")) > 0  # read back from the store


def test_a_failed_bisection_trim_is_left_for_the_resume(vehicle, calls, tmp_path, monkeypatch):
    store = tmp_path / "map.sqlite"
    build(vehicle, store=store, mach=[7.0, 8.0])
    calls()
    monkeypatch.setenv("MAP_TOY_FAIL_MACH", "8.0")
    broken = build(vehicle, store=store, mach=[7.0, 8.0], refine_envelope=2)
    assert len(calls()) == 2 * 2 + 2  # Mach 7: two levels per line; Mach 8: one failure each
    at8 = broken.sel(mach=8.0)["status"].values
    assert int(np.sum(at8 == "failed")) == 2 * 3  # the failure and its interval's two others
    monkeypatch.delenv("MAP_TOY_FAIL_MACH")
    mended = build(vehicle, store=store, mach=[7.0, 8.0], refine_envelope=2)
    assert len(calls()) == 2 * 2
    assert not bool((mended["status"] == "failed").any())
    for f in COARSE["fuel_fraction"]:
        top = float(envelope(mended).sel(mach=8.0, fuel_fraction=f))
        assert top <= toy_limit(8.0, f) < top + 0.5


@pytest.mark.parametrize(("levels", "stop", "match"), [
    (1, False, "stop_at_limit=True"), (MAX_ENVELOPE_LEVELS + 1, True, "0 to 4"),
    (-1, True, "0 to 4"), (1.5, True, "integer")])
def test_bad_refinement_is_refused_naming_the_field(vehicle, levels, stop, match):
    with pytest.raises(InputError, match="refine_envelope") as error:
        build(vehicle, refine_envelope=levels, stop_at_limit=stop)
    assert match in str(error.value)


def test_the_surrogate_takes_the_refined_envelope_and_fits_the_bisection_trims(vehicle):
    """Interior points are holes of the fit; the envelope is the bisected top; the toy's
    fuel flow is linear in a, so the per-line quadratic reproduces every trim."""
    from hyperascent.trajectory.surrogate import Surrogate

    refined = build(vehicle, refine_envelope=2)
    surrogate = Surrogate.from_map(refined)
    top = envelope(refined)
    for f in COARSE["fuel_fraction"]:
        for m in COARSE["mach"]:
            assert float(surrogate.max_acceleration(m, f, 100e3)) == pytest.approx(
                float(top.sel(mach=m, fuel_fraction=f)))
    line = refined.sel(mach=8.0, fuel_fraction=0.5, dynamic_pressure=100e3)
    trimmed = line["status"].values == "trimmed"
    a = line["acceleration"].values[trimmed]
    np.testing.assert_allclose(surrogate.fuel_mass_flow(8.0, a, 0.5, 100e3),
                               line["fuel_mass_flow"].values[trimmed], rtol=1e-9)
    assert a.max() not in COARSE["acceleration"]  # the top is a bisection trim


def stalling_trim(vehicle, mach, dynamic_pressure, acceleration=0.0, fuel_fraction=1.0, **kw):
    """The toy, but its trim stalls at Mach 7, a = 4 m/s^2 from any start (a hole of the map)."""
    result = toy_trim(vehicle, mach, dynamic_pressure, acceleration, fuel_fraction, **kw)
    if mach == 7.0 and acceleration == 4.0:
        from dataclasses import replace

        return replace(result, converged=False, reason="stalled: no step reduces the residual")
    return result


def test_a_stalled_grid_point_inside_the_envelope_is_bisected_from_below(vehicle, calls):
    refined = build(vehicle, trim_function=stalling_trim, refine_envelope=1,
                    mach=[7.0]).squeeze()
    line = refined.sel(fuel_fraction=1.0)
    status = dict(zip(line["acceleration"].values.tolist(), line["status"].values.tolist(),
                      strict=True))
    assert status[4.0] == "infeasible"  # the hole, after its retry from a = 6
    assert status[3.0] == "trimmed"  # bisected from the trim at a = 2
    assert status[5.0] == "interior"  # below the trim at a = 6
    assert status[8.0] == "trimmed" and status[9.0] == "infeasible"  # bisected: the limit
    assert "the trimmed a = 6" in str(line["reason"].sel(acceleration=5.0).values)
    assert calls()
