"""Unit tests of the wave-tracking inlet: conservation, forces, capture, friction, errors."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hyperascent as ha
from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76
from hyperascent.errors import InputError
from hyperascent.gas.friction import van_driest_ii_average_cf
from hyperascent.gas.thermally_perfect import oblique_shock_tp, prandtl_meyer_turn_tp
from hyperascent.gas.thermo import air
from hyperascent.propulsion.inlet import InletError, solve_inlet

GAS = air()
MAX1A = ha.Vehicle.from_preset("max1a").flowpath
MAX1B = ha.Vehicle.from_preset("max1b").flowpath
FAST = {"fan_waves": 2, "min_strength": 1e-3}


def freestream(mach, q=1e5):
    atm = us76(float(altitude_for_dynamic_pressure(q, mach)))
    return float(atm.pressure), float(atm.temperature)


def solve(mach, alpha_deg=0.0, flowpath=MAX1A, **kw):
    p, t = freestream(mach)
    return solve_inlet(flowpath, mach, p, t, math.radians(alpha_deg), **kw)


@pytest.fixture(scope="module")
def mach8():
    return solve(8.0, 1.0, fan_waves=4)


@pytest.fixture(scope="module")
def mach8_inviscid():
    return solve(8.0, 1.0, fan_waves=4, viscous=False)


def test_fluxes_balance_the_wall_forces(mach8):
    """Control volume: nose plane (x_t = 0, up to the lip streamline), open top to the lip,
    body side and cowl inner to station 2, station-2 plane.

    Inflow - outflow - spill = force of the gas on the walls.
    """
    sol, x2 = mach8.solution, 13.5
    f_in, f_out, f_spill = sol.fluxes(0.0), sol.fluxes(x2), mach8.spill_fluxes
    low, up = sol.wall_force("lower"), sol.wall_force("upper")
    for key in ("mass", "energy"):
        assert f_in[key] - f_out[key] - f_spill[key] == pytest.approx(0.0, abs=5e-3 * f_in[key])
    scale = f_in["momentum_x"]
    res_x = f_in["momentum_x"] - f_out["momentum_x"] - f_spill["momentum_x"]
    res_y = f_in["momentum_y"] - f_out["momentum_y"] - f_spill["momentum_y"]
    assert res_x == pytest.approx(low[0] + up[0], abs=5e-3 * scale)
    assert res_y == pytest.approx(low[1] + up[1], abs=5e-3 * scale)
    # and the spilled mass is the capture deficit
    assert f_spill["mass"] * mach8.width == pytest.approx(mach8.spillage, rel=5e-3)


def test_capture_reference_is_the_entrance_stream_tube(mach8):
    sol, fs = mach8.solution, mach8.freestream
    assert mach8.capture_mass_flow == pytest.approx(sol.fluxes(0.0)["mass"] * mach8.width,
                                                    rel=1e-12)
    a = math.radians(1.0)
    tube = MAX1A.capture_height * math.cos(a) + 11.0 * math.sin(a)
    assert mach8.capture_mass_flow == pytest.approx(
        fs.density(GAS) * fs.speed(GAS) * MAX1A.width * tube, rel=1e-12)
    assert mach8.spillage == pytest.approx(mach8.capture_mass_flow - mach8.mass_flow)
    assert mach8.mass_capture_ratio == pytest.approx(mach8.mass_flow / mach8.capture_mass_flow)


def test_station_2_average_carries_the_captured_flow(mach8):
    s2 = mach8.station_2
    assert mach8.height_2 == pytest.approx(MAX1A.isolator_height, rel=1e-12)
    mdot = s2.density(GAS) * s2.speed(GAS) * mach8.height_2 * mach8.width
    assert mdot == pytest.approx(mach8.mass_flow, rel=1e-9)
    assert s2.flow_angle == 0.0 and s2.mach > 1.0
    # adiabatic inviscid walls: the averaged flow keeps the freestream total enthalpy
    assert s2.total_enthalpy(GAS) == pytest.approx(mach8.freestream.total_enthalpy(GAS),
                                                   rel=1e-9)
    ds = s2.entropy(GAS) - mach8.freestream.entropy(GAS)
    assert mach8.total_pressure_recovery == pytest.approx(math.exp(-ds / GAS.gas_constant))
    assert 0.0 < mach8.total_pressure_recovery < 1.0
    assert mach8.pressure_nonuniformity > 0.0 and mach8.mach_nonuniformity > 0.0


def test_first_ramp_carries_the_exact_wedge_pressure(mach8_inviscid):
    """The nose shock of a 4.7 deg ramp at alpha = 1 deg: a 5.7 deg thermally perfect wedge."""
    fs = mach8_inviscid.freestream
    shock = oblique_shock_tp(GAS, fs.mach, math.radians(5.7), fs.temperature)
    p1 = fs.pressure * float(shock.pressure_ratio)
    (x0, z0), (x1, z1) = MAX1A.body_side[:2]
    f = mach8_inviscid.surfaces["ramp 1"].pressure_force_b
    # gas below the ramp, normal into the gas n = (tz, -tx) for a wall running aft
    assert f[0] == pytest.approx(-(p1 - fs.pressure) * (z1 - z0) * MAX1A.width, rel=1e-9)
    assert f[2] == pytest.approx((p1 - fs.pressure) * (x1 - x0) * MAX1A.width, rel=1e-9)


def test_surface_pressure_forces_are_the_tracker_wall_forces(mach8_inviscid):
    """Gauge body-axis forces map back to the tracker's absolute per-depth forces."""
    res, w = mach8_inviscid, MAX1A.width
    sol, p_ref = res.solution, res.freestream.pressure
    body = sum(res.surfaces[n].pressure_force_b for n in ("ramp 1", "ramp 2", "shoulder 1"))
    cowl = res.surfaces["cowl internal ramp"].pressure_force_b
    (fx_l, fy_l), (fx_u, fy_u) = sol.wall_force("lower"), sol.wall_force("upper")
    low, upw = sol.walls["lower"], sol.walls["upper"]
    dy_l, dx_l = low.y_at(13.5) - low.y_at(0.0), 13.5
    dy_u, dx_u = upw.y_at(13.5) - upw.y_at(11.0), 2.5
    assert body[0] == pytest.approx(-w * (fx_l - p_ref * dy_l), rel=1e-9)
    assert body[2] == pytest.approx(w * (fy_l + p_ref * dx_l), rel=1e-9)
    assert cowl[0] == pytest.approx(-w * (fx_u + p_ref * dy_u), rel=1e-6, abs=1e-6)
    assert cowl[2] == pytest.approx(w * (fy_u - p_ref * dx_u), rel=1e-9)
    force, moment = res.force_b, res.moment_b
    assert force == pytest.approx(sum(s.force_b for s in res.surfaces.values()))
    assert moment == pytest.approx(sum(s.moment_b for s in res.surfaces.values()))
    assert all(np.all(s.friction_force_b == 0.0) for s in res.surfaces.values())


