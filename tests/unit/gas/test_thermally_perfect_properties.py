"""Property tests of the thermally perfect relations: conservation, entropy, reversibility."""

from __future__ import annotations

import math

import cantera
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from hyperascent.constants import AIR_MOLE_FRACTIONS, DEFAULT_MECHANISM
from hyperascent.errors import InputError
from hyperascent.gas.thermally_perfect import (
    max_deflection_tp,
    normal_shock_tp,
    oblique_shock_tp,
    prandtl_meyer_turn_tp,
)
from hyperascent.gas.thermo import ThermallyPerfectGas, air


def _products() -> ThermallyPerfectGas:
    solution = cantera.Solution(DEFAULT_MECHANISM)
    solution.TP = 300.0, 101325.0
    solution.set_equivalence_ratio(1.0, "H2", AIR_MOLE_FRACTIONS)
    solution.equilibrate("HP")
    return ThermallyPerfectGas.from_mass_fractions(solution.Y)


GASES = {"air": air(), "products": _products()}
SETTINGS = settings(max_examples=60, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow])


@st.composite
def upstream_states(draw, mach_min=1.0):
    """(gas name, Mach, T1) with the stagnation temperature below about 5500 K."""
    name = draw(st.sampled_from(sorted(GASES)))
    T1 = draw(st.floats(100.0, 2500.0))
    mach_max = min(12.0, math.sqrt((5500.0 / T1 - 1.0) / 0.2))
    near_one = draw(st.booleans())
    if near_one:
        mach = 1.0 + draw(st.floats(1e-7, 1e-2))
    else:
        mach = draw(st.floats(max(1.01, mach_min), max(mach_max, 1.02)))
    return name, max(mach, mach_min), T1


def _fit_jumps(gas, Ta, Tb):
    """|Jumps| of h [J/kg] and s [J/(kg K)] between the NASA-7 fits at breakpoints crossed.

    The relations integrate cp across a breakpoint (leaving out the fits' tiny
    mismatch there); ``gas.h`` and ``gas.s`` keep it, as Cantera does.
    """
    def h(a, T):
        return a[5] + sum(a[j] * T ** (j + 1) / (j + 1) for j in range(5))

    def s(a, T):
        return a[0] * math.log(T) + a[6] + sum(a[j] * T**j / j for j in range(1, 5))

    c = gas.coefficients
    jump_h = jump_s = 0.0
    for i, T in enumerate(gas.breakpoints):
        if min(Ta, Tb) <= T < max(Ta, Tb):
            jump_h += abs(h(c[i + 1], T) - h(c[i], T))
            jump_s += abs(s(c[i + 1], T) - s(c[i], T))
    return jump_h, jump_s


def _check_shock_conservation(gas, r, mach1, T1):
    """Mass, momentum (normal and tangential), energy, state equation and entropy across r."""
    R = gas.gas_constant
    p1 = 1e5
    rho1 = p1 / (R * T1)
    V1 = mach1 * float(gas.speed_of_sound(T1))
    beta, theta = float(r.wave_angle), float(r.deflection)
    T2 = float(r.temperature2)
    p2, rho2 = p1 * float(r.pressure_ratio), rho1 * float(r.density_ratio)
    V2 = float(r.mach2) * float(gas.speed_of_sound(T2))
    u1, w1 = V1 * math.sin(beta), V1 * math.cos(beta)
    u2, w2 = V2 * math.sin(beta - theta), V2 * math.cos(beta - theta)
    assert rho2 * u2 == pytest.approx(rho1 * u1, rel=1e-10, abs=1e-10 * rho1 * V1)
    assert p2 + rho2 * u2**2 == pytest.approx(p1 + rho1 * u1**2, rel=1e-10)
    assert w2 == pytest.approx(w1, rel=1e-10, abs=1e-10 * V1)
    jump_h, jump_s = _fit_jumps(gas, T1, T2)
    energy_scale = 0.5 * V1**2 + float(gas.cp(T1)) * T1
    energy_residual = float(gas.h(T2) - gas.h(T1)) + 0.5 * (V2**2 - V1**2)
    assert abs(energy_residual) <= 1e-10 * energy_scale + 1.001 * jump_h
    assert p2 / p1 == pytest.approx(rho2 / rho1 * T2 / T1, rel=1e-12)
    entropy_rise = float(gas.s(T2, p2) - gas.s(T1, p1))
    assert entropy_rise >= -1e-12 * R - jump_s
    assert float(r.total_pressure_ratio) == pytest.approx(math.exp(-entropy_rise / R),
                                                          rel=1e-9 + 1.001 * jump_s / R)
    assert float(r.total_pressure_ratio) <= 1.0 + 1e-12
    normal_mach2 = u2 / float(gas.speed_of_sound(T2))
    assert normal_mach2 <= 1.0 + 1e-9
    return entropy_rise, mach1 * math.sin(beta)


