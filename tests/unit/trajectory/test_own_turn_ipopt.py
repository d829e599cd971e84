"""The own-turn direct method on Ipopt (``optimize_ascent(own_turn=True, solver="ipopt")``).

The full-space form (:mod:`hyperascent.trajectory._optimize_turns_ipopt`: a, the
fuel burnt and ν all variables, the normal balance an equality constraint) is
checked against the SLSQP path that eliminates ν, which is itself checked against
an independent optimisation of the path's own forces (``test_own_turn.py``), and
against the synthetic vehicle's true fuel here.
"""

from __future__ import annotations

import numpy as np
import pytest
from _force_only_map import interior_flow, path_fuel

from hyperascent.errors import InputError
from hyperascent.flight.constant_q import flight_path_angle
from hyperascent.trajectory import normal_balance, optimize_ascent
from hyperascent.trajectory._optimize_inputs import checked_problem
from hyperascent.trajectory._optimize_turns import TurningProblem
from hyperascent.trajectory._optimize_turns_ipopt import turning_ipopt_schedule

pytest.importorskip("casadi")

EMPTY = 19300.0  # the force-only vehicle's empty mass [kg] (conftest.interior)


@pytest.mark.parametrize("hessian", ["limited-memory", "exact"])
def test_ipopt_finds_the_slsqp_own_turn_optimum_of_the_paths_own_forces(interior, hessian):
    """Interior optimum (a ≈ 2.5 m/s²): Ipopt on the full space finds SLSQP's own-turn
    optimum (measured: equal to 7e-12), and its fuel is the true fuel of its own forces."""
    slsqp = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach",
                            own_turn=True, starts=3)
    problem = checked_problem(interior, 7.0, 9.0, 100e3, 0.5, 9, None, "mach")
    turning = TurningProblem(problem, EMPTY, end_accelerations=tuple(
        float(v) for v in slsqp.acceleration[[0, -1]]))
    start = turning.project(np.full(9, 1.5))
    a, converged, message = turning_ipopt_schedule(turning, [start], hessian=hessian)
    assert converged and hessian in message
    assert a == pytest.approx(slsqp.acceleration, abs=1e-6)
    assert float(turning.fuel_profile(a).burnt[-1]) == pytest.approx(slsqp.fuel_used,
                                                                      rel=1e-10)
    gamma = flight_path_angle(slsqp.speed, a, 100e3)
    truth = path_fuel(interior_flow, slsqp.mach, slsqp.speed, slsqp.altitude, a, gamma, 0.5)
    assert truth.total_fuel == pytest.approx(slsqp.fuel_used, rel=2e-6)


def test_ipopt_own_turn_through_optimize_ascent(interior):
    ipopt = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach",
                            own_turn=True, solver="ipopt", starts=3)
    slsqp = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach",
                            own_turn=True, starts=3)
    assert ipopt.own_turn and ipopt.converged and "Ipopt" in ipopt.message
    assert ipopt.fuel_used == pytest.approx(slsqp.fuel_used, rel=1e-10)
    # the ends are each solver's map-turn optimum's (measured 1.8e-8 m/s^2 apart)
    assert ipopt.acceleration[[0, -1]] == pytest.approx(slsqp.acceleration[[0, -1]], abs=1e-6)


def test_ipopt_own_turn_converges_with_the_nodes_at_second_order(interior):
    """Eq. (15)'s trapezoid and the compact turn stencil are second order: the own-turn
    optimum's fuel at 9, 17, 33 and 65 nodes (evenly spaced in speed) has an observed order
    of 2 (measured 2.0001 and 1.9992: 1701.9127, 1701.8810, 1701.8731, 1701.8711 kg)."""
    fuel = [optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=n, own_turn=True,
                            solver="ipopt", starts=2).fuel_used for n in (9, 17, 33, 65)]
    changes = np.abs(np.diff(fuel))
    orders = np.log2(changes[:-1] / changes[1:])
    assert orders == pytest.approx(2.0, abs=0.05)


def test_max1b_ipopt_own_turn_optimum_is_slsqps(max1b):
    """MAX-1B refined map, 100 kPa, half tanks, 26 nodes: the same own-turn optimum as
    SLSQP (measured 1898.035022 kg both, 2e-10 apart), and its fuel is its normal balance."""
    ipopt = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True,
                            solver="ipopt", starts=2)
    slsqp = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True, starts=2)
    assert ipopt.converged
    assert ipopt.fuel_used == pytest.approx(slsqp.fuel_used, rel=1e-8)
    assert ipopt.acceleration == pytest.approx(slsqp.acceleration, abs=1e-4)
    balance = normal_balance(ipopt, max1b)
    assert balance.covered.all()
    assert balance.fuel_used == pytest.approx(ipopt.fuel_used, rel=1e-9)
    assert balance.envelope_margin.min() > -1e-7


def test_ipopt_own_turn_refuses_an_unknown_hessian(interior):
    problem = checked_problem(interior, 7.0, 9.0, 100e3, 0.5, 5, None, "mach")
    turning = TurningProblem(problem, EMPTY)
    with pytest.raises(InputError, match="limited-memory") as error:
        turning_ipopt_schedule(turning, [np.full(5, 2.0)], hessian="bfgs")
    assert error.value.name == "hessian"
