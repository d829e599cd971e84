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


def test_stall_held_at_a_bound_stops_after_one_refresh():
    """x^2 = 4 with x <= 1, and the maximum above: both end on their bound sooner.

    The refreshed Jacobian's Newton step asks past the bound and leaves r short with
    its sign: the solver stops there instead of iterating on.
    """
    for fun, x0 in ((lambda x: x**2 - 4.0, [0.5]), (lambda x: -(1.0 + (x - 1.0) ** 2), [0.0])):
        kw = {"tolerance": [1e-6], "step": [1e-6], "lower": [-5.0], "upper": [1.0],
              "max_evaluations": 80}
        new = broyden_solve(fun, x0, **kw)
        old = broyden_solve(fun, x0, stop_at_bound=False, **kw)
        assert not new.converged and new.reason.startswith("held at a bound")
        assert new.evaluations <= old.evaluations
        assert new.jacobian is not None


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.05, 0.9))
def test_a_root_inside_the_bounds_is_found_as_before(seed, margin):
    """A linear system's root within the box by ``margin``: the bound rule never fires."""
    rng = np.random.default_rng(seed)
    n = 4
    a = rng.normal(size=(n, n)) + 4.0 * np.eye(n)
    x_true = rng.uniform(-1.0 + margin, 1.0 - margin, n)
    kw = {"tolerance": np.full(n, 1e-10), "step": np.full(n, 1e-7),
          "lower": -np.ones(n), "upper": np.ones(n), "max_evaluations": 60}
    new = broyden_solve(lambda x: a @ (x - x_true) + 0.1 * (x - x_true) ** 3, np.zeros(n), **kw)
    old = broyden_solve(lambda x: a @ (x - x_true) + 0.1 * (x - x_true) ** 3, np.zeros(n),
                        stop_at_bound=False, **kw)
    assert new.converged == old.converged
    assert new.evaluations == old.evaluations
    if new.converged:
        assert new.x == pytest.approx(x_true, abs=1e-8)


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
                        step=[1e-6], lower=[-5.0], upper=[5.0], max_evaluations=80,
                        stop_at_bound=False)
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


def _edge_exp(edge: float, level: float = 5.0):
    """exp(x) − level, no solution (NaN) beyond x > edge: a thrust curve cut by choking."""
    return lambda x: np.where(x > edge, np.nan, np.exp(x) - level)


def _edge_solve(fun, stop_at_edge: bool, n: int = 1, x0=(0.0,), step: float = 0.05):
    return broyden_solve(fun, list(x0), tolerance=[1e-10] * n, step=[step] * n,
                         lower=[-5.0] * n, upper=[5.0] * n, max_evaluations=80,
                         stop_at_edge=stop_at_edge, stop_at_bound=stop_at_edge)


@pytest.mark.parametrize("edge", [1.2, 1.55])
def test_root_beyond_the_edge_stops_there_sooner(edge):
    """Root ln 5 = 1.609 past the edge: the rule stops within a difference step of it."""
    fun = _edge_exp(edge)
    new, old = _edge_solve(fun, True), _edge_solve(fun, False)
    assert not new.converged and not old.converged
    assert new.reason.startswith("at the model's edge")
    assert edge - 0.05 <= new.x[0] <= edge
    assert new.residual[0] < 0.0 and new.wanted[0] > edge  # short, and the target beyond
    assert new.evaluations < old.evaluations
    assert new.jacobian is not None


@settings(max_examples=40, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(0.1, 1.0))
def test_root_inside_the_edge_converges_as_before(root, margin):
    """exp(x) = e^root with the edge at least two difference steps past the root."""
    fun = _edge_exp(root + margin, float(np.exp(root)))
    new, old = _edge_solve(fun, True), _edge_solve(fun, False)
    assert old.converged, old.reason
    assert new.converged, new.reason
    assert new.x[0] == pytest.approx(root, abs=1e-9)
    assert new.evaluations == old.evaluations  # the rule never fired


