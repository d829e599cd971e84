"""LiftPolar: the fuel flow across fuel fractions as a drag polar with a physical curvature.

Checked on a synthetic vehicle whose drag due to lift is known (D_i = L α, α linear in L),
on that vehicle's map with a concave error across the fractions added (the fit error that
lets own-turn optima alternate their turns), against the full MAX-1B trimmed on three
turns, and on the shipped MAX-1B map with f = 0.7 at every q.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _force_only_map import CAPACITY, EMPTY, force_only_map
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.trajectory import LiftPolar, Surrogate, optimize_ascent
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._free_normal import MapTurn
from hyperascent.trajectory._optimize_path import speed_and_altitude
from hyperascent.trajectory._turn_pricing import Pricing

DATA = Path(__file__).resolve().parents[3] / "examples" / "data"
LAYERED = DATA / "max1b_refined_q50-100_f0.3-0.7_mach4.5-7.nc"

# the synthetic vehicle: mdot = c0 + c_t (F_t + D_i), D_i = F_n α, α = F_n / LIFT_SLOPE
C0, C_T = 0.5, 1.0e-4  # [kg/s], [kg/(s N)]
LIFT_SLOPE = 8.6e6  # dL/dα [N/rad]: α = 2° at 300 kN
SHARE = EMPTY / CAPACITY


def polar_flow(force_t, force_n, _mass):
    """mdot [kg/s] of a vehicle paying its drag due to lift, F_n² / LIFT_SLOPE, at c_t."""
    return C0 + C_T * (force_t + force_n**2 / LIFT_SLOPE)


def polar_alpha(force_n, _q):
    """α [rad] of the synthetic vehicle: linear in the lift through zero."""
    return force_n / LIFT_SLOPE


def concave_flow(force_t, force_n, mass):
    """The polar vehicle's flow with a concave error across masses, −(m − m̄)² 4e-8 kg/s/kg²:
    0.9 kg/s at the fractions 0.3 and 0.7, ten times the vehicle's own curvature."""
    return polar_flow(force_t, force_n, mass) - 4e-8 * (mass - (EMPTY + 0.5 * CAPACITY))**2


def _map(flow):
    return force_only_map(flow, np.linspace(7.0, 9.0, 9), np.arange(6.0),
                          np.array([0.3, 0.5, 0.7]), (50e3, 100e3), empty_mass=EMPTY,
                          alpha=polar_alpha)


@pytest.fixture(scope="module")
def polar_map():
    return _map(polar_flow)


@pytest.fixture(scope="module")
def concave_map():
    return _map(concave_flow)


@pytest.fixture(scope="module")
def max1b_layered():
    from hyperascent.maps import load_map

    return Surrogate.from_map(load_map(LAYERED))


def _truth_on_turn(mach, a, f, q, nu):
    """The synthetic vehicle's flow at mass ratio ν: its tangential force held, its normal
    force ν times that of the constant-q climb at its own a (the turn's definition)."""
    speed, altitude = speed_and_altitude(q, mach)
    climb = MapTurn.at(np.array([mach]), np.array([speed]), np.array([altitude]), q)
    mass = EMPTY + f * CAPACITY
    gk = float(gravity(altitude)) * float(climb.slope[0])
    force_t = mass * a * (1.0 + gk)
    force_n = nu * mass * float(climb.normal(np.array([a / nu]))[0][0])
    return polar_flow(force_t, force_n, mass)


def _second_difference(model, mach, a, f, q, step=0.15):
    pricing = Pricing(model, 1.0, EMPTY)
    flows = [float(pricing.flow(mach, a / nu, nu * f + (nu - 1.0) * SHARE, q))
             for nu in (1.0, 1.0 - step, 1.0 + step)]
    return flows[1] + flows[2] - 2.0 * flows[0]


CASES = [(7.3, 1.5, 0.42, 60e3), (8.1, 3.0, 0.55, 80e3), (8.8, 2.2, 0.35, 95e3)]


