"""EnvelopeMargin: the same fuel-flow model with its envelope lowered by a margin.

On the closed-form model with a binding envelope (Eq. 19's a* = 4 m/s² above a_max = 2)
every method rides the envelope, so with a margin Δa each rides a_max − Δa, and its fuel
is the closed form (c0/a + c1 + c2 a) ΔV at that constant a.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _models import QuadraticModel
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.trajectory import EnvelopeMargin, FuelFlowModel, optimize_ascent

BINDING = QuadraticModel(top=2.0)


@pytest.mark.parametrize(("method", "options"), [
    ("direct", {}), ("direct", {"solver": "ipopt"}), ("sequential", {}),
    ("dynamic_programming", {"levels": 41}), ("max_acceleration", {})])
def test_every_method_rides_the_envelope_less_the_margin(method, options):
    """a = a_max − Δa = 1.5 m/s² at every node, fuel (c0/a + c1 + c2 a) ΔV to 1e-9."""
    margin = 0.5
    kept = EnvelopeMargin(BINDING, margin)
    run = optimize_ascent(kept, 7.0, 9.0, 100e3, 0.5, method, nodes=11, **options)
    np.testing.assert_allclose(run.acceleration, BINDING.top - margin, rtol=0, atol=1e-7)
    a = BINDING.top - margin
    dv = run.speed[-1] - run.speed[0]
    assert run.fuel_used == pytest.approx((BINDING.c0 / a + BINDING.c1 + BINDING.c2 * a) * dv,
                                          rel=1e-7)
    full = optimize_ascent(BINDING, 7.0, 9.0, 100e3, 0.5, method, nodes=11, **options)
    np.testing.assert_allclose(full.acceleration, BINDING.top, rtol=0, atol=1e-7)
    assert run.fuel_used > full.fuel_used   # a constraint added costs fuel here


def test_no_margin_is_the_model_itself():
    """Δa = 0: the direct optimum of the wrapped model is the model's, to the last bit."""
    model = QuadraticModel(top=5.0, envelope_slope=-1.0)
    ours = optimize_ascent(EnvelopeMargin(model, 0.0), 7.0, 9.0, 100e3, 0.5, nodes=11)
    theirs = optimize_ascent(model, 7.0, 9.0, 100e3, 0.5, nodes=11)
    assert np.array_equal(ours.acceleration, theirs.acceleration)
    assert ours.fuel_used == theirs.fuel_used


def test_an_interior_optimum_is_left_alone():
    """Where the optimum lies below a_max − Δa (a* = 4 < 10 − 1) the margin changes nothing."""
    model = QuadraticModel()
    ours = optimize_ascent(EnvelopeMargin(model, 1.0), 7.0, 9.0, 100e3, 0.5, nodes=11)
    theirs = optimize_ascent(model, 7.0, 9.0, 100e3, 0.5, nodes=11)
    np.testing.assert_allclose(ours.acceleration, theirs.acceleration, rtol=1e-9)
    assert ours.fuel_used == pytest.approx(theirs.fuel_used, rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(mach=st.floats(4.0, 14.0), fraction=st.floats(0.0, 1.0), q=st.floats(50e3, 100e3),
       a=st.floats(-2.0, 12.0), margin=st.floats(0.0, 5.0))
def test_the_envelope_moves_down_by_the_margin_and_nothing_else(mach, fraction, q, a, margin):
    model = QuadraticModel(envelope_slope=0.3, lightening=1.5)
    kept = EnvelopeMargin(model, margin)
    top = model.max_acceleration(mach, fraction, q)
    assert kept.max_acceleration(mach, fraction, q) == pytest.approx(top - margin, abs=1e-12)
    assert bool(kept.feasible(mach, a, fraction, q)) == bool(a <= top - margin)
    assert kept.fuel_mass_flow(mach, a, fraction, q) == model.fuel_mass_flow(mach, a, fraction, q)
    for ours, theirs in zip(kept.fuel_mass_flow_gradient(mach, a, fraction, q),
                            model.fuel_mass_flow_gradient(mach, a, fraction, q), strict=True):
        assert ours == theirs
    assert kept.fuel_capacity == model.fuel_capacity
    assert kept.mach_range == model.mach_range


def test_a_surrogate_keeps_its_modes_and_ranges(max1b):
    """Every other attribute is the model's: the ranges, empty mass, modes, mode envelopes."""
    kept = EnvelopeMargin(max1b, 0.5)
    assert isinstance(kept, FuelFlowModel)
    assert kept.empty_mass == max1b.empty_mass
    assert kept.acceleration_range == max1b.acceleration_range
    assert kept.fuel_fraction_range == max1b.fuel_fraction_range
    assert kept.modes == max1b.modes
    for mode in max1b.modes:
        assert kept.max_acceleration(5.5, 0.5, 75e3, mode=mode) \
            == pytest.approx(max1b.max_acceleration(5.5, 0.5, 75e3, mode=mode) - 0.5)
    # the mode of a point is the vehicle's, not moved by the reserve
    assert kept.mode(5.5, 1.0, 0.5, 75e3) == max1b.mode(5.5, 1.0, 0.5, 75e3)


def test_own_turn_optimum_keeps_the_margin_on_its_own_turns(interior):
    """The force-only vehicle on its own turns: every node's equivalent point keeps Δa below
    the envelope, and the optimum burns no less than without the margin."""
    from hyperascent.trajectory import normal_balance

    margin = 1.0
    free = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=11, own_turn=True)
    kept = optimize_ascent(EnvelopeMargin(interior, margin), 7.0, 9.0, 100e3, 0.5, nodes=11,
                           own_turn=True)
    assert kept.own_turn and kept.converged
    assert kept.fuel_used >= free.fuel_used * (1.0 - 1e-9)
    balance = normal_balance(kept, interior)
    assert balance.covered.all()
    assert np.all(balance.envelope_margin >= margin - 1e-6)
    assert np.all(normal_balance(free, interior).envelope_margin >= -1e-6)


@pytest.mark.parametrize("margin", [-0.1, math.nan, math.inf, "half", None])
def test_a_bad_margin_is_named(margin):
    with pytest.raises(InputError, match="margin"):
        EnvelopeMargin(BINDING, margin)


def test_a_model_without_the_contract_is_named():
    with pytest.raises(InputError, match="model"):
        EnvelopeMargin(object(), 0.5)
