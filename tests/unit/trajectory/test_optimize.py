"""optimize_ascent on analytic fuel-flow models whose optimum is known (paper Eqs. 15, 18-20)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from _models import CoveredModel, QuadraticModel
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.trajectory._optimize_inputs import checked_problem
from hyperascent.trajectory.fuel import fuel_used, segment_times
from hyperascent.trajectory.optimize import optimize_ascent

Q = 100e3
#: Mass-dependent model: the flow grows with the fuel on board, the envelope rises as
#: the vehicle lightens and falls with Mach; a* = sqrt(c0(M)/c2) crosses the envelope.
HEAVY = QuadraticModel(mach_slope=0.3, mass_sensitivity=0.8, top=4.5, envelope_slope=-0.1,
                       lightening=1.5)


def ascent(model, method="direct", nodes=11, **kw):
    return optimize_ascent(model, 7.0, 13.0, Q, 1.0, method, nodes=nodes, **kw)


def span(traj):
    return traj.speed[-1] - traj.speed[0]


def assert_consistent(traj, model, f0=1.0):
    """Constraints at every node, the mass balance, Eq. (15) and Eq. (18)."""
    assert np.all(traj.acceleration >= 0.1 - 1e-12)
    assert np.all(traj.acceleration <= traj.max_acceleration + 1e-9)
    np.testing.assert_allclose(
        traj.max_acceleration, model.max_acceleration(traj.mach, traj.fuel_fraction, Q),
        rtol=1e-12)
    np.testing.assert_allclose(
        traj.fuel_mass_flow, model.fuel_mass_flow(traj.mach, traj.acceleration,
                                                  traj.fuel_fraction, Q), rtol=1e-9)
    np.testing.assert_allclose(traj.fuel_fraction,
                               f0 - traj.cumulative_fuel / model.fuel_capacity, rtol=1e-12)
    assert traj.fuel_used == pytest.approx(
        fuel_used(traj.speed, traj.acceleration, traj.fuel_mass_flow), rel=1e-12)
    assert traj.total_time == pytest.approx(
        segment_times(traj.speed, traj.acceleration).sum(), rel=1e-12)


@pytest.mark.parametrize("method", ["direct", "sequential", "dynamic_programming"])
def test_mass_independent_optimum_is_eq_19_at_every_node(method):
    """(a) mdot = c0(M) + c1 a + c2 a^2, generous envelope: a* = sqrt(c0(M)/c2), Eq. (19)."""
    model = QuadraticModel(mach_slope=0.1)
    traj = ascent(model, method, nodes=11, levels=201)
    optimum = model.optimum(traj.mach)
    tolerance = 2e-6 if method != "dynamic_programming" else (10.0 - 0.1) / 200
    np.testing.assert_allclose(traj.acceleration, optimum, atol=tolerance)
    exact = fuel_used(traj.speed, optimum, model.fuel_mass_flow(traj.mach, optimum, 1.0, Q))
    assert traj.fuel_used == pytest.approx(exact, rel=1e-12 if method != "dynamic_programming"
                                           else 1e-4)
    assert traj.fuel_used >= exact - 1e-9
    assert_consistent(traj, model)


@pytest.mark.parametrize("method", ["direct", "sequential"])
def test_constant_c0_optimum_burns_the_analytic_integral(method):
    """(a) with c0 constant the integrand is constant at a*: m_f = (2 sqrt(c0 c2) + c1) dV."""
    model = QuadraticModel()
    traj = ascent(model, method, nodes=9, starts=3)
    assert traj.fuel_used == pytest.approx((2.0 * np.sqrt(4.0 * 0.25) + 0.5) * span(traj),
                                           rel=1e-12)
    assert traj.converged


@pytest.mark.parametrize("a", [0.7, 2.0, 4.0, 6.5])
def test_constant_schedule_burns_the_analytic_integral(a):
    """(b) constant a: m_f = (c0/a + c1 + c2 a)(V_end - V_start), t = (V_end - V_start)/a."""
    model = QuadraticModel()
    traj = ascent(model, "constant", nodes=13, acceleration=a)
    np.testing.assert_array_equal(traj.acceleration, a)
    assert traj.fuel_used == pytest.approx((4.0 / a + 0.5 + 0.25 * a) * span(traj), rel=1e-12)
    assert traj.total_time == pytest.approx(span(traj) / a, rel=1e-12)
    assert traj.time[0] == 0.0 and traj.cumulative_fuel[0] == 0.0


@pytest.mark.parametrize("method", ["direct", "sequential", "dynamic_programming"])
def test_binding_envelope_holds_the_optimum_on_it(method):
    """(c) envelope 3 + 0.3 (M - 7) m/s^2 below a* = 4 up to Mach 10.3: a = min(a*, envelope)."""
    model = QuadraticModel(top=3.0, envelope_slope=0.3)
    traj = ascent(model, method, nodes=13, levels=201)
    expected = np.minimum(4.0, traj.max_acceleration)
    binding = traj.max_acceleration < 4.0
    assert 3 <= binding.sum() <= 10
    np.testing.assert_allclose(traj.acceleration[binding], traj.max_acceleration[binding],
                               rtol=1e-9)
    atol = 1e-5 if method != "dynamic_programming" else 10.0 / 200
    np.testing.assert_allclose(traj.acceleration, expected, atol=atol)
    assert_consistent(traj, model)


def test_max_acceleration_method_rides_the_envelope():
    """(c) max_acceleration equals the envelope with the fuel on board at each node."""
    traj = ascent(HEAVY, "max_acceleration", nodes=15)
    np.testing.assert_allclose(traj.acceleration, traj.max_acceleration, rtol=1e-12)
    np.testing.assert_allclose(
        traj.acceleration, HEAVY.max_acceleration(traj.mach, traj.fuel_fraction, Q), rtol=1e-12)
    assert traj.acceleration[-1] > 4.5 - 0.1 * 6.0  # lighter: above the full-tank envelope
    assert_consistent(traj, HEAVY)


def test_mass_dependent_methods_agree_and_respect_the_envelope():
    """(d) direct, sequential and DP agree (DP within its resolution); constraints hold."""
    runs = {m: ascent(HEAVY, m, nodes=15, starts=4, levels=161)
            for m in ("direct", "sequential", "dynamic_programming", "max_acceleration")}
    for traj in runs.values():
        assert_consistent(traj, HEAVY)
    direct = runs["direct"]
    assert direct.converged
    assert direct.fuel_used <= runs["sequential"].fuel_used + 1e-6
    assert direct.fuel_used <= runs["max_acceleration"].fuel_used
    assert direct.fuel_used <= runs["dynamic_programming"].fuel_used + 1e-6
    assert runs["sequential"].fuel_used == pytest.approx(direct.fuel_used, rel=1e-6)
    step = (HEAVY.top + HEAVY.lightening - 0.1) / 160
    np.testing.assert_allclose(runs["dynamic_programming"].acceleration, direct.acceleration,
                               atol=step)
    assert runs["dynamic_programming"].fuel_used == pytest.approx(direct.fuel_used, rel=1e-5)
    # the flow falls as fuel burns: the mass-following fuel is below the full-tank one
    full = fuel_used(direct.speed, direct.acceleration,
                     HEAVY.fuel_mass_flow(direct.mach, direct.acceleration, 1.0, Q))
    assert direct.fuel_used < full


def test_direct_gradient_is_the_derivative_of_the_fuel():
    """The forward sensitivities of the fuel recursion match central differences."""
    problem = checked_problem(HEAVY, 7.0, 13.0, Q, 0.9, 9, 0.1, "speed")
    a = np.linspace(2.0, 4.0, 9)
    sens = problem.sensitivity(a, problem.fuel_profile(a))
    step = 1e-6
    numeric = np.array([(problem.fuel_profile(a + step * e).burnt
                         - problem.fuel_profile(a - step * e).burnt) / (2 * step)
                        for e in np.eye(9)]).T
    np.testing.assert_allclose(sens, numeric, rtol=1e-6, atol=1e-6)
    assert np.all(np.diag(sens)[1:] < 0.0)  # a faster node burns less (a < a* = 4+)


def test_constant_method_lowers_a_to_the_envelope_where_not_achievable():
    """(e) paper Table 2 note b: a = 3 only where achievable, the envelope below that Mach."""
    model = QuadraticModel(top=2.0, envelope_slope=0.5)  # 3 m/s^2 achievable from Mach 9
    traj = ascent(model, "constant", nodes=13, acceleration=3.0)
    low = traj.mach < 9.0 - 1e-9
    assert low.any() and (~low).any()
    np.testing.assert_allclose(traj.acceleration[low], traj.max_acceleration[low], rtol=1e-12)
    np.testing.assert_array_equal(traj.acceleration[~low], 3.0)
    assert f"at {low.sum()} of 13 nodes" in traj.message
    assert_consistent(traj, model)


def test_fuel_converges_as_the_nodes_double():
    """(f) the change of fuel_used falls roughly fourfold per doubling (trapezoid, 2nd order)."""
    fuel = {n: ascent(HEAVY, "direct", nodes=n, starts=2).fuel_used for n in (5, 9, 17)}
    fuel[33] = ascent(HEAVY, "sequential", nodes=33).fuel_used
    changes = np.abs(np.diff([fuel[n] for n in (5, 9, 17, 33)]))
    assert np.all(changes[1:] < 0.5 * changes[:-1])
    assert changes[-1] / fuel[33] < 1e-4


@settings(max_examples=25, deadline=None)
@given(c0=st.floats(0.5, 8.0), c1=st.floats(0.0, 2.0), c2=st.floats(0.05, 1.0),
       top=st.floats(1.0, 8.0), slope=st.floats(-0.2, 0.4), a=st.floats(0.3, 8.0))
def test_optimum_never_burns_more_than_a_constant_schedule(c0, c1, c2, top, slope, a):
    """(g) within the envelope no constant-a schedule beats the optimum; fuel >= 0; Eq. (18)."""
    assume(top + 6.0 * slope >= 0.3)  # the vehicle trims at >= a_min = 0.1 up to Mach 13
    model = QuadraticModel(c0=c0, c1=c1, c2=c2, top=top, envelope_slope=slope,
                           fuel_capacity=1e6)
    best = ascent(model, "sequential", nodes=7)
    constant = ascent(model, "constant", nodes=7, acceleration=a)
    assert 0.0 <= best.fuel_used <= constant.fuel_used * (1 + 1e-12)
    assert best.total_time == pytest.approx(
        np.sum(2.0 * np.diff(best.speed) / (best.acceleration[1:] + best.acceleration[:-1])),
        rel=1e-12)
    assert np.all(np.diff(best.time) > 0.0) and np.all(np.diff(best.cumulative_fuel) >= 0.0)


@settings(max_examples=8, deadline=None)
@given(k=st.floats(0.0, 1.0), light=st.floats(0.0, 2.0), a=st.floats(2.0, 5.0))  # fuel suffices
def test_direct_optimum_with_mass_never_burns_more_than_a_constant_schedule(k, light, a):
    """(g) the mass-dependent direct optimum is no worse than a feasible constant schedule."""
    model = dataclasses.replace(HEAVY, mass_sensitivity=k, lightening=light)
    best = ascent(model, "direct", nodes=6, starts=2)
    assert best.fuel_used <= ascent(model, "constant", nodes=6, acceleration=a).fuel_used + 1e-6
    assert best.fuel_used <= ascent(model, "max_acceleration", nodes=6).fuel_used + 1e-6


def test_nodes_are_evenly_spaced_in_speed_or_mach_on_the_constant_q_path():
    from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76

    by_speed = ascent(QuadraticModel(), "sequential", nodes=9)
    np.testing.assert_allclose(np.diff(by_speed.speed), np.diff(by_speed.speed)[0], rtol=1e-10)
    by_mach = ascent(QuadraticModel(), "sequential", nodes=9, spacing="mach")
    np.testing.assert_allclose(by_mach.mach, np.linspace(7.0, 13.0, 9), rtol=1e-14)
    for traj in (by_speed, by_mach):
        assert traj.mach[0] == 7.0 and traj.mach[-1] == 13.0
        np.testing.assert_allclose(traj.altitude, altitude_for_dynamic_pressure(Q, traj.mach))
        np.testing.assert_allclose(traj.speed, traj.mach * us76(traj.altitude).speed_of_sound)
        np.testing.assert_array_equal(traj.dynamic_pressure, Q)


def test_flight_path_angle_satisfies_eq_10_on_the_constant_q_path():
    """Eq. (11) gives the same gamma as a dh/dV = V sin gamma (Eq. 10) along h(V)."""
    traj = ascent(QuadraticModel(), "constant", nodes=401, acceleration=3.0)
    slope = np.gradient(traj.altitude, traj.speed)
    inner = slice(5, -5)
    lhs, rhs = (3.0 * slope)[inner], (traj.speed * np.sin(traj.flight_path_angle))[inner]
    np.testing.assert_allclose(lhs, rhs, rtol=1e-2)  # the kink of T(h) at 32 km: one node
    assert np.median(np.abs(lhs / rhs - 1.0)) < 1e-5
    assert np.all(traj.flight_path_angle > 0.0) and np.all(traj.flight_path_angle < 0.01)


def test_to_dataset_carries_the_nodes_with_units():
    traj = ascent(HEAVY, "max_acceleration", nodes=7)
    ds = traj.to_dataset()
    assert ds.sizes["node"] == 7
    np.testing.assert_array_equal(ds["acceleration"].values, traj.acceleration)
    assert ds["speed"].attrs["units"] == "m/s" and ds["fuel_mass_flow"].attrs["units"] == "kg/s"
    assert ds["flight_path_angle"].attrs["units"] == "rad"
    assert ds.attrs["fuel_used"] == traj.fuel_used and ds.attrs["method"] == "max_acceleration"
    with pytest.raises(dataclasses.FrozenInstanceError):
        traj.fuel_used = 0.0


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"mach_start": 3.0}, "mach_start"),
    ({"mach_end": 15.0}, "mach_end"),
    ({"mach_start": 9.0, "mach_end": 8.0}, "mach_end"),
    ({"dynamic_pressure": 120e3}, "dynamic_pressure"),
    ({"dynamic_pressure": "high"}, "dynamic_pressure"),
    ({"dynamic_pressure": "free", "method": "sequential"}, "method"),
    ({"dynamic_pressure": "free", "dynamic_pressure_bounds": (40e3, 100e3)},
     "dynamic_pressure_bounds"),
    ({"dynamic_pressure": "free", "dynamic_pressure_bounds": (90e3, 60e3)},
     "dynamic_pressure_bounds"),
    ({"dynamic_pressure": "free", "dynamic_pressure_bounds": (60e3, 90e3),
      "dynamic_pressure_start": 100e3}, "dynamic_pressure_start"),
    ({"dynamic_pressure": "free", "dynamic_pressure_end": 0.0}, "dynamic_pressure_end"),
    ({"dynamic_pressure": "free", "max_flight_path_angle": 0.0}, "max_flight_path_angle"),
    ({"fuel_fraction_start": 0.0}, "fuel_fraction_start"),
    ({"fuel_fraction_start": 1.2}, "fuel_fraction_start"),
    ({"nodes": 1}, "nodes"),
    ({"nodes": 2.5}, "nodes"),
    ({"method": "fastest"}, "method"),
    ({"method": "constant"}, "acceleration"),
    ({"method": "constant", "acceleration": -1.0}, "acceleration"),
    ({"acceleration": 2.0}, "acceleration"),
    ({"starts": 0}, "starts"),
    ({"levels": 1}, "levels"),
    ({"min_acceleration": 0.0}, "min_acceleration"),
    ({"spacing": "time"}, "spacing"),
    ({"model": object()}, "model"),
])
def test_input_errors_name_the_field(kwargs, field):
    """(h) each bad argument raises InputError naming the field, its value and the range."""
    args = {"model": QuadraticModel(), "mach_start": 7.0, "mach_end": 13.0,
            "dynamic_pressure": Q} | kwargs
    with pytest.raises(InputError) as caught:
        optimize_ascent(**args)
    assert caught.value.name == field
    assert str(caught.value).startswith(f"{field} = ")


def test_a_vehicle_that_cannot_trim_is_refused_naming_the_condition():
    with pytest.raises(InputError, match=r"dynamic_pressure = 100000 .*mach = 7"):
        ascent(QuadraticModel(top=0.05), "max_acceleration")


#: Fuel flow rising with q at Mach 7 and falling with q at Mach 13 (a ram-to-scram-like trade):
#: the free-altitude optimum flies high early and low late (paper Fig. 19, trajectory A).
CROSSING = QuadraticModel(mach_slope=0.1, mass_sensitivity=0.3, top=5.0, lightening=0.5,
                          pressure_slope=0.4, pressure_mach_slope=-0.15)


#: Both solvers of the direct method.
SOLVERS = ("slsqp", "ipopt")


def free(model, nodes=9, **kw):
    return optimize_ascent(model, 7.0, 13.0, "free", 1.0, "direct", nodes=nodes, starts=3, **kw)


@pytest.mark.parametrize("gravity", [False, True])
def test_free_altitude_gradient_is_the_derivative_of_the_fuel(gravity):
    """With gravity node i's flow also moves with q_i−1 and q_i+1 (through κ_i)."""
    from hyperascent.trajectory._optimize_free import (
        _factor_jacobian,
        _q_slopes,
        _sensitivity,
        free_path,
    )
    from hyperascent.trajectory._optimize_problem import Problem

    mach, a = np.linspace(7, 13, 7), np.linspace(2, 4, 7)
    q = np.array([60e3, 72e3, 66e3, 80e3, 75e3, 88e3, 90e3])  # up and down: κ away from 1

    def problem_at(q):
        return Problem(CROSSING, free_path(mach, q, gravity), 1.0, 0.1, climb_gravity=gravity)

    def burnt(a, q):
        return problem_at(q).fuel_profile(a).burnt

    problem = problem_at(q)
    speed_slope, _, up, down = _q_slopes(mach, q)
    factor = _factor_jacobian(problem.path, up, down) if gravity else None
    sens = _sensitivity(problem, a, problem.fuel_profile(a), speed_slope, factor)
    by_a = np.array([(burnt(a + 1e-6 * e, q) - burnt(a - 1e-6 * e, q)) / 2e-6
                     for e in np.eye(7)]).T
    by_q = np.array([(burnt(a, q + e) - burnt(a, q - e)) / 2.0 for e in np.eye(7)]).T
    np.testing.assert_allclose(sens[:, :7], by_a, atol=1e-5)
    np.testing.assert_allclose(sens[:, 7:], by_q, atol=1e-8)
    assert np.abs(by_q).max() > 1e-3