@pytest.mark.parametrize(("mach", "a", "f", "q"), CASES)
def test_on_a_drag_polar_vehicle_the_polar_is_the_vehicle(polar_map, mach, a, f, q):
    """Where the map holds a vehicle with D_i = L α, α linear in L: the polar's flow on turns
    ν = 0.85–1.15 is the vehicle's own to 2e-4 (measured 2e-5), and its curvature in ν, from
    the fitted α and the flow's slope alone, is the vehicle's to 2 % (measured 0.3-0.6 %)."""
    polar = LiftPolar(polar_map)
    for nu in (0.85, 1.0, 1.15):
        f_eq = nu * f + (nu - 1.0) * SHARE
        value = float(polar.fuel_mass_flow(mach, a / nu, f_eq, q))
        assert value == pytest.approx(_truth_on_turn(mach, a, f, q, nu), rel=2e-4)
    truth = sum(_truth_on_turn(mach, a, f, q, nu) * w for nu, w in ((0.85, 1), (1.15, 1),
                                                                   (1.0, -2)))
    assert float(polar.turn_curvature(mach, a, f, q)) * 0.15**2 == pytest.approx(truth,
                                                                               rel=0.02)


@pytest.mark.parametrize(("mach", "a", "f", "q"), CASES)
def test_a_concave_map_error_does_not_reach_the_turn_price(concave_map, mach, a, f, q):
    """The same vehicle whose map errs concavely across the fractions: the surrogate priced on
    turns is concave (second difference −0.9 kg/s-ish), the polar keeps the vehicle's convex
    curvature to 2 %. The error is left in the polar's level as the least-squares line of it
    over the fractions: its mean, −(2/3) 0.906 kg/s (symmetric about the middle one)."""
    assert _second_difference(concave_map, mach, a, f, q) < 0.0
    polar = LiftPolar(concave_map)
    truth = sum(_truth_on_turn(mach, a, f, q, nu) * w for nu, w in ((0.85, 1), (1.15, 1),
                                                                   (1.0, -2)))
    assert truth > 0.0
    assert _second_difference(polar, mach, a, f, q) == pytest.approx(truth, rel=0.02)
    level = float(polar.fuel_mass_flow(mach, a, f, q))
    spread = 4e-8 * (0.2 * CAPACITY) ** 2
    assert level - _truth_on_turn(mach, a, f, q, 1.0) == pytest.approx(-2.0 * spread / 3.0,
                                                                      abs=0.01)


@settings(max_examples=40, deadline=None)
@given(mach=st.floats(4.6, 6.9), a=st.floats(0.2, 7.5), f=st.floats(0.32, 0.68),
       q=st.floats(51e3, 99e3), step=st.floats(0.02, 0.3))
def test_the_priced_turn_is_a_parabola_in_nu_with_the_polars_curvature(max1b_layered, mach,
                                                                        a, f, q, step):
    """On MAX-1B's map: along a node's equivalent points (mass ν m at a / ν) the flow is a
    parabola in ν whose second difference is m² K δ², never negative."""
    polar = LiftPolar(max1b_layered)
    share = EMPTY / max1b_layered.fuel_capacity
    flows = [float(polar.fuel_mass_flow(mach, a / nu, nu * f + (nu - 1.0) * share, q))
             for nu in (1.0 - step, 1.0, 1.0 + step)]
    second = flows[0] + flows[2] - 2.0 * flows[1]
    curvature = float(polar.turn_curvature(mach, a, f, q))
    assert curvature >= 0.0
    assert second == pytest.approx(curvature * step**2, rel=1e-6, abs=1e-9)