@settings(max_examples=40, deadline=None)
@given(st.floats(1.0, 3.0), st.floats(0.1, 0.8))
def test_an_edge_stop_is_short_of_a_root_the_newton_step_puts_past_the_edge(root, gap):
    """Edge two or more difference steps before the root. Where the rule stops the solve,
    V̇'s analogue is still short (r < 0) and the Newton target lies past the edge; the
    bisection towards the edge costs at most n + 5 = 6 evaluations more than creeping."""
    edge = root - gap
    fun = _edge_exp(edge, float(np.exp(root)))
    new, old = _edge_solve(fun, True), _edge_solve(fun, False)
    assert new.evaluations <= old.evaluations + 6
    if new.reason.startswith("at the model's edge"):
        assert new.residual[0] < -1.0 and new.wanted[0] > edge


def test_edge_stop_needs_an_equation_that_cannot_reach_zero():
    """Two unknowns, no solution where x0 > 1. Residuals (x0 + x1 − 3, x0 − x1): root
    (1.5, 1.5) beyond the edge; the first equation keeps its sign towards the edge."""
    def fun(x):
        if x[0] > 1.0:
            return np.full(2, np.nan)
        return np.array([x[0] + x[1] - 3.0, x[0] - x[1]])

    new = _edge_solve(fun, True, n=2, x0=(0.0, 0.0))
    old = _edge_solve(fun, False, n=2, x0=(0.0, 0.0))
    assert not new.converged and not old.converged
    assert new.reason.startswith("at the model's edge"), new.reason
    assert new.x[0] == pytest.approx(1.0, abs=0.05)
    assert new.evaluations <= old.evaluations


@settings(max_examples=60, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(0.05, 3.5), st.floats(0.2, 2.0), st.floats(1e-4, 0.02))
def test_the_early_stops_only_ever_stop(root, edge, upper, step):
    """Random edge and upper bound around a root: with the rules on, the solver converges
    where it did, to the same root, and it does not stop a solve that converges.

    Evaluations are not compared: locating an edge it then does not stop at costs up to
    n + 5 of them per line search (1-D here, where the refresh it saves costs one; on the
    6-unknown trims of docs/maps.md the rules save a third to a half of a failing trim)."""
    fun = _edge_exp(edge, float(np.exp(root)))
    kw = {"tolerance": [1e-10], "step": [step], "lower": [-5.0], "upper": [upper],
          "max_evaluations": 80}
    new = broyden_solve(fun, [0.0], **kw)
    old = broyden_solve(fun, [0.0], stop_at_edge=False, stop_at_bound=False, **kw)
    assert new.converged == old.converged
    if new.converged:
        assert new.x[0] == pytest.approx(old.x[0], abs=1e-9)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_six_unknowns_past_an_edge_in_one_stop_sooner(seed):
    """A trim-like system: six unknowns, the root's third (an ER) past an edge where the
    model has no solution. The rules end it sooner than the Jacobian refreshes would (on
    seeds 0–199: all 200 stopped at the edge, 5081 evaluations against 6700)."""
    rng = np.random.default_rng(seed)
    n = 6
    a = rng.normal(size=(n, n)) * 0.3 + np.eye(n)
    root = rng.uniform(-0.5, 0.5, n)
    root[2] = 0.5

    def fun(x):
        if x[2] > 0.42:
            return np.full(n, np.nan)
        return a @ (x - root) + 0.2 * (x - root) ** 2

    kw = {"tolerance": np.full(n, 1e-8), "step": np.full(n, 1e-3), "lower": np.full(n, -2.0),
          "upper": np.full(n, 2.0), "max_evaluations": 120}
    x0 = np.zeros(n)
    new = broyden_solve(fun, x0, **kw)
    old = broyden_solve(fun, x0, stop_at_edge=False, stop_at_bound=False, **kw)
    assert new.converged == old.converged  # the quadratic term can make a root within
    if old.converged:
        assert np.array_equal(new.x, old.x)
        return
    assert new.x[2] <= 0.42
    if new.reason.startswith("at the model's edge"):
        assert new.evaluations < old.evaluations
