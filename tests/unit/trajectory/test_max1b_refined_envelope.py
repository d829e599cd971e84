"""MAX-1B's envelope between the map's accelerations, resolved by bisection (sessions 16-18).

`examples/data/max1b_refined_q50-100_mach4.5-7.nc` is the shipped map's eleven q lines,
50 ... 100 kPa (a 0:10:11), with one level of envelope refinement
(`hyperascent map --refine-envelope 1`, seeded from the shipped map's store): on
each line one more trim half a step above its top, warm-started from it, and
the inserted accelerations below the top recorded interior (docs/maps.md,
docs/studies.md). It checks what the refinement changes: the envelope, the fit
near it, against trims nobody fitted to (session 14's re-trims of the 100 kPa
optimum), and the optima.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hyperascent.maps import load_map
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.surrogate import Surrogate

DATA = Path(__file__).resolve().parents[3] / "examples" / "data"
REFINED = DATA / "max1b_refined_q50-100_mach4.5-7.nc"
COARSE = DATA / "max1b_q50-100_mach4.5-7.nc"
DYNAMIC_PRESSURES = (50e3, 55e3, 60e3, 65e3, 70e3, 75e3, 80e3, 85e3, 90e3, 95e3, 100e3)
#: Direct optima [kg], 26 nodes in Mach number, half tanks (docs/studies.md): refined, coarse.
QUOTED = {50e3: (2532.0, 2579.3), 55e3: (2412.5, 2426.5), 60e3: (2264.9, 2343.8),
          65e3: (2167.5, 2186.9), 70e3: (2107.9, 2114.7), 75e3: (2055.7, 2076.0),
          80e3: (2012.6, 2041.8), 85e3: (1982.8, 1987.6), 90e3: (1948.2, 1966.3),
          95e3: (1924.2, 1924.0), 100e3: (1892.6, 1883.5)}
#: Constant-acceleration schedules on the refined map [kg] (docs/studies.md).
QUOTED_CONSTANT_A = {1.0: {50e3: 4282.9, 55e3: 4240.3, 60e3: 4217.9, 65e3: 4203.5,
                           70e3: 4211.1, 75e3: 4229.1, 80e3: 4259.9, 85e3: 4281.1,
                           90e3: 4316.8, 95e3: 4353.0, 100e3: 4398.5},
                     2.0: {50e3: 2917.5, 55e3: 2887.0, 60e3: 2829.0, 65e3: 2813.8,
                           70e3: 2800.1, 75e3: 2805.4, 80e3: 2806.6, 85e3: 2807.3,
                           90e3: 2820.8, 95e3: 2830.8, 100e3: 2848.2}}
#: `hyperascent trim --vehicle max1b --q-kpa 100` at nodes of the coarse map's 100 kPa
#: optimum (session 14, docs/studies.md): (M, a [m/s^2], fuel flow [kg/s]), all ram mode.
RETRIMS = ((4.8, 4.29, 7.186), (5.3, 5.69, 10.497), (5.8, 6.86, 15.555), (6.3, 7.37, 22.219),
           (6.8, 8.06, 31.482))


@pytest.fixture(scope="module")
def maps():
    refined = load_map(REFINED)
    coarse = load_map(COARSE).sel(dynamic_pressure=list(DYNAMIC_PRESSURES))
    return refined, coarse


def tops(ds):
    trimmed = ds["status"] == "trimmed"
    return ds["acceleration"].where(trimmed).max("acceleration")


def optimum(surrogate, q, **options):
    return optimize_ascent(surrogate, 4.5, 7.0, q, 0.5, "direct", nodes=26, spacing="mach",
                           **options)


@pytest.fixture(scope="module")
def retrim_errors(maps):
    """Relative error of a map's fit at the re-trims, ``(dataset, degree) -> array``.

    The fuel fraction at each re-trim is the coarse 100 kPa optimum's at its Mach number
    (where session 14 trimmed), found once for every fit compared.
    """
    _, coarse = maps
    path = optimum(Surrogate.from_map(coarse), 100e3)
    fuel = np.interp([m for m, _, _ in RETRIMS], path.mach, path.fuel_fraction)
    trimmed = np.array([t for _, _, t in RETRIMS])

    def errors(ds, degree=2):
        surrogate = Surrogate.from_map(ds, degree=degree)
        predicted = [float(surrogate.fuel_mass_flow(m, a, f, 100e3))
                     for (m, a, _), f in zip(RETRIMS, fuel, strict=True)]
        return np.array(predicted) / trimmed - 1.0

    return errors


def rms(errors):
    return float(np.sqrt(np.mean(errors ** 2)))


def test_the_grid_points_are_the_shipped_map_s_and_the_top_moves_by_at_most_a_half_step(maps):
    refined, coarse = maps
    assert refined.attrs["refine_envelope"] == 1 and refined.sizes["acceleration"] == 21
    on_grid = refined.sel(acceleration=coarse["acceleration"].values)
    for name in ("status", "reason", "fuel_mass_flow", "alpha", "equivalence_ratio"):
        np.testing.assert_array_equal(on_grid[name].values, coarse[name].values)
    rise = (tops(refined) - tops(coarse)).values
    assert set(np.unique(rise)) == {0.0, 0.5}
    # of 12 lines at each q; on the others the half step is past the engine limit
    assert [int(n) for n in (rise == 0.5).sum(axis=(1, 2))] == [7, 4, 7, 5, 3, 7, 6, 5, 6, 7,
                                                                 8]
    # each inserted trim is the bisection at a line's top or in a hole (a stalled grid point)
    inserted = refined.drop_sel(acceleration=coarse["acceleration"].values)
    status = inserted["status"].values
    evaluations = inserted["evaluations"].values
    assert np.all(evaluations[status == "interior"] == 0)
    assert np.all(evaluations[status == "trimmed"] > 0)
    a = np.broadcast_to(inserted["acceleration"].values, status.shape)
    top = tops(refined).values[..., None]
    assert np.all((a < top)[status == "interior"])


def test_the_refined_fit_agrees_better_with_trims_at_the_coarse_optimum(maps, retrim_errors):
    """Near the envelope the fuel flow rises faster than the coarse line's quadratic: the
    half-step trims sit 0.2-4.4 % above its continuation, and the refined fit meets the
    re-trims at the optimum's nodes to 0.7 % (the coarse one to 2.0 %)."""
    refined, coarse = maps
    by_map = {"refined": retrim_errors(refined), "coarse": retrim_errors(coarse)}
    assert np.max(np.abs(by_map["refined"])) < 0.007
    assert np.max(np.abs(by_map["coarse"])) == pytest.approx(0.020, abs=0.001)
    assert rms(by_map["refined"]) < 0.5 * rms(by_map["coarse"])