def test_gradient_against_central_differences(max1b_layered):
    """(d/dM, d/da, d/df, d/dq) against central differences at 30 random points of the
    MAX-1B map to 1e-6 relative (measured 4e-9)."""
    polar = LiftPolar(max1b_layered)
    rng = np.random.default_rng(7)
    point = [rng.uniform(4.6, 6.9, 30), rng.uniform(0.3, 7.5, 30), rng.uniform(0.31, 0.69, 30),
             rng.uniform(52e3, 98e3, 30)]
    gradient = polar.fuel_mass_flow_gradient(*point)
    for index, step in enumerate((1e-4, 1e-4, 1e-5, 1.0)):
        up, down = list(point), list(point)
        up[index], down[index] = point[index] + step, point[index] - step
        difference = (polar.fuel_mass_flow(*up) - polar.fuel_mass_flow(*down)) / (2 * step)
        scale = np.abs(gradient[index]) + 1e-3 * np.abs(gradient[index]).max()
        assert np.max(np.abs(difference - gradient[index]) / scale) < 1e-6, index


#: The full MAX-1B trimmed on three turns at constant tangential force (ν = 1, 0.85, 1.15)
#: [kg/s], each on its constant-q γ with γ̇ for ν times the climb's normal force: the slow
#: test of test_max1b_fuel_layer.py (Mach 5.5), the two most concave nodes of the 90 kPa
#: own-turn optimum on the layered map (session 27), and six points across the map at 0.6
#: (one 0.3) of the surrogate's envelope, f = 0.45 (session 28; docs/models/trajectory.md).
#: With each: the level error the polar's flow may have there (the surrogate's own error at
#: ν = 1 is 4.3 % at Mach 6, 100 kPa).
TRIMS = [((5.5, 4.0, 0.45, 100e3), (8.8993, 8.6915, 9.1419), 0.02),
         ((6.9, 6.88, 0.423, 90e3), (29.112, 28.305, 29.976), 0.02),
         ((6.7, 6.59, 0.434, 90e3), (24.997, 24.321, 25.741), 0.02),
         ((4.8, 1.05, 0.45, 55e3), (3.2158, 3.0050, 3.4615), 0.02),
         ((5.2, 2.94, 0.45, 85e3), (6.3713, 6.1917, 6.5866), 0.02),
         ((5.8, 2.77, 0.45, 65e3), (8.0960, 7.6602, 8.5771), 0.02),
         ((6.2, 4.52, 0.45, 95e3), (13.7163, 13.2920, 14.2192), 0.02),
         ((6.6, 3.48, 0.45, 75e3), (14.4123, 13.7328, 15.1746), 0.04),
         ((6.0, 2.33, 0.45, 100e3), (8.7425, 8.3549, 9.1722), 0.05)]


@pytest.mark.parametrize(("point", "trims", "level"), TRIMS)
def test_the_polars_curvature_against_the_full_vehicles_trims(max1b_layered, point, trims,
                                                              level):
    """The curvature predicted from the map's α and flow slope meets the trims' second
    difference within a factor 0.5–1.45 at all nine points (measured 0.54–1.42, median
    0.68: drag due to lift alone misses the elevon's trim drag and the engine's response
    to α), always positive; the surrogate's is −11.5 to +3.4 times the trims' and negative
    at four of the nine. The polar's flows on the three turns are the trims' to the level
    error of the map there: 0.1–1.9 % at seven points, 2.4–3.4 % at Mach 6.6, 75 kPa and
    4.3–4.4 % at Mach 6, 100 kPa, where the surrogate errs by 2.5 and 4.7 %."""
    mach, a, f, q = point
    polar = LiftPolar(max1b_layered)
    middle, low, high = trims
    measured = low + high - 2.0 * middle
    predicted = _second_difference(polar, mach, a, f, q)
    assert 0.5 < predicted / measured < 1.45
    share = EMPTY / max1b_layered.fuel_capacity
    for nu, trim in zip((1.0, 0.85, 1.15), trims, strict=True):
        value = float(polar.fuel_mass_flow(mach, a / nu, nu * f + (nu - 1.0) * share, q))
        assert abs(value / trim - 1.0) < level


