"""Surrogate of an operating map: exactness, gradients, envelope, holes, modes, errors, files."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.maps.grid import DIMS, MapGrid
from hyperascent.maps.runner import map_dataset
from hyperascent.maps.variables import empty_record
from hyperascent.trajectory.protocol import FuelFlowModel
from hyperascent.trajectory.surrogate import FitError, Surrogate

MACH = np.linspace(7.0, 13.0, 7)
ACC = np.arange(0.0, 7.0)
FUEL = np.array([0.0, 0.5, 1.0])
Q = np.array([50e3, 75e3, 100e3])
CAPACITY = 9000.0


def cubic_coefficients(M, f, q):
    """c_k of mdot = c0 + c1 a + c2 a^2: cubic in M, times (1 + k f) and linear in q."""
    x = M - 7.0
    scale = (1.0 + 0.8 * f) * (1.0 + 0.3 * (q / 1e5 - 1.0))
    return ((20.0 + 3.0 * x + 0.2 * x**2 - 0.01 * x**3) * scale,
            (4.0 + 0.5 * x - 0.03 * x**2) * scale,
            (0.3 + 0.02 * x) * scale)


def quadratic_flow(M, a, f, q):
    c0, c1, c2 = cubic_coefficients(M, f, q)
    return c0 + c1 * a + c2 * a * a


def synthetic_map(flow=quadratic_flow, *, mach=MACH, acc=ACC, fuel=FUEL, q=Q, trims=None,
                  mode=None, attrs=None, extra=None):
    """A dataset shaped like map_dataset's: status/mode text, float variables over DIMS.

    ``trims(M, a, f, q)`` -> bool (default: all trim); ``mode(M, a, f, q)`` -> str array.
    """
    grids = np.meshgrid(q, fuel, mach, acc, indexing="ij")
    Qg, Fg, Mg, Ag = grids
    ok = np.ones(Mg.shape, bool) if trims is None else np.asarray(trims(Mg, Ag, Fg, Qg))
    status = np.where(ok, "trimmed", "infeasible")
    modes = np.where(ok, "scram", "") if mode is None else np.where(ok, mode(Mg, Ag, Fg, Qg), "")
    values = {
        "fuel_mass_flow": flow(Mg, Ag, Fg, Qg),
        "alpha": 0.02 - 0.001 * Ag + 0.0005 * (Mg - 7.0) + 0.01 * Fg,
        "equivalence_ratio": 0.4 + 0.1 * Ag + 0.05 * (Mg - 7.0),
        "elevon": -0.01 * Ag + 0.002 * Mg,
        "thrust": 5e4 + 1e4 * Ag + 0.1 * Qg,
        "specific_impulse": 1500.0 + 10.0 * Mg - 5.0 * Ag,
        **(extra or {}),
    }
    data_vars = {"status": (DIMS, status), "mode": (DIMS, modes)}
    for name, v in values.items():
        data_vars[name] = (DIMS, np.where(ok, v, np.nan), {"units": "kg s-1"}
                           if name == "fuel_mass_flow" else {})
    coords = {name: (name, np.asarray(axis, float))
              for name, axis in zip(DIMS, (q, fuel, mach, acc), strict=True)}
    base = {"vehicle_name": "synthetic", "vehicle_file_hash": "abc123",
            "hyperascent_version": "0.test", "fuel_capacity": CAPACITY}
    return xr.Dataset(data_vars, coords=coords, attrs={**base, **(attrs or {})})


def random_points(s, n=200, seed=0):
    rng = np.random.default_rng(seed)
    lo_hi = (s.mach_range, s.acceleration_range, s.fuel_fraction_range, s.dynamic_pressure_range)
    return [rng.uniform(lo, hi, n) for lo, hi in lo_hi]


@pytest.fixture(scope="module")
def exact():
    return Surrogate.from_map(synthetic_map())


def test_is_a_fuel_flow_model(exact):
    assert isinstance(exact, FuelFlowModel)
    assert exact.fuel_capacity == CAPACITY
    assert exact.mach_range == (7.0, 13.0)
    assert exact.dynamic_pressure_range == (50e3, 100e3)
    assert exact.variables[0] == "fuel_mass_flow"


def test_reproduces_a_map_polynomial_in_a_and_cubic_in_mach_to_round_off(exact):
    M, a, f, q = random_points(exact)
    assert np.allclose(exact.fuel_mass_flow(M, a, f, q), quadratic_flow(M, a, f, q),
                       rtol=1e-12, atol=0.0)
    _c0, c1, c2 = cubic_coefficients(M, f, q)
    _, d_acc, *_ = exact.fuel_mass_flow_gradient(M, a, f, q)
    assert np.allclose(d_acc, c1 + 2.0 * c2 * a, rtol=1e-11)
    assert np.allclose(exact.evaluate("thrust", M, a, f, q), 5e4 + 1e4 * a + 0.1 * q, rtol=1e-12)


def test_smooth_function_of_mach_is_reproduced_within_stated_tolerance():
    """c_k with exp and sin in M (13 nodes, dM = 0.5): <= 1e-4 relative between nodes."""
    def flow(M, a, f, q):
        return (np.exp(0.25 * M) + 3.0 * np.sin(0.5 * M) + 5.0) * (1 + 0.5 * f) + (
            1.0 + 0.1 * np.cos(M)) * a + 0.2 * a * a

    s = Surrogate.from_map(synthetic_map(flow, mach=np.linspace(7.0, 13.0, 13)))
    M, a, f, q = random_points(s, 500)
    error = np.abs(s.fuel_mass_flow(M, a, f, q) / flow(M, a, f, q) - 1.0)
    assert error.max() < 1e-4


@pytest.mark.parametrize("axis", range(4))
def test_gradient_matches_central_differences(exact, axis):
    points = random_points(exact, 50, seed=3)
    lows = [r[0] for r in (exact.mach_range, exact.acceleration_range,
                           exact.fuel_fraction_range, exact.dynamic_pressure_range)]
    highs = [r[1] for r in (exact.mach_range, exact.acceleration_range,
                            exact.fuel_fraction_range, exact.dynamic_pressure_range)]
    step = 1e-6 * (highs[axis] - lows[axis])
    up, down = list(points), list(points)
    up[axis] = np.minimum(points[axis] + step, highs[axis])
    down[axis] = np.maximum(points[axis] - step, lows[axis])
    fd = (exact.fuel_mass_flow(*up) - exact.fuel_mass_flow(*down)) / (up[axis] - down[axis])
    analytic = exact.fuel_mass_flow_gradient(*points)[axis]
    assert np.allclose(analytic, fd, rtol=1e-6, atol=1e-9 * np.abs(analytic).max())


def test_gradient_is_continuous_across_mach_nodes():
    """C1 in M: one-sided derivatives meet at every interior node (noisy, non-polynomial data)."""
    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, 0.5, (Q.size, FUEL.size, MACH.size, 1))

    def flow(M, a, f, q):
        return quadratic_flow(M, a, f, q) + noise * (1 + 0.1 * a)

    s = Surrogate.from_map(synthetic_map(flow))
    for node in MACH[1:-1]:
        left = s.fuel_mass_flow_gradient(node - 1e-9, 2.5, 0.3, 60e3)
        right = s.fuel_mass_flow_gradient(node + 1e-9, 2.5, 0.3, 60e3)
        for lhs, rhs in zip(left, right, strict=True):
            assert lhs == pytest.approx(rhs, rel=1e-6, abs=1e-8)


def envelope_map():
    """Largest trimmed a falls with M; nothing trims at (q0, f0, M = 10); an interior hole."""
    limit = np.array([6.0, 5.0, 5.0, 3.0, 2.0, 0.0, 1.0])  # by Mach node

    def trims(M, a, f, q):
        top = np.interp(M, MACH, limit)
        ok = a <= top + 1e-9
        ok &= ~((q == Q[0]) & (f == FUEL[0]) & (M == 10.0))
        ok &= ~((q == Q[1]) & (M == 8.0) & (a == 2.0))  # a hole below the limit
        return ok

    return synthetic_map(trims=trims), limit


def test_envelope_is_the_largest_trimmed_acceleration_at_the_nodes():
    ds, limit = envelope_map()
    s = Surrogate.from_map(ds)
    for i, q in enumerate(Q):
        for j, f in enumerate(FUEL):
            got = s.max_acceleration(MACH, f, q)
            expected = limit.copy()
            if i == 0 and j == 0:
                expected[3] = np.nan
            assert np.array_equal(got, expected, equal_nan=True)


def test_envelope_interpolation_is_monotone_between_nodes_and_nan_next_to_empty_lines():
    ds, limit = envelope_map()
    s = Surrogate.from_map(ds)
    for k in range(MACH.size - 1):
        between = np.linspace(MACH[k], MACH[k + 1], 41)[1:-1]
        values = s.max_acceleration(between, FUEL[2], Q[2])
        low, high = sorted(limit[k:k + 2])
        assert np.all(values >= low - 1e-12) and np.all(values <= high + 1e-12)
        if limit[k] != limit[k + 1]:
            assert np.all(np.diff(values) * np.sign(limit[k + 1] - limit[k]) >= 0.0)
    # (q0, f0, M=10) trims nowhere: the cells around it are NaN, the others are not.
    assert np.all(np.isnan(s.max_acceleration(np.array([9.5, 10.0, 10.5]), 0.0, 50e3)))
    assert np.all(np.isfinite(s.max_acceleration(np.array([8.0, 8.9, 11.1, 13.0]), 0.0, 50e3)))
    assert np.isnan(s.max_acceleration(10.0, 0.25, 60e3))  # touches the empty line in f and q
    assert np.isfinite(s.max_acceleration(10.0, 0.75, 90e3))
    assert not s.feasible(10.0, 0.0, 0.0, 50e3)
    assert s.feasible(10.0, 2.9, 1.0, 1e5) and not s.feasible(10.0, 3.1, 1.0, 1e5)


def test_holes_are_skipped_and_every_trimmed_point_is_reproduced():
    ds, _ = envelope_map()
    s = Surrogate.from_map(ds)
    trimmed = ds["status"].values == "trimmed"
    grids = np.meshgrid(Q, FUEL, MACH, ACC, indexing="ij")
    Qg, Fg, Mg, Ag = (g[trimmed] for g in grids)
    assert np.allclose(s.fuel_mass_flow(Mg, Ag, Fg, Qg), quadratic_flow(Mg, Ag, Fg, Qg),
                       rtol=1e-12)
    # The line with one point (M = 12, a = 0 only) passes through it and keeps its
    # neighbours' slope; the empty line is filled from its neighbours: finite, smooth.
    assert np.isfinite(s.fuel_mass_flow(10.0, 3.0, 0.0, 50e3))
    assert np.all(np.isfinite(s.fuel_mass_flow_gradient(10.0, 3.0, 0.0, 50e3)))
    slope = s.fuel_mass_flow_gradient(12.0, 0.0, 1.0, 1e5)[1]
    _c0, c1, _c2 = cubic_coefficients(12.0, 1.0, 1e5)
    assert slope > 0.0 and slope == pytest.approx(c1, rel=0.2)


def mixed_modes():
    """Scram at a < 3, ram above (ram fuel flow offset by +10 kg/s), unstart at a = 6."""
    def mode(M, a, f, q):
        return np.where(a < 3.0, "scram", np.where(a < 6.0, "ram", "unstart"))

    def flow(M, a, f, q):
        return quadratic_flow(M, a, f, q) + np.where(a < 3.0, 0.0, 10.0)

    def trims(M, a, f, q):
        return a <= np.where(M == 13.0, 3.0, 6.0)

    return synthetic_map(flow, mode=mode, trims=trims)


def test_scram_only_treats_ram_as_infeasible_and_unstart_is_never_feasible():
    ds = mixed_modes()
    both = Surrogate.from_map(ds)
    scram = Surrogate.from_map(ds, scram_only=True)
    assert both.modes == ("scram", "ram") and scram.modes == ("scram",)
    top = np.where(MACH == 13.0, 3.0, 5.0)  # unstart at 6 m/s^2 is not feasible
    assert np.array_equal(both.max_acceleration(MACH, 0.5, 75e3), top)
    assert np.all(both.max_acceleration(MACH, 0.5, 75e3, mode="scram") == 2.0)
    assert np.array_equal(both.max_acceleration(MACH, 0.5, 75e3, mode="ram"), top)
    assert np.all(scram.max_acceleration(MACH, 0.5, 75e3) == 2.0)
    assert scram.acceleration_range == (0.0, 2.0)
    M, a, f, q = random_points(scram)
    assert np.allclose(scram.fuel_mass_flow(M, a, f, q), quadratic_flow(M, a, f, q), rtol=1e-12)
    with pytest.raises(InputError, match="acceleration = 4"):
        scram.fuel_mass_flow(9.0, 4.0, 0.5, 75e3)
    with pytest.raises(InputError) as error:
        scram.max_acceleration(9.0, 0.5, 75e3, mode="ram")
    assert error.value.name == "mode"


def test_mode_is_scram_below_the_boundary_ram_above_and_empty_beyond_the_envelope():
    s = Surrogate.from_map(mixed_modes())
    assert s.acceleration_range == (0.0, 5.0)  # unstart at 6 m/s^2 is not feasible
    assert list(s.mode(9.0, np.array([0.0, 2.0, 2.5, 4.0, 5.0]), 0.5, 75e3)) == [
        "scram", "scram", "ram", "ram", "ram"]
    assert list(s.mode(13.0, np.array([1.0, 3.0, 4.0]), 0.5, 75e3)) == ["scram", "ram", ""]
    with pytest.raises(InputError, match="engine modes"):
        Surrogate.from_map(synthetic_map(mode=lambda M, a, f, q: np.full(M.shape, ""))
                           ).mode(9.0, 1.0, 0.5, 75e3)


def test_a_feasible_point_above_both_mode_envelopes_is_ram():
    """Between a line topped by ram and one with no ram point the envelopes part.

    At M = 13 only scram trims (a <= 2: the ram envelope is NaN on the cells
    touching it); at M = 12 ram trims up to 5. Between them the feasible
    envelope interpolates 5 -> 2 while the scram one stays at 2, so a point
    above 2 and within the feasible envelope can only be in the later mode.
    """
    def trims(M, a, f, q):
        return a <= np.where(M == 13.0, 2.0, 5.0)

    s = Surrogate.from_map(synthetic_map(
        mode=lambda M, a, f, q: np.where(a < 3.0, "scram", "ram"), trims=trims))
    top = float(s.max_acceleration(12.5, 0.5, 75e3))
    assert 2.0 < top < 5.0
    assert np.isnan(s.max_acceleration(12.5, 0.5, 75e3, mode="ram"))
    assert list(s.mode(12.5, np.array([1.0, 2.0, 0.5 * (2.0 + top), top, top + 0.01]), 0.5,
                       75e3)) == ["scram", "scram", "ram", "ram", ""]
    M, a, f, q = random_points(s, n=500, seed=3)
    assert np.array_equal(s.mode(M, a, f, q) != "", s.feasible(M, a, f, q))


def test_trimmed_points_without_a_mode_are_feasible_but_scram_only_needs_modes():
    ds = synthetic_map(mode=lambda M, a, f, q: np.full(M.shape, ""))
    assert Surrogate.from_map(ds).modes == ()
    with pytest.raises(InputError) as error:
        Surrogate.from_map(ds, scram_only=True)
    assert error.value.name == "scram_only"


@pytest.mark.parametrize(("call", "field", "value"), [
    (lambda s: s.fuel_mass_flow(6.5, 1.0, 0.5, 75e3), "mach", "6.5"),
    (lambda s: s.fuel_mass_flow(8.0, 7.5, 0.5, 75e3), "acceleration", "7.5"),
    (lambda s: s.fuel_mass_flow_gradient(8.0, 1.0, 1.2, 75e3), "fuel_fraction", "1.2"),
    (lambda s: s.max_acceleration(8.0, 0.5, 120e3), "dynamic_pressure", "120000"),
    (lambda s: s.fuel_mass_flow(np.array([8.0, np.nan]), 1.0, 0.5, 75e3), "mach", "nan"),
    (lambda s: s.evaluate("drag", 8.0, 1.0, 0.5, 75e3), "name", "drag"),
    (lambda s: s.max_acceleration(8.0, 0.5, 75e3, mode="dual"), "mode", "dual"),
])
def test_input_errors_name_the_field_the_value_and_the_range(exact, call, field, value):
    with pytest.raises(InputError) as error:
        call(exact)
    assert error.value.name == field
    assert str(error.value).startswith(f"{field} = ") and value in str(error.value).lower()
    if field in ("mach", "acceleration", "fuel_fraction", "dynamic_pressure"):
        assert "the range the surrogate covers" in str(error.value)


def test_single_dynamic_pressure_map_has_equal_ends_and_refuses_other_q():
    s = Surrogate.from_map(synthetic_map(q=np.array([100e3])))
    assert s.dynamic_pressure_range == (100e3, 100e3)
    assert s.fuel_mass_flow(9.0, 2.0, 0.5, 100e3) == pytest.approx(
        quadratic_flow(9.0, 2.0, 0.5, 100e3), rel=1e-12)
    assert s.fuel_mass_flow_gradient(9.0, 2.0, 0.5, 100e3)[3] == 0.0
    with pytest.raises(InputError, match="only value") as error:
        s.fuel_mass_flow(9.0, 2.0, 0.5, 99e3)
    assert error.value.name == "dynamic_pressure"


def test_construction_errors():
    ds = synthetic_map()
    no_capacity = ds.copy()
    no_capacity.attrs = {k: v for k, v in ds.attrs.items() if k != "fuel_capacity"}
    with pytest.raises(InputError, match="fuel_capacity") as error:
        Surrogate.from_map(no_capacity)
    assert error.value.name == "fuel_capacity"
    assert Surrogate.from_map(no_capacity, fuel_capacity=123.0).fuel_capacity == 123.0
    assert Surrogate.from_map(ds, fuel_capacity=CAPACITY).fuel_capacity == CAPACITY
    for kwargs, name in [({"fuel_capacity": 1.0}, "fuel_capacity"), ({"degree": 4}, "degree"),
                         ({"degree": True}, "degree"), ({"variables": ["status"]}, "variables")]:
        with pytest.raises(InputError) as error:
            Surrogate.from_map(ds, **kwargs)
        assert error.value.name == name
    with pytest.raises(InputError) as error:
        Surrogate.from_map(ds.drop_vars("fuel_mass_flow"))
    assert error.value.name == "ds"
    with pytest.raises(InputError, match="strictly increasing") as error:
        Surrogate.from_map(ds.isel(mach=slice(None, None, -1)))
    assert error.value.name == "ds"
    with pytest.raises(InputError, match="broadcast") as error:
        Surrogate.from_map(ds).fuel_mass_flow([8.0, 9.0], [1.0, 2.0, 3.0], 0.5, 75e3)
    assert error.value.name == "mach"
    with pytest.raises(InputError, match="no feasible point"):
        Surrogate.from_map(synthetic_map(trims=lambda M, a, f, q: np.zeros(M.shape, bool)))


@pytest.mark.parametrize("engine", [None, "scipy"])
def test_save_and_load_round_trip_is_identical(tmp_path, exact, engine):
    """Default netCDF4, and scipy's NetCDF-3 (all a plain `pip install` has: the demo's case)."""
    ds = mixed_modes()
    s = Surrogate.from_map(ds)
    path = tmp_path / "surrogate.nc"
    s.save(path, engine=engine)
    loaded = Surrogate.load(path)
    points = random_points(s, 100, seed=5)
    for name in s.variables:
        assert np.array_equal(loaded.evaluate(name, *points), s.evaluate(name, *points))
        assert np.array_equal(np.array(loaded.gradient(name, *points)),
                              np.array(s.gradient(name, *points)))
    M, a, f, q = points
    for mode in (None, "scram", "ram"):
        assert np.array_equal(loaded.max_acceleration(M, f, q, mode=mode),
                              s.max_acceleration(M, f, q, mode=mode), equal_nan=True)
    assert np.array_equal(loaded.mode(M, a, f, q), s.mode(M, a, f, q))
    assert loaded.cross_validation() == s.cross_validation()
    assert (loaded.fuel_capacity, loaded.modes, loaded.degree, loaded.mach_range) == (
        s.fuel_capacity, s.modes, s.degree, s.mach_range)
    assert loaded.provenance["vehicle_name"] == "synthetic"
    assert loaded.provenance["vehicle_file_hash"] == "abc123"
    assert loaded.provenance["hyperascent_version"] == "0.test"
    with xr.open_dataset(path) as raw:  # a plain NetCDF file, readable without HyperAscent
        assert raw.attrs["format"] == "hyperascent-surrogate"
        assert raw.attrs["map_vehicle_file_hash"] == "abc123"
        assert "coefficient_fuel_mass_flow" in raw.data_vars
    other = tmp_path / "other.nc"
    xr.Dataset({"x": ("x", [1.0])}).to_netcdf(other)
    for bad in (other, tmp_path / "missing.nc"):
        with pytest.raises(InputError) as error:
            Surrogate.load(bad)
        assert error.value.name == "path"


def test_cross_validation_is_round_off_on_exact_data_and_equals_brute_force_leave_one_out():
    cv = Surrogate.from_map(synthetic_map()).cross_validation()
    assert set(cv) == {"fuel_mass_flow", "alpha", "equivalence_ratio", "elevon", "thrust",
                       "specific_impulse"}
    assert all(isinstance(e, FitError) and e.relative_max < 1e-12 for e in cv.values())
    assert cv["fuel_mass_flow"].points == Q.size * FUEL.size * MACH.size * ACC.size

    # Noisy data with holes: compare with refitting the map without each of a few points.
    rng = np.random.default_rng(11)
    mach, acc = MACH[:4], np.array([0.0, 1.0, 2.0, 3.0])
    noise = rng.normal(0.0, 0.3, (2, 2, mach.size, acc.size))

    def flow(M, a, f, q):
        return quadratic_flow(M, a, f, q) + noise

    def trims(M, a, f, q):
        return a <= np.where(M > 9.5, 1.0, 3.0)  # lines of 2 points: borrowing

    kwargs = {"mach": mach, "acc": acc, "fuel": FUEL[:2], "q": Q[:2]}
    ds = synthetic_map(flow, trims=trims, **kwargs)
    s = Surrogate.from_map(ds, variables=["fuel_mass_flow"])
    error = s.cross_validation()["fuel_mass_flow"]
    assert 0.0 < error.relative_rms < error.relative_max < 1.0
    left_out = []
    for index in [(0, 0, 0, 1), (1, 1, 2, 3), (0, 1, 3, 0), (1, 0, 3, 1)]:
        def without(M, a, f, q, index=index):
            keep = trims(M, a, f, q)
            keep[index] = False
            return keep

        refit = Surrogate.from_map(synthetic_map(flow, trims=without, **kwargs),
                                   variables=["fuel_mass_flow"])
        point = [axis[i] for axis, i in zip((mach, acc, FUEL[:2], Q[:2]),
                                             (index[2], index[3], index[1], index[0]),
                                             strict=True)]
        left_out.append(refit.fuel_mass_flow(*point) - flow(*point[:2], *point[2:])[index])
    from hyperascent.trajectory._surrogate_fit import leave_one_out

    y = s._tables.data["fuel_mass_flow"]
    predicted = leave_one_out(s._t(s._tables.acceleration), y, 3, s._tables.axes)
    for index, expected in zip([(0, 0, 0, 1), (1, 1, 2, 3), (0, 1, 3, 0), (1, 0, 3, 1)],
                               left_out, strict=True):
        assert predicted[index] - y[index] == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_a_map_built_by_map_dataset_is_accepted():
    grid = MapGrid.from_axes(mach=[7.0, 8.0, 9.0], acceleration=[0.0, 1.0, 2.0],
                             fuel_fraction=1.0, dynamic_pressure=100e3)
    records = {}
    for point in grid.points():
        q, f, M, a = point
        record = empty_record()
        if a < 2.0 or M < 9.0:
            record.update(status="trimmed", converged=True, mode="scram",
                          fuel_mass_flow=quadratic_flow(M, a, f, q), alpha=0.01,
                          equivalence_ratio=0.5 + 0.2 * a, elevon=0.0, thrust=1e5,
                          specific_impulse=1800.0)
        else:
            record.update(status="infeasible")
        records[point] = record
    s = Surrogate.from_map(map_dataset(grid, records, {"vehicle_name": "t"}), fuel_capacity=1e3)
    assert s.fuel_fraction_range == (1.0, 1.0)
    assert np.array_equal(s.max_acceleration([7.0, 8.0, 9.0], 1.0, 100e3), [2.0, 2.0, 1.0])
    assert s.fuel_mass_flow(8.0, 1.5, 1.0, 100e3) == pytest.approx(
        quadratic_flow(8.0, 1.5, 1.0, 100e3), rel=1e-12)
    assert s.fuel_mass_flow(7.5, 1.5, 1.0, 100e3) == pytest.approx(  # three Mach nodes:
        quadratic_flow(7.5, 1.5, 1.0, 100e3), rel=1e-3)  # quadratic in M, data cubic


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), degree=st.sampled_from([1, 2, 3]))
def test_property_every_trimmed_point_is_reproduced(seed, degree):
    """Data polynomial in a on each line (any values across lines), random top holes."""
    rng = np.random.default_rng(seed)
    mach, acc, fuel, q = MACH[:5], ACC[:5], FUEL[:2], Q[:2]
    shape = (q.size, fuel.size, mach.size, 1)
    c = [rng.uniform(-5.0, 5.0, shape) for _ in range(degree + 1)]
    tops = rng.integers(-1, acc.size, shape)  # index of the largest trimmed a (-1: none)
    tops.flat[0] = acc.size - 1  # at least one full line

    def flow(M, a, f, qq):
        return sum(ck * a**k for k, ck in enumerate(c))

    def trims(M, a, f, qq):
        return a <= np.where(tops >= 0, acc[np.maximum(tops, 0)], -1.0)

    ds = synthetic_map(flow, mach=mach, acc=acc, fuel=fuel, q=q, trims=trims)
    s = Surrogate.from_map(ds, degree=degree, variables=[])
    used = ds["status"].values == "trimmed"
    grids = np.meshgrid(q, fuel, mach, acc, indexing="ij")
    Qg, Fg, Mg, Ag = (g[used] for g in grids)
    Ag = np.minimum(Ag, s.acceleration_range[1])
    expected = ds["fuel_mass_flow"].values[used]
    got = s.fuel_mass_flow(Mg, Ag, Fg, Qg)
    assert np.allclose(got, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), share=st.floats(0.0, 1.0))
def test_property_between_two_q_lines_the_surface_is_their_weighted_mean(seed, share):
    """Linear in q: no overshoot between q lines, whatever the data do across q.

    Data with noise and a strong curvature in q on four unevenly spaced q nodes (the
    kind that made the cubic across q overshoot): between two nodes the value is
    (1 - s) y(q_i) + s y(q_i+1) and d/dq their secant, at any (M, a, f).
    """
    rng = np.random.default_rng(seed)
    q = np.array([50e3, 55e3, 75e3, 100e3])
    noise = rng.normal(0.0, 2.0, (q.size, FUEL.size, MACH.size, 1))

    def flow(M, a, f, qq):
        return quadratic_flow(M, a, f, qq) * (1.0 + 3.0 * (qq / 1e5 - 0.75) ** 2) + noise

    s = Surrogate.from_map(synthetic_map(flow, q=q), variables=[])
    M, a, f, _ = random_points(s, 50, seed=seed % 1000)
    i = rng.integers(0, q.size - 1, M.size)
    qq = q[i] + share * (q[i + 1] - q[i])
    low, high = s.fuel_mass_flow(M, a, f, q[i]), s.fuel_mass_flow(M, a, f, q[i + 1])
    value = s.fuel_mass_flow(M, a, f, qq)
    scale = np.abs(value).max()
    assert np.allclose(value, (1.0 - share) * low + share * high, rtol=1e-12, atol=1e-12 * scale)
    assert np.all(value >= np.minimum(low, high) - 1e-12 * scale)
    assert np.all(value <= np.maximum(low, high) + 1e-12 * scale)
    inside = share < 1.0  # at the upper node the derivative is the next interval's
    d_q = s.fuel_mass_flow_gradient(M, a, f, qq)[3]
    if inside:
        assert np.allclose(d_q, (high - low) / (q[i + 1] - q[i]), rtol=1e-9,
                           atol=1e-12 * scale / 1e3)


def test_held_out_lines_are_exact_on_exact_data_and_equal_refitting_without_them():
    """hold_out: linear in q and f, cubic in M are reproduced from the other lines; on noisy
    data with holes each held-out line's prediction is that of a map without the line."""
    exact = Surrogate.from_map(synthetic_map())
    for axis, nodes in (("dynamic_pressure", Q), ("fuel_fraction", FUEL), ("mach", MACH)):
        errors = exact.hold_out(axis)
        assert sorted(errors) == list(nodes[1:-1])
        assert all(e.relative_max < 1e-11 for e in errors.values())
        assert errors[float(nodes[1])].points == ACC.size * Q.size * FUEL.size * MACH.size \
            // nodes.size

    rng = np.random.default_rng(5)
    q = np.array([50e3, 60e3, 75e3, 100e3])
    noise = rng.normal(0.0, 0.5, (q.size, FUEL.size, MACH.size, ACC.size))

    def flow(M, a, f, qq):
        return quadratic_flow(M, a, f, qq) * (1.0 + 2.0 * (qq / 1e5 - 0.7) ** 2) + noise

    def trims(M, a, f, qq):
        return a <= 2.0 + (qq > 55e3) + (M > 9.5) * 2.0

    ds = synthetic_map(flow, q=q, trims=trims)
    s = Surrogate.from_map(ds, variables=[])
    for axis, index in (("dynamic_pressure", 1), ("dynamic_pressure", 2), ("mach", 3)):
        node = float(ds[axis].values[index])
        without = Surrogate.from_map(ds.drop_sel({axis: node}), variables=[])
        line = ds.sel({axis: node})
        used = line["status"].values == "trimmed"
        grids = dict(zip(line["fuel_mass_flow"].dims, np.meshgrid(
            *(line[d].values for d in line["fuel_mass_flow"].dims), indexing="ij"), strict=True))
        grids[axis] = np.full(used.shape, node)
        expected = without.fuel_mass_flow(grids["mach"][used], grids["acceleration"][used],
                                          grids["fuel_fraction"][used],
                                          grids["dynamic_pressure"][used])
        error = expected - line["fuel_mass_flow"].values[used]
        held = s.hold_out(axis)[node]
        assert held.points == used.sum()
        assert held.rms == pytest.approx(np.sqrt(np.mean(error**2)), rel=1e-9)
        assert held.max == pytest.approx(np.abs(error).max(), rel=1e-9)
        assert held.relative_rms > 1e-3
    with pytest.raises(InputError) as error:
        s.hold_out("altitude")
    assert error.value.name == "axis"