def test_the_segment_climb_rows_and_their_jacobian():
    """|γ| is bounded at both ends of every segment; the rows' Jacobian in (a, q) equals central
    differences, and the rows imply the bound on numpy.gradient's node slope."""
    from hyperascent.trajectory._free_climb import climb_jacobian, climb_rows
    from hyperascent.trajectory._optimize_free import _q_slopes, free_path

    mach, a = np.linspace(7, 13, 7), np.linspace(2, 4, 7)
    q = np.array([60e3, 72e3, 66e3, 80e3, 75e3, 88e3, 90e3])
    sine = np.sin(np.radians(4.0))

    def rows(a, q):
        p = free_path(mach, q)
        return np.concatenate(climb_rows(p.speed, p.altitude, a, sine))

    speed_slope, height_slope, _, _ = _q_slopes(mach, q)
    exact = np.vstack(climb_jacobian(free_path(mach, q), a, speed_slope, height_slope, sine))
    by_a = np.array([(rows(a + 1e-6 * e, q) - rows(a - 1e-6 * e, q)) / 2e-6
                     for e in np.eye(7)]).T
    by_q = np.array([(rows(a, q + e) - rows(a, q - e)) / 2.0 for e in np.eye(7)]).T
    np.testing.assert_allclose(exact[:, :7], by_a, atol=1e-6 * np.abs(by_a).max())
    np.testing.assert_allclose(exact[:, 7:], by_q, atol=1e-6 * np.abs(by_q).max())
    # where every segment row holds, the node slope's does too
    p = free_path(mach, np.full(7, 80e3))
    assert np.all(rows(a, np.full(7, 80e3)) >= 0.0)
    assert np.all(np.abs(a * np.gradient(p.altitude, p.speed)) <= p.speed * sine)