def test_surfaces_are_named_after_the_flowpath(mach8):
    assert set(mach8.surfaces) == {"ramp 1", "ramp 2", "shoulder 1", "cowl internal ramp",
                                   "cowl outer"}
    # the ramps lift the body (gas below, z down) and the captured flow pushes the cowl down
    assert mach8.surfaces["ramp 2"].pressure_force_b[2] < 0.0
    assert mach8.surfaces["cowl internal ramp"].pressure_force_b[2] > 0.0


def test_friction_on_the_first_ramp_is_a_van_driest_plate(mach8, mach8_inviscid):
    """Ramp 1 is one uniform piece from the nose: tau = q C_F(Re_L) up to the start term."""
    st1 = mach8.solution.wall_pressure("lower").states[0]
    (x0, z0), (x1, z1) = MAX1A.body_side[:2]
    length = math.hypot(x1 - x0, z1 - z0)
    rho, u, t = st1.density(GAS), st1.speed(GAS), st1.temperature
    mu = 1.458e-6 * t**1.5 / (t + 110.4)
    c_f = float(van_driest_ii_average_cf(rho * u * length / mu, st1.mach, t,
                                         gamma=float(GAS.gamma(t))))
    drag = 0.5 * rho * u * u * c_f * length * MAX1A.width
    ff = mach8.surfaces["ramp 1"].friction_force_b
    assert math.hypot(ff[0], ff[2]) == pytest.approx(drag, rel=1e-4)
    assert ff[0] < 0.0 and ff[2] > 0.0  # along the wall, aft and down
    for name, s in mach8.surfaces.items():
        assert s.friction_force_b[0] < 0.0, name
        assert s.pressure_force_b == pytest.approx(mach8_inviscid.surfaces[name].pressure_force_b)


