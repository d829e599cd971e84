"""The normal balance of a free path: the map's trim at an equivalent mass (session 21).

A map point is a trim on the constant-q climb at its own γ_q, γ̇_q (Eqs. 11–12);
a free path that turns otherwise needs another lift. With the cg fixed, the trim is
set by the forces per unit mass, so the map point with the same forces has the mass
ν m and the acceleration κ a / ν (``_free_normal``). These tests check the free-fall
normal acceleration against the WGS84 apparent gravity, the fixed point's limits
and balances, and the equivalence itself against full MAX-1B trims.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76
from hyperascent.constants import WGS84_ROTATION_RATE
from hyperascent.earth import gravity_ned
from hyperascent.errors import InputError
from hyperascent.flight.constant_q import flight_path_angle, flight_path_rate
from hyperascent.trajectory._free_normal import (
    free_fall_normal,
    free_fall_parts,
    map_normal,
    normal_equivalent,
)

EMPTY, CAPACITY = 19300.0, 23800.0  # MAX-1A/B, paper Table 1 [kg]
EQUATOR_RADIUS = 6378137.0  # WGS84 a [m]


def _point(mach: float, q: float):
    altitude = float(altitude_for_dynamic_pressure(q, mach))
    return altitude, mach * float(us76(altitude).speed_of_sound)


@settings(max_examples=25, deadline=None)
@given(mach=st.floats(3.0, 12.0), altitude=st.floats(15e3, 45e3))
def test_level_free_fall_is_apparent_gravity_less_centrifugal_and_coriolis(mach, altitude):
    """Due east on the equator at γ = 0: n_0 = g_down − V² / (a + h) − 2 Ω V exactly.

    g_down is the J2 gravitation plus the Earth's centrifugal term
    (``earth.gravity_ned``); the path's circle has the equator's radius a + h.
    """
    speed = mach * float(us76(altitude).speed_of_sound)
    expected = (float(gravity_ned(0.0, 0.0, altitude)[2])
                - speed**2 / (EQUATOR_RADIUS + altitude) - 2.0 * WGS84_ROTATION_RATE * speed)
    assert float(free_fall_normal(mach, altitude, 0.0)) == pytest.approx(expected, abs=1e-9)


@settings(max_examples=25, deadline=None)
@given(mach=st.floats(3.0, 12.0), altitude=st.floats(15e3, 45e3),
       angle=st.floats(-np.radians(4.0), np.radians(4.0)))
def test_free_fall_normal_scales_with_cos_gamma(mach, altitude, angle):
    """Within |γ| <= 4° the normal share is the level value times cos γ, to 1e-3 m/s²."""
    level = float(free_fall_normal(mach, altitude, 0.0))
    assert float(free_fall_normal(mach, altitude, angle)) == pytest.approx(
        level * np.cos(angle), abs=1e-3)


@settings(max_examples=30, deadline=None)
@given(mach=st.floats(3.0, 12.0), altitude=st.floats(15e3, 45e3),
       angle=st.floats(-np.radians(10.0), np.radians(10.0)))
def test_free_fall_parts_closed_form_is_the_equations_of_motion(mach, altitude, angle):
    """A cos γ + B in closed form (B = −2 Ω V) equals the EOM's n_0 to 1e-10 m/s² at any γ."""
    cosine, constant = free_fall_parts(mach, altitude)
    speed = mach * float(us76(altitude).speed_of_sound)
    assert float(constant) == pytest.approx(-2.0 * WGS84_ROTATION_RATE * speed, rel=1e-14)
    assert float(cosine * np.cos(angle) + constant) == pytest.approx(
        float(free_fall_normal(mach, altitude, angle)), abs=1e-10)


@settings(max_examples=30, deadline=None)
@given(mach=st.floats(4.5, 10.0), q=st.floats(50e3, 125e3), a=st.floats(0.1, 8.0),
       fraction=st.floats(0.0, 1.0))