@pytest.mark.parametrize("solver", SOLVERS)
def test_free_altitude_stays_at_the_best_bound_when_q_only_helps(solver):
    """Flow falling with q everywhere, ends at 100 kPa: the constant-q optimum at 100 kPa.

    (With open ends the first node may go higher: at fixed Mach a warmer, higher start is a
    faster one, and the speed range of Eq. 14 shrinks.)
    """
    model = dataclasses.replace(HEAVY, pressure_slope=-0.3)
    traj = free(model, dynamic_pressure_start=100e3, dynamic_pressure_end=100e3, solver=solver)
    np.testing.assert_allclose(traj.dynamic_pressure, 100e3, rtol=1e-9)
    fixed = optimize_ascent(model, 7.0, 13.0, 100e3, method="direct", nodes=9, starts=2,
                            spacing="mach")
    assert traj.fuel_used == pytest.approx(fixed.fuel_used, rel=1e-7)
    assert traj.converged


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("angle_deg", [4.0, 0.5])
def test_free_altitude_beats_every_constant_q_within_its_constraints(angle_deg, solver):
    """High early, low late; q within 50-100 kPa, |gamma| <= the bound (Eq. 10) at every node."""
    traj = free(CROSSING, max_flight_path_angle=np.radians(angle_deg), solver=solver)
    best_constant = min(optimize_ascent(CROSSING, 7.0, 13.0, q, method="direct", nodes=9,
                                        starts=2, spacing="mach").fuel_used
                        for q in (50e3, 75e3, 100e3))
    assert traj.fuel_used < best_constant - 10.0
    assert np.all((traj.dynamic_pressure >= 50e3 - 1e-6) & (traj.dynamic_pressure <= 100e3 + 1e-6))
    assert traj.dynamic_pressure[0] < 60e3 and traj.dynamic_pressure[-1] > 99e3
    sine = traj.acceleration * np.gradient(traj.altitude, traj.speed) / traj.speed
    np.testing.assert_allclose(np.sin(traj.flight_path_angle), sine, rtol=1e-12)
    assert np.all(np.abs(traj.flight_path_angle) <= np.radians(angle_deg) * (1 + 1e-6))
    assert_consistent_free(traj, CROSSING)