def test_the_envelope_and_the_rest_are_the_models(max1b_layered):
    """max_acceleration, modes and ranges are the model's; at the map's fractions the polar
    departs from the surrogate by 0.7 % RMS over MAX-1B's feasible points (measured)."""
    polar = LiftPolar(max1b_layered)
    m, f, q = np.meshgrid(np.linspace(4.5, 7.0, 11), [0.3, 0.5, 0.7], [50e3, 75e3, 100e3])
    assert np.array_equal(polar.max_acceleration(m, f, q), max1b_layered.max_acceleration(m, f, q),
                          equal_nan=True)
    assert polar.fuel_fraction_range == max1b_layered.fuel_fraction_range
    assert polar.modes == max1b_layered.modes
    mach, a, qq = np.meshgrid(np.linspace(4.5, 7.0, 11), np.linspace(0.0, 8.0, 17),
                              [50e3, 75e3, 100e3], indexing="ij")
    residual = polar.fraction_residuals(mach, a, qq)
    fractions = max1b_layered.fuel_fractions
    feasible = max1b_layered.feasible(mach[..., None], a[..., None], fractions, qq[..., None])
    flow = max1b_layered.fuel_mass_flow(mach[..., None], a[..., None], fractions, qq[..., None])
    relative = (residual / flow)[feasible]
    assert np.sqrt(np.mean(relative**2)) < 0.01


def test_own_turn_optimum_on_the_polar_is_convex_at_every_node(max1b_layered):
    """26 nodes, 100 kPa, half tanks, Ipopt: on the surrogate the fit is concave in the lift at
    8 of 26 nodes; on the polar at none, and the optimum burns within 0.3 % of the
    surrogate's (measured 1896.24 against 1898.30 kg)."""
    plain = optimize_ascent(max1b_layered, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True,
                            solver="ipopt", starts=4)
    polar = optimize_ascent(LiftPolar(max1b_layered), 4.5, 7.0, 100e3, 0.5, nodes=26,
                            own_turn=True, solver="ipopt", starts=4)
    assert polar.converged
    assert "concave" in plain.message and "concave" not in polar.message
    assert abs(polar.fuel_used / plain.fuel_used - 1.0) < 3e-3


@pytest.mark.parametrize(("build", "field"), [
    (lambda s: LiftPolar(object()), "model"),
    (lambda s: LiftPolar(Surrogate.from_map(s, variables=("fuel_mass_flow",))), "model"),
])
def test_models_it_cannot_price_are_named(build, field):
    from hyperascent.maps import load_map

    ds = load_map(LAYERED).sel(dynamic_pressure=[100e3])
    with pytest.raises(InputError, match=field):
        build(ds)


def test_a_map_on_one_fraction_or_without_empty_mass_is_named():
    from hyperascent.maps import load_map

    ds = load_map(LAYERED).sel(dynamic_pressure=[100e3])
    with pytest.raises(InputError, match="fuel_fractions"):
        LiftPolar(Surrogate.from_map(ds.sel(fuel_fraction=[0.5])))
    unknown = force_only_map(polar_flow, np.linspace(7.0, 9.0, 3), np.arange(3.0),
                             np.array([0.3, 0.7]), (100e3,), alpha=polar_alpha)
    with pytest.raises(InputError, match="empty_mass"):
        LiftPolar(unknown)


@pytest.mark.slow
def test_own_turn_optimum_on_the_polar_converges_in_the_nodes(max1b_layered):
    """100 kPa, half tanks, Ipopt, 4 starts on 26/51/101/201 nodes: on the polar the change
    falls to 0.03 kg (1896.2410, 1895.6858, 1895.6306, 1895.5986 kg measured); on the
    surrogate it does not (1898.2972, 1897.6003, 1896.2658, 1895.5446 kg: changes of 0.70,
    1.33 and 0.72 kg, the fine grids alternating their turns). About a minute."""
    polar = LiftPolar(max1b_layered)
    fuel = [optimize_ascent(polar, 4.5, 7.0, 100e3, 0.5, nodes=n, own_turn=True,
                            solver="ipopt", starts=4).fuel_used for n in (26, 51, 101, 201)]
    changes = np.abs(np.diff(fuel))
    assert changes[1] < 0.1 and changes[2] < 0.06
    assert changes[2] < changes[1] < changes[0]