@SETTINGS
@given(upstream_states())
def test_normal_shocks_conserve_fluxes_and_raise_entropy(state):
    name, mach, T1 = state
    gas = GASES[name]
    r = normal_shock_tp(gas, mach, T1)
    entropy_rise, _ = _check_shock_conservation(gas, r, mach, T1)
    assert float(r.mach2) < 1.0
    assert float(r.pressure_ratio) > 1.0
    assert float(r.temperature_ratio) > 1.0
    if mach > 1.05:
        assert entropy_rise > 0.0


@SETTINGS
@given(upstream_states(), st.floats(0.0, 1.0), st.booleans())
def test_oblique_shocks_conserve_fluxes_and_raise_entropy(state, fraction, strong):
    name, mach, T1 = state
    gas = GASES[name]
    # On a breakpoint the two fits' cp differ by ~3e-7, so deflections below ~1e-8 rad give
    # the Mach wave there (test_tiny_deflection_on_a_breakpoint_gives_the_mach_wave).
    assume(fraction > 1e-6 or np.all(np.abs(T1 - gas.breakpoints) > 1e-9 * T1))
    theta = fraction * float(max_deflection_tp(gas, mach, T1))
    r = oblique_shock_tp(gas, mach, theta, T1, strong=strong)
    for field in ("wave_angle", "mach2", "pressure_ratio", "temperature_ratio", "density_ratio",
                  "total_pressure_ratio", "temperature2"):
        assert np.isfinite(getattr(r, field))
    entropy_rise, normal_mach = _check_shock_conservation(gas, r, mach, T1)
    assert float(r.deflection) == theta
    assert math.asin(1.0 / mach) - 1e-12 <= float(r.wave_angle) <= 0.5 * math.pi
    if normal_mach > 1.05:
        assert entropy_rise > 0.0
    if not strong:
        other = oblique_shock_tp(gas, mach, theta, T1, strong=True)
        assert float(r.wave_angle) <= float(other.wave_angle) + 1e-6


@SETTINGS
@given(st.floats(1.1, 5.0 / 3.0), st.floats(1.0 + 1e-6, 12.0), st.floats(0.0, 0.999), st.booleans())
def test_constant_cp_oblique_shocks_match_the_closed_form(gamma, mach, fraction, strong):
    T1 = 100.0
    assume(T1 * (1.0 + 0.5 * (gamma - 1.0) * mach * mach) < 5500.0)
    gas = ThermallyPerfectGas.calorically_perfect(gamma, 287.0)
    theta = fraction * float(max_deflection_tp(gas, mach, T1))
    r = oblique_shock_tp(gas, mach, theta, T1, strong=strong)
    # Closed form from the computed wave angle (Anderson, MCF Eqs. 4.17, 3.57, 3.53).
    beta = float(r.wave_angle)
    mn2 = (mach * math.sin(beta)) ** 2
    theta_of_beta = math.atan2(2.0 * (mn2 - 1.0) / math.tan(beta),
                               mach * mach * (gamma + math.cos(2.0 * beta)) + 2.0)
    assert theta_of_beta == pytest.approx(theta, rel=1e-8, abs=1e-12)
    pressure = 1.0 + 2.0 * gamma / (gamma + 1.0) * (mn2 - 1.0)
    density = (gamma + 1.0) * mn2 / ((gamma - 1.0) * mn2 + 2.0)
    assert float(r.pressure_ratio) == pytest.approx(pressure, rel=1e-8)
    assert float(r.density_ratio) == pytest.approx(density, rel=1e-8)
    assert float(r.temperature_ratio) == pytest.approx(pressure / density, rel=1e-8)


@st.composite
def turns(draw):
    name, mach, T1 = draw(upstream_states())
    return name, mach, T1, draw(st.floats(1e-6, 0.4)), draw(st.floats(-0.4, 0.4))


def _turn_or_reject(gas, mach, T1, angle):
    try:
        return prandtl_meyer_turn_tp(gas, mach, T1, angle)
    except InputError as error:
        assume(error.name != "turn_angle")  # beyond the sonic or 50 K limit
        raise