@pytest.fixture(scope="module")
def optima(maps):
    """Direct optima [kg] at every q on both maps: ``{"refined": {q: kg}, "coarse": ...}``."""
    refined, coarse = maps
    fuel = {}
    for name, ds in (("refined", refined), ("coarse", coarse)):
        surrogate = Surrogate.from_map(ds)
        fuel[name] = {q: optimum(surrogate, q).fuel_used for q in DYNAMIC_PRESSURES}
    return fuel


def test_the_optima_fall_by_up_to_3_4_percent_and_fuel_still_falls_with_q(optima):
    """The grid envelope's bias on the optimum: -3.36 % at 60 kPa (its half-tank Mach 4.5, 5
    and 5.5 lines trim half a step higher, where the ascent is slowest), -1.84 % at 50 kPa,
    -1.43 % at 80 kPa, -0.24 ... -0.98 % at the other q below 95 kPa, +0.01 % at 95 kPa (only
    Mach 5 rises with half tanks, with a hole at 0.5 m/s^2), +0.49 % at 100 kPa (neither
    Mach 4.5 nor 5 rises; the refit raises the fuel flow near the top). The fuel still falls
    at every step up in q, and 100 kPa stays the best, by 1.6 % over 95 kPa and 2.9 % over
    90 kPa (coarse: 2.1 and 4.2 %)."""
    for q, (quoted_refined, quoted_coarse) in QUOTED.items():
        assert optima["refined"][q] == pytest.approx(quoted_refined, abs=0.5)
        assert optima["coarse"][q] == pytest.approx(quoted_coarse, abs=0.5)
        assert -0.035 < optima["refined"][q] / optima["coarse"][q] - 1.0 < 0.006
    by_q = [optima["refined"][q] for q in DYNAMIC_PRESSURES]
    assert by_q == sorted(by_q, reverse=True)