def assert_consistent_free(traj, model, gravity=True):
    """The path's flow is the model's at κ a, κ recomputed from the path's nodes."""
    from hyperascent.trajectory._optimize_free import free_path

    kappa = free_path(traj.mach, traj.dynamic_pressure, gravity).acceleration_factor
    kappa = 1.0 if kappa is None else kappa
    assert np.all(traj.acceleration <= traj.max_acceleration + 1e-9)
    assert np.all(kappa * traj.acceleration <= model.max_acceleration(
        traj.mach, traj.fuel_fraction, traj.dynamic_pressure) * (1 + 1e-9))
    np.testing.assert_allclose(traj.fuel_mass_flow, model.fuel_mass_flow(
        traj.mach, kappa * traj.acceleration, traj.fuel_fraction, traj.dynamic_pressure),
        rtol=1e-9)
    assert traj.fuel_used == pytest.approx(
        fuel_used(traj.speed, traj.acceleration, traj.fuel_mass_flow), rel=1e-12)
    assert np.all(np.diff(traj.speed) > 0.0)


@pytest.mark.parametrize("solver", SOLVERS)
def test_free_altitude_with_fixed_ends_costs_more_than_open_ends(solver):
    """Paper trajectory B: q fixed at 100 kPa at both ends; no cheaper than open ends (A)."""
    open_ends = free(CROSSING, solver=solver)
    fixed = free(CROSSING, dynamic_pressure_start=100e3, dynamic_pressure_end=100e3,
                 solver=solver)
    assert fixed.dynamic_pressure[0] == 100e3 and fixed.dynamic_pressure[-1] == 100e3
    assert fixed.fuel_used > open_ends.fuel_used
    assert fixed.dynamic_pressure[2] < 60e3  # it still climbs to low q early
    assert np.all(np.abs(fixed.flight_path_angle) <= np.radians(4.0) * (1 + 1e-6))
    assert_consistent_free(fixed, CROSSING)