@SETTINGS
@given(turns())
def test_turning_back_returns_the_start_state_and_turns_add(case):
    name, mach, T1, a, b = case
    gas = GASES[name]
    # cp (so the speed of sound) of the fits jumps by ~3e-7 at a breakpoint: a round trip
    # that ends on the other side of it by a rounding error would change M by ~5e-8.
    assume(np.all(np.abs(T1 - gas.breakpoints) > 1e-9 * T1))
    one = _turn_or_reject(gas, mach, T1, a)
    back = prandtl_meyer_turn_tp(gas, float(one.mach2), float(one.temperature2), -a)
    assert float(back.mach2) == pytest.approx(mach, rel=1e-9, abs=1e-9)
    assert float(back.temperature2) == pytest.approx(T1, rel=1e-11)
    assert float(one.pressure_ratio * back.pressure_ratio) == pytest.approx(1.0, rel=1e-10)
    two = _turn_or_reject(gas, float(one.mach2), float(one.temperature2), b)
    both = _turn_or_reject(gas, mach, T1, a + b)
    assert float(both.temperature2) == pytest.approx(float(two.temperature2), rel=1e-10)
    assert float(both.mach2) == pytest.approx(float(two.mach2), rel=1e-9)
    assert float(both.pressure_ratio) == pytest.approx(
        float(one.pressure_ratio * two.pressure_ratio), rel=1e-9)


@SETTINGS
@given(turns())
@example(("air", 1.000001, 100.0, 0.25, 1e-10))  # found by hypothesis in CI: a sonic start
def test_turns_are_isentropic_and_keep_total_enthalpy(case):
    name, mach, T1, _, angle = case
    gas = GASES[name]
    r = _turn_or_reject(gas, mach, T1, angle)
    T2 = float(r.temperature2)
    V1 = mach * float(gas.speed_of_sound(T1))
    V2 = float(r.mach2) * float(gas.speed_of_sound(T2))
    assert np.isfinite([T2, V2, float(r.pressure_ratio), float(r.density_ratio)]).all()
    assert float(r.mach2) >= 1.0 - 1e-9
    jump_h, jump_s = _fit_jumps(gas, T1, T2)
    residual = float(gas.h(T2) - gas.h(T1)) + 0.5 * (V2**2 - V1**2)
    assert abs(residual) <= 1e-10 * (0.5 * V1**2 + float(gas.cp(T1)) * T1) + 1.001 * jump_h
    p2 = 1e5 * float(r.pressure_ratio)
    entropy_change = float(gas.s(T2, p2) - gas.s(T1, 1e5))
    assert abs(entropy_change) <= 1e-11 * gas.gas_constant + 1.001 * jump_s
    if abs(angle) > 1e-9:
        assert (T2 < T1) == (angle > 0.0)
    else:
        # a tiny turn changes T little, but not in proportion to the angle near M = 1: there
        # nu ~ (M - 1)^(3/2), so |1 - T2/T1| ~ 0.39 |angle|^(2/3) from a sonic start (gamma 1.4)
        assert abs(T2 / T1 - 1.0) <= 1e-8 + 0.5 * abs(angle) ** (2.0 / 3.0)


@SETTINGS
@given(st.floats(1.1, 5.0 / 3.0), st.floats(1.0, 6.0), st.floats(-1.0, 1.0))
def test_constant_cp_turns_match_the_closed_form(gamma, mach, fraction):
    T1 = 300.0
    k = (gamma + 1.0) / (gamma - 1.0)

    def nu(m):
        m = max(m, 1.0)  # M2 = 1 - 1e-16 after compressing to the sonic limit
        root = math.sqrt(m * m - 1.0)
        return math.sqrt(k) * math.atan(root / math.sqrt(k)) - math.atan(root)

    def temperature_ratio(m1, m2):
        return (1.0 + 0.5 * (gamma - 1.0) * m1 * m1) / (1.0 + 0.5 * (gamma - 1.0) * m2 * m2)

    gas = ThermallyPerfectGas.calorically_perfect(gamma, 287.0)
    angle = fraction * (nu(mach) if fraction < 0.0 else 0.3)
    r = _turn_or_reject(gas, mach, T1, angle)
    # nu(M2) - nu(M1) is the turn; M2 computed by us, checked through the closed form.
    assert nu(float(r.mach2)) - nu(mach) == pytest.approx(angle, abs=1e-11)
    ratio = temperature_ratio(mach, float(r.mach2))
    assert float(r.temperature_ratio) == pytest.approx(ratio, rel=1e-12)
    assert float(r.pressure_ratio) == pytest.approx(ratio ** (gamma / (gamma - 1.0)), rel=1e-11)


@pytest.mark.parametrize("theta", [1e-300, 1e-12, 1e-9])
def test_tiny_deflection_on_a_breakpoint_gives_the_mach_wave(theta):
    gas = GASES["air"]
    r = oblique_shock_tp(gas, 2.0, theta, 1000.0)
    assert float(r.wave_angle) == pytest.approx(math.asin(0.5), abs=1e-7)
    assert float(r.pressure_ratio) == pytest.approx(1.0, abs=1e-7)
