"""Free altitude priced on its own turns (``optimize_ascent(..., "free", own_turn=True)``).

The turns of a free path (:class:`PathTurns`): sin γ = a k with k the constant-q
climb's slope plus the chord difference, κ the force balance of that γ; the (a, q)
solver's exact gradient (:mod:`hyperascent.trajectory._optimize_free_turns`); and
the synthetic vehicle whose fuel flow depends only on its forces, whose true fuel is
marched from the path's own F_t and F_n with no ν anywhere.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from _force_only_map import EMPTY, force_only_map, interior_flow, path_fuel
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from hyperascent.errors import InputError
from hyperascent.flight.constant_q import flight_path_angle
from hyperascent.trajectory import Surrogate, optimize_ascent
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._optimize_free import free_path
from hyperascent.trajectory._optimize_free_turns import _Iterate
from hyperascent.trajectory._optimize_inputs import checked_free
from hyperascent.trajectory._optimize_path import constant_dynamic_pressure_path
from hyperascent.trajectory._turns import PathTurns
from hyperascent.trajectory.normal_balance import normal_balance

DATA = Path(__file__).resolve().parents[3] / "examples" / "data"
MACH = np.linspace(7.0, 9.0, 9)
MAX_ANGLE = math.radians(4.0)


@pytest.fixture(scope="module")
def interior():
    return force_only_map(interior_flow, MACH, np.arange(6.0), np.linspace(0.0, 1.0, 5),
                          (50e3, 75e3, 100e3), empty_mass=EMPTY)


@pytest.fixture(scope="module")
def max1b():
    from hyperascent.maps import load_map

    return Surrogate.from_map(load_map(DATA / "max1b_refined_q50-100_mach4.5-7.nc"))


@settings(max_examples=15, deadline=None)
@given(q=st.floats(50e3, 100e3), low=st.floats(1.0, 4.0), rise=st.floats(0.0, 4.0))
def test_a_free_path_that_holds_q_turns_as_the_constant_q_path(q, low, rise):
    """κ = 1 and the same ν and ∂ν/∂a exactly: the chord difference s − s_q vanishes."""
    path = free_path(np.linspace(4.5, 7.0, 8), np.full(8, q), gravity=True)
    a = np.linspace(low, low + rise, 8)
    held = constant_dynamic_pressure_path(q, 4.5, 7.0, 8, spacing="mach")
    assert held.acceleration_factor is None  # the constant-q branch of on_path
    free, constant = PathTurns.on_path(path), PathTurns.on_path(held)
    assert free.factor == pytest.approx(1.0, abs=1e-15)
    for mine, theirs in zip(free.ratio(a), constant.ratio(a), strict=True):
        assert mine == pytest.approx(theirs, rel=1e-13, abs=1e-15)


@settings(max_examples=15, deadline=None)
@given(profile=st.lists(st.floats(55e3, 100e3), min_size=7, max_size=7),
       a_nodes=st.lists(st.floats(1.0, 5.0), min_size=7, max_size=7))
def test_free_path_turns_balance_forces_and_differentiate(profile, a_nodes):
    """On any q profile: the map point at a' = κ a / ν with mass ν m has the node's
    tangential force, ν m (a' + g sin γ_q(a')) = m (a + g sin γ) (γ_q from Eq. 10 of
    the constant-q module), and ∂ν/∂a is its central differences."""
    q, a = np.array(profile), np.array(a_nodes)
    path = free_path(np.linspace(4.5, 7.0, 7), q, gravity=True)
    turns = PathTurns.on_path(path)
    try:
        nu, jacobian = turns.ratio(a)
    except InputError:  # a turn that needs negative lift: no equivalent point
        return
    g = gravity(path.altitude)
    a_eq = turns.factor * a / nu
    lhs = nu * (a_eq + g * np.sin(flight_path_angle(path.speed, a_eq, q)))
    assert lhs == pytest.approx(a + g * np.sin(turns.angle(a)), rel=1e-10)
    step = 1e-6
    columns = []
    for j in range(a.size):
        e = np.zeros(a.size)
        e[j] = step
        columns.append((turns.ratio(a + e)[0] - turns.ratio(a - e)[0]) / (2 * step))
    assert jacobian == pytest.approx(np.column_stack(columns), abs=1e-7)


def test_free_own_turn_gradients_match_differences(max1b):
    """MAX-1B refined map, 6 nodes, q inside its bounds: the fuel's exact gradient in
    (a, q), the envelope margin's, f''s and the end slopes' against central differences."""
    base, *_ = checked_free(max1b, 4.5, 7.0, 0.5, 6, 0.1, (50e3, 100e3), None, None,
                            MAX_ANGLE)
    base = replace(base, climb_gravity=True)
    covered = tuple(float(v) for v in max1b.dynamic_pressure_range)
    a = np.linspace(3.0, 6.0, 6)
    q = np.array([95e3, 92e3, 94e3, 90e3, 88e3, 91e3])
    here = _Iterate(base, EMPTY, a, q, covered)
    x = np.concatenate([a, q])
    names = ("fuel", "margin", "f_eq")
    numeric = {name: [] for name in (*names, "ends")}
    for j in range(x.size):
        e = np.zeros(x.size)
        e[j] = 1e-5 if j < a.size else 1.0
        up, down = (_Iterate(base, EMPTY, y[:6], y[6:], covered) for y in (x + e, x - e))
        width = 2.0 * e[j]
        for name in names:
            numeric[name].append((np.asarray(getattr(up, name))
                                  - np.asarray(getattr(down, name))) / width)
        numeric["ends"].append((up.a[[0, -1]] * up.end_slope
                                - down.a[[0, -1]] * down.end_slope) / width)
    fuel = np.array(numeric["fuel"])
    assert here.sens[-1] == pytest.approx(fuel, rel=1e-6, abs=1e-8 * np.abs(fuel).max())
    assert here.d_margin == pytest.approx(np.column_stack(numeric["margin"]), abs=1e-6)
    assert here.d_f_eq == pytest.approx(np.column_stack(numeric["f_eq"]), abs=1e-8)
    ends = np.zeros((2, 12))
    for row, node in enumerate((0, 5)):
        ends[row, node] = here.end_slope[row]
        ends[row, 6:] = a[node] * here.d_slope_q[node]
    assert ends == pytest.approx(np.column_stack(numeric["ends"]), abs=1e-10)


@pytest.mark.parametrize("fixed", [False, True])
def test_free_own_turn_fuel_is_that_of_the_paths_own_forces(interior, fixed):
    """The synthetic vehicle, ends free (A: it dives from 50 kPa, ν up to 1.28) and fixed
    at 100 kPa (B): the solver's fuel is the truth of its own forces and γ, and
    ``normal_balance`` of the trajectory is the solver's fuel; every constraint holds."""
    ends = {"dynamic_pressure_start": 100e3, "dynamic_pressure_end": 100e3} if fixed else {}
    own = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=4, own_turn=True,
                          **ends)
    plain = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=4, **ends)
    assert own.own_turn and own.converged
    truth = path_fuel(interior_flow, own.mach, own.speed, own.altitude, own.acceleration,
                      own.flight_path_angle, 0.5)
    assert own.fuel_used == pytest.approx(truth.total_fuel, rel=1e-7)
    balance = normal_balance(own, interior)
    assert balance.covered.all()
    assert balance.fuel_used == pytest.approx(own.fuel_used, rel=1e-12)
    assert balance.envelope_margin.min() > -1e-9
    q = own.dynamic_pressure
    assert q.min() >= 50e3 * (1 - 1e-12) and q.max() <= 100e3 * (1 + 1e-12)
    segment = np.diff(own.altitude) / np.diff(own.speed)
    for a_end, v_end in ((own.acceleration[:-1], own.speed[:-1]),
                         (own.acceleration[1:], own.speed[1:])):  # |γ| <= 4° at both ends
        assert np.all(np.abs(a_end * segment) <= np.sin(MAX_ANGLE) * v_end + 1e-9)
    if fixed:
        assert q[[0, -1]] == pytest.approx(100e3)
    else:
        assert balance.mass_ratio.max() > 1.1  # it pulls up out of its dive
        assert own.fuel_used > plain.fuel_used  # the pull-up's lift costs fuel