def test_at_a_constant_acceleration_the_best_q_is_below_100_kpa(maps):
    """The paper's finding for the ram-scram ascent holds on the refined map at a constant
    a: at 1 m/s^2 65 kPa is best (4.4 % below 100 kPa; coarse: 70 kPa, 0.26 % below 65),
    at 2 m/s^2 70 kPa (1.7 % below 100 kPa)."""
    refined, _ = maps
    surrogate = Surrogate.from_map(refined)
    for a, quoted in QUOTED_CONSTANT_A.items():
        fuel = {q: optimize_ascent(surrogate, 4.5, 7.0, q, 0.5, "constant", nodes=26,
                                   spacing="mach", acceleration=a).fuel_used
                for q in DYNAMIC_PRESSURES}
        for q, value in quoted.items():
            assert fuel[q] == pytest.approx(value, abs=0.5)
        best = min(fuel, key=fuel.get)
        assert best == {1.0: 65e3, 2.0: 70e3}[a]
        assert fuel[best] < fuel[100e3] * (1 - {1.0: 0.04, 2.0: 0.015}[a])


def test_a_cubic_in_a_is_no_substitute_for_the_refined_trims(maps, retrim_errors):
    """docs/models/surrogate.md, Limits: on the refined lines a cubic follows the trims'
    scatter and meets the re-trims worse than the default quadratic (0.90 % against 0.33 %
    RMS); on the coarse lines it overshoots at the Mach 6.8 node (+2.05 %)."""
    refined, coarse = maps
    quadratic, cubic = retrim_errors(refined, 2), retrim_errors(refined, 3)
    assert rms(cubic) == pytest.approx(0.0090, abs=0.0005)
    assert rms(quadratic) < 0.5 * rms(cubic)
    assert np.sum(np.abs(cubic) < np.abs(quadratic)) == 1
    assert retrim_errors(coarse, 3)[-1] == pytest.approx(0.0205, abs=0.001)


@pytest.mark.parametrize("solver", ["slsqp", "ipopt"])
def test_on_the_refined_lines_free_altitude_dips_only_at_mach_4_6(maps, solver):
    """Without the climb's gravity (sessions 18-19): the coarse map's free path A left
    100 kPa at Mach 4.5 and 5.5, where the 95 and 100 kPa grid envelopes tie (docs/studies.md).
    Refined, 100 kPa's half-tank Mach 5.5 line reaches 6.5 m/s^2 and 95 kPa's does not, and the
    dip at Mach 5.5 is gone. Near Mach 4.5 neither half-tank line rises: the grid start
    (free_seed) finds the basin that flies Mach 4.6 at 94.75 kPa, A starting at 94.8 kPa,
    0.037 % below the 100 kPa optimum (q bounds 50-100 kPa, the paper's), and B, held at
    100 kPa at both ends, 0.011 % below it. Both solvers polish it to the same fuel (1e-4 kg).
    Without the grid start SLSQP stopped in the next basin up (A 0.026 % below, B equal to the
    optimum: session 18). The dip flies 0.5 deg where the constant-q climb would fly 1.3:
    test_with_the_climb_s_gravity_the_dip_shrinks_and_an_open_start_starts_high."""
    refined, _ = maps
    surrogate = Surrogate.from_map(refined)
    best = optimum(surrogate, 100e3).fuel_used
    common = dict(dynamic_pressure_bounds=(50e3, 100e3), solver=solver, climb_gravity=False)
    free = {"A": optimum(surrogate, "free", **common),
            "B": optimum(surrogate, "free", dynamic_pressure_start=100e3,
                         dynamic_pressure_end=100e3, **common)}
    for path in free.values():
        assert path.fuel_used <= best * (1 + 1e-9)
        assert path.converged
        q, mach = np.asarray(path.dynamic_pressure), np.asarray(path.mach)
        assert np.all(mach[q < 100e3 - 1.0] < 4.65)  # no dip left at Mach 5.5
        assert q[1] == pytest.approx(94.75e3, abs=0.05e3)
    assert free["A"].fuel_used == pytest.approx(FREE_REFINED["A"], abs=1e-4)
    assert free["B"].fuel_used == pytest.approx(FREE_REFINED["B"], abs=1e-4)
    assert free["A"].fuel_used / best - 1.0 == pytest.approx(-3.7e-4, abs=0.1e-4)
    assert free["B"].fuel_used / best - 1.0 == pytest.approx(-1.1e-4, abs=0.1e-4)
    assert free["A"].dynamic_pressure[0] == pytest.approx(94.8e3, abs=0.2e3)


