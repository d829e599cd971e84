"""Schedules priced on their own turns inside the solvers (``optimize_ascent(own_turn=True)``).

The kernel (:mod:`hyperascent.trajectory._turns`) is checked against the
analysis functions it restates (the equations of motion's free-fall normal,
``normal_equivalent``'s fixed point, ``numpy.gradient``) and its derivatives
against central differences; the solver against the path's own forces on a
synthetic vehicle (:mod:`_force_only_map`), optimised independently, and on the
shipped MAX-1B map against :func:`~hyperascent.trajectory.normal_balance`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from _force_only_map import force_only_map, interior_flow, path_fuel, segment_rate
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from hyperascent.errors import InputError
from hyperascent.flight.constant_q import flight_path_angle, flight_path_rate
from hyperascent.trajectory import Surrogate, normal_balance, optimize_ascent
from hyperascent.trajectory._free_normal import free_fall_normal, map_normal, normal_equivalent
from hyperascent.trajectory._optimize_inputs import checked_problem
from hyperascent.trajectory._optimize_path import (
    constant_dynamic_pressure_path,
    speed_and_altitude,
)
from hyperascent.trajectory._optimize_turns import TurningProblem
from hyperascent.trajectory._turn_pricing import Pricing
from hyperascent.trajectory._turns import PathTurns, path_turn_rate, turn_stencil
from hyperascent.trajectory.schedule import build_trajectory

DATA = Path(__file__).resolve().parents[3] / "examples" / "data"
EMPTY, CAPACITY = 19300.0, 23800.0

MACH = np.linspace(7.0, 9.0, 9)
_flow = interior_flow


@pytest.fixture(scope="module")
def interior():
    return force_only_map(_flow, MACH, np.arange(6.0), np.linspace(0.0, 1.0, 5), (50e3, 100e3),
                          empty_mass=EMPTY)


@pytest.fixture(scope="module")
def max1b():
    from hyperascent.maps import load_map

    return Surrogate.from_map(load_map(DATA / "max1b_refined_q50-100_mach4.5-7.nc"))


@pytest.fixture(scope="module")
def path():
    return constant_dynamic_pressure_path(100e3, 4.5, 7.0, 26)


def _differences(function, a, step=1e-6):
    """Central differences of function(a) (an array) in every a_j, columns j."""
    columns = []
    for j in range(a.size):
        e = np.zeros(a.size)
        e[j] = step
        columns.append((function(a + e) - function(a - e)) / (2.0 * step))
    return np.column_stack(columns)


@settings(max_examples=30, deadline=None)
@given(mach=st.floats(4.0, 13.0), altitude=st.floats(20e3, 40e3),
       angle=st.floats(-0.1, 0.1))
def test_free_fall_normal_is_a_cosine_plus_a_constant(mach, altitude, angle):
    """Flight due east on the equator: n_0(γ) = A cos γ + B exactly (module docstring)."""
    probe = 0.05
    level, tilted = (float(free_fall_normal(mach, altitude, g)) for g in (0.0, probe))
    cosine = (level - tilted) / (1.0 - math.cos(probe))
    expected = float(free_fall_normal(mach, altitude, angle))
    assert cosine * math.cos(angle) + level - cosine == pytest.approx(expected, abs=1e-11)


@settings(max_examples=20, deadline=None)
@given(mach=st.floats(4.5, 12.0), q=st.floats(50e3, 125e3), acceleration=st.floats(0.0, 10.0))
def test_map_normal_in_closed_form_is_the_equations_of_motion(mach, q, acceleration):
    """MapTurn's V γ̇_q + A cos γ_q + B against Eq. (12) and the equations of motion."""
    speed, altitude = speed_and_altitude(q, mach)
    expected = (speed * flight_path_rate(speed, acceleration, q)
                + free_fall_normal(mach, altitude, flight_path_angle(speed, acceleration, q)))
    assert float(map_normal(mach, speed, altitude, acceleration, q)) == pytest.approx(
        float(expected), abs=1e-10)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=12, max_size=12))
def test_mass_ratio_is_the_normal_equivalent(wiggle):
    """ν of the kernel equals the analysis fixed point of ``normal_equivalent``."""
    path = constant_dynamic_pressure_path(75e3, 5.0, 9.0, 12)
    a = np.linspace(2.0, 8.0, 12) + 0.5 * np.asarray(wiggle)
    nu = PathTurns.on_path(path).ratio(a)[0]
    gamma = flight_path_angle(path.speed, a, path.dynamic_pressure)
    rate = segment_rate(a, gamma, path.speed, path.altitude)
    expected = normal_equivalent(path.mach, path.speed, path.altitude, path.dynamic_pressure,
                                 a, 1.0, gamma, rate, 0.5, EMPTY, CAPACITY).mass_ratio
    assert nu == pytest.approx(expected, rel=1e-12)


