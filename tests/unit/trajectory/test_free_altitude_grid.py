"""Free altitude by dynamic programming over (q, a), the grid start of the direct method, and
the derivatives of the Ipopt form of the free-altitude problem."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from _models import CoveredModel, QuadraticModel
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.trajectory import optimize as optimize_module
from hyperascent.trajectory._optimize_inputs import checked_free
from hyperascent.trajectory.fuel import fuel_used
from hyperascent.trajectory.optimize import optimize_ascent

#: Fuel flow rising with q at Mach 7 and falling with q at Mach 13 (as test_optimize's).
CROSSING = QuadraticModel(mach_slope=0.1, mass_sensitivity=0.3, top=5.0, lightening=0.5,
                          pressure_slope=0.4, pressure_mach_slope=-0.15)


def grid(model=CROSSING, nodes=9, levels=21, pressures=11, **kw):
    return optimize_ascent(model, 7.0, 13.0, "free", 1.0, "dynamic_programming", nodes=nodes,
                           levels=levels, dynamic_pressure_levels=pressures, **kw)


def direct(model=CROSSING, nodes=9, **kw):
    return optimize_ascent(model, 7.0, 13.0, "free", 1.0, "direct", nodes=nodes, starts=3, **kw)


@pytest.mark.parametrize("angle_deg", [4.0, 1.0])
def test_the_grid_schedule_is_feasible_for_the_direct_method(angle_deg):
    """|γ| is bounded on both segments at each node, so on np.gradient's slope too (Eq. 10)."""
    angle = np.radians(angle_deg)
    traj = grid(max_flight_path_angle=angle)
    q = np.asarray(traj.dynamic_pressure)
    assert np.all((q >= 50e3 - 1e-6) & (q <= 100e3 + 1e-6))
    levels = np.linspace(50e3, 100e3, 11)
    assert np.all(np.min(np.abs(q[:, None] - levels[None, :]), axis=1) < 1e-6)  # on the grid
    assert np.all(np.abs(traj.flight_path_angle) <= angle * (1 + 1e-9))
    assert np.all(traj.acceleration <= traj.max_acceleration * (1 + 1e-9))
    assert np.all(np.diff(traj.speed) > 0.0)
    assert traj.fuel_used == pytest.approx(
        fuel_used(traj.speed, traj.acceleration, traj.fuel_mass_flow), rel=1e-12)
    assert direct(max_flight_path_angle=angle).fuel_used <= traj.fuel_used * (1 + 1e-9)


@settings(max_examples=15, deadline=None)
@given(pressure=st.floats(-0.5, 0.5), pressure_mach=st.floats(-0.2, 0.2),
       angle_deg=st.floats(0.3, 6.0), nodes=st.integers(3, 8))
def test_every_grid_schedule_meets_the_direct_method_s_constraints(pressure, pressure_mach,
                                                                   angle_deg, nodes):
    """Whatever the model's q dependence and the |γ| bound: the segment bounds imply the
    np.gradient one (Eq. 10), so the grid's schedule is feasible for the direct method."""
    model = dataclasses.replace(CROSSING, pressure_slope=pressure,
                                pressure_mach_slope=pressure_mach)
    angle = np.radians(angle_deg)
    traj = grid(model, nodes=nodes, levels=6, pressures=6, max_flight_path_angle=angle)
    assert np.all(np.abs(traj.flight_path_angle) <= angle * (1 + 1e-9))
    assert np.all(traj.acceleration <= traj.max_acceleration * (1 + 1e-9))
    assert np.all(np.diff(traj.speed) > 0.0)
    q = np.asarray(traj.dynamic_pressure)
    assert np.all((q >= 50e3 - 1e-6) & (q <= 100e3 + 1e-6))


def test_nested_finer_grids_never_burn_more_and_close_on_the_direct_optimum():
    """Each grid holds the coarser one's schedules (q steps 10, 5, 2.5 kPa; a levels nested),
    and the fuel per state is exact (a label, not a grid), so the optimum cannot rise; the
    direct method, continuous in a and q, lies below all of them."""
    fuels = [grid(levels=k, pressures=j).fuel_used for k, j in ((11, 6), (21, 11), (41, 21))]
    best = direct().fuel_used
    assert fuels[0] >= fuels[1] * (1 - 1e-12) >= fuels[2] * (1 - 1e-12)
    assert fuels[2] >= best * (1 - 1e-9)
    assert fuels[2] - best < fuels[0] - best


def test_with_both_ends_fixed_where_q_only_helps_the_grid_is_the_constant_q_one():
    """Flow falling with q everywhere, ends at 100 kPa: the grid stays at the 100 kPa level
    and equals the constant-q dynamic programme on the same nodes and levels."""
    model = QuadraticModel(mach_slope=0.3, mass_sensitivity=0.8, top=4.5, envelope_slope=-0.1,
                           lightening=1.5, pressure_slope=-0.3)
    traj = grid(model, dynamic_pressure_start=100e3, dynamic_pressure_end=100e3)
    np.testing.assert_allclose(traj.dynamic_pressure, 100e3, rtol=1e-12)
    fixed = optimize_ascent(model, 7.0, 13.0, 100e3, 1.0, "dynamic_programming", nodes=9,
                            levels=21, spacing="mach")
    assert traj.fuel_used == pytest.approx(fixed.fuel_used, rel=1e-9)
    np.testing.assert_allclose(traj.acceleration, fixed.acceleration, rtol=1e-9)


