"""The normal balance of a trajectory (hyperascent.trajectory.normal_balance).

A synthetic vehicle whose fuel flow depends on nothing but the forces per unit mass
times the mass, along and normal to the flight path (the principle of
:mod:`hyperascent.trajectory._free_normal`):

    mdot = c0 + c_t F_t + c_n F_n,   F_t = m (a + g sin γ),   F_n = m (V γ̇ + n_0(γ)).

Its map is trimmed on constant-q climbs (γ_q, γ̇_q of Eqs. 11–12), so a path that
turns otherwise burns what the map holds at another point; the test flies one
and compares with the forces the path itself needs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _force_only_map import CAPACITY, EMPTY, force_only_map, path_fuel, segment_rate
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.errors import InputError
from hyperascent.flight.constant_q import flight_path_angle
from hyperascent.trajectory import Surrogate, fuel_history, optimize_ascent
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._free_normal import free_fall_normal
from hyperascent.trajectory._optimize_path import speed_and_altitude
from hyperascent.trajectory.normal_balance import normal_balance
from hyperascent.trajectory.schedule import Trajectory

C0, C_T, C_N = 0.5, 1.0e-4, 1.0e-5  # [kg/s], [kg/(s N)], [kg/(s N)]
MACH = np.array([7.0, 7.5, 8.0, 8.5, 9.0])
Q_LINES = (50e3, 75e3, 100e3)


def _flow(force_t, force_n):
    return C0 + C_T * force_t + C_N * force_n


@pytest.fixture(scope="module")
def surrogate():
    """The synthetic vehicle's map: a 0–5 m/s², f = 0, 0.5, 1, three q lines."""
    return force_only_map(lambda force_t, force_n, _mass: _flow(force_t, force_n), MACH,
                          np.arange(6.0), (0.0, 0.5, 1.0), Q_LINES)


def _trajectory(q, a, fraction_start, fuel_used=math.nan) -> Trajectory:
    """A schedule on the map's Mach nodes at the q of each node (its own γ from h(V))."""
    speed, altitude = speed_and_altitude(q, MACH)
    gamma = np.arcsin(a * np.gradient(altitude, speed) / speed)  # Eq. (10)
    n = MACH.size
    nan = np.full(n, math.nan)
    return Trajectory(mach=MACH.copy(), speed=speed, altitude=altitude, dynamic_pressure=q,
                      acceleration=a, max_acceleration=nan, flight_path_angle=gamma,
                      fuel_mass_flow=nan, fuel_fraction=np.full(n, fraction_start),
                      cumulative_fuel=nan, time=nan, fuel_used=fuel_used, total_time=math.nan,
                      method="test", converged=True, message="")


def test_a_turning_path_burns_what_its_own_forces_need(surrogate):
    """q from 50 to 100 kPa and back with a rising a: ν from the path's own turn.

    The truth marches Eq. (15) with mdot(F_t, F_n) of the path's own γ and
    γ̇ = a dγ/dV; the normal balance prices the map (which never flew that turn)
    at (a', f') and must give the same fuel to the fit's error (the fuel flow is
    quadratic in a on the map's lines up to γ^4, linear in f and exact at the
    Mach and q nodes). The tangential balance alone must miss by far more.
    """
    q = np.array([75e3, 50e3, 75e3, 100e3, 75e3])
    a = np.array([1.0, 1.5, 2.5, 3.0, 2.0])
    path = _trajectory(q, a, 0.5)
    gamma, speed, altitude = path.flight_path_angle, path.speed, path.altitude
    expected = path_fuel(lambda force_t, force_n, _mass: _flow(force_t, force_n), MACH, speed,
                         altitude, a, gamma, 0.5)
    tangential = a + gravity(altitude) * np.sin(gamma)
    node = {float(v): i for i, v in enumerate(speed)}
    balance = normal_balance(path, surrogate, empty_mass=EMPTY)
    assert balance.covered.all()
    assert balance.mass_ratio.min() < 0.98 and balance.mass_ratio.max() > 1.05  # it turns
    assert balance.fuel_mass_flow == pytest.approx(expected.fuel_mass_flow, rel=2e-6)
    assert balance.fuel_used == pytest.approx(expected.total_fuel, rel=2e-6)
    # the map point has the path's mass times ν: m_e + f' C = ν (m_e + f C)
    assert EMPTY + balance.fuel_fraction * CAPACITY == pytest.approx(
        balance.mass_ratio * (EMPTY + expected.fuel_fraction * CAPACITY), rel=1e-8)

    def tangential_only(v, a_node, f):  # the map at the path's tangential balance, f
        i = node[float(v)]
        kappa = tangential[i] / (a_node + gravity(altitude[i]) * math.sin(
            flight_path_angle(speed[i], a_node, q[i])))
        return float(surrogate.fuel_mass_flow(MACH[i], kappa * a_node, f, q[i]))

    old = fuel_history(speed, a, tangential_only, fuel_fraction_start=0.5, tank_mass=CAPACITY)
    assert abs(old.total_fuel / expected.total_fuel - 1.0) > 100 * 2e-6


