"""Free altitude on its own turns with Ipopt (``_optimize_free_turns_ipopt``).

The full-space NLP's normal balance, κ and k are :class:`PathTurns`' at any (a, q);
its Jacobian is that of its residuals; and its optima are SLSQP's (ν eliminated) on
the synthetic vehicle whose fuel flow depends only on its forces, whose true fuel is
marched from the path's own F_t and F_n.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from _force_only_map import EMPTY, force_only_map, interior_flow, path_fuel
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.trajectory import optimize_ascent
from hyperascent.trajectory._optimize_free import free_problem
from hyperascent.trajectory._optimize_inputs import checked_free
from hyperascent.trajectory._optimize_turns import TurningProblem
from hyperascent.trajectory.normal_balance import normal_balance

ca = pytest.importorskip("casadi")

from hyperascent.trajectory._optimize_free_turns_ipopt import free_turning_nlp  # noqa: E402

MACH = np.linspace(7.0, 9.0, 9)
NODES = 6
SCALE = 1000.0  # U [kg]


@pytest.fixture(scope="module")
def interior():
    """The force-only vehicle on three q lines (50, 75, 100 kPa), as test_free_own_turn's."""
    return force_only_map(interior_flow, MACH, np.arange(6.0), np.linspace(0.0, 1.0, 5),
                          (50e3, 75e3, 100e3), empty_mass=EMPTY)


@pytest.fixture(scope="module")
def nlp(interior):
    problem, q_low, q_high, angle = checked_free(interior, 7.0, 9.0, 0.5, NODES, None,
                                                 (50e3, 100e3), None, None, math.radians(4.0))
    problem = replace(problem, climb_gravity=True)
    built = free_turning_nlp(problem, EMPTY, q_low, q_high, angle, (0.05, -0.05), SCALE)
    return problem, built


@settings(max_examples=12, deadline=None)
@given(a=st.lists(st.floats(1.0, 3.5), min_size=NODES, max_size=NODES),
       q=st.lists(st.floats(55e3, 100e3), min_size=NODES, max_size=NODES))
def test_the_nlp_holds_the_path_turns_and_the_trapezoid(nlp, a, q):
    """At ν = PathTurns' fixed point and u its fuel profile, the normal balance and Eq. (15)'s
    residuals vanish, and κ, k are PathTurns' (the same closed forms in CasADi symbols)."""
    problem, (form, _bounds, q_ref, keep) = nlp
    a, q = np.array(a), np.array(q)
    turning = TurningProblem(free_problem(problem, q), EMPTY)
    try:
        nu = turning.ratio(a)[0]
        profile = turning.fuel_profile(a)
    except ValueError:  # a turn that needs negative lift, or a model past its reach
        return
    variables = keep["variables"]
    values = ca.Function("values", list(variables),
                         [keep["balance"], keep["kappa"], keep["slope"]])
    balance, kappa, slope = (np.asarray(v).ravel()
                             for v in values(a, q / q_ref, profile.burnt / SCALE, nu))
    assert np.abs(balance).max() <= 1e-9
    assert kappa == pytest.approx(turning.kappa, rel=1e-13)
    assert slope == pytest.approx(turning.turns.slope, rel=1e-12, abs=1e-18)
    rows = np.asarray(ca.Function("g", [form["x"]], [form["g"]])(
        np.concatenate([a, q / q_ref, profile.burnt / SCALE, nu]))).ravel()
    assert np.abs(rows[:NODES - 1]).max() <= 1e-9  # the trapezoid, in units of U


