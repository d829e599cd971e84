"""Quasi-1-D duct ODEs: Rayleigh, Fanno and isentropic limits, choking, mass addition, API."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from hyperascent import Vehicle
from hyperascent.errors import InputError
from hyperascent.gas import ThermallyPerfectGas
from hyperascent.gas.mechanism import solution
from hyperascent.propulsion.combustor import (
    DuctArea,
    DuctInlet,
    DuctSolution,
    MassAddition,
    duct_area_from_flowpath,
    frozen_chemistry,
    integrate_duct,
)

GAMMA, R_AIR = 1.4, 287.05
PERFECT = ThermallyPerfectGas.calorically_perfect(GAMMA, R_AIR)
AREA, D_H = 0.01, 0.05  # m^2, m (the wall terms use P_w = 4 A / D_h)
AIR_Y = {"N2": 0.7553, "O2": 0.2314, "AR": 0.0133}


def _inlet(mach: float, T: float = 600.0, p: float = 5e4) -> DuctInlet:
    return DuctInlet(T, p, mach * math.sqrt(GAMMA * R_AIR * T))


# ----------------------------------------------------------------------------- closed forms
# Anderson, Modern Compressible Flow, 3rd ed., §3.8 (Rayleigh), §3.9 (Fanno), §5.4 (A/A*).


def rayleigh_t0(M, g=GAMMA):
    """T0/T0* of Rayleigh flow."""
    return (g + 1.0) * M**2 * (2.0 + (g - 1.0) * M**2) / (1.0 + g * M**2) ** 2


def rayleigh_p(M, g=GAMMA):
    """p/p* of Rayleigh flow."""
    return (1.0 + g) / (1.0 + g * M**2)


def fanno(M, g=GAMMA):
    """4 cf L*/D of Fanno flow."""
    return (1.0 - M**2) / (g * M**2) + (g + 1.0) / (2.0 * g) * np.log(
        (g + 1.0) * M**2 / (2.0 + (g - 1.0) * M**2)
    )


def fanno_t(M, g=GAMMA):
    """T/T* of Fanno flow."""
    return (g + 1.0) / (2.0 + (g - 1.0) * M**2)


def area_ratio(M, g=GAMMA):
    """A/A* of isentropic flow."""
    return (1.0 / M) * ((2.0 + (g - 1.0) * M**2) / (g + 1.0)) ** ((g + 1.0) / (2.0 * (g - 1.0)))


# ----------------------------------------------------------------------------- Rayleigh


@pytest.mark.parametrize("mach", [0.3, 3.0])
def test_heat_addition_follows_the_rayleigh_line_and_chokes_where_theory_says(mach):
    inlet = _inlet(mach)
    q_w = -2e6  # W/m^2 into the gas
    sol = integrate_duct(inlet, AREA, (0.0, 50.0), gas=PERFECT, wall_heat_flux=q_w,
                         hydraulic_diameter=D_H)
    M = sol.mach
    t0_err = sol.stagnation_temperature / sol.stagnation_temperature[0] - (
        rayleigh_t0(M) / rayleigh_t0(M[0]))
    p_err = sol.pressure / sol.pressure[0] - rayleigh_p(M) / rayleigh_p(M[0])
    assert np.max(np.abs(t0_err)) < 1e-6
    assert np.max(np.abs(p_err)) < 1e-6
    # The heat moves M towards 1 from either side.
    assert np.all(np.diff(M) * (1.0 - mach) > 0.0)
    # Choking: heat needed to reach T0 at M = 1 -/+ margin, in a duct of perimeter 4 A/D_h.
    assert sol.choked and not sol.completed
    assert "thermally choked at s =" in sol.reason
    cp = GAMMA * R_AIR / (GAMMA - 1.0)
    mdot = sol.mass_flow[0]
    heat_per_length = -q_w * 4.0 * AREA / D_H
    M_stop = 1.0 - 1e-3 if mach < 1.0 else 1.0 + 1e-3
    T0_in = sol.stagnation_temperature[0]
    for M_end, rel in ((M_stop, 1e-6), (1.0, 1e-4)):
        T0_end = T0_in * rayleigh_t0(M_end) / rayleigh_t0(mach)
        s_theory = mdot * cp * (T0_end - T0_in) / heat_per_length
        assert sol.choke_position == pytest.approx(s_theory, rel=rel)
    assert sol.distance[-1] == sol.choke_position
    assert abs(sol.mach[-1] - M_stop) < 1e-9


@settings(max_examples=20)
@given(mach=st.one_of(st.floats(0.2, 0.8), st.floats(1.3, 4.0)),
       heat=st.floats(1e5, 5e6), length=st.floats(0.05, 1.0))
def test_rayleigh_ratios_hold_for_any_inlet_mach_and_heat_flux(mach, heat, length):
    sol = integrate_duct(_inlet(mach), AREA, (0.0, length), gas=PERFECT, wall_heat_flux=-heat,
                         hydraulic_diameter=D_H)
    M = sol.mach
    ratio = sol.stagnation_temperature / sol.stagnation_temperature[0]
    assert np.max(np.abs(ratio / (rayleigh_t0(M) / rayleigh_t0(M[0])) - 1.0)) < 1e-5
    p_ratio = sol.pressure / sol.pressure[0]
    assert np.max(np.abs(p_ratio / (rayleigh_p(M) / rayleigh_p(M[0])) - 1.0)) < 1e-5
    assert sol.completed or (sol.choked and abs(M[-1] - 1.0) < 1.1e-3)


def test_a_prescribed_heat_source_profile_follows_the_rayleigh_line():
    # q_w(s) as a callable: heat only in 0.2 < s < 0.6 m.
    def q_w(s):
        return -3e6 if 0.2 <= s < 0.6 else 0.0

    sol = integrate_duct(_inlet(2.5), AREA, (0.0, 1.0), gas=PERFECT, wall_heat_flux=q_w,
                         hydraulic_diameter=D_H, max_step=0.01)
    assert sol.completed and not sol.choked
    M = sol.mach
    ratio = sol.stagnation_temperature / sol.stagnation_temperature[0]
    assert np.max(np.abs(ratio - rayleigh_t0(M) / rayleigh_t0(M[0]))) < 1e-4
    cp = GAMMA * R_AIR / (GAMMA - 1.0)
    added = 3e6 * 4.0 * AREA / D_H * 0.4
    assert sol.mass_flow[0] * cp * (sol.stagnation_temperature[-1]
                                    - sol.stagnation_temperature[0]) == pytest.approx(
        added, rel=1e-6)


# ----------------------------------------------------------------------------- Fanno


@pytest.mark.parametrize("mach", [0.4, 3.0])
def test_friction_follows_the_fanno_line_and_chokes_at_l_star(mach):
    cf = 0.004
    sol = integrate_duct(_inlet(mach), AREA, (0.0, 50.0), gas=PERFECT,
                         friction_coefficient=cf, hydraulic_diameter=D_H)
    M = sol.mach
    expected = fanno(M[0]) - fanno(M)
    assert np.max(np.abs(4.0 * cf * sol.distance / D_H - expected)) < 1e-6 * fanno(M[0])
    t_err = sol.temperature / sol.temperature[0] - fanno_t(M) / fanno_t(M[0])
    assert np.max(np.abs(t_err)) < 1e-6
    assert np.ptp(sol.stagnation_temperature) < 1e-7 * sol.stagnation_temperature[0]
    assert np.all(np.diff(sol.stagnation_pressure) < 0.0)  # friction loses p0
    assert sol.choked
    M_stop = 1.0 - 1e-3 if mach < 1.0 else 1.0 + 1e-3
    L_stop = (fanno(mach) - fanno(M_stop)) * D_H / (4.0 * cf)
    L_star = fanno(mach) * D_H / (4.0 * cf)
    assert sol.choke_position == pytest.approx(L_stop, rel=1e-6)
    assert sol.choke_position == pytest.approx(L_star, rel=1e-4)


# ----------------------------------------------------------------------------- isentropic


@pytest.mark.parametrize(("mach", "slope"), [(2.0, 0.8), (0.3, -0.3), (0.3, 0.5), (2.5, -0.2)])
def test_area_change_alone_follows_the_isentropic_area_mach_relation(mach, slope):
    def area(s):
        return AREA * (1.0 + slope * s), AREA * slope

    sol = integrate_duct(_inlet(mach), area, (0.0, 1.0), gas=PERFECT)
    assert sol.completed
    M = sol.mach
    expected = area_ratio(M) / area_ratio(M[0])
    assert np.max(np.abs(sol.area / sol.area[0] - expected)) < 1e-6
    assert np.ptp(sol.stagnation_pressure) < 1e-7 * sol.stagnation_pressure[0]
    assert np.ptp(sol.stagnation_temperature) < 1e-7 * sol.stagnation_temperature[0]
    # Supersonic flow speeds up in a diverging duct, subsonic flow slows down.
    assert np.sign(M[-1] - M[0]) == np.sign(slope) * np.sign(mach - 1.0)


def test_a_converging_subsonic_duct_chokes_at_its_sonic_area():
    # A/A* = area_ratio(M_in): a nozzle converging below A* must choke before its end.
    mach = 0.5
    a_star = AREA / area_ratio(mach)

    def area(s):
        return AREA - (AREA - 0.8 * a_star) * s, -(AREA - 0.8 * a_star)

    sol = integrate_duct(_inlet(mach), area, (0.0, 1.0), gas=PERFECT)
    assert sol.choked
    assert sol.area[-1] == pytest.approx(a_star * area_ratio(1.0 - 1e-3), rel=1e-6)


# ----------------------------------------------------------------------------- reacting choking


def _premixed(equivalence_ratio: float, T: float, p: float):
    gas = solution()
    gas.set_equivalence_ratio(equivalence_ratio, "H2", "O2:0.209476, N2:0.78084, AR:0.009684",
                              basis="mole")
    gas.TP = T, p
    return gas, math.sqrt(gas.cp_mass / gas.cv_mass * gas.P / gas.density)


def test_enough_fuel_chokes_a_constant_area_supersonic_duct_thermally():
    gas, a = _premixed(1.0, 1300.0, 101325.0)
    sol = integrate_duct(DuctInlet(1300.0, 101325.0, 1.5 * a, gas.Y), AREA, (0.0, 1.0))
    assert sol.choked and not sol.completed
    assert sol.choke_position == sol.distance[-1] < 1.0
    assert sol.mach[-1] == pytest.approx(1.001, abs=1e-9)
    assert np.all(sol.mach > 1.0)
    assert f"thermally choked at s = {sol.choke_position:.6g} m" in sol.reason
    # Less fuel: the same duct stays supersonic.
    lean, a = _premixed(0.05, 1300.0, 101325.0)
    ok = integrate_duct(DuctInlet(1300.0, 101325.0, 1.5 * a, lean.Y), AREA, (0.0, 1.0))
    assert ok.completed and not ok.choked and math.isnan(ok.choke_position)
    assert ok.mach[-1] > 1.0


# ----------------------------------------------------------------------------- mass addition


def _element_flows(sol: DuctSolution, gas) -> np.ndarray:
    """Element mass flows [kg/s] of H, O, N, Ar along the duct."""
    rows = []
    for element in ("H", "O", "N", "Ar"):
        w_e = gas.atomic_weight(element)
        per_species = np.array([gas.n_atoms(k, element) * w_e / gas.molecular_weights[k]
                                for k in range(gas.n_species)])
        rows.append(sol.mass_flow * (sol.mass_fractions @ per_species))
    return np.array(rows)


def test_injection_conserves_mass_elements_momentum_and_energy():
    gas = solution()
    T, p, M = 1400.0, 8e4, 3.0
    gas.TPY = T, p, AIR_Y
    u = M * math.sqrt(gas.cp_mass / gas.cv_mass * p / gas.density)
    mdot_air = gas.density * u * AREA
    fuel = MassAddition.from_stagnation_temperature(
        mass_flow=0.0146 * mdot_air, start=0.1, end=0.2, mass_fractions={"H2": 1.0},
        stagnation_temperature=298.0, velocity=300.0)
    sol = integrate_duct(DuctInlet(T, p, u, AIR_Y), AREA, (0.0, 0.6), mass_addition=[fuel])
    assert sol.completed
    mdot_total = mdot_air + fuel.mass_flow
    assert sol.mass_flow[-1] == pytest.approx(mdot_total, rel=1e-12)
    # The integrated mass flow agrees with rho u A from the primitive state.
    rho_u_A = sol.density * sol.velocity * sol.area
    assert np.max(np.abs(rho_u_A / sol.mass_flow - 1.0)) < 1e-8
    flows = _element_flows(sol, gas)
    injected = np.array([fuel.mass_flow, 0.0, 0.0, 0.0])
    change = flows[:, -1] - flows[:, 0] - injected
    assert np.all(np.abs(change) < 1e-12 * flows[:, 0].max())
    # Constant area: (p + rho u^2) A gains the injected axial momentum; energy is conserved.
    F = (sol.pressure + sol.density * sol.velocity**2) * AREA
    assert abs(F[-1] - F[0] - fuel.mass_flow * fuel.velocity) < 1e-7 * F[0]
    energy = sol.mass_flow * sol.total_enthalpy
    scale = mdot_total * gas.cp_mass * sol.stagnation_temperature[0]
    assert abs(energy[-1] - energy[0] - fuel.mass_flow * fuel.total_enthalpy) < 1e-7 * scale
    # Hydrogen burns downstream of the injector.
    k = sol.species_index("H2O")
    assert sol.mass_fractions[0, k] == 0.0 and sol.mass_fractions[-1, k] > 0.05


def test_frozen_injection_into_a_perfect_gas_follows_the_mass_addition_balance():
    # Same-gas injection with the total enthalpy and axial velocity of the duct flow:
    # the constant-area balances of mass, momentum and energy must hold.
    inlet = _inlet(2.0)
    h0 = float(PERFECT.h(600.0)) + 0.5 * inlet.velocity**2
    stream = MassAddition(mass_flow=0.05, start=0.0, end=0.5, total_enthalpy=h0,
                          velocity=inlet.velocity)
    sol = integrate_duct(inlet, AREA, (0.0, 1.0), gas=PERFECT, mass_addition=[stream])
    mdot0 = sol.mass_flow[0]
    assert sol.mass_flow[-1] == pytest.approx(mdot0 + 0.05, rel=1e-12)
    assert np.ptp(sol.stagnation_temperature) < 1e-7 * sol.stagnation_temperature[0]
    F = (sol.pressure + sol.density * sol.velocity**2) * AREA
    assert abs(F[-1] - F[0] - 0.05 * inlet.velocity) < 1e-7 * F[0]
    assert sol.mach[-1] < sol.mach[0]  # mass addition drives supersonic flow towards M = 1


# ----------------------------------------------------------------------------- source terms API


def test_source_terms_can_be_replaced_by_a_closure():
    gas, a = _premixed(1.0, 1300.0, 101325.0)
    inlet = DuctInlet(1300.0, 101325.0, 3.0 * a, gas.Y)
    frozen = integrate_duct(inlet, AREA, (0.0, 0.5), source_terms=frozen_chemistry)
    assert np.max(np.abs(frozen.mass_fractions - frozen.mass_fractions[0])) < 1e-15
    assert np.ptp(frozen.temperature) < 1e-6 * 1300.0
    calls = []
    reference = solution()

    def kinetics(T, p, Y):
        calls.append(T)
        reference.set_unnormalized_mass_fractions(Y)
        reference.TP = T, p
        return reference.net_production_rates * reference.molecular_weights / reference.density

    closure = integrate_duct(inlet, AREA, (0.0, 0.5), source_terms=kinetics, s_eval=[0.25, 0.5])
    default = integrate_duct(inlet, AREA, (0.0, 0.5), s_eval=[0.25, 0.5])
    assert calls
    np.testing.assert_allclose(closure.temperature, default.temperature, rtol=1e-12)
    assert closure.distance.tolist() == [0.0, 0.25, 0.5]


@pytest.mark.parametrize("slope", [0.02, -0.02])
def test_a_manifold_source_keeps_the_composition_on_its_manifold(slope):
    # a synthetic manifold Y(p, h) = Y0 + alpha ln(p/p0) d1 + beta (h - h0) d2 with two
    # element-neutral directions (H2O -> H2 + O2/2, H2 -> 2 H): the ODEs solve its p and h
    # terms with the momentum and energy equations (_quasi1d, "Manifold sources")
    from hyperascent.propulsion._quasi1d import ManifoldSource

    gas = solution()
    names = gas.species_names
    W = dict(zip(names, gas.molecular_weights, strict=True))
    Y0 = np.zeros(len(names))
    for k, v in {"N2": 0.70, "O2": 0.12, "H2O": 0.15, "H2": 0.02, "H": 0.002, "AR": 0.008}.items():
        Y0[names.index(k)] = v
    d1, d2 = np.zeros(len(names)), np.zeros(len(names))
    d1[[names.index("H2O"), names.index("H2"), names.index("O2")]] = (
        -1.0, W["H2"] / W["H2O"], 0.5 * W["O2"] / W["H2O"])
    d2[[names.index("H2"), names.index("H")]] = (-1.0, 1.0)
    alpha, beta = 0.01, 2e-9  # [-], [kg/J]
    T0, p0 = 1800.0, 1e5
    gas.TPY = T0, p0, Y0
    h_in = gas.enthalpy_mass
    a = math.sqrt(gas.cp_mass / gas.cv_mass * (gas.cp_mass - gas.cv_mass) * T0)

    def source(T, p, Y):
        return ManifoldSource(np.zeros(len(names)), alpha * d1, beta * d2)

    length = 1.0
    area = DuctArea(knots=np.array([0.0, length]), heights=np.array([0.1, 0.1 + slope]),
                    width=0.1, start_x=0.0)
    sol = integrate_duct(DuctInlet(T0, p0, 2.5 * a, Y0), area, (0.0, length),
                         source_terms=source, rtol=1e-10)
    assert sol.completed
    h = sol.total_enthalpy - 0.5 * sol.velocity**2
    manifold = (Y0 + alpha * np.log(sol.pressure / p0)[:, None] * d1
                + beta * (h - h_in)[:, None] * d2)
    assert np.max(np.abs(sol.mass_fractions - manifold)) < 1e-9
    assert abs(np.log(sol.pressure[-1] / p0)) > 0.05  # the manifold did move
    # energy and the elements are those of the inlet
    assert np.allclose(sol.total_enthalpy, sol.total_enthalpy[0], rtol=1e-9, atol=0.0)
    elements = np.array([[gas.n_atoms(k, e) * gas.atomic_weight(e) / W[k] for k in names]
                         for e in ("H", "O", "N")])
    flows = sol.mass_fractions @ elements.T * sol.mass_flow[:, None]
    assert np.allclose(flows, flows[0], rtol=1e-12, atol=0.0)


# ----------------------------------------------------------------------------- flowpath area


def test_duct_area_from_the_flowpath_is_height_times_width():
    flowpath = Vehicle.from_preset("max1a").flowpath
    x3, x4, x5 = (flowpath.stations[k] for k in (3, 4, 5))
    duct = duct_area_from_flowpath(flowpath, x3, x5)
    assert isinstance(duct, DuctArea)
    assert duct.knots[0] == 0.0 and duct.knots[-1] == pytest.approx(x3 - x5)
    assert duct.breakpoints == pytest.approx([x3 - x4])
    for s in np.linspace(0.0, x3 - x5, 17):
        A, dA = duct(s)
        assert A == pytest.approx(flowpath.duct_height(x3 - s) * flowpath.width, rel=1e-12)
        h = 1e-6
        if s + h <= x3 - x5 and not (s < x3 - x4 < s + h):
            fd = (duct(s + h)[0] - A) / h
            assert dA == pytest.approx(fd, rel=1e-6, abs=1e-9)
    h3 = flowpath.duct_height(x3)
    w = flowpath.width
    assert duct.hydraulic_diameter(0.0) == pytest.approx(2 * w * h3 / (w + h3))
    assert duct.body_x(0.5) == pytest.approx(x3 - 0.5)
    # A supersonic flow through the constant-area then divergent combustor speeds up.
    sol = integrate_duct(_inlet(2.0), duct, (0.0, x3 - x5), gas=PERFECT,
                         friction_coefficient=0.002)
    assert sol.completed and sol.mach[-1] > sol.mach[0]
    assert np.any(np.isclose(sol.distance, x3 - x4))  # restarted at the knot
    with pytest.raises(InputError, match="end_x"):
        duct_area_from_flowpath(flowpath, x5, x3)


# ----------------------------------------------------------------------------- inputs


# ----------------------------------------------------------------------------- reattachment


def _diverging(s):
    """A duct 30 % wider than AREA at s = 0, growing by 10 % of AREA per metre."""
    return 1.3 * AREA + 0.1 * AREA * s, 0.1 * AREA


def test_a_heated_constant_pressure_core_stops_where_it_fills_the_duct():
    # Constant pressure, no friction: u is constant and the area follows A = mdot/(rho u),
    # so A/A_in = T/T_in for a calorically perfect gas; heating grows it to the duct's.
    heat = dict(gas=PERFECT, constant_pressure=True, wall_heat_flux=-4e5, hydraulic_diameter=D_H)
    inlet = _inlet(0.5)
    free = integrate_duct(inlet, AREA, (0.0, 2.0), **heat)
    assert free.completed and not free.reattached
    stop = integrate_duct(inlet, AREA, (0.0, 2.0), reattachment_area=_diverging, **heat)
    assert stop.reattached and not stop.completed and not stop.choked
    s_r = stop.distance[-1]
    assert 0.0 < s_r < 2.0
    assert f"reattached at s = {s_r:.6g} m" in stop.reason
    assert stop.area[-1] == pytest.approx(_diverging(s_r)[0], rel=1e-9)
    assert stop.temperature[-1] / inlet.temperature == pytest.approx(
        stop.area[-1] / AREA, rel=1e-9)
    assert stop.pressure[-1] == pytest.approx(inlet.pressure, rel=1e-12)
    assert stop.velocity[-1] == pytest.approx(inlet.velocity, rel=1e-9)
    # closed form: with P_w = 4 A/D_h on the growing area, cp dT/ds = -q_w 4 A/(D_h mdot) and
    # A = A_in T/T_in give A = A_in exp(k s), k = -q_w 4 A_in/(D_h mdot cp T_in)
    mdot = inlet.pressure / (R_AIR * inlet.temperature) * inlet.velocity * AREA
    k = 4e5 * 4.0 * AREA / (D_H * mdot * GAMMA * R_AIR / (GAMMA - 1.0) * inlet.temperature)
    s_exact = brentq(lambda x: math.exp(k * x) - _diverging(x)[0] / AREA, 0.0, 2.0, xtol=1e-14)
    assert s_r == pytest.approx(s_exact, rel=1e-6)
    assert free.area[-1] / AREA == pytest.approx(math.exp(k * 2.0), rel=1e-6)
    # a duct it never fills: the run completes
    wide = integrate_duct(inlet, AREA, (0.0, 2.0),
                          reattachment_area=lambda s: (10.0 * AREA, 0.0), **heat)
    assert wide.completed and not wide.reattached


def test_reattachment_needs_a_constant_pressure_run_and_an_area_function():
    with pytest.raises(InputError, match="reattachment_area"):
        integrate_duct(_inlet(2.0), AREA, (0.0, 1.0), gas=PERFECT, reattachment_area=_diverging)
    with pytest.raises(InputError, match="reattachment_area"):
        integrate_duct(_inlet(2.0), AREA, (0.0, 1.0), gas=PERFECT, constant_pressure=True,
                       reattachment_area=0.02)


def test_bad_inputs_name_the_argument():
    _, a = _premixed(1.0, 1300.0, 101325.0)
    with pytest.raises(InputError, match=r"inlet\.velocity"):
        integrate_duct(_inlet(1.0005), AREA, (0.0, 1.0), gas=PERFECT)
    with pytest.raises(InputError, match="hydraulic_diameter"):
        integrate_duct(_inlet(2.0), AREA, (0.0, 1.0), gas=PERFECT, friction_coefficient=0.003)
    with pytest.raises(InputError, match="s_span"):
        integrate_duct(_inlet(2.0), AREA, (1.0, 0.0), gas=PERFECT)
    with pytest.raises(InputError, match=r"inlet\.mass_fractions"):
        integrate_duct(_inlet(2.0), AREA, (0.0, 1.0))
    with pytest.raises(InputError, match=r"inlet.mass_fractions\['XX'\]"):
        integrate_duct(DuctInlet(1300.0, 1e5, 2 * a, {"XX": 1.0}), AREA, (0.0, 1.0))
    with pytest.raises(InputError, match="method"):
        integrate_duct(_inlet(2.0), AREA, (0.0, 1.0), gas=PERFECT, method="RK45")
    with pytest.raises(InputError, match="mass_fractions"):
        integrate_duct(DuctInlet(600.0, 1e5, 900.0, AIR_Y), AREA, (0.0, 1.0), gas=PERFECT)


def test_a_spent_budget_of_right_hand_sides_ends_the_integration():
    """A step size that collapses must end the solve with a reason, not hang it."""
    def area(s):
        return AREA * (1.0 + 0.8 * s), AREA * 0.8

    full = integrate_duct(_inlet(2.0), area, (0.0, 1.0), gas=PERFECT)
    assert full.completed and full.n_rhs > 20
    cut = integrate_duct(_inlet(2.0), area, (0.0, 1.0), gas=PERFECT, max_rhs=20)
    assert not cut.completed and not cut.choked
    assert "20 right-hand sides without reaching the end" in cut.reason
    assert cut.n_rhs == 21


@pytest.mark.parametrize("budget", [0, -5, 2.5])
def test_budget_of_right_hand_sides_must_be_a_positive_integer(budget):
    with pytest.raises(InputError, match="max_rhs"):
        integrate_duct(_inlet(2.5), AREA, (0.0, 1.0), gas=PERFECT, max_rhs=budget)