def test_the_grid_reaches_an_interior_optimum_below_a_capped_envelope():
    """Mass-independent flow with a* = sqrt(c0 / c2) = 4 m/s^2 inside the envelope (4.5), which
    a cover of 0-5 m/s^2 caps as a surrogate's would: the grid's levels reach the envelope,
    so it holds a* to within a level spacing and its fuel to second order. (Without the climb's
    gravity: with it the optimum is κ a = a*, at an a that moves with the path's γ.)"""
    model = CoveredModel(top=4.5, acceleration_range=(0.0, 5.0))
    traj = grid(model, levels=41, climb_gravity=False)
    spacing = (4.5 - 0.1) / 40
    assert np.all(np.abs(traj.acceleration - 4.0) <= spacing)
    assert traj.fuel_used == pytest.approx(direct(model, climb_gravity=False).fuel_used,
                                           rel=1e-3)


def test_the_direct_method_keeps_its_grid_start_when_every_polish_burns_more(monkeypatch):
    """A local solver that leaves the grid optimum for a worse point (Ipopt at a kink of the
    coarse MAX-1B surrogate) does not cost fuel: the grid start is returned, not converged."""
    real = optimize_module.free_schedule

    def worse(base, q_low, q_high, angle, starts, *args):
        a, q = starts[-1]  # a random start: not an optimum
        return a, np.clip(q, q_low, q_high), True, "polished"

    monkeypatch.setattr(optimize_module, "free_schedule", worse)
    kept = direct()
    monkeypatch.setattr(optimize_module, "free_schedule", real)
    seed = grid(levels=11, pressures=11)
    assert not kept.converged and "kept that start" in kept.message
    assert kept.fuel_used == pytest.approx(seed.fuel_used, rel=1e-9)
    assert direct().fuel_used <= kept.fuel_used


def test_bad_dynamic_pressure_levels_name_the_field():
    with pytest.raises(InputError, match="dynamic_pressure_levels"):
        grid(pressures=1)


@pytest.mark.parametrize("gravity", [False, True])
def test_free_ipopt_derivatives_are_those_of_the_problem(gravity):
    """The Jacobian of the constraints and the Hessian of the Lagrangian that Ipopt is given
    equal central differences of the constraints and of the Lagrangian's gradient (with
    gravity: κ_i of q_i−1..q_i+1 in symbols, and the level slope's callback)."""
    ca = pytest.importorskip("casadi")
    from hyperascent.trajectory._optimize_free_ipopt import free_nlp

    model = dataclasses.replace(CROSSING, lightening=0.8)
    n = 7
    base, q_low, q_high, angle = checked_free(model, 7.0, 13.0, 1.0, n, None, (50e3, 100e3),
                                              None, None, np.radians(4.0))
    base = dataclasses.replace(base, climb_gravity=gravity)
    nlp, _bounds, _q_ref, _callbacks = free_nlp(base, q_low, q_high, angle, 1000.0)
    rng = np.random.default_rng(3)
    x0 = np.concatenate([rng.uniform(2.0, 4.0, n), rng.uniform(0.6, 0.9, n),
                         np.linspace(0.05, 1.0, n)])  # inside: f < 1 at every node
    multipliers = rng.normal(size=nlp["g"].shape[0])
    lagrangian = nlp["f"] + ca.dot(ca.DM(multipliers), nlp["g"])
    gradient = ca.Function("gradient", [nlp["x"]], [ca.gradient(lagrangian, nlp["x"])])
    hessian = ca.Function("hessian", [nlp["x"]], [ca.hessian(lagrangian, nlp["x"])[0]])
    constraints = ca.Function("g", [nlp["x"]], [nlp["g"], ca.jacobian(nlp["g"], nlp["x"])])

    def column(function, j, step):
        up, down = x0.copy(), x0.copy()
        up[j] += step
        down[j] -= step
        return (np.asarray(function(up)).ravel() - np.asarray(function(down)).ravel()) / (
            2 * step)

    jacobian = np.asarray(ca.DM(constraints(x0)[1]))
    by_g = np.column_stack([column(lambda x: constraints(x)[0], j, 1e-6) for j in range(3 * n)])
    np.testing.assert_allclose(jacobian, by_g, atol=1e-6 * np.abs(by_g).max())
    exact = np.asarray(ca.DM(hessian(x0)))
    by_gradient = np.column_stack([column(gradient, j, 1e-5) for j in range(3 * n)])
    np.testing.assert_allclose(exact, by_gradient, atol=1e-4 * np.abs(by_gradient).max())
    assert np.abs(exact[:n, n:2 * n]).max() > 0.0  # a and q are coupled through the flow