def test_the_nlp_jacobian_is_that_of_its_rows(nlp):
    """CasADi's Jacobian (exact in the closed forms, the callbacks' partials) against central
    differences of the rows at one interior point."""
    problem, (form, _bounds, q_ref, _keep) = nlp
    a = np.array([2.0, 2.3, 2.6, 2.4, 2.2, 2.5])
    q = np.array([60e3, 70e3, 85e3, 95e3, 90e3, 80e3])
    turning = TurningProblem(free_problem(problem, q), EMPTY)
    x = np.concatenate([a, q / q_ref, turning.fuel_profile(a).burnt / SCALE, turning.ratio(a)[0]])
    rows = ca.Function("g", [form["x"]], [form["g"]])
    jacobian = np.asarray(ca.Function("j", [form["x"]], [ca.jacobian(form["g"], form["x"])])(x))
    numeric = np.zeros_like(jacobian)
    for j in range(x.size):
        step = np.zeros_like(x)
        step[j] = 1e-6 * max(1.0, abs(x[j]))
        numeric[:, j] = (np.asarray(rows(x + step)).ravel()
                         - np.asarray(rows(x - step)).ravel()) / (2.0 * step[j])
    assert np.abs(jacobian - numeric).max() <= 1e-5 * np.abs(numeric).max()


@pytest.mark.parametrize("fixed", [False, True])
def test_ipopt_finds_the_slsqp_own_turn_free_optimum(interior, fixed):
    """A (ends free: it dives from 50 kPa and pulls out, ν up to 1.3) and B (ends at 100
    kPa): Ipopt's optimum is SLSQP's to 1e-9 and the truth of its own forces to 1e-7; its
    fuel is its normal balance; the reference at the top q is Ipopt's own-turn optimum on
    the free path's nodes (measured: A 1595.99943342 against 1595.99943328 kg, B equal to
    2e-11)."""
    ends = {"dynamic_pressure_start": 100e3, "dynamic_pressure_end": 100e3} if fixed else {}
    slsqp = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=NODES, starts=4,
                            own_turn=True, **ends)
    ipopt = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=NODES, starts=4,
                            own_turn=True, solver="ipopt", **ends)
    assert ipopt.own_turn and ipopt.converged
    assert "Ipopt on its own turns" in ipopt.message and "at the top q" in ipopt.message
    assert ipopt.fuel_used == pytest.approx(slsqp.fuel_used, rel=1e-9)
    assert ipopt.acceleration == pytest.approx(slsqp.acceleration, abs=1e-5)
    assert ipopt.dynamic_pressure == pytest.approx(slsqp.dynamic_pressure, rel=1e-7)
    truth = path_fuel(interior_flow, ipopt.mach, ipopt.speed, ipopt.altitude,
                      ipopt.acceleration, ipopt.flight_path_angle, 0.5)
    assert ipopt.fuel_used == pytest.approx(truth.total_fuel, rel=1e-7)
    balance = normal_balance(ipopt, interior)
    assert balance.covered.all()
    assert balance.fuel_used == pytest.approx(ipopt.fuel_used, rel=1e-12)


@pytest.mark.slow
def test_max1b_own_turn_free_paths_on_ipopt(max1b):
    """MAX-1B refined map, 26 nodes in Mach, half tanks. B (ends at 100 kPa): Ipopt's is
    SLSQP's 1898.028326 kg to 1e-8 (13 s against 7 s). A (ends free): SLSQP converges from
    none of its starts and Ipopt converges from all four, to 1903.04–1903.16 kg with dips
    to 82 kPa; both keep the first start, the own-turn optimum at 100 kPa on the same
    nodes (16 s against 43 s): the map, whose top fraction is 0.5, does not hold A's
    pull-up (docs/models/trajectory.md)."""
    fixed = {"dynamic_pressure_start": 100e3, "dynamic_pressure_end": 100e3}
    b_slsqp = optimize_ascent(max1b, 4.5, 7.0, "free", 0.5, nodes=26, own_turn=True, **fixed)
    b_ipopt = optimize_ascent(max1b, 4.5, 7.0, "free", 0.5, nodes=26, own_turn=True,
                              solver="ipopt", **fixed)
    assert b_ipopt.converged
    assert b_ipopt.fuel_used == pytest.approx(b_slsqp.fuel_used, rel=1e-8)
    a_ipopt = optimize_ascent(max1b, 4.5, 7.0, "free", 0.5, nodes=26, own_turn=True,
                              solver="ipopt")
    assert "4 converged and feasible" in a_ipopt.message
    assert a_ipopt.fuel_used == pytest.approx(b_slsqp.fuel_used, rel=1e-8)