def test_constant_q_at_constant_acceleration_is_the_map_itself(surrogate):
    """The map's own turn: ν = 1 to the difference stencil's error, the same fuel."""
    path = optimize_ascent(surrogate, 7.0, 9.0, 75e3, 0.6, method="constant",
                           acceleration=2.0, nodes=41)
    balance = normal_balance(path, surrogate, empty_mass=EMPTY)
    assert balance.covered.all()
    assert np.abs(balance.mass_ratio - 1.0).max() < 1e-4
    assert balance.fuel_used == pytest.approx(path.fuel_used, rel=1e-5)
    assert balance.change == pytest.approx(0.0, abs=1e-5)


def test_a_pull_up_from_the_top_of_the_map_needs_the_reach(surrogate):
    """From full tanks a pull-up needs f' > 1: priced to first order within the reach only."""
    q = np.array([100e3, 100e3, 75e3, 50e3, 50e3])  # climbing ever steeper: a pull-up
    a = np.full(5, 2.0)
    path = _trajectory(q, a, 1.0)
    balance = normal_balance(path, surrogate, empty_mass=EMPTY, fuel_fraction_reach=0.0)
    assert balance.mass_ratio.max() > 1.0
    pulled = balance.fuel_fraction > 1.0
    assert pulled.any() and not balance.covered[pulled].any()
    assert np.isnan(balance.fuel_used) and np.isnan(balance.fuel_mass_flow[pulled]).all()
    assert balance.fuel_fraction_extension[pulled] == pytest.approx(
        balance.fuel_fraction[pulled] - 1.0)
    # not re-marched: f' is of the trajectory's own f = 1, the map point's mass ν times its
    assert EMPTY + balance.fuel_fraction * CAPACITY == pytest.approx(
        balance.mass_ratio * (EMPTY + CAPACITY), rel=1e-12)
    reached = normal_balance(path, surrogate, empty_mass=EMPTY, fuel_fraction_reach=0.2)
    assert reached.covered.all() and math.isfinite(reached.fuel_used)
    # the synthetic fuel flow is linear in the mass, so the first-order extension is exact
    mass = EMPTY + reached.fuel_fraction * CAPACITY
    speed, altitude, gamma = path.speed, path.altitude, path.flight_path_angle
    normal = (speed * segment_rate(a, gamma, speed, altitude)
              + free_fall_normal(MACH, altitude, gamma))
    force_t = mass / reached.mass_ratio * (a + gravity(altitude) * np.sin(gamma))
    assert reached.fuel_mass_flow == pytest.approx(
        _flow(force_t, mass / reached.mass_ratio * normal), rel=2e-6)


@pytest.mark.parametrize(("keyword", "value", "field"), [
    ({"empty_mass": 0.0}, 0.0, "empty_mass"),
    ({"empty_mass": EMPTY, "fuel_fraction_reach": -0.1}, -0.1, "fuel_fraction_reach"),
])
def test_bad_masses_and_reaches_are_named(surrogate, keyword, value, field):
    path = _trajectory(np.full(5, 75e3), np.full(5, 1.0), 0.5)
    with pytest.raises(InputError, match=field):
        normal_balance(path, surrogate, **keyword)


def _max1b_optimum():
    from pathlib import Path

    from hyperascent.maps import load_map

    data = Path(__file__).resolve().parents[3] / "examples" / "data"
    model = Surrogate.from_map(load_map(data / "max1b_refined_q50-100_mach4.5-7.nc"))
    return model, optimize_ascent(model, 4.5, 7.0, 100e3, 0.5, nodes=26)


def test_max1b_optimum_at_100_kpa_pays_for_its_rising_acceleration():
    """The shipped refined MAX-1B map: a rises 3 -> 8.6 m/s^2, so γ rises and the
    constant-q path pulls up beyond the map's turn. Measured (session 22): ν up to
    1.057, +0.30 % fuel (1892.6 -> 1898.3 kg), envelope margin down to -0.05 m/s^2."""
    model, path = _max1b_optimum()
    balance = normal_balance(path, model)  # m_e from the MAX-1B preset of the map's hash
    assert balance.covered.all()
    assert 1.0 < balance.mass_ratio.min() and 1.03 < balance.mass_ratio.max() < 1.1
    assert 0.001 < balance.change < 0.006
    assert balance.fuel_fraction_extension.max() > 0.0  # it needs the reach past f = 0.5
    assert balance.envelope_margin.min() > -0.25  # within half the refined envelope's step