def test_free_own_turn_accelerations_are_optimal_on_the_truth(interior):
    """On the solver's q (A), an independent Nelder–Mead on the true fuel of the interior
    nodes' a (ends held where the solver put them) finds the solver's optimum."""
    own = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=4, own_turn=True)
    ends = own.acceleration[[0, -1]]
    turns = PathTurns.on_path(free_path(own.mach, own.dynamic_pressure, gravity=True))

    def truth(inner):
        a = np.concatenate([[ends[0]], inner, [ends[1]]])
        return path_fuel(interior_flow, own.mach, own.speed, own.altitude, a,
                         turns.angle(a), 0.5).total_fuel

    found = minimize(truth, own.acceleration[1:-1] + 0.05, method="Nelder-Mead",
                     options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 20000})
    assert own.fuel_used == pytest.approx(found.fun, rel=5e-6)
    assert own.acceleration[1:-1] == pytest.approx(found.x, abs=5e-3)


@pytest.mark.parametrize(("keyword", "name"), [
    ({"method": "max_acceleration"}, "own_turn"),
    ({"climb_gravity": False}, "climb_gravity"),
])
def test_free_own_turn_is_refused_where_it_is_not_built(interior, keyword, name):
    with pytest.raises(InputError) as error:
        optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=4, own_turn=True, **keyword)
    assert error.value.name == name


