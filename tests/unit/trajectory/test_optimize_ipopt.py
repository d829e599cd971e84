"""The Ipopt (CasADi) path of the direct method against closed forms and the SLSQP path."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from _models import CoveredModel, QuadraticModel
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.trajectory._optimize_inputs import checked_problem
from hyperascent.trajectory._optimize_ipopt import _NodeFunctions, ipopt_schedule
from hyperascent.trajectory.fuel import fuel_used
from hyperascent.trajectory.optimize import optimize_ascent

pytest.importorskip("casadi")

Q = 100e3
#: As test_optimize.HEAVY: flow growing with the fuel on board, envelope crossing a*.
HEAVY = QuadraticModel(mach_slope=0.3, mass_sensitivity=0.8, top=4.5, envelope_slope=-0.1,
                       lightening=1.5)


def ascent(model, nodes=11, solver="ipopt", **kw):
    return optimize_ascent(model, 7.0, 13.0, Q, 1.0, "direct", nodes=nodes, solver=solver, **kw)


def test_mass_independent_optimum_is_eq_19_at_every_node():
    """mdot = c0(M) + c1 a + c2 a^2 under a generous envelope: a* = sqrt(c0(M)/c2)."""
    model = QuadraticModel(mach_slope=0.1)
    traj = ascent(model)
    optimum = model.optimum(traj.mach)
    np.testing.assert_allclose(traj.acceleration, optimum, atol=2e-6)
    exact = fuel_used(traj.speed, optimum, model.fuel_mass_flow(traj.mach, optimum, 1.0, Q))
    assert traj.fuel_used == pytest.approx(exact, rel=1e-12)
    assert traj.converged and "Ipopt" in traj.message


def test_binding_envelope_holds_the_optimum_on_it():
    """Envelope 3 + 0.3 (M - 7) below a* = 4 up to Mach 10.3: a = min(a*, envelope)."""
    model = QuadraticModel(top=3.0, envelope_slope=0.3)
    traj = ascent(model, nodes=13)
    np.testing.assert_allclose(traj.acceleration, np.minimum(4.0, traj.max_acceleration),
                               atol=1e-5)
    assert np.sum(traj.max_acceleration < 4.0) >= 3


@pytest.mark.parametrize("hessian", ["exact", "limited-memory"])
def test_mass_dependent_optimum_equals_the_slsqp_one(hessian):
    """Both solvers, two Hessians: one optimum (fuel to 1e-8, schedule to 1e-4 m/s^2)."""
    problem = checked_problem(HEAVY, 7.0, 13.0, Q, 1.0, 21, None, "speed")
    slsqp = ascent(HEAVY, nodes=21, solver="slsqp", starts=3)
    a, converged, message = ipopt_schedule(problem, [slsqp.acceleration * 0.7], hessian=hessian)
    assert converged and hessian in message
    assert float(problem.fuel_profile(a).burnt[-1]) == pytest.approx(slsqp.fuel_used, rel=1e-8)
    np.testing.assert_allclose(a, slsqp.acceleration, atol=1e-4)
    assert np.all(a <= problem.envelope(np.arange(21), problem.fraction(
        problem.fuel_profile(a).burnt)) + 1e-9)


def test_second_derivatives_are_the_model_s():
    """The 2 x 2 Hessian blocks per node: ∂²mdot/∂a² = 2 c2 (1 + k f), ∂²/∂a∂f = k (c1 + 2 c2 a),
    ∂²/∂f² = 0; the envelope's curvature in f is 0 for an envelope linear in f."""
    model = dataclasses.replace(HEAVY, c1=0.7)
    problem = checked_problem(model, 7.0, 13.0, Q, 1.0, 7, None, "speed")
    functions = _NodeFunctions(problem)
    a, f = np.linspace(0.5, 4.0, 7), np.linspace(0.95, 0.3, 7)
    aa, af, fa, ff = functions.flow_second(a, f)
    k, c1, c2 = model.mass_sensitivity, model.c1, model.c2
    np.testing.assert_allclose(aa, 2.0 * c2 * (1.0 + k * f), rtol=1e-7)
    np.testing.assert_allclose(af, k * (c1 + 2.0 * c2 * a), rtol=1e-7)
    np.testing.assert_allclose(fa, af, rtol=1e-7)
    np.testing.assert_allclose(ff, 0.0, atol=1e-6)
    slope = functions.envelope_partials(a, f)[1]
    np.testing.assert_allclose(slope, -model.lightening, rtol=1e-7)
    np.testing.assert_allclose(functions.envelope_second(a, f)[3], 0.0, atol=1e-3)


def test_a_model_that_refuses_queries_outside_its_cover_is_never_asked_one():
    """Like the fitted Surrogate: the bounds and the difference steps stay inside the cover."""
    model = CoveredModel(mach_slope=0.3, mass_sensitivity=0.8, top=4.5, envelope_slope=0.2,
                         lightening=1.5, fuel_fraction_range=(0.5, 1.0),
                         acceleration_range=(0.8, 5.5))
    traj = ascent(model, nodes=9, starts=3)
    assert traj.converged
    assert traj.acceleration.min() >= 0.8 and traj.acceleration.max() <= 5.5
    assert traj.fuel_fraction[-1] > 0.5
    slsqp = ascent(model, nodes=9, starts=3, solver="slsqp")
    assert traj.fuel_used == pytest.approx(slsqp.fuel_used, rel=1e-7)


@settings(max_examples=12, deadline=None)
@given(k=st.floats(0.0, 1.5), light=st.floats(0.0, 2.0), a=st.floats(0.5, 6.0))
def test_ipopt_optimum_never_burns_more_than_a_constant_schedule(k, light, a):
    """No constant a within the envelope beats the optimum (tanks large enough for every a)."""
    model = QuadraticModel(mach_slope=0.2, mass_sensitivity=k, top=3.5, lightening=light,
                           fuel_capacity=1e5)
    best = ascent(model, nodes=9, starts=2)
    constant = optimize_ascent(model, 7.0, 13.0, Q, 1.0, "constant", nodes=9, acceleration=a)
    assert best.fuel_used <= constant.fuel_used * (1 + 1e-9)
    assert np.all(best.acceleration <= best.max_acceleration + 1e-9)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"solver": "newton"}, "solver"),
    ({"solver": "ipopt", "method": "sequential"}, "solver"),
    ({"solver": "ipopt", "method": "dynamic_programming", "dynamic_pressure": "free"},
     "solver"),
])
def test_bad_solver_names_the_field(kwargs, match):
    args = {"method": "direct", "dynamic_pressure": Q} | kwargs
    with pytest.raises(InputError, match=match):
        optimize_ascent(QuadraticModel(), 7.0, 9.0, args.pop("dynamic_pressure"), 1.0,
                        args.pop("method"), nodes=5, **args)


def test_bad_hessian_names_the_field():
    problem = checked_problem(QuadraticModel(), 7.0, 9.0, Q, 1.0, 5, None, "speed")
    with pytest.raises(InputError, match="hessian"):
        ipopt_schedule(problem, [np.ones(5)], hessian="bfgs")