def test_a_file_of_the_cubic_in_q_format_is_refused_with_the_reason(tmp_path, exact):
    path = tmp_path / "old.nc"
    exact.save(path, engine="scipy")
    with xr.open_dataset(path) as opened:
        old = opened.load()
    old.attrs["format_version"] = 1
    old.to_netcdf(tmp_path / "v1.nc", engine="scipy")
    with pytest.raises(InputError, match="version 1: refit it from its map") as error:
        Surrogate.load(tmp_path / "v1.nc")
    assert error.value.name == "path"


def test_scram_only_cuts_the_mach_range_to_where_scram_trims():
    """A ram-scram map (MAX-1B-like): ram only below Mach 9; scram_only covers 9 to 13."""
    ds = synthetic_map(mode=lambda M, a, f, q: np.where((M >= 9.0) & (a <= 2.0), "scram", "ram"))
    both, scram = Surrogate.from_map(ds), Surrogate.from_map(ds, scram_only=True)
    assert both.mach_range == (7.0, 13.0) and scram.mach_range == (9.0, 13.0)
    assert both.max_acceleration(8.0, 0.5, 75e3, mode="ram") == 6.0
    assert np.isnan(both.max_acceleration(8.0, 0.5, 75e3, mode="scram"))
    assert list(both.mode(np.array([8.0, 10.0, 10.0]), np.array([1.0, 1.0, 4.0]), 0.5, 75e3)
                ) == ["ram", "scram", "ram"]
    with pytest.raises(InputError) as error:
        scram.fuel_mass_flow(8.0, 1.0, 0.5, 75e3)
    assert error.value.name == "mach" and "[9, 13]" in str(error.value)