def test_a_cold_wall_has_more_friction():
    hot, cold = solve(8.0, **FAST), solve(8.0, wall_temperature=300.0, **FAST)
    fr_hot = hot.surfaces["ramp 2"].friction_force_b[0]
    fr_cold = cold.surfaces["ramp 2"].friction_force_b[0]
    assert fr_cold < fr_hot < 0.0


def test_cowl_outer_sees_the_spilled_flow(mach8):
    """Spilling at Mach 8: the flow outside the lip has been turned by the ramp shocks."""
    first = mach8.cowl_outer_states[0]
    assert first.flow_angle == pytest.approx(
        math.atan2(1.80099658 - 1.68, 11.56924414 - 11.0), rel=1e-6)
    assert mach8.shock_positions["ramp 1"] > 0.0
    # each cowl-outer state follows its segment
    pts = np.column_stack([-MAX1A.cowl_outer[:, 0], MAX1A.cowl_outer[:, 1]])
    angles = np.arctan2(np.diff(pts[:, 1]), np.diff(pts[:, 0]))
    assert [s.flow_angle for s in mach8.cowl_outer_states] == pytest.approx(list(angles))


def test_cowl_outer_pressure_follows_the_two_ramp_shocks_and_a_fan():
    """Mach 8, alpha 0: both ramp shocks pass outside the lip, so the cowl meets the flow behind
    the 4.7 and 11.9 deg wedges (16.6 deg) and its 12.0 deg first face expands it by 4.6 deg."""
    res = solve(8.0, 0.0, viscous=False, **FAST)
    assert min(res.shock_positions.values()) > 0.0
    fs = res.freestream
    (x0, z0), (x1, z1), (x2, z2) = MAX1A.body_side[:3]
    th1, th2 = math.atan2(z1 - z0, x0 - x1), math.atan2(z2 - z1, x1 - x2)
    s1 = oblique_shock_tp(GAS, fs.mach, th1, fs.temperature)
    s2 = oblique_shock_tp(GAS, float(s1.mach2), th2 - th1, float(s1.temperature2))
    p_ramp2 = fs.pressure * float(s1.pressure_ratio * s2.pressure_ratio)
    first = res.cowl_outer_states[0]
    fan = prandtl_meyer_turn_tp(GAS, float(s2.mach2), float(s2.temperature2),
                                th2 - first.flow_angle)
    assert first.pressure == pytest.approx(p_ramp2 * float(fan.pressure_ratio), rel=1e-6)
    # each later face expands the flow where it turns away from it (the flat bottom, the
    # boattail) and compresses it where it turns into it (the outer line following the
    # diverging cowl nozzle); the spilled flow still lifts the cowl (paper §IV.A)
    states = res.cowl_outer_states
    turns = [(b.flow_angle - a.flow_angle, b.pressure / a.pressure)
             for a, b in itertools.pairwise(states)]
    assert any(turn > 0 for turn, _ in turns) and any(turn < 0 for turn, _ in turns)
    for turn, ratio in turns:
        assert (ratio > 1.0) == (turn > 0.0), (turn, ratio)
    assert res.surfaces["cowl outer"].pressure_force_b[2] < 0.0


def test_capture_rises_with_mach_to_shock_on_lip():
    ratios, ramp1 = [], []
    for mach in (7.0, 8.0, 11.0, 12.5):
        res = solve(mach, **FAST)
        ratios.append(res.mass_capture_ratio)
        ramp1.append(res.shock_positions["ramp 1"])
        assert res.mass_flow <= res.capture_mass_flow * (1.0 + 2e-3)
    assert ratios == sorted(ratios)
    assert ramp1 == sorted(ramp1, reverse=True)
    assert ratios[1] < 0.8  # Mach 8 spills (PHYSICS.md §Vehicle)
    assert ramp1[2] > 0.0 > ramp1[3]  # the nose shock crosses the lip between Mach 11 and 12.5
    assert ratios[3] == pytest.approx(1.0, abs=2e-3)


