"""Our engine against a Heiser & Pratt stream-thrust analysis built from its own components.

The cycle is :mod:`hyperascent.propulsion.stream_thrust` (Heiser & Pratt,
*Hypersonic Airbreathing Propulsion*, 1994, Ch. 5). Its inputs are taken from
one solution of our engine (MAX-1A, q = 100 kPa, alpha = 1 deg, ER = 1):

- compression: psi = T3/T0 of our inlet + isolator; eta_c from their entropy
  rise evaluated with the cycle's calorically perfect gas,
  s3 - s0 = cp_c ln psi - R ln(p3/p0); cp_c the secant cp of our air between T0
  and T3 (which makes the compression energy equation exact).
- burner (general control volume, 3 -> 5 of our duct): A5/A3 of our combustor,
  its wall-pressure integral int p dA as k p5 (A5 - A3), its wall friction as
  C_f A_w/A_3 = 2 F_shear/(mdot3 u3) with F_shear from the duct's momentum
  balance, eta_b = our combustion efficiency eta_c (Y_H2O over complete), the
  fuel injected normal to the flow (V_fx = 0) at its stagnation temperature;
  cp_b the constant for which H&P's burner energy equation (one cp for the air
  in and the products out, enthalpies from T° = 298.15 K) gives our sensible
  enthalpies at T3 and T5.
- expansion 5 -> 7: the stream-thrust average (mass, axial momentum, energy) of
  our nozzle's exit plane at the vehicle trailing edge gives p7 and T7; eta_e is
  H&P's (T5 - T7)/(T5 - T7s), cp_e the secant cp of the exhaust.

Our model applies the skin friction of the inlet and of the nozzle to their
walls only (the wave-tracked flow is inviscid), and our thrust also holds the
cowl outer surface and the ramp pressure under the spilled air, which lie
outside H&P's captured stream tube: these are reported as drags beside the cycle.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import pytest

import hyperascent as ha
from hyperascent.constants import STANDARD_GRAVITY
from hyperascent.flight.condition import Controls, FlightCondition
from hyperascent.flight.forces import ForceSettings, centreline_direction_b
from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion import stream_thrust as st

#: The comparison's flight conditions (brief of issue 7).
DYNAMIC_PRESSURE, ALPHA, ER = 100e3, math.radians(1.0), 1.0


@dataclass(frozen=True)
class EngineComponents:
    """H&P inputs taken from one engine solution, and the forces H&P does not hold.

    ``inputs`` exits at our nozzle-exit pressure p7; drags [N] are positive aft.
    """

    inputs: st.CycleInputs
    heat_release_efficiency: float
    exit_pressure: float
    air_mass_flow: float
    wall_friction_drag: float
    cowl_outer_drag: float
    spillage_drag: float
    station_5: tuple
    station_7: tuple
    exit_thrust_flux: float
    freestream_momentum: float


def _sensible(gas, T):
    return float(gas.h(T) - gas.h(st.REFERENCE_TEMPERATURE))


def engine_components(engine, fuel_stagnation_temperature: float) -> EngineComponents:
    """H&P cycle inputs from an :class:`EnginePerformance` (module docstring)."""
    inlet, duct, nozzle = engine.inlet, engine.combustor, engine.nozzle
    air, gas5 = inlet.solution.gas, duct.gas_5
    free = inlet.freestream
    T0, p0 = free.temperature, free.pressure
    V0 = free.mach * float(air.speed_of_sound(T0))
    s3, s5 = duct.states[3], duct.states[5]
    T3, p3, u3, T5, p5, u5 = (s3.temperature, s3.pressure, s3.velocity,
                              s5.temperature, s5.pressure, s5.velocity)
    R0, R5 = air.gas_constant, gas5.gas_constant

    psi = T3 / T0
    cp_c = (_sensible(air, T3) - _sensible(air, T0)) / (T3 - T0)
    eta_c = st.compression_efficiency_from_entropy(
        psi, cp_c * math.log(psi) - R0 * math.log(p3 / p0), cp_c)

    prof = duct.profiles
    i3 = int(abs(prof.x_b - s3.x_b).argmin())
    i5 = int(abs(prof.x_b - s5.x_b).argmin())
    A3, A5, m3 = prof.area[i3], prof.area[i5], prof.mass_flow[i3]
    p_dA = sum(0.5 * (prof.pressure[k] + prof.pressure[k + 1]) * (prof.area[k + 1] - prof.area[k])
               for k in range(i3, i5))
    shear = m3 * u3 + p3 * A3 + p_dA - (prof.mass_flow[i5] * u5 + p5 * A5)
    f = duct.fuel_mass_flow / duct.air_mass_flow
    h2 = ThermallyPerfectGas.from_mass_fractions({"H2": 1.0})
    h_fuel = _sensible(h2, fuel_stagnation_temperature)
    T_ref = st.REFERENCE_TEMPERATURE
    rise = (1.0 + f) * _sensible(gas5, T5) - _sensible(air, T3)
    cp_b = rise / ((1.0 + f) * (T5 - T_ref) - (T3 - T_ref))
    heat = ((1.0 + f) * (_sensible(gas5, T5) + 0.5 * u5**2) - (_sensible(air, T3) + 0.5 * u3**2)
            - f * h_fuel)
    heat_release = heat / (f * st.HYDROGEN_HEATING_VALUE)

    sol = nozzle.solution
    exit_state, _ = sol.one_dimensional_average(sol.x_end, gas5)
    T7, p7 = exit_state.temperature, exit_state.pressure
    u7 = exit_state.mach * float(gas5.speed_of_sound(T7))
    cp_e = (_sensible(gas5, T5) - _sensible(gas5, T7)) / (T5 - T7)
    T7s = T5 * (p7 / p5) ** (R5 / cp_e)
    eta_e = (T5 - T7) / (T5 - T7s)

    inputs = st.CycleInputs(
        temperature_0=T0, pressure_0=p0, velocity_0=V0, psi=psi, compression_efficiency=eta_c,
        cp_c=cp_c, R_c=R0, fuel_air_ratio=f, burner_efficiency=duct.combustion_efficiency,
        cp_b=cp_b, R_b=R5, friction=_friction(shear, m3 * u3), fuel_velocity_ratio=0.0,
        fuel_total_enthalpy=h_fuel, area_ratio=A5 / A3,
        wall_pressure_ratio=p_dA / (p5 * (A5 - A3)), expansion_efficiency=eta_e, cp_e=cp_e,
        R_e=R5, exit_pressure=p7)

    # forces our thrust holds outside the cycle (body x = the isolator centreline here)
    internal = [s for name, s in inlet.surfaces.items() if name != "cowl outer"]
    friction = (sum(s.friction_force_b[0] for s in internal)
                + sum(s.friction_force_b[0] for s in nozzle.surfaces.values()))
    m0, st2 = inlet.mass_flow, inlet.station_2
    u2 = st2.mach * float(air.speed_of_sound(st2.temperature))
    A2 = inlet.height_2 * inlet.width
    captured = m0 * V0 * math.cos(free.flow_angle) - (m0 * u2 + (st2.pressure - p0) * A2)
    spill = -sum(s.pressure_force_b[0] for s in internal) - captured
    return EngineComponents(
        inputs=inputs, heat_release_efficiency=heat_release, exit_pressure=p7,
        air_mass_flow=m0, wall_friction_drag=-friction,
        cowl_outer_drag=-float(inlet.surfaces["cowl outer"].force_b[0]), spillage_drag=spill,
        station_5=(T5, p5, u5), station_7=(T7, p7, u7),
        exit_thrust_flux=nozzle.exit_fluxes["momentum_x"] - p0 * nozzle.exit_fluxes["height"],
        freestream_momentum=m0 * V0 * math.cos(free.flow_angle))


def _friction(shear: float, momentum_flux: float) -> float:
    """H&P's burner friction term 2 tau A_w / (mdot3 u3) [-] from the duct's momentum residual.

    Without friction the residual is round-off (-2e-8 measured at Mach 12), which the
    cycle, asking for >= 0, would refuse: residuals within 1e-6 of zero are zero.
    """
    value = 2.0 * shear / momentum_flux
    return 0.0 if abs(value) < 1e-6 else value


def control_volume_thrust(c: EngineComponents) -> float:
    """Thrust [N] from our own fluxes: (I7 - p0 A7) - mdot0 V0 cos(alpha) minus the drags."""
    return (c.exit_thrust_flux - c.freestream_momentum - c.wall_friction_drag
            - c.cowl_outer_drag - c.spillage_drag)


def installed(c: EngineComponents, burner_efficiency: float | None = None) -> float:
    """H&P specific impulse [s] with our components, less the drags it does not hold."""
    i = c.inputs if burner_efficiency is None else c.inputs.with_(
        burner_efficiency=burner_efficiency)
    drag = c.wall_friction_drag + c.cowl_outer_drag + c.spillage_drag
    return st.cycle(i).specific_impulse - drag / (STANDARD_GRAVITY * i.fuel_air_ratio
                                                  * c.air_mass_flow)


def breakdown(c: EngineComponents) -> dict:
    """Specific impulse [s] as our losses are switched on one after another."""
    i, p7 = c.inputs, c.exit_pressure
    steps = {}
    ideal = i.with_(compression_efficiency=1.0, burner_efficiency=1.0, friction=0.0,
                    expansion_efficiency=1.0, exit_pressure=None)
    steps["ideal"] = ideal
    steps["compression"] = ideal.with_(compression_efficiency=i.compression_efficiency)
    steps["combustion"] = steps["compression"].with_(burner_efficiency=i.burner_efficiency)
    steps["burner friction"] = steps["combustion"].with_(friction=i.friction)
    steps["nozzle efficiency"] = steps["burner friction"].with_(
        expansion_efficiency=i.expansion_efficiency, lossy_expansion_pressure=p7)
    steps["under-expansion"] = i
    out = {k: st.cycle(v).specific_impulse for k, v in steps.items()}
    g0_f_m0 = STANDARD_GRAVITY * i.fuel_air_ratio * c.air_mass_flow
    out["wall friction"] = out["under-expansion"] - c.wall_friction_drag / g0_f_m0
    out["installation"] = out["wall friction"] - (c.cowl_outer_drag + c.spillage_drag) / g0_f_m0
    return out


def solve(mach: float, viscous: bool):
    vehicle = ha.Vehicle.from_preset("max1a")
    condition = FlightCondition.from_dynamic_pressure(mach=mach,
                                                      dynamic_pressure=DYNAMIC_PRESSURE,
                                                      alpha=ALPHA)
    out = vehicle.forces(condition, Controls(equivalence_ratio=ER, elevon=0.0),
                         fuel_fraction=1.0, settings=ForceSettings(viscous=viscous))
    assert tuple(centreline_direction_b(vehicle.flowpath)) == (1.0, 0.0, 0.0)
    t_fuel = vehicle.config.engine.injectors.fuel_stagnation_temperature
    return out.engine, engine_components(out.engine, t_fuel)


#: Ours against H&P with eta_b = the energy-equivalent heat release (module notes): the
#: cycle reproduces our station 5 to 1e-5 and our I_sp to +0.3 ... +1.6 % (the remainder
#: is the nozzle: trailing-edge fan momentum, the exit's non-uniformity, docs/nozzle.md).
ENERGY_TOLERANCE = 0.04
#: Ours against H&P with eta_b = our combustion efficiency (Y_H2O over complete). The
#: radicals at station 5 (H, O, OH: positive, on the chemistry table's manifold) hold
#: formation enthalpy, so our heat release eta_q is 0.025-0.08 below eta_c, worth
#: 3-17 % of I_sp (most at Mach 12, where the I_sp is a small difference); measured
#: -2.7 ... -17.2 %.
COMBUSTION_TOLERANCE = 0.22
#: Our wall-force thrust against the fluxes of our own control volume (same drags), as a
#: fraction of the exit's gauge momentum flux I7 - p0 A7. The inlet closes by construction
#: (its spillage drag is defined from it) and the duct to the ODE tolerance (< 1 N); what
#: is left is the nozzle tracker's exit plane at the force settings (waves weaker than
#: min_strength = 1e-3 dropped: 6e-4 of the mass flux lost at Mach 12; 8 waves a fan, each
#: discrete isentropic wave off in momentum by O(dp^3)). That error scales with the fluxes,
#: not with the net thrust: measured 0.004, 0.04 and 0.11 % of I7 - p0 A7 at Mach 8, 10 and
#: 12 with friction (+0.03, +0.56 and +2.97 % of the thrust, which at Mach 12 is 3.8 % of
#: the flux). Refining the tracker takes it away and leaves the walls' force where it is
#: (test_control_volume_residual_is_the_nozzle_trackers).
CONTROL_VOLUME_TOLERANCE = 2e-3


def check_against_heiser_pratt(engine, c: EngineComponents) -> None:
    assert engine.mode == "scram"
    i = c.inputs
    # the burner with our heat release reproduces our combustor exit (station 5)
    s4 = st.cycle(i.with_(burner_efficiency=c.heat_release_efficiency)).states[4]
    T5, p5, u5 = c.station_5
    assert s4.temperature == pytest.approx(T5, rel=1e-4)   # measured <= 6e-6
    assert s4.velocity == pytest.approx(u5, rel=1e-4)
    assert s4.pressure == pytest.approx(p5, rel=1e-4)
    # that heat release (sensible enthalpy, over f h_PR) is the engine's own eta_q (formation
    # enthalpies at 298.15 K): energy conservation of the duct; h_PR is NIST-JANAF's to 6e-5
    assert c.heat_release_efficiency == pytest.approx(
        engine.combustor.heat_release_fraction, rel=1e-4)
    # the nozzle carries the duct's mass flow (to the ODE tolerance, rtol 1e-6)
    assert engine.nozzle.entrance_fluxes["mass"] == pytest.approx(
        engine.combustor.profiles.mass_flow[-1], rel=1e-5)
    # momentum closure of our engine as one control volume
    assert abs(engine.thrust - control_volume_thrust(c)) \
        <= CONTROL_VOLUME_TOLERANCE * c.exit_thrust_flux
    # the specific impulse of H&P's cycle with our components
    assert engine.specific_impulse == pytest.approx(
        installed(c, c.heat_release_efficiency), rel=ENERGY_TOLERANCE)
    hp, hp_heat = installed(c), installed(c, c.heat_release_efficiency)
    assert engine.specific_impulse == pytest.approx(hp, rel=COMBUSTION_TOLERANCE)
    # ... and the difference is the heat-release term plus the residual of the line above
    assert abs(engine.specific_impulse - hp) <= (abs(hp_heat - hp)
                                                 + ENERGY_TOLERANCE * engine.specific_impulse)
    if abs(c.heat_release_efficiency - i.burner_efficiency) > 0.03:
        # more heat in our duct than eta_c says -> more I_sp than H&P's, and vice versa
        more_heat = c.heat_release_efficiency > i.burner_efficiency
        assert (engine.specific_impulse > hp) == more_heat
    # every loss costs I_sp, and the ideal cycle on our psi bounds the engine
    steps = list(breakdown(c).values())
    assert all(a >= b - 1e-9 for a, b in itertools.pairwise(steps)), steps
    assert steps[0] > engine.specific_impulse
    assert 0.5 < i.compression_efficiency < 1.0 and 0.5 < i.expansion_efficiency < 1.0
    assert 0.0 < i.burner_efficiency < 1.0 and 1.0 < i.psi < 10.0


@pytest.fixture(scope="module")
def mach_10():
    return solve(10.0, viscous=True)


def test_engine_against_heiser_pratt_mach_10(mach_10):
    engine, c = mach_10
    check_against_heiser_pratt(engine, c)
    assert 0.0 < c.inputs.friction < 0.2 and c.wall_friction_drag > 0.0


@pytest.mark.slow
@pytest.mark.parametrize(("mach", "viscous"), [
    (8.0, True), (8.0, False), (10.0, True), (10.0, False), (12.0, True), (12.0, False)])
def test_engine_against_heiser_pratt(mach, viscous):
    engine, c = solve(mach, viscous)
    check_against_heiser_pratt(engine, c)
    if not viscous:
        assert abs(c.inputs.friction) < 1e-3 and abs(c.wall_friction_drag) < 1.0


def _nozzle_residual(nozzle) -> float:
    """The nozzle's pressure force [N] (body x) less its fluxes' (I5 - pA5) - (I7 - pA7)."""
    inflow, outflow, p_amb = nozzle.entrance_fluxes, nozzle.exit_fluxes, nozzle.ambient_pressure
    friction = sum(s.friction_force_b[0] for s in nozzle.surfaces.values())
    flux_force_t = ((inflow["momentum_x"] - p_amb * inflow["height"])
                    - (outflow["momentum_x"] - p_amb * outflow["height"]))
    return float(nozzle.force_b[0] - friction + flux_force_t)   # F_x_b = -F_x_t


@pytest.mark.slow
def test_control_volume_residual_is_the_nozzle_trackers():
    """Mach 12 with friction, where the control volume misses our thrust by most (+2.97 %, 939 N):
    the whole of it is the nozzle's exit plane (walls against fluxes: 938 N), and the tracker
    refined (32 waves a fan, waves to 1e-5) closes it to 26 N (0.08 % of the thrust) and the
    mass flux to 3e-6 (6e-4 at the force settings), while the walls' force moves by 23 N
    (0.07 % of the thrust). The thrust is the walls'; the fluxes are the coarser measure."""
    from hyperascent.propulsion.nozzle import solve_nozzle

    engine, c = solve(12.0, True)
    residual = engine.thrust - control_volume_thrust(c)
    assert residual > 0.02 * engine.thrust
    assert _nozzle_residual(engine.nozzle) == pytest.approx(residual, abs=2e-4 * engine.thrust)
    duct, coarse = engine.combustor, engine.nozzle
    refined = solve_nozzle(ha.Vehicle.from_preset("max1a").flowpath, duct.station_5,
                           duct.gas_5, coarse.ambient_pressure, fan_waves=32,
                           min_strength=1e-5)
    assert abs(_nozzle_residual(refined)) < 2e-3 * engine.thrust
    assert coarse.exit_fluxes["mass"] / coarse.entrance_fluxes["mass"] - 1.0 < -1e-4
    assert refined.exit_fluxes["mass"] == pytest.approx(refined.entrance_fluxes["mass"],
                                                        rel=1e-5)
    assert refined.force_b[0] == pytest.approx(coarse.force_b[0], abs=2e-3 * engine.thrust)