def test_transition_mach_is_where_constant_acceleration_flight_turns_scram():
    """Scram from Mach 9 at a <= 2, from Mach 11 at a <= 4 (limit interpolated between)."""
    def mode(M, a, f, q):
        top = np.where(M >= 11.0, 4.0, np.where(M >= 9.0, 2.0, -1.0))
        return np.where(a <= top, "scram", "ram")

    s = Surrogate.from_map(synthetic_map(mode=mode))
    got = s.transition_mach(np.array([1.0, 2.0, 3.0, 4.0, 5.0]), 0.5, 75e3)
    assert got[:2] == pytest.approx([9.0, 9.0], abs=1e-9)
    assert 10.0 < got[2] < 11.0
    assert s.max_acceleration(got[2], 0.5, 75e3, mode="scram") == pytest.approx(3.0, abs=1e-8)
    assert got[3] == pytest.approx(11.0, abs=1e-6)  # the limit meets 4 with zero slope
    assert np.isnan(got[4])  # never scram at 5 m/s^2
    with pytest.raises(InputError) as error:
        Surrogate.from_map(synthetic_map()).transition_mach(1.0, 0.5, 75e3)
    assert error.value.name == "mode"


def test_every_optimiser_runs_on_a_map_that_stops_at_the_starting_fuel():
    """A map over f in [0, 0.5] and an ascent starting at f = 0.5 (the demo's case): the
    optimiser's derivatives in f stay inside the covered range, and the methods agree."""
    from _closed_form_map import closed_form_map

    import hyperascent as ha

    ds = closed_form_map(mach=(7.0, 8.0, 9.0), fuel_fraction=(0.0, 0.25, 0.5))
    surrogate = ha.Surrogate.from_map(ds)
    assert surrogate.fuel_fraction_range == (0.0, 0.5)
    fuel = {method: ha.optimize_ascent(surrogate, 7.0, 9.0, 100e3, 0.5, method=method,
                                       nodes=15).fuel_used
            for method in ("direct", "sequential")}
    assert fuel["direct"] == pytest.approx(fuel["sequential"], rel=1e-6)
    # a start above the fuel the map covers is refused, not clipped to it
    with pytest.raises(InputError, match="fuel_fraction_range"):
        ha.optimize_ascent(surrogate, 7.0, 9.0, 100e3, 1.0)