@pytest.mark.parametrize("fixed", [False, True])
def test_free_own_turn_reuses_a_given_map_turn_optimum(interior, fixed):
    """``map_turn_optimum``: the map-turn free optimum of the same arguments, given, gives
    the own-turn optimum it would have computed, to the last bit (A and B)."""
    ends = {"dynamic_pressure_start": 100e3, "dynamic_pressure_end": 100e3} if fixed else {}
    plain = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=4, **ends)
    own = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=4, own_turn=True,
                          **ends)
    reused = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=4,
                             own_turn=True, map_turn_optimum=plain, **ends)
    assert reused.fuel_used == own.fuel_used
    assert np.array_equal(reused.acceleration, own.acceleration)
    assert np.array_equal(reused.dynamic_pressure, own.dynamic_pressure)
    assert reused.message == own.message


def test_a_map_turn_optimum_of_another_problem_is_refused(interior):
    plain = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=2)
    constant = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=6, spacing="mach")
    cases = [
        ({"nodes": 7}, plain, "map_turn_optimum.mach"),
        ({"fuel_fraction_start": 0.4}, plain, "map_turn_optimum.fuel_fraction[0]"),
        ({"dynamic_pressure_start": 100e3}, plain, "map_turn_optimum.dynamic_pressure"),
        ({}, normal_free := optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=6, starts=2,
                                            own_turn=True), "map_turn_optimum"),
        ({}, "a path", "map_turn_optimum"),
    ]
    for changes, offered, name in cases:
        arguments = {"nodes": 6, "fuel_fraction_start": 0.5, "starts": 2, **changes}
        start = arguments.pop("fuel_fraction_start")
        with pytest.raises(InputError) as error:
            optimize_ascent(interior, 7.0, 9.0, "free", start, own_turn=True,
                            map_turn_optimum=offered, **arguments)
        assert error.value.name == name, (changes, str(error.value))
    assert normal_free.own_turn
    with pytest.raises(InputError) as error:  # only with own turns and free altitude
        optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=6, own_turn=True,
                        map_turn_optimum=constant)
    assert error.value.name == "map_turn_optimum"