def table_rows(mach: float, viscous: bool) -> tuple[str, str]:
    """Markdown rows of the two docs/validation.md tables (``python this_file.py``)."""
    engine, c = solve(mach, viscous)
    b = breakdown(c)
    hp_heat = installed(c, c.heat_release_efficiency)
    i = c.inputs
    head = [f"{mach:g}", "yes" if viscous else "no"]
    drags = (c.wall_friction_drag, c.cowl_outer_drag, c.spillage_drag)
    kn = [f"{round(v / 1e3, 1) + 0.0:.1f}" for v in drags]   # + 0.0: no "-0.0"
    components = [*head, f"{i.psi:.2f}", f"{i.compression_efficiency:.3f}",
                  f"{i.burner_efficiency:.3f}", f"{c.heat_release_efficiency:.3f}",
                  f"{i.friction:.4f}", f"{i.area_ratio:.2f}", f"{i.wall_pressure_ratio:.2f}",
                  f"{i.expansion_efficiency:.3f}", f"{c.exit_pressure / i.pressure_0:.2f}", *kn,
                  f"{engine.thrust / control_volume_thrust(c) - 1:+.1%}",
                  f"{(engine.thrust - control_volume_thrust(c)) / c.exit_thrust_flux:+.3%}"]
    isp = [*head, *(f"{v:.0f}" for v in b.values()), f"{engine.specific_impulse:.0f}",
           f"{engine.specific_impulse / b['installation'] - 1:+.1%}", f"{hp_heat:.0f}",
           f"{engine.specific_impulse / hp_heat - 1:+.1%}"]
    return ("| " + " | ".join(components) + " |", "| " + " | ".join(isp) + " |")


if __name__ == "__main__":
    rows = [table_rows(mach, viscous) for viscous in (True, False) for mach in (8.0, 10.0, 12.0)]
    for k in (0, 1):
        print("\n".join(r[k] for r in rows), end="\n\n")