def test_empty_mass_from_the_map_its_preset_or_the_caller(tmp_path):
    """m_e for the normal balance: the map's attribute, else its preset's by file hash."""
    import math
    from pathlib import Path

    from hyperascent.maps import load_map

    ds = synthetic_map()
    assert math.isnan(Surrogate.from_map(ds).empty_mass)  # no attribute, no preset's hash
    assert Surrogate.from_map(ds, empty_mass=1.5e4).empty_mass == 1.5e4
    stored = ds.copy()
    stored.attrs = {**ds.attrs, "empty_mass": 1.2e4}
    assert Surrogate.from_map(stored).empty_mass == 1.2e4
    for value, name in [(1.5e4, "empty_mass"), (0.0, "empty_mass")]:
        with pytest.raises(InputError) as error:
            Surrogate.from_map(stored, empty_mass=value)
        assert error.value.name == name
    shipped = Path(__file__).resolve().parents[3] / "examples" / "data"
    model = Surrogate.from_map(load_map(shipped / "max1b_q50-100_mach4.5-7.nc"))
    assert model.empty_mass == 19300.0  # Table 1, from the MAX-1B preset of the same hash
    model.save(tmp_path / "s.nc", engine="scipy")
    assert Surrogate.load(tmp_path / "s.nc").empty_mass == 19300.0