@pytest.mark.parametrize("method", ["direct", "sequential", "dynamic_programming"])
def test_a_model_that_refuses_queries_outside_its_cover_is_never_asked_one(method):
    """Like the fitted Surrogate: SLSQP's box and the scans stay within the covered a and q."""
    model = CoveredModel(mach_slope=0.3, mass_sensitivity=0.8, top=4.5, envelope_slope=0.2,
                         lightening=1.5, fuel_fraction_range=(0.5, 1.0))
    traj = ascent(model, method, nodes=9, starts=3)
    assert traj.fuel_fraction[-1] > 0.5
    assert ascent(dataclasses.replace(model, acceleration_range=(0.8, 5.5)), method, nodes=9,
                  starts=2).acceleration.min() >= 0.8  # default a_min: the lowest covered a
    assert np.all(traj.acceleration <= 5.5)
    assert traj.acceleration[-1] == pytest.approx(5.5)  # envelope capped at the cover


@pytest.mark.parametrize("solver", SOLVERS)
def test_free_altitude_on_a_model_that_refuses_queries_outside_its_cover(solver):
    model = CoveredModel(mach_slope=0.1, mass_sensitivity=0.3, top=5.0, lightening=0.5,
                         pressure_slope=0.4, pressure_mach_slope=-0.15,
                         fuel_fraction_range=(0.6, 1.0))
    traj = free(model, nodes=7, solver=solver)
    assert traj.converged and traj.dynamic_pressure.min() == pytest.approx(50e3)


