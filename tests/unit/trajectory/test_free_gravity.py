"""Gravity along a free-altitude path: the equivalent constant-q acceleration κ a (session 20).

The map is trimmed on constant-q climbs (γ_q of Eq. 10 on the constant-q path);
a free path at the same (M, q) flies its own γ and needs the thrust minus drag of
a (1 + g s / V) instead of a (1 + g s_q / V). These tests check κ's limits, its
agreement with the tangential balance computed independently (the analytic
constant-q slope of ``flight.constant_q`` and a fine difference of the path),
and its effect on the optimisers.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from _models import QuadraticModel
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.flight.constant_q import altitude_derivatives
from hyperascent.maps import load_map
from hyperascent.trajectory._free_gravity import gravity, level_slope
from hyperascent.trajectory._optimize_free import free_path
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.surrogate import Surrogate


@settings(max_examples=30, deadline=None)
@given(q=st.floats(20e3, 150e3), mach_start=st.floats(3.0, 9.0), span=st.floats(0.2, 4.0),
       nodes=st.integers(2, 40))
def test_on_a_constant_q_path_the_factor_is_exactly_one(q, mach_start, span, nodes):
    """Both slopes use the same stencil on the same points: κ = 1 to the last bit."""
    mach = np.linspace(mach_start, mach_start + span, nodes)
    path = free_path(mach, np.full(nodes, q), gravity=True)
    assert np.array_equal(path.acceleration_factor, np.ones(nodes))


def _smooth_path(nodes: int):
    """q from 95 to 60 kPa and back up over Mach 5 -> 6: climbing, then descending."""
    mach = np.linspace(5.0, 6.0, nodes)
    return mach, 60e3 + 35e3 * (2.0 * (mach - 5.0) - 1.0) ** 2


def _tangential_balance(mach, q, acceleration):
    """a_eq from (T − D)/m = a + g sin γ = a_eq (1 + g h'_q / V), independently of the stencil.

    h'_q: the analytic constant-q slope (US 1976 layer formulas); the path's
    dh/dV: a central difference in Mach of step 1e-5 of h(q(M), M) and V(M).
    """
    def point(m):
        q_m = 60e3 + 35e3 * (2.0 * (m - 5.0) - 1.0) ** 2  # _smooth_path's q(M)
        p = free_path(np.atleast_1d(m), np.atleast_1d(q_m))
        return p.speed[0], p.altitude[0]

    out = []
    for m, q_m, a in zip(mach, q, acceleration, strict=True):
        (v_up, h_up), (v_down, h_down) = point(m + 1e-5), point(m - 1e-5)
        v, h = point(m)
        slope = (h_up - h_down) / (v_up - v_down)
        _, level, _ = altitude_derivatives(v, q_m)
        g = float(gravity(h))
        out.append((a + g * a * slope / v) / (1.0 + g * float(level) / v))
    return np.array(out)


def test_the_factor_is_the_tangential_balance_to_second_order_in_the_node_spacing():
    """Inner nodes of a smooth path: κ a against the balance above, errors falling ~4x per
    halving of the Mach step (the chord's and the level chord's errors are O(ΔM²))."""
    errors = []
    for nodes in (11, 21, 41):
        mach, q = _smooth_path(nodes)
        path = free_path(mach, q, gravity=True)
        a = np.full(nodes, 4.0)
        exact = _tangential_balance(mach, q, a)
        errors.append(np.max(np.abs(path.acceleration_factor[1:-1] * 4.0 - exact[1:-1])))
    # the correction itself is large here: κ spans 0.34 (a_eq from about 3.3 to 4.7 m/s^2)
    mach, q = _smooth_path(21)
    kappa = free_path(mach, q, gravity=True).acceleration_factor
    assert np.ptp(kappa) > 0.3
    # measured 9.3e-3, 2.4e-3, 5.9e-4 m/s^2 (0.2 % of a_eq at 11 nodes)
    assert errors[0] < 1.2e-2 and errors[1] < 0.3 * errors[0] and errors[2] < 0.3 * errors[1]


def test_climbing_needs_more_thrust_and_descending_less():
    """Climbing faster than the constant-q climb: κ > 1; slower (or descending): κ < 1."""
    mach, q = _smooth_path(21)
    path = free_path(mach, q, gravity=True)
    level = level_slope(mach, q, path.speed, path.altitude)
    slope = np.gradient(path.altitude, path.speed)
    inner = slice(2, -2)
    assert np.all(np.sign(path.acceleration_factor[inner] - 1.0)
                  == np.sign(slope[inner] - level[inner]))


#: A model whose fuel flow falls with q (the MAX-1B trend) and rises with a.
FALLING = QuadraticModel(mach_slope=0.1, mass_sensitivity=0.3, top=5.0, lightening=0.5,
                         pressure_slope=-0.4)


@pytest.mark.parametrize("solver", ["slsqp", "ipopt"])
def test_with_fixed_ends_gravity_keeps_the_constant_q_optimum(solver):
    """Ends held at 100 kPa, flow falling with q: any excursion climbs and descends again, and
    with gravity accounted the climb is paid for; the optimum is the 100 kPa one (κ = 1)."""
    common = dict(nodes=9, spacing="mach")
    constant = optimize_ascent(FALLING, 5.0, 6.0, 100e3, 0.5, "direct", **common).fuel_used
    free = optimize_ascent(FALLING, 5.0, 6.0, "free", 0.5, "direct", nodes=9,
                           dynamic_pressure_bounds=(50e3, 100e3), dynamic_pressure_start=100e3,
                           dynamic_pressure_end=100e3, solver=solver)
    assert free.fuel_used == pytest.approx(constant, rel=1e-8)
    assert np.allclose(free.dynamic_pressure, 100e3, rtol=1e-6)


def test_an_open_start_takes_the_energy_of_a_higher_start():
    """Mach to Mach with the first altitude free: at the same Mach number a higher start has
    more energy, g Δh and (above 20 km, where the air warms with height) a faster start.
    Without gravity only the speed is credited; with it the height too, so the open start's
    gain over a start held at 100 kPa grows (toy model, Mach 5 -> 6: 4.4 % -> 12.8 %). Held,
    the path stays at 100 kPa with and without gravity (κ = 1 there)."""
    model = dataclasses.replace(FALLING, pressure_slope=-0.05)
    common = dict(nodes=9, dynamic_pressure_bounds=(50e3, 100e3))
    runs = {}
    for gravity_on in (True, False):
        runs[gravity_on] = [optimize_ascent(model, 5.0, 6.0, "free", 0.5, "direct",
                                            climb_gravity=gravity_on, **common, **held)
                            for held in ({}, {"dynamic_pressure_start": 100e3})]
    for open_start, held in runs.values():
        assert open_start.dynamic_pressure[0] == pytest.approx(50e3, rel=1e-6)
        assert np.allclose(held.dynamic_pressure, 100e3, rtol=1e-6)
        assert np.all(np.abs(open_start.flight_path_angle) <= np.radians(4.0) * (1 + 1e-6))
    assert runs[True][1].fuel_used == pytest.approx(runs[False][1].fuel_used, rel=1e-10)
    gain = {k: 1.0 - v[0].fuel_used / v[1].fuel_used for k, v in runs.items()}
    assert gain[False] == pytest.approx(0.044, abs=0.002)
    assert gain[True] == pytest.approx(0.128, abs=0.002)


#: Full MAX-1B trims at a flight-path angle other than the constant-q climb's (session 20,
#: `hyperascent trim --vehicle max1b --mach M --q-kpa Q --accel A --fuel F --gamma-deg G`, all
#: ram mode): (M, q [Pa], a [m/s^2], f, γ [deg], fuel flow [kg/s]). The constant-q climb flies
#: 1.31 deg at the first two, 0.98 at the third.
TRIMS_AT_GAMMA = ((4.6, 94.75e3, 3.3, 0.5, 0.5, 5.57842), (4.6, 94.75e3, 3.3, 0.5, -2.0, 5.21067),
                  (5.0, 80e3, 3.0, 0.5, 3.0, 6.37929), (6.0, 100e3, 5.0, 0.45, -1.0, 12.55319))
REFINED_MAP = (Path(__file__).resolve().parents[3] / "examples" / "data"
               / "max1b_refined_q50-100_mach4.5-7.nc")


def _equivalent(mach, q, a, gamma_deg):
    """a_eq of the tangential balance with the analytic constant-q slope [m/s^2]."""
    node = free_path(np.array([mach]), np.array([q]))
    speed, altitude = node.speed[0], node.altitude[0]
    _, level, _ = altitude_derivatives(speed, q)
    g = float(gravity(altitude))
    return (a + g * np.sin(np.radians(gamma_deg))) / (1.0 + g * float(level) / speed)


def test_trims_at_the_path_s_own_gamma_are_the_map_s_at_the_equivalent_acceleration():
    """The correction against the full vehicle: at γ 0.8-2.0 deg from the constant-q climb's
    the refined map's surrogate at a misses the trims by 2.0-9.3 %, at a_eq by 0.07-1.1 %
    (its fit error: 0.33 % RMS on session 14's re-trims, docs/studies.md)."""
    surrogate = Surrogate.from_map(load_map(REFINED_MAP))
    for mach, q, a, f, gamma_deg, trimmed in TRIMS_AT_GAMMA:
        at_a = float(surrogate.fuel_mass_flow(mach, a, f, q)) / trimmed - 1.0
        at_equivalent = float(surrogate.fuel_mass_flow(
            mach, _equivalent(mach, q, a, gamma_deg), f, q)) / trimmed - 1.0
        assert abs(at_a) > 0.019
        assert abs(at_equivalent) < 0.012
        assert abs(at_equivalent) < 0.25 * abs(at_a)


#: The same vehicle trimmed on the constant-q climb (no --gamma-deg) at the equivalent
#: acceleration of each of TRIMS_AT_GAMMA (a_eq [m/s^2], fuel flow [kg/s]; session 20).
TRIMS_AT_EQUIVALENT = ((3.170985, 5.57865), (2.772610, 5.21210), (3.325222, 6.37869),
                       (4.650731, 12.55826))


def test_the_vehicle_at_gamma_burns_what_it_burns_at_the_equivalent_constant_q_acceleration():
    """The tangential balance in the full vehicle model, without the surrogate: trimmed at
    (a, γ) and at (a_eq, γ_q(a_eq)) the fuel flows agree to 0.004-0.04 % (the normal balance,
    m g cos γ and the Earth's rotation, differ by a share of 1e-4)."""
    for (mach, q, a, _f, gamma_deg, at_gamma), (equivalent, at_level) in zip(
            TRIMS_AT_GAMMA, TRIMS_AT_EQUIVALENT, strict=True):
        assert _equivalent(mach, q, a, gamma_deg) == pytest.approx(equivalent, abs=2e-6)
        assert at_gamma == pytest.approx(at_level, rel=5e-4)


@pytest.mark.slow
def test_the_stored_trims_at_gamma_are_the_vehicle_s():
    """Re-trim the steepest pair (γ = −2 deg at Mach 4.6; about a minute on one core)."""
    from hyperascent import trim
    from hyperascent.vehicle import load_vehicle

    vehicle = load_vehicle("max1b")
    mach, q, a, f, gamma_deg, at_gamma = TRIMS_AT_GAMMA[1]
    equivalent, at_level = TRIMS_AT_EQUIVALENT[1]
    down = trim(vehicle, mach=mach, dynamic_pressure=q, acceleration=a, fuel_fraction=f,
                flight_path_angle=np.radians(gamma_deg))
    level = trim(vehicle, mach=mach, dynamic_pressure=q, acceleration=equivalent,
                 fuel_fraction=f)
    assert down.converged and level.converged
    assert down.fuel_mass_flow == pytest.approx(at_gamma, rel=1e-4)
    assert level.fuel_mass_flow == pytest.approx(at_level, rel=1e-4)


def test_the_message_reports_the_turn_the_map_does_not_hold():
    """The lift beyond the map's constant-q rate, m V (dγ/dt − dγ_q/dt): an open start that
    descends and pulls up reports it; a path held at one q reports next to none (the nodes'
    difference of γ against Eq. 12)."""
    import re

    from hyperascent.trajectory._free_gravity import turn_excess

    model = dataclasses.replace(FALLING, pressure_slope=-0.05)
    common = dict(nodes=9, dynamic_pressure_bounds=(50e3, 100e3))
    open_start = optimize_ascent(model, 5.0, 6.0, "free", 0.5, "direct", **common)
    held = optimize_ascent(model, 5.0, 6.0, "free", 0.5, "direct", dynamic_pressure_start=100e3,
                           dynamic_pressure_end=100e3, **common)

    def reported(path):
        return float(re.search(r"dγ_q/dt\): up to ([-+0-9.e]+) m/s\^2", path.message).group(1))

    kappa = free_path(np.asarray(open_start.mach), np.asarray(open_start.dynamic_pressure),
                      gravity=True).acceleration_factor
    excess = turn_excess(open_start.speed, open_start.acceleration, open_start.dynamic_pressure,
                         open_start.flight_path_angle, kappa)
    assert reported(open_start) == pytest.approx(excess[np.argmax(np.abs(excess))], rel=2e-3)
    assert abs(reported(open_start)) > 1.0
    assert abs(reported(held)) < 0.05


def test_a_bad_climb_gravity_is_named():
    from hyperascent.errors import InputError

    with pytest.raises(InputError, match="climb_gravity"):
        optimize_ascent(FALLING, 5.0, 6.0, "free", 0.5, "direct", nodes=5, climb_gravity="yes")