def test_max1b_free_own_turn_with_fixed_ends_keeps_the_top_q(max1b):
    """MAX-1B refined map, ends at 100 kPa (the paper's B), 26 nodes in Mach: on the map's
    turn the free path dips to 94.8 kPa at Mach 4.6 for 0.05 kg (8 starts); on its own
    turns it stays within 0.2 kPa of 100 kPa and within 1e-5 of the own-turn constant-q
    optimum on the same nodes (1898.03 kg, session 24), which it contains."""
    own = optimize_ascent(max1b, 4.5, 7.0, "free", 0.5, nodes=26, starts=2, own_turn=True,
                          dynamic_pressure_start=100e3, dynamic_pressure_end=100e3)
    constant = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=26, spacing="mach",
                               own_turn=True)
    assert own.own_turn and "at the top q" in own.message
    assert constant.fuel_used * (1 - 1e-5) <= own.fuel_used <= constant.fuel_used * (1 + 1e-9)
    assert own.dynamic_pressure.min() > 99.8e3
    balance = normal_balance(own, max1b)
    assert balance.covered.all()
    assert balance.fuel_used == pytest.approx(own.fuel_used, rel=1e-9)
    assert 0.9 < balance.mass_ratio.min() and balance.mass_ratio.max() < 1.08


def _force_trim(vehicle, *, mach, dynamic_pressure, acceleration, fuel_fraction, initial=None,
                flight_path_angle=None, flight_path_rate=None, **options):
    """The force-only vehicle 'trimmed' on a path: its fuel flow from its own F_t and F_n."""
    from types import SimpleNamespace

    from _force_only_map import CAPACITY

    from hyperascent.flight.constant_q import flight_path_angle as constant_q_angle
    from hyperascent.trajectory._free_normal import free_fall_normal
    from hyperascent.trajectory._optimize_path import speed_and_altitude

    speed, altitude = speed_and_altitude(dynamic_pressure, mach)
    gamma = (float(constant_q_angle(speed, acceleration, dynamic_pressure))
             if flight_path_angle is None else flight_path_angle)
    mass = EMPTY + fuel_fraction * CAPACITY
    force_t = mass * (acceleration + float(gravity(altitude)) * math.sin(gamma))
    force_n = mass * (speed * flight_path_rate + float(free_fall_normal(mach, altitude, gamma)))
    return SimpleNamespace(converged=True, reason="converged",
                           fuel_mass_flow=float(interior_flow(force_t, force_n, mass)))


def test_free_own_turn_optimum_flown_in_time(interior):
    """``simulate`` flies the own-turn free optima in time, each sample on the path's own γ
    and γ̇ (numpy.gradient of its γ, Simpson in time), against the solver's pricing (the
    compact stencil, the trapezoid in speed). B (ends at 100 kPa) converges to it at second
    order: −1.1e-4, −2.8e-5 and −7.2e-6 at 6, 11 and 21 nodes. A (ends free) comes within
    −1.3e-3, +3.7e-4 and +4.5e-4: its corner, where the path meets the 100 kPa bound, is a
    turn that the two stencils spread differently however fine the nodes."""
    from types import SimpleNamespace

    from _force_only_map import CAPACITY

    from hyperascent.trajectory.simulate import simulate

    vehicle = SimpleNamespace(mass_properties=lambda f: SimpleNamespace(fuel_mass=f * CAPACITY))
    gaps = []
    for nodes in (6, 11):
        b = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=nodes, starts=4,
                            own_turn=True, dynamic_pressure_start=100e3,
                            dynamic_pressure_end=100e3)
        gaps.append(simulate(vehicle, b, trim_function=_force_trim).fuel_used / b.fuel_used - 1)
    assert abs(gaps[0]) < 2e-4 and abs(gaps[1]) < abs(gaps[0]) / 3.0
    a = optimize_ascent(interior, 7.0, 9.0, "free", 0.5, nodes=11, starts=4, own_turn=True)
    assert np.ptp(a.dynamic_pressure) > 40e3  # the path A shape: a climb through the corridor
    flown = simulate(vehicle, a, trim_function=_force_trim)
    assert flown.fuel_used / a.fuel_used - 1.0 == pytest.approx(3.7e-4, abs=2e-4)