def test_alpha_raises_the_captured_flow_and_station_2_pressure():
    low, high = solve(8.0, 0.0, **FAST), solve(8.0, 1.0, **FAST)
    assert high.mass_flow > low.mass_flow
    assert high.station_2.pressure > low.station_2.pressure
    assert high.surfaces["ramp 1"].pressure_force_b[2] < low.surfaces["ramp 1"].pressure_force_b[2]


def test_max1b_at_mach_5():
    res = solve(5.0, 0.0, flowpath=MAX1B, **FAST)
    assert 0.0 < res.mass_capture_ratio < 1.0
    assert res.station_2.mach > 1.0 and res.station_2.pressure > res.freestream.pressure
    assert 0.0 < res.total_pressure_recovery < 1.0


@settings(max_examples=6, deadline=None)
@given(mach=st.floats(7.0, 11.0), alpha_deg=st.floats(-0.5, 1.0))
def test_capture_never_exceeds_the_reference(mach, alpha_deg):
    res = solve(mach, alpha_deg, fan_waves=1, min_strength=1e-2, viscous=False)
    assert res.mass_flow <= res.capture_mass_flow * (1.0 + 5e-3)
    assert res.spill_fluxes["mass"] >= 0.0
    assert res.station_2.pressure > res.freestream.pressure
    assert 0.0 < res.total_pressure_recovery < 1.0


@pytest.mark.parametrize(("name", "kwargs"), [
    ("mach", {"mach": 0.9}),
    ("pressure", {"pressure": -1.0}),
    ("temperature", {"temperature": 20.0}),
    ("alpha", {"alpha": -0.5}),
    ("fan_waves", {"fan_waves": 0}),
    ("min_strength", {"min_strength": 0.0}),
    ("gas", {"gas": "air"}),
])
def test_bad_inputs_name_the_field(name, kwargs):
    args = {"mach": 8.0, "pressure": 2500.0, "temperature": 222.0, "alpha": 0.0, **kwargs}
    with pytest.raises(InputError, match=name):
        solve_inlet(MAX1A, **args)


def test_no_regular_solution_is_an_inlet_error():
    with pytest.raises(InletError, match="inlet at M = 2"):
        solve(2.0, **FAST)


def _freestream(mach):
    atm = us76(altitude_for_dynamic_pressure(100e3, mach))
    return float(atm.pressure), float(atm.temperature)


def test_mach_14_interactions_stay_inside_the_gas_data():
    """The Riemann bracket is capped where a trial shock would pass 6000 K (it once failed here)."""
    p, t = _freestream(14.0)
    res = solve_inlet(ha.Vehicle.from_preset("max1a").flowpath, 14.0, p, t, 0.0,
                      fan_waves=4, min_strength=1e-3)
    assert res.station_2.mach > 1.0 and res.station_2.temperature < 6000.0
    assert res.mass_capture_ratio == pytest.approx(1.0, abs=0.01)  # shocks inside the lip


def test_subsonic_inlet_flow_is_a_clear_inlet_error():
    """At Mach 2 a reflection leaves subsonic flow: the tracker says so, not a bare InputError."""
    p, t = _freestream(2.0)
    with pytest.raises(InletError, match="subsonic"):
        solve_inlet(ha.Vehicle.from_preset("max1a").flowpath, 2.0, p, t, 0.0)


def test_a_cowl_boattail_expanded_to_near_vacuum_has_no_friction():
    """Mach 12, alpha -3 deg: the flow round the 20-deg cowl boattail expands to an edge Mach
    number of 124, beyond the friction model's range (it raised an InputError inside a
    trim); such a piece is near vacuum and carries no shear."""
    res = solve(12.0, -3.0, **FAST)
    outer = res.surfaces["cowl outer"]
    assert np.all(np.isfinite(outer.force_b))
    assert res.station_2.mach > 1.0