def test_on_the_maps_own_turn_the_point_is_itself(mach, q, a, fraction):
    """γ = γ_q(a), γ̇ = γ̇_q(a), κ = 1: ν = 1, a' = a, f' = f."""
    altitude, speed = _point(mach, q)
    angle, rate = flight_path_angle(speed, a, q), flight_path_rate(speed, a, q)
    out = normal_equivalent(mach, speed, altitude, q, a, 1.0, angle, rate, fraction, EMPTY,
                            CAPACITY)
    assert float(out.mass_ratio) == pytest.approx(1.0, abs=1e-12)
    assert float(out.acceleration) == pytest.approx(a, rel=1e-12)
    assert float(out.fuel_fraction) == pytest.approx(fraction, abs=1e-11)


@settings(max_examples=30, deadline=None)
@given(mach=st.floats(4.5, 10.0), q=st.floats(50e3, 125e3), a=st.floats(0.1, 8.0),
       factor=st.floats(0.7, 1.3), turn=st.floats(-3.0, 3.0), fraction=st.floats(0.0, 1.0))
def test_the_equivalent_point_carries_the_paths_forces(mach, q, a, factor, turn, fraction):
    """ν m a' = m κ a (tangential) and ν N_map(a') = N_path (normal), f' = (ν m − m_e) / C.

    ``turn`` is V (γ̇ − γ̇_q) [m/s²]: positive a pull-up, which needs a heavier map
    point (ν > 1), negative a push-over (ν < 1).
    """
    altitude, speed = _point(mach, q)
    angle = flight_path_angle(speed, a, q)
    rate = flight_path_rate(speed, a, q) + turn / speed
    out = normal_equivalent(mach, speed, altitude, q, a, factor, angle, rate, fraction, EMPTY,
                            CAPACITY)
    ratio = float(out.mass_ratio)
    assert ratio * float(out.acceleration) == pytest.approx(factor * a, rel=1e-12)
    path = speed * rate + free_fall_normal(mach, altitude, angle)
    assert ratio * float(map_normal(mach, speed, altitude, out.acceleration, q)) == \
        pytest.approx(float(path), rel=1e-10)
    mass = EMPTY + fraction * CAPACITY
    assert float(out.fuel_fraction) == pytest.approx((ratio * mass - EMPTY) / CAPACITY,
                                                     abs=1e-12)


@pytest.mark.parametrize(("turn", "ratio", "fraction"), [(1.0, 1.108, 0.642),
                                                         (-1.0, 0.892, 0.359)])
def test_a_tenth_of_g_of_turn_moves_the_map_point_by_a_tenth_of_the_mass(turn, ratio, fraction):
    """MAX-1B at Mach 5, 80 kPa, 3 m/s², half tanks, ±1 m/s² of turn (n_0 ≈ 9.1 m/s²).

    The pull-up needs the map at 64 % fuel, above the MAX-1B maps' 0.3–0.5; the
    push-over at 36 %, inside them.
    """
    altitude, speed = _point(5.0, 80e3)
    angle, rate = flight_path_angle(speed, 3.0, 80e3), flight_path_rate(speed, 3.0, 80e3)
    out = normal_equivalent(5.0, speed, altitude, 80e3, 3.0, 1.0, angle, rate + turn / speed,
                            0.5, EMPTY, CAPACITY)
    assert float(out.mass_ratio) == pytest.approx(ratio, abs=1e-3)
    assert float(out.fuel_fraction) == pytest.approx(fraction, abs=1e-3)


def test_bad_masses_and_a_turn_beyond_weightlessness_are_named():
    altitude, speed = _point(5.0, 80e3)
    angle = flight_path_angle(speed, 3.0, 80e3)
    args = (5.0, speed, altitude, 80e3, 3.0, 1.0, angle)
    with pytest.raises(InputError, match="empty_mass"):
        normal_equivalent(*args, 0.0, 0.5, 0.0, CAPACITY)
    with pytest.raises(InputError, match="capacity"):
        normal_equivalent(*args, 0.0, 0.5, EMPTY, -1.0)
    with pytest.raises(InputError, match="flight_path_rate"):
        normal_equivalent(*args, -20.0 / speed, 0.5, EMPTY, CAPACITY)