@pytest.mark.slow
def test_free_own_turn_path_a_on_the_polar_flown_in_time(max1b_layered):
    """Free path A (ends free, q 50–100 kPa) on its own turns on the polar, 0.5 m/s² below the
    envelope (EnvelopeMargin), 11 nodes, Ipopt: it converges below the own-turn optimum at
    100 kPa (measured 1926.26 against 1930.84 kg) with its turns smooth (ν 0.98, then one
    pull-up of 1.19 easing to 1.0: the sign of Δν changes twice, not at every node). Flown in
    time by the full MAX-1B, on its own turns, every one of its 21 trims converges; it burns
    1920.73 kg, −0.29 % of its prediction, and the node flows are within 1.35 % of the
    polar's (0.54 % RMS; the surrogate's: 1.73 %, 0.67 %). About 5 minutes."""
    from hyperascent.trajectory import EnvelopeMargin, normal_balance, simulate
    from hyperascent.vehicle import load_vehicle

    model = EnvelopeMargin(LiftPolar(max1b_layered), 0.5)
    path = optimize_ascent(model, 4.5, 7.0, "free", 0.5, nodes=11, own_turn=True,
                           solver="ipopt", starts=4)
    assert path.converged and "concave" not in path.message
    constant = optimize_ascent(model, 4.5, 7.0, 100e3, 0.5, nodes=11, own_turn=True,
                               solver="ipopt", starts=4)
    assert path.fuel_used < constant.fuel_used
    nu = normal_balance(path, model).mass_ratio
    assert np.count_nonzero(np.diff(np.sign(np.diff(nu)))) <= 2
    flown = simulate(load_vehicle("max1b"), path)
    assert bool(np.all(flown.converged))
    assert abs(flown.fuel_used / path.fuel_used - 1.0) < 0.01
    nodes = np.asarray(flown.fuel_mass_flow)[np.asarray(flown.is_node)]
    relative = nodes / np.asarray(flown.predicted_fuel_mass_flow) - 1.0
    assert np.abs(relative).max() < 0.02


def test_surrogate_derivative_is_its_gradients_entry(max1b_layered):
    """Surrogate.derivative (what the polar reads) is the matching entry of gradient to
    1e-13 for every variable and axis; a bad axis is named."""
    rng = np.random.default_rng(3)
    point = (rng.uniform(4.5, 7.0, 12), rng.uniform(0.0, 8.0, 12), rng.uniform(0.3, 0.7, 12),
             rng.uniform(50e3, 100e3, 12))
    for name in ("fuel_mass_flow", "alpha"):
        gradient = max1b_layered.gradient(name, *point)
        for index, along in enumerate(("mach", "acceleration", "fuel_fraction",
                                       "dynamic_pressure")):
            np.testing.assert_allclose(max1b_layered.derivative(name, along, *point),
                                       gradient[index], rtol=1e-13, atol=0.0)
    with pytest.raises(InputError, match="along"):
        max1b_layered.derivative("alpha", "altitude", *point)
    # several at once (one query): each that of derivative, in order, shapes kept
    requests = [(name, along) for along in ("acceleration", "fuel_fraction", "mach",
                                            "dynamic_pressure")
                for name in ("fuel_mass_flow", "alpha", "elevon")][::-1]
    grid = tuple(np.reshape(v, (3, 4)) for v in point)
    for (name, along), value in zip(requests, max1b_layered.derivatives(requests, *grid),
                                    strict=True):
        assert value.shape == (3, 4)
        np.testing.assert_allclose(value, max1b_layered.derivative(name, along, *grid),
                                   rtol=1e-13, atol=1e-300)
    with pytest.raises(InputError, match="along"):
        max1b_layered.derivatives([("alpha", "mach"), ("alpha", "altitude")], *point)