@dataclasses.dataclass(frozen=True)
class _HeavyLateModel(QuadraticModel):
    """No trim above Mach 9 with more than 40 % fuel on board (NaN envelope there), as a
    real map's holes: the ascent is still flyable, because the fuel is burnt by then."""

    def max_acceleration(self, mach, fuel_fraction, dynamic_pressure):
        top = super().max_acceleration(mach, fuel_fraction, dynamic_pressure)
        m, f = np.broadcast_arrays(np.asarray(mach, float), np.asarray(fuel_fraction, float))
        return np.where((m > 9.0) & (f > 0.4), np.nan, top)


@pytest.mark.parametrize("method", ["direct", "sequential", "max_acceleration"])
def test_holes_in_the_envelope_at_the_starting_fuel_are_no_obstacle(method):
    """Found on the 1001-point map: Mach 7 -> 11 with 30 % tanks raised 'acceleration = nan'."""
    model = _HeavyLateModel(top=3.0, fuel_capacity=10000.0)
    traj = optimize_ascent(model, 7.0, 10.0, 100e3, 0.45, method, nodes=11)
    assert np.all(np.isfinite(traj.acceleration))
    late = traj.mach > 9.0
    assert np.all(traj.fuel_fraction[late] <= 0.4)  # the fuel on board there is trimmable