#: MAX-1B trimmed with the path's own γ and γ̇ (``trim(..., flight_path_angle=γ,
#: flight_path_rate=dγ/dt)``) and at the equivalent map point (a', f', the constant-q
#: climb's γ_q and γ̇_q), session 21. Columns: M, q [Pa], a [m/s^2], f, γ − γ_q(a) [deg],
#: V (γ̇ − γ̇_q(a)) [m/s^2]; a' [m/s^2], f' [-]; fuel flow [kg/s] of the path's trim,
#: of the equivalent point's, and of the map point with the tangential balance alone
#: (κ a, f: what the free-altitude problem evaluates today).
NORMAL_TRIMS = (
    (5.0, 80e3, 3.0, 0.5, 0.0, 1.0, 2.707273, 0.641745, 6.156256, 6.156229, 6.010838),
    (5.0, 80e3, 3.0, 0.5, 0.0, -1.0, 3.362735, 0.358592, 5.887443, 5.887437, 6.010838),
    (4.6, 94.75e3, 3.3, 0.45, -1.5, 2.0, 2.525534, 0.717320, 5.473818, 5.473005, 5.350311),
    (6.0, 100e3, 5.0, 0.4, 1.0, -1.5, 6.162160, 0.203772, 12.707287, 12.706920, 13.044059),
)


def _equivalent_of(mach, q, a, f, offset_deg, turn):
    """The equivalent point of a stored case, κ from the analytic constant-q slope."""
    from hyperascent.flight.constant_q import altitude_derivatives
    from hyperascent.trajectory._free_gravity import gravity

    altitude, speed = _point(mach, q)
    angle = float(flight_path_angle(speed, a, q)) + np.radians(offset_deg)
    rate = float(flight_path_rate(speed, a, q)) + turn / speed
    _, level, _ = altitude_derivatives(speed, q)
    g = float(gravity(altitude))
    factor = (a + g * np.sin(angle)) / (a * (1.0 + g * float(level) / speed))
    return factor, angle, rate, normal_equivalent(mach, speed, altitude, q, a, factor, angle,
                                                  rate, f, EMPTY, CAPACITY)


def test_the_vehicle_on_its_own_turn_burns_what_it_burns_at_the_equivalent_point():
    """Full MAX-1B trims, ν from 0.84 to 1.21: the path's own (γ, γ̇) and the map point
    (a', f') agree to 0.015 %, while the tangential balance alone misses by 2.1–2.7 %.

    So the trim depends on the mass only through the forces per unit mass, and the
    map's fuel axis can carry the normal balance, where it spans f'.
    """
    for mach, q, a, f, offset, turn, a_eq, f_eq, own, equivalent, tangential in NORMAL_TRIMS:
        _, _, _, out = _equivalent_of(mach, q, a, f, offset, turn)
        assert float(out.acceleration) == pytest.approx(a_eq, abs=2e-6)
        assert float(out.fuel_fraction) == pytest.approx(f_eq, abs=2e-6)
        assert equivalent == pytest.approx(own, rel=2e-4)
        assert abs(tangential / own - 1.0) > 0.02


@pytest.mark.slow
def test_the_stored_normal_trims_are_the_vehicle_s():
    """Re-trim the pull-up at Mach 5 (+1 m/s² of turn) both ways (about a minute)."""
    from hyperascent import trim
    from hyperascent.vehicle import load_vehicle

    vehicle = load_vehicle("max1b")
    mach, q, a, f, offset, turn, _, _, own, equivalent, _ = NORMAL_TRIMS[0]
    _, angle, rate, out = _equivalent_of(mach, q, a, f, offset, turn)
    path = trim(vehicle, mach, q, a, f, flight_path_angle=angle, flight_path_rate=rate)
    point = trim(vehicle, mach, q, float(out.acceleration), float(out.fuel_fraction))
    assert path.converged and point.converged
    assert path.fuel_mass_flow == pytest.approx(own, rel=1e-4)
    assert point.fuel_mass_flow == pytest.approx(equivalent, rel=1e-4)