def test_mass_ratio_jacobian_matches_differences(path):
    a = np.linspace(3.0, 8.6, 26) + 0.4 * np.sin(np.arange(26.0))
    turns = PathTurns.on_path(path)
    nu, jacobian = turns.ratio(a)
    assert 0.9 < nu.min() and nu.max() > 1.05  # it turns both ways
    expected = _differences(lambda x: turns.ratio(x)[0], a)
    assert jacobian == pytest.approx(expected, abs=1e-8 * np.abs(expected).max())
    band = np.abs(np.subtract.outer(np.arange(26), np.arange(26)))
    assert np.all(jacobian[band > 1] == 0.0)  # a_i−1, a_i, a_i+1: tridiagonal


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.1, 5.0), min_size=2, max_size=12),
       st.lists(st.floats(-3.0, 3.0), min_size=12, max_size=12),
       st.lists(st.floats(0.5, 8.0), min_size=12, max_size=12))
def test_turn_stencil_telescopes_and_sees_a_zigzag(steps, heights, accelerations):
    """With Eq. (15)'s trapezoid weights the nodes' dγ/dV sum to γ_n − γ_1 exactly (no
    turn for free inside); the kernel is the test's node-by-node form; and an odd–even
    zigzag of the altitudes turns the path at every node (the centred chord of node
    angles is blind to it inside)."""
    speed = 1000.0 + 40.0 * np.cumsum(steps)
    n = speed.size
    altitude = 25e3 + 10.0 * np.asarray(heights[:n])
    a = np.asarray(accelerations[:n])
    gamma = np.radians(np.linspace(-1.0, 2.0, n))
    rate = path_turn_rate(speed, altitude, a, gamma)
    weight = np.empty(n)
    weight[1:-1] = 0.5 * (speed[2:] - speed[:-2])
    weight[0], weight[-1] = 0.5 * (speed[1] - speed[0]), 0.5 * (speed[-1] - speed[-2])
    assert float(weight @ rate) == pytest.approx(gamma[-1] - gamma[0], abs=1e-12)
    assert a * rate == pytest.approx(segment_rate(a, gamma, speed, altitude), rel=1e-10,
                                     abs=1e-14)
    segments, nodes = turn_stencil(speed)
    assert segments.shape == (n, n - 1) and np.count_nonzero(nodes) == 2
    if n >= 4:
        zigzag = 25e3 + 5.0 * (-1.0) ** np.arange(n)
        flat = np.zeros(n)
        inside = path_turn_rate(speed, zigzag, np.full(n, 4.0), flat)[1:-1]
        assert np.all(np.abs(inside) > 1e-6)


@pytest.mark.parametrize(("acceleration", "fraction"), [
    (3.0, 0.4),  # inside
    (3.0, 0.56),  # past the top fraction (a pull-up from half tanks)
    (9.55, 0.45),  # past the acceleration axis
    (9.55, 0.25),  # past both
])
def test_priced_gradient_matches_differences(max1b, acceleration, fraction):
    pricing = Pricing(max1b, 0.1)
    args = (5.5, acceleration, fraction, 100e3)
    d_a, d_f = pricing.flow_gradient(*args)
    h = 1e-6
    flow = pricing.flow
    expected_a = (flow(5.5, acceleration + h, fraction, 100e3)
                  - flow(5.5, acceleration - h, fraction, 100e3)) / (2 * h)
    expected_f = (flow(5.5, acceleration, fraction + h, 100e3)
                  - flow(5.5, acceleration, fraction - h, 100e3)) / (2 * h)
    assert float(d_a) == pytest.approx(float(expected_a), rel=1e-5)
    assert float(d_f) == pytest.approx(float(expected_f), rel=1e-5)


def _turning(max1b, fraction_start=0.5):
    problem = checked_problem(max1b, 4.5, 7.0, 100e3, fraction_start, 26, None, "speed")
    return problem, TurningProblem(problem, max1b.empty_mass)


def test_the_solvers_fuel_is_the_normal_balance(max1b):
    """TurningProblem's Eq. (15) equals normal_balance of the same schedule (to its tolerance)."""
    problem, turning = _turning(max1b)
    a = np.linspace(2.5, 8.0, 26)
    profile = turning.fuel_profile(a)
    balance = normal_balance(build_trajectory(problem, a, method="test", converged=True,
                                              message=""), max1b)
    assert balance.covered.all() and balance.fuel_fraction_extension.max() > 0.0
    assert profile.burnt[-1] == pytest.approx(balance.fuel_used, rel=1e-9)
    assert turning.margin(a, profile) == pytest.approx(balance.envelope_margin, abs=1e-6)