@dataclasses.dataclass(frozen=True)
class _NoLowQModel(QuadraticModel):
    """No trim below 70 kPa (NaN envelope there), as MAX-1A's map at 50 kPa with heavy tanks;
    fuel flow falling with q, so the optimum would like to fly low."""

    def max_acceleration(self, mach, fuel_fraction, dynamic_pressure):
        top = super().max_acceleration(mach, fuel_fraction, dynamic_pressure)
        q = np.broadcast_to(np.asarray(dynamic_pressure, float), np.shape(top))
        return np.where(q < 70e3, np.nan, top)


@pytest.mark.parametrize("solver", SOLVERS)
def test_free_altitude_keeps_to_the_dynamic_pressures_where_the_vehicle_trims(solver):
    model = _NoLowQModel(top=3.0, pressure_slope=0.3)  # fuel flow lower at lower q
    traj = optimize_ascent(model, 7.0, 9.0, "free", 0.5, "direct", nodes=9, starts=3,
                           solver=solver)
    assert np.all(traj.dynamic_pressure >= 70e3 * (1 - 1e-9))
    assert np.all(np.isfinite(traj.acceleration))
    # the floor binds somewhere: the fuel flow falls with q, so the path wants to go low
    assert np.min(traj.dynamic_pressure) < 72e3