@pytest.mark.parametrize("solver", ["slsqp", "ipopt"])
def test_with_the_climb_s_gravity_the_dip_shrinks_and_an_open_start_starts_high(maps, solver):
    """With the map's fuel flow taken at the acceleration of the path's own γ (the default):

    - B (100 kPa at both ends) gains less from its dip to 94.8 kPa at Mach 4.6: the dip flew
      0.5 deg where the constant-q climb flies 1.3 deg, so gravity took less of the thrust
      there, which the surrogate credited without charging the climb back. On 26 nodes Ipopt
      stays at 100 kPa (1892.6402 kg, the 100 kPa optimum to 1e-7) and SLSQP finds the dip
      (1892.5863, -2.9e-5); converged in nodes (201, Ipopt) it saves 0.24 kg where without
      gravity it saved 0.35 kg (docs/models/trajectory.md).
    - A (ends free) starts at 50 kPa, 4.4 km higher than at 100 kPa, descends with its
      segments at the 4 deg bound and flies 100 kPa from Mach 5.0 on: 1855.43-1855.46 kg,
      2.0 % below the 100 kPa optimum. Its start has 54.7 kJ/kg more energy, worth 77 kg at
      that optimum's 1.41 kg per kJ/kg: a Mach-to-Mach ascent with a free start altitude is
      not at equal energy.
    """
    from hyperascent.trajectory._free_climb import segment_climb_violated
    from hyperascent.trajectory._optimize_free import free_path

    refined, _ = maps
    surrogate = Surrogate.from_map(refined)
    best = optimum(surrogate, 100e3).fuel_used
    common = dict(dynamic_pressure_bounds=(50e3, 100e3), solver=solver)
    a = optimum(surrogate, "free", **common)
    b = optimum(surrogate, "free", dynamic_pressure_start=100e3, dynamic_pressure_end=100e3,
                **common)
    assert b.fuel_used <= best * (1 + 1e-9)
    assert b.fuel_used / best - 1.0 > -3.5e-5
    assert np.all(np.asarray(b.dynamic_pressure) > 94.5e3)
    assert a.fuel_used == pytest.approx(FREE_REFINED_GRAVITY, abs=0.04)
    assert a.dynamic_pressure[0] == pytest.approx(50e3, rel=1e-9)
    assert np.all(np.asarray(a.dynamic_pressure)[5:] > 100e3 - 1.0)
    for path in (a, b):
        nodes = free_path(np.asarray(path.mach), np.asarray(path.dynamic_pressure))
        assert not segment_climb_violated(nodes, np.asarray(path.acceleration),
                                          np.sin(np.radians(4.0)))
        assert path.converged


#: Free path A on the refined map with the climb's gravity [kg] (26 nodes in Mach, half tanks;
#: SLSQP 1855.4588, Ipopt 1855.4275).
FREE_REFINED_GRAVITY = 1855.44


#: Free paths A and B on the refined map without the climb's gravity [kg] (26 nodes in Mach,
#: half tanks, 50-100 kPa).
FREE_REFINED = {"A": 1891.9322, "B": 1892.4174}
