"""Broyden's method with a finite-difference start, bounds and damping (trim solver)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.flight._broyden import broyden_solve


def _solve(fun, x0, n, **kw):
    base = {"tolerance": np.full(n, 1e-10), "step": np.full(n, 1e-7),
            "lower": np.full(n, -10.0), "upper": np.full(n, 10.0)}
    return broyden_solve(fun, x0, **{**base, **kw})


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_linear_system_in_one_newton_step(seed):
    """For a linear residual the forward-difference Jacobian is exact: 1 + n + 1 calls."""
    rng = np.random.default_rng(seed)
    n = 6
    a = rng.normal(size=(n, n)) + 4.0 * np.eye(n)
    x_true = rng.uniform(-1.0, 1.0, n)
    out = _solve(lambda x: a @ (x - x_true), np.zeros(n), n)
    assert out.converged
    assert out.x == pytest.approx(x_true, abs=1e-8)
    assert out.evaluations <= 1 + n + 2


def test_broyden_tridiagonal_function():
    """Moré, Garbow & Hillstrom (ACM TOMS 7, 1981), problem 30: root-finding benchmark."""
    n = 6

    def fun(x):
        xp = np.concatenate([[0.0], x, [0.0]])
        return (3.0 - 2.0 * xp[1:-1]) * xp[1:-1] - xp[:-2] - 2.0 * xp[2:] + 1.0

    out = _solve(fun, -np.ones(n), n, max_evaluations=80)
    assert out.converged, out.reason
    assert np.max(np.abs(fun(out.x))) < 1e-10
    assert out.evaluations < 40  # superlinear: far fewer than a finite-difference Newton


def test_bound_stops_with_the_unknown_flagged():
    """x^2 = 4 with x <= 1: the solver ends on the bound and says it stalled."""
    out = broyden_solve(lambda x: x**2 - 4.0, [0.5], tolerance=[1e-9], step=[1e-6],
                        lower=[0.0], upper=[1.0], max_evaluations=30)
    assert not out.converged
    assert out.at_bound.tolist() == [True]
    assert out.x[0] == 1.0


def test_infeasible_region_is_backed_out_of():
    """A residual that is NaN beyond x > 2 (an unstarted engine, say) halves the step."""
    def fun(x):
        return np.where(x > 2.0, np.nan, np.exp(x) - 5.0)  # root ln 5 = 1.609

    out = broyden_solve(fun, [0.0], tolerance=[1e-10], step=[1e-7], lower=[-5.0],
                        upper=[5.0], max_evaluations=60)
    assert out.converged
    assert out.x[0] == pytest.approx(np.log(5.0), abs=1e-9)


def test_nan_at_start_says_so():
    out = broyden_solve(lambda x: np.full(2, np.nan), [0.0, 0.0], tolerance=[1, 1],
                        step=[1e-3, 1e-3], lower=[-1, -1], upper=[1, 1])
    assert not out.converged and "starting point" in out.reason
    assert out.evaluations == 1


def test_projected_step_holds_a_bound_and_solves_the_rest():
    """x0 + x1 = 3, x0 - x1 = 1 (root (2, 1)) with x0 <= 1.5: x0 stays on 1.5, the Newton
    target says 2, and x1 solves the remaining least-squares problem."""
    out = broyden_solve(lambda x: np.array([x[0] + x[1] - 3.0, x[0] - x[1] - 1.0]),
                        [0.0, 0.0], tolerance=[1e-9, 1e-9], step=[1e-6, 1e-6],
                        lower=[-5.0, -5.0], upper=[1.5, 5.0], max_evaluations=40)
    assert not out.converged
    assert out.x[0] == 1.5
    assert out.x[1] == pytest.approx(1.0, abs=1e-6)  # least squares of (1.5 + x1 - 3, 0.5 - x1)
    assert out.wanted[0] == pytest.approx(2.0, abs=1e-6)


def test_stall_at_a_maximum_returns_its_jacobian():
    """r = -(1 + (x - 1)^2) has no root; the solver stalls near the top, where dr/dx ~ 0.

    This is the shape of an acceleration shortfall against equivalence ratio when
    the engine's thrust curve tops out: the Jacobian it returns says so.
    """
    out = broyden_solve(lambda x: -(1.0 + (x - 1.0) ** 2), [0.0], tolerance=[1e-6],
                        step=[1e-6], lower=[-5.0], upper=[5.0], max_evaluations=80)
    assert not out.converged
    assert out.reason.startswith("stalled")
    assert out.jacobian is not None
    slope = out.jacobian[0, 0] * 1e-6  # back to d r / d x
    assert abs(slope) < 2.0 * abs(out.x[0] - 1.0) + 1e-3  # dr/dx = -2 (x - 1)


def test_converged_solve_carries_no_jacobian():
    out = _solve(lambda x: x - 3.0, [0.0], 1)
    assert out.converged and out.jacobian is None


def test_step_across_a_kink_is_accepted_on_the_sum_of_squares():
    """A residual whose slope changes just past the start (a wave meeting a trailing edge).

    r = (2.9 (e - 1), 2 d + g(e) + 3), g' = -5 up to e = 1e-5 and -1 beyond: the
    finite-difference Jacobian sees -5, so along the Newton step the largest residual
    (the second) grows for every step length, while the sum of squares falls. A line
    search on the largest residual refuses every step and stalls at the start; the
    Armijo search on ||r||^2 / 2 takes the step, and Broyden's update learns the slope.
    """
    kink = 1e-5

    def fun(x):
        e, d = x
        g = -5.0 * min(e, kink) - 1.0 * max(e - kink, 0.0)
        return np.array([2.9 * (e - 1.0), 2.0 * d + g + 3.0])

    out = _solve(fun, [0.0, 0.0], 2, step=np.full(2, 1e-6), max_evaluations=60)
    assert out.converged, out.reason
    assert out.x == pytest.approx([1.0, -1.0 + 0.5 * 4.0 * kink], abs=1e-9)