def test_free_altitude_with_no_trimmable_q_names_the_bounds():
    model = _NoLowQModel(top=3.0)
    with pytest.raises(InputError, match="dynamic_pressure_bounds"):
        optimize_ascent(model, 7.0, 9.0, "free", 0.5, "direct", nodes=5,
                        dynamic_pressure_bounds=(50e3, 65e3))


@pytest.mark.parametrize("model", [HEAVY, _HeavyLateModel(top=3.0, fuel_capacity=10000.0)],
                         ids=["heavy", "holes at the starting fuel"])
def test_all_node_sweeps_equal_the_node_by_node_march(model):
    """Sequential, envelope, constant and projection rules: the sweeps (or their fallback to
    the march, where the envelope has holes at the starting fuel) give the march's schedule."""
    from hyperascent.trajectory._optimize_rules import best_ratio, sequential_schedule

    f0 = 0.45 if isinstance(model, _HeavyLateModel) else 1.0
    problem = checked_problem(model, 7.0, 10.0, Q, f0, 17, None, "speed")
    marched = problem.march(lambda i, f: best_ratio(problem, i, f))
    np.testing.assert_allclose(sequential_schedule(problem), marched, atol=1e-6)
    target = np.linspace(0.3, 6.0, 17)
    for wanted, low in ((np.inf, -np.inf), (2.0, -np.inf), (target, 0.1)):
        each = np.broadcast_to(wanted, 17)
        rule = problem.march(lambda i, f, w=each, low=low: max(
            low, min(float(w[i]), problem.checked_envelope(i, f))))
        np.testing.assert_allclose(problem.follow_envelope(wanted, low), rule, rtol=1e-10)


def test_envelope_too_low_with_the_fuel_of_a_sweep_still_names_the_node():
    """The sweeps hand a node the vehicle cannot trim to the march, whose error names it."""
    model = QuadraticModel(top=0.05)
    problem = checked_problem(model, 7.0, 9.0, Q, 1.0, 5, None, "speed")
    with pytest.raises(InputError, match="min_acceleration"):
        problem.follow_envelope(np.inf)


@pytest.mark.parametrize("solver", SOLVERS)
def test_a_burn_down_to_the_lowest_covered_fraction_is_priced(solver):
    """The fuel sweeps start with the starting fuel at every node, which overestimates the
    burn of a vehicle whose flow falls as it lightens: their first iterates pass the model's
    lowest fraction where the profile itself stays above it (session 30: MAX-1A's candidate
    from Mach 7 to 13 from full tanks, where every direct start was refused)."""
    model = CoveredModel(mass_sensitivity=5.0, top=4.5, lightening=1.5, fuel_capacity=26000.0,
                         fuel_fraction_range=(0.5, 1.0))
    problem = checked_problem(model, 7.0, 10.0, Q, 1.0, 11, None, "speed")
    a = np.full(11, 2.0)
    profile = problem.fuel_profile(a)
    assert 0.5 < profile.fraction[-1] < 0.51
    rate = profile.flow / a  # a fixed point of Eq. (15)'s trapezoid at its own fuel
    np.testing.assert_allclose(profile.burnt[1:],
                               np.cumsum(0.5 * (rate[1:] + rate[:-1]) * problem.steps),
                               rtol=1e-6)
    direct = optimize_ascent(model, 7.0, 10.0, Q, 1.0, "direct", nodes=11, starts=3,
                             solver=solver)
    sequential = optimize_ascent(model, 7.0, 10.0, Q, 1.0, "sequential", nodes=11)
    assert direct.converged
    assert direct.fuel_used <= sequential.fuel_used * (1.0 + 1e-9)
    assert direct.fuel_fraction[-1] > 0.5
    # a profile that does end below the cover is still refused, naming the fraction
    with pytest.raises(InputError, match="fuel_fraction"):
        problem.fuel_profile(np.full(11, 1.0))