def test_turning_sensitivities_match_differences(max1b):
    """Exact ∂u/∂a and ∂margin/∂a through ν's neighbours and the first-order f' extension."""
    _problem, turning = _turning(max1b)
    a = np.linspace(2.5, 8.0, 26) + 0.2 * np.cos(np.arange(26.0))
    profile = turning.fuel_profile(a)
    sens = turning.sensitivity(a, profile)
    assert (turning.equivalent_fraction(turning.ratio(a)[0], profile.fraction) > 0.5).any()
    expected = _differences(lambda x: turning.fuel_profile(x).burnt, a)
    assert sens == pytest.approx(expected, abs=1e-6 * np.abs(expected).max())
    jacobian = turning.margin_jacobian(a, profile, sens)
    expected = _differences(lambda x: turning.margin(x, turning.fuel_profile(x)), a)
    assert jacobian == pytest.approx(expected, abs=1e-6 * np.abs(expected).max())


def test_own_turn_direct_optimum_is_that_of_the_paths_own_forces(interior):
    """The synthetic vehicle's true fuel, from the path's own F_t and F_n, optimised
    independently (Nelder–Mead on the interior nodes, the ends held where the solver holds
    them): the own-turn optimum is that optimum; the map-turn optimum is not."""
    own = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach",
                          own_turn=True)
    plain = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach")
    assert own.own_turn and own.converged and not plain.own_turn

    def truth(a):
        gamma = flight_path_angle(own.speed, a, 100e3)
        return path_fuel(_flow, own.mach, own.speed, own.altitude, a, gamma, 0.5).total_fuel

    assert own.fuel_used == pytest.approx(truth(own.acceleration), rel=2e-6)
    ends = own.acceleration[[0, -1]]

    def interior_truth(x):
        return truth(np.concatenate([[ends[0]], x, [ends[1]]]))

    found = minimize(interior_truth, plain.acceleration[1:-1], method="Nelder-Mead",
                     options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 20000})
    assert own.fuel_used == pytest.approx(found.fun, rel=5e-6)
    assert own.acceleration[1:-1] == pytest.approx(found.x, abs=2e-3)
    assert truth(plain.acceleration) > found.fun  # the map's turn is not the optimum
    assert np.ptp(own.acceleration) > 0.03  # a changes along it, so it turns


def test_max1b_own_turn_optimum_rides_its_envelope(max1b):
    """MAX-1B refined map, 100 kPa, half tanks: the own-turn optimum is on the own-turn
    envelope, as the map-turn optimum is on the map's, and costs more than the map's turn.
    Measured (session 23): 1898.0 kg against 1892.6 kg (map's turn) and 1898.3 kg (the
    map-turn optimum priced with its turns, past the own-turn envelope)."""
    own = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True)
    top = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, "max_acceleration", nodes=26,
                          own_turn=True)
    plain = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=26)
    assert own.converged and top.own_turn
    balance = normal_balance(own, max1b)
    assert balance.covered.all()
    assert balance.fuel_used == pytest.approx(own.fuel_used, rel=1e-9)
    # the map-turn price of it: a ≤ ν a_max(f') lets a node pass the map-turn envelope
    assert balance.tangential_fuel_used == pytest.approx(plain.fuel_used, rel=3e-3)
    assert balance.envelope_margin.min() > -1e-7
    assert normal_balance(top, max1b).envelope_margin == pytest.approx(0.0, abs=1e-9)
    # its ends are the map-turn optimum's (put on the own-turn envelope), which differ from
    # the own-turn envelope's own ends by ν's neighbours (7e-4 m/s^2): 3e-6 of the fuel
    assert own.fuel_used == pytest.approx(top.fuel_used, rel=1e-5)
    assert 0.0005 < own.fuel_used / plain.fuel_used - 1.0 < 0.006
    assert own.acceleration[[0, -1]] == pytest.approx(top.acceleration[[0, -1]], abs=2e-3)


def test_own_turn_constant_is_lowered_to_the_own_turn_envelope_only(max1b):
    const = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, "constant", acceleration=4.0,
                            nodes=26, own_turn=True)
    margin = normal_balance(const, max1b).envelope_margin
    lowered = const.acceleration < 4.0 * (1 - 1e-12)
    assert lowered.any() and (~lowered).any()
    assert margin[lowered] == pytest.approx(0.0, abs=1e-9)
    assert (margin[~lowered] >= -1e-9).all()