def test_the_empty_mass_defaults_to_the_models(surrogate):
    """The synthetic map names no preset, so it has no m_e: the error says what to pass."""
    path = _trajectory(np.full(5, 75e3), np.full(5, 1.0), 0.5)
    with pytest.raises(InputError, match="empty_mass") as error:
        normal_balance(path, surrogate)
    assert error.value.name == "empty_mass"


@pytest.mark.slow
@pytest.mark.parametrize(("node", "measured"), [(8, 5.88e-3), (20, 1.97e-3)])
def test_max1b_optimum_re_trimmed_on_its_own_turn(node, measured):
    """The full MAX-1B trimmed at a node of the 100 kPa optimum twice: on the map's
    constant-a turn and on the path's own (γ̇ = a dγ/dV). The normal balance's
    surrogate ratio predicts the fuel-flow ratio to 0.1 percentage point (measured:
    +0.588 % trimmed against +0.541 % predicted at Mach 5.31, +0.197 % against
    +0.155 % at Mach 6.51). Node 4 (Mach 4.91, on the envelope, ν = 1.057) does not
    trim on its own turn at all (engine limit at ER 0.594), as its negative envelope
    margin says. About 40 and 160 s."""
    from hyperascent.flight.trim import trim
    from hyperascent.vehicle import load_vehicle

    model, path = _max1b_optimum()
    balance = normal_balance(path, model)
    vehicle = load_vehicle("max1b")
    args = (vehicle, path.mach[node], path.dynamic_pressure[node], path.acceleration[node],
            path.fuel_fraction[node])
    own = trim(*args, flight_path_angle=float(path.flight_path_angle[node]),
               flight_path_rate=float(balance.flight_path_rate[node]))
    base = trim(*args)
    assert own.converged and base.converged
    trimmed = own.fuel_mass_flow / base.fuel_mass_flow - 1.0
    predicted = balance.fuel_mass_flow[node] / path.fuel_mass_flow[node] - 1.0
    assert trimmed == pytest.approx(measured, abs=2e-4)
    assert predicted == pytest.approx(trimmed, abs=1e-3)


def test_a_push_over_past_weightlessness_is_off_the_map_not_an_error(surrogate):
    """A dive from 50 to 100 kPa over one Mach step at 10 m/s^2: V γ̇ + n_0 < 0 at its start."""
    q = np.array([50e3, 50e3, 100e3, 100e3, 100e3])
    path = _trajectory(q, np.full(5, 10.0), 0.5)
    balance = normal_balance(path, surrogate, empty_mass=EMPTY)
    negative = np.isnan(balance.mass_ratio)
    assert negative.any() and not balance.covered[negative].any()
    assert np.isnan(balance.fuel_used)
    assert np.all(balance.mass_ratio[~negative] > 0.0)


@settings(max_examples=25, deadline=None)
@given(q_nodes=st.lists(st.sampled_from(Q_LINES), min_size=5, max_size=5),
       a_nodes=st.lists(st.floats(0.5, 4.5), min_size=5, max_size=5),
       start=st.floats(0.2, 0.8))
def test_each_equivalent_point_has_the_node_s_forces(surrogate, q_nodes, a_nodes, start):
    """Invariants at every node with a ν: its map point's tangential force is the node's,
    m' (a' + g sin γ_q(a')) = m (a + g sin γ) with m' = ν m; and where the fuel is not
    re-marched (a node off the map, here reach 0), f' = ν f + (ν − 1) m_e / C of the
    trajectory's own f: the map point's mass m_e + f' C is ν times the node's."""
    q, a = np.array(q_nodes), np.array(a_nodes)
    path = _trajectory(q, a, start)
    g = gravity(path.altitude)
    for reach in (1.0, 0.0):
        balance = normal_balance(path, surrogate, empty_mass=EMPTY, fuel_fraction_reach=reach)
        nu = balance.mass_ratio
        ok = np.isfinite(nu)
        mass = EMPTY + start * CAPACITY
        own = (nu * mass - EMPTY) / CAPACITY  # f' of the trajectory's own fuel
        low, high = surrogate.fuel_fraction_range
        a_low, a_high = surrogate.acceleration_range
        on_map = (ok & (own >= low - reach) & (own <= high + reach)
                  & (np.abs(balance.acceleration - np.clip(balance.acceleration, a_low, a_high))
                     <= 0.01 * (a_high - a_low)))
        if not on_map.all():  # not re-marched
            assert EMPTY + balance.fuel_fraction[ok] * CAPACITY == pytest.approx(
                nu[ok] * mass, rel=1e-12)
        lhs = nu * (balance.acceleration + g * np.sin(flight_path_angle(
            path.speed, balance.acceleration, q)))
        rhs = a + g * np.sin(path.flight_path_angle)
        assert lhs[ok] == pytest.approx(rhs[ok], rel=1e-9)