@pytest.mark.parametrize(("keyword", "match"), [
    ({"method": "sequential"}, "method is one of"),
    ({"dynamic_pressure": "free", "method": "dynamic_programming"}, "free"),
    ({"dynamic_pressure": "free", "method": "max_acceleration"}, "free"),
    ({"own_turn": "yes"}, "True or False"),
])
def test_own_turn_is_refused_where_it_is_not_built(max1b, keyword, match):
    arguments = {"dynamic_pressure": 100e3, "own_turn": True, **keyword}
    with pytest.raises(InputError, match=match) as error:
        optimize_ascent(max1b, 4.5, 7.0, fuel_fraction_start=0.5, nodes=6, **arguments)
    assert error.value.name == "own_turn"


def test_own_turn_needs_the_models_empty_mass():
    model = force_only_map(_flow, MACH[:4], np.arange(4.0), (0.0, 1.0), (50e3, 100e3))
    with pytest.raises(InputError, match="empty mass") as error:
        optimize_ascent(model, 7.0, 8.5, 100e3, 0.5, nodes=4, own_turn=True)
    assert error.value.name == "own_turn"


def test_own_turn_optimum_stays_where_the_map_prices_it(max1b):
    """At 90 kPa, without the reach constraints, SLSQP dipped a at the second-last node to
    pull up into the last one, priced at f' = 0.71, past the map's reach (session 23): the
    optimum must keep every equivalent point covered, and stay near the own-turn envelope."""
    own = optimize_ascent(max1b, 4.5, 7.0, 90e3, 0.5, nodes=26, own_turn=True)
    top = optimize_ascent(max1b, 4.5, 7.0, 90e3, 0.5, "max_acceleration", nodes=26,
                          own_turn=True)
    balance = normal_balance(own, max1b)
    assert own.converged and balance.covered.all()
    assert balance.fuel_fraction.max() <= 0.6 + 1e-9
    assert own.fuel_used <= top.fuel_used * (1 + 1e-9)
    assert own.acceleration[:-1] == pytest.approx(top.acceleration[:-1], abs=0.01)


@pytest.mark.parametrize("fraction", [0.56, 0.62, 0.24])
def test_envelope_past_the_fractions_is_the_lower_estimate(max1b, fraction):
    """Past the map's fractions a_max is the lower of the first-order extension and the
    thrust-limited scaling a_max(f_n) m_n / m'; its slope is that estimate's."""
    pricing = Pricing(max1b, 0.1, EMPTY)
    mach = np.array([4.91, 5.5, 6.5])
    near = min(max(fraction, 0.3), 0.5)
    top = max1b.max_acceleration(mach, near, 100e3)
    scaled = top * (EMPTY + near * CAPACITY) / (EMPTY + fraction * CAPACITY)
    linear = Pricing(max1b, 0.1).envelope(mach, fraction, 100e3)
    assert pricing.envelope(mach, fraction, 100e3) == pytest.approx(np.minimum(scaled, linear),
                                                                    rel=1e-12)
    h = 1e-6
    expected = (pricing.envelope(mach, fraction + h, 100e3)
                - pricing.envelope(mach, fraction - h, 100e3)) / (2 * h)
    assert pricing.envelope_slope(mach, fraction, 100e3) == pytest.approx(expected, rel=1e-5)


@pytest.mark.slow
@pytest.mark.parametrize(("node", "measured"), [(3, 0.00167)])
def test_max1b_own_turn_optimum_re_trimmed_on_its_own_turn(max1b, node, measured):
    """The full MAX-1B trimmed at a node of the 100 kPa own-turn optimum on that node's own
    γ and γ̇: the fuel flow the solver priced it with, to the 2 % of issue 9 (measured,
    session 23: +0.17 % at Mach 4.81, ν = 1.057; about 30 s)."""
    from hyperascent.flight.trim import trim
    from hyperascent.vehicle import load_vehicle

    own = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True)
    balance = normal_balance(own, max1b)
    result = trim(load_vehicle("max1b"), own.mach[node], own.dynamic_pressure[node],
                  own.acceleration[node], own.fuel_fraction[node],
                  flight_path_angle=float(own.flight_path_angle[node]),
                  flight_path_rate=float(balance.flight_path_rate[node]))
    assert result.converged
    change = result.fuel_mass_flow / own.fuel_mass_flow[node] - 1.0
    assert change == pytest.approx(measured, abs=5e-4)
    assert abs(change) < 0.02
