"""The ``hyperascent demo`` study: what the pipeline can show today.

Today, for a vehicle (MAX-1A by default) at a flight Mach number, dynamic
pressure and angle of attack: the freestream (US 1976); the flow behind the
external forebody ramps, with calorically perfect air (gamma = 1.4) and with
thermally perfect air (NASA-7 cp(T), frozen composition) side by side; where
the ramp shocks fall relative to the cowl lip and how much air the inlet
captures; the forces on the external (non-engine) surfaces; the engine at an
equivalence ratio (wave-tracked inlet, combustor mode, nozzle); and the whole
vehicle's force, moment and state rates. The study grows with the pipeline.
"""

from __future__ import annotations

import math

import numpy as np

from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76
from hyperascent.errors import require_finite, require_in_range
from hyperascent.gas import air, oblique_shock, oblique_shock_tp

__all__ = [
    "MAX1A_RAMP_ANGLES",
    "forebody_demo",
    "format_forebody_demo",
    "format_study_demo",
    "study_demo",
]

#: External ramp angles of MAX-1A relative to the body x axis [rad]: 4.7 and 11.9 deg
#: (Dalle et al., Minimum-Fuel Ascent of a Hypersonic Vehicle Using Surrogate Optimization,
#: §II.A, text of Fig. 4).
MAX1A_RAMP_ANGLES = (math.radians(4.7), math.radians(11.9))


def forebody_demo(
    mach: float = 8.0,
    dynamic_pressure: float = 100e3,
    alpha: float = 0.0,
    ramp_angles: tuple[float, ...] = MAX1A_RAMP_ANGLES,
) -> dict:
    """Freestream and the states behind successive forebody-ramp shocks.

    Each ramp turns the flow by its angle minus that of the ramp before it
    (the first by its angle plus ``alpha``); every turn is a weak oblique
    shock (NACA Report 1135 Eqs. 148-150 for the calorically perfect gas; the
    conservation laws with cp(T) for the thermally perfect one).

    Parameters
    ----------
    mach : float
        Flight Mach number [-], > 1.
    dynamic_pressure : float
        Flight dynamic pressure q = gamma p M^2 / 2 [Pa], > 0.
    alpha : float
        Angle of attack [rad]; the first deflection is ``ramp_angles[0] + alpha``.
    ramp_angles : tuple of float
        Ramp angles from the body x axis [rad], increasing.

    Returns
    -------
    dict
        ``freestream`` (altitude [m], temperature [K], pressure [Pa], density
        [kg/m^3], speed_of_sound [m/s], velocity [m/s], viscosity [Pa s],
        unit_reynolds [1/m]) and, for each gas model, a list of ramp states
        (deflection [rad], wave_angle [rad], mach, temperature [K], pressure
        [Pa], density [kg/m^3], total_pressure_recovery [-], cumulative).
    """
    mach = float(require_in_range("mach", mach, 1.0, low_inclusive=False))
    dynamic_pressure = float(
        require_in_range("dynamic_pressure", dynamic_pressure, 0.0, low_inclusive=False, unit="Pa")
    )
    alpha = float(require_finite("alpha", alpha, unit="rad"))
    altitude = float(altitude_for_dynamic_pressure(dynamic_pressure, mach))
    state = us76(altitude)
    temperature = float(state.temperature)
    pressure = float(state.pressure)
    density = float(state.density)
    velocity = mach * float(state.speed_of_sound)
    freestream = {
        "mach": mach,
        "dynamic_pressure": dynamic_pressure,
        "altitude": altitude,
        "temperature": temperature,
        "pressure": pressure,
        "density": density,
        "speed_of_sound": float(state.speed_of_sound),
        "velocity": velocity,
        "viscosity": float(state.viscosity),
        "unit_reynolds": density * velocity / float(state.viscosity),
    }
    turns = np.diff(np.concatenate([[-alpha], np.asarray(ramp_angles, dtype=float)]))
    for index, turn in enumerate(turns):
        require_in_range(
            f"deflection at ramp {index + 1} (ramp angle step, plus alpha at the first)",
            turn,
            0.0,
            unit="rad",
            allowed=">= 0 rad (a compression; lower alpha expands the flow ahead of ramp 1)",
        )

    def march(shock_at, start_mach: float, start_density: float) -> list[dict]:
        states = []
        m, t, p, rho, recovery = start_mach, temperature, pressure, start_density, 1.0
        for turn in turns:
            shock = shock_at(m, float(turn), t)
            m = float(shock.mach2)
            t *= float(shock.temperature_ratio)
            p *= float(shock.pressure_ratio)
            rho *= float(shock.density_ratio)
            recovery *= float(shock.total_pressure_ratio)
            states.append(
                {
                    "deflection": float(turn),
                    "wave_angle": float(shock.wave_angle),
                    "mach": m,
                    "temperature": t,
                    "pressure": p,
                    "density": rho,
                    "total_pressure_recovery": recovery,
                }
            )
        return states

    # The flight speed is the invariant: the flight Mach number uses the US 1976 speed of
    # sound (gamma = 1.4); thermally perfect air has its own gamma(T) and gas constant.
    gas = air()
    tp_mach = velocity / float(gas.speed_of_sound(temperature))
    tp_density = pressure / (gas.gas_constant * temperature)
    return {
        "freestream": freestream,
        "alpha": alpha,
        "ramp_angles": [float(a) for a in ramp_angles],
        "calorically_perfect": march(lambda m, turn, t: oblique_shock(m, turn, 1.4), mach, density),
        "thermally_perfect": march(
            lambda m, turn, t: oblique_shock_tp(gas, m, turn, t), tp_mach, tp_density
        ),
    }


def format_forebody_demo(result: dict) -> str:
    """Format :func:`forebody_demo` output as text tables for people.

    Parameters
    ----------
    result : dict
        The output of :func:`forebody_demo`.

    Returns
    -------
    str
        Multi-line text with units in the column headers.
    """
    fs = result["freestream"]
    lines = [
        "HyperAscent demo: MAX-1A forebody (external ramps 4.7 and 11.9 deg)",
        "",
        f"Freestream at Mach {fs['mach']:.3g}, q = {fs['dynamic_pressure'] / 1e3:.4g} kPa, "
        f"alpha = {math.degrees(result['alpha']):.3g} deg (US 1976)",
        f"  altitude        {fs['altitude'] / 1e3:10.4f} km",
        f"  temperature     {fs['temperature']:10.3f} K",
        f"  pressure        {fs['pressure']:10.2f} Pa",
        f"  density         {fs['density']:10.6f} kg/m^3",
        f"  speed of sound  {fs['speed_of_sound']:10.3f} m/s",
        f"  velocity        {fs['velocity']:10.2f} m/s",
        f"  unit Reynolds   {fs['unit_reynolds']:10.4g} 1/m",
    ]
    header = (
        f"  {'ramp':>4} {'turn [deg]':>10} {'beta [deg]':>10} {'Mach':>8} {'T [K]':>9} "
        f"{'p [kPa]':>9} {'rho [kg/m3]':>11} {'p0/p0inf':>9}"
    )
    titles = {
        "calorically_perfect": "Calorically perfect air (gamma = 1.4)",
        "thermally_perfect": "Thermally perfect air (NASA-7 cp(T), frozen composition)",
    }
    for key, title in titles.items():
        lines += ["", title, header]
        for index, s in enumerate(result[key], start=1):
            lines.append(
                f"  {index:>4} {math.degrees(s['deflection']):10.3f} "
                f"{math.degrees(s['wave_angle']):10.3f} {s['mach']:8.4f} {s['temperature']:9.3f} "
                f"{s['pressure'] / 1e3:9.4f} {s['density']:11.6f} "
                f"{s['total_pressure_recovery']:9.5f}"
            )
    return "\n".join(lines)


def study_demo(
    mach: float = 8.0, dynamic_pressure: float = 100e3, alpha: float = 0.0, vehicle: str = "max1a",
    equivalence_ratio: float = 0.5,
) -> dict:
    """Run the demo study: forebody shocks, inlet capture, external forces, the engine, the rates.

    Parameters
    ----------
    mach : float
        Flight Mach number [-], > 1.
    dynamic_pressure : float
        Flight dynamic pressure [Pa], > 0.
    alpha : float
        Angle of attack [rad].
    vehicle : str
        A preset name or the path of a vehicle file.
    equivalence_ratio : float
        ER [-] of the engine solve (the whole-vehicle force at this point).

    Returns
    -------
    dict
        ``vehicle`` (name, source, hash), ``forebody`` (see :func:`forebody_demo`),
        ``inlet`` (shock-on-lip Mach number of the bow shock at this alpha [-],
        lip offsets of each ramp shock [m], capture ratio [-], captured air mass
        flow [kg/s]) and ``external_aero`` (force and moment about the cg in body
        axes [N], [N m], CL, CD, Cm on the planform area and length),
        ``engine`` (the wave-tracked inlet, the combustor mode and performance)
        and ``vehicle_rates`` (V_dot [m/s^2], gamma_dot [rad/s], Q_dot
        [rad/s^2] under the whole-vehicle force, full tanks, no controls).
    """
    from pathlib import Path

    from hyperascent.aero import coefficients, external_forces, planform_area
    from hyperascent.flight import Controls, FlightCondition, derivatives, vehicle_forces
    from hyperascent.vehicle import PRESETS, Vehicle
    from hyperascent.vehicle.design import forebody_shocks, shock_on_lip_mach

    model = Vehicle.from_preset(vehicle) if vehicle in PRESETS else Vehicle.from_file(Path(vehicle))
    ramps = tuple(math.radians(a) for a in model.config.engine.inlet.ramp_angles_deg)
    forebody = forebody_demo(mach, dynamic_pressure, alpha, ramps)
    shocks = forebody_shocks(model, mach, alpha, dynamic_pressure)
    flowpath = model.flowpath
    freestream = forebody["freestream"]
    capture_height = flowpath.capture_height * math.cos(alpha) - flowpath.stations[1] * math.sin(
        alpha
    )
    mesh = model.mesh()
    props = model.mass_properties(1.0)
    forces = external_forces(
        mesh, mach, freestream["pressure"], freestream["temperature"], alpha, cg_b=props.cg_b
    )
    area, length = planform_area(mesh), model.config.body.length
    c = coefficients(
        forces.force_b,
        forces.moment_b,
        dynamic_pressure,
        alpha,
        0.0,
        area,
        length,
        model.config.body.maximum_width,
    )
    cond = FlightCondition.from_dynamic_pressure(mach=mach, dynamic_pressure=dynamic_pressure,
                                                 alpha=alpha)
    controls = Controls(equivalence_ratio=equivalence_ratio)
    whole = vehicle_forces(model, cond, controls, 1.0)
    rates = derivatives(cond, whole.force_b, whole.moment_b, props)
    eng = whole.engine
    station_2 = eng.inlet.station_2
    engine = {
        "equivalence_ratio": equivalence_ratio, "mode": eng.mode, "reason": eng.reason,
        "mass_capture_ratio": eng.mass_capture_ratio, "air_mass_flow": eng.air_mass_flow,
        "mach_2": station_2.mach, "pressure_2": station_2.pressure,
        "temperature_2": station_2.temperature,
        "total_pressure_recovery": eng.inlet.total_pressure_recovery,
        "fuel_mass_flow": eng.fuel_mass_flow, "thrust": eng.thrust,
        "specific_impulse": eng.specific_impulse,
        "combustion_efficiency": eng.combustion_efficiency, "mach_4": eng.mach_4,
        "oxygen_fraction_5": eng.oxygen_fraction_5,
        "force_b": [float(v) for v in whole.force_b],
        "moment_b": [float(v) for v in whole.moment_b],
        "components": {k: {"force_b": [float(v) for v in f], "moment_b": [float(v) for v in m]}
                       for k, (f, m) in whole.components.items()},
    }
    return {
        "vehicle_rates": {"speed_rate": rates.speed_rate,
                          "flight_path_rate": rates.flight_path_rate,
                          "pitch_acceleration": rates.pitch_acceleration},
        "engine": engine,
        "vehicle": {"name": model.name, "source": model.source, "hash": model.file_hash},
        "forebody": forebody,
        "inlet": {
            "shock_on_lip_mach": shock_on_lip_mach(model, alpha, dynamic_pressure),
            "lip_offsets": [float(v) for v in shocks.lip_offsets],
            "capture_ratio": shocks.capture_ratio,
            "captured_air_mass_flow": shocks.capture_ratio
            * shocks.freestream_mass_flux
            * capture_height
            * flowpath.width,
        },
        "external_aero": {
            "force_b": [float(v) for v in forces.force_b],
            "moment_b": [float(v) for v in forces.moment_b],
            "lift_coefficient": c.lift,
            "drag_coefficient": c.drag,
            "pitching_moment_coefficient": c.pitch,
            "reference_area": area,
            "reference_length": length,
        },
    }


def format_study_demo(result: dict) -> str:
    """Format :func:`study_demo` output as text for people.

    Parameters
    ----------
    result : dict
        The output of :func:`study_demo`.

    Returns
    -------
    str
        Multi-line text with units.
    """
    inlet, aero = result["inlet"], result["external_aero"]
    eng, rates = result["engine"], result["vehicle_rates"]
    offsets = ", ".join(f"{v:+.3f}" for v in inlet["lip_offsets"])
    lines = [
        format_forebody_demo(result["forebody"]).replace(
            "MAX-1A forebody", f"{result['vehicle']['name']} forebody"
        ),
        "",
        "Inlet (2-D straight ramp shocks, thermally perfect air)",
        f"  bow shock on the cowl lip at Mach {inlet['shock_on_lip_mach']:.3f} at this alpha",
        f"  ramp shocks below (+) / inside (-) the lip: {offsets} m",
        f"  capture ratio {inlet['capture_ratio']:.4f}; captured air "
        f"{inlet['captured_air_mass_flow']:.2f} kg/s",
        "",
        "External surfaces (panel method, Van Driest II friction; engine faces excluded)",
        f"  force_b [kN]  {', '.join(f'{v / 1e3:9.2f}' for v in aero['force_b'])}",
        f"  moment_b about the cg [kN m]  {', '.join(f'{v / 1e3:9.1f}' for v in aero['moment_b'])}",
        f"  CL {aero['lift_coefficient']:.5f}  CD {aero['drag_coefficient']:.5f}  "
        f"Cm {aero['pitching_moment_coefficient']:.5f}  (S = {aero['reference_area']:.2f} m^2, "
        f"c = {aero['reference_length']:g} m)",
        "",
        f"Engine at ER {eng['equivalence_ratio']:g} (wave-tracked inlet, quasi-1-D reacting "
        "combustor, wave-tracked nozzle)",
        f"  inlet: capture {eng['mass_capture_ratio']:.4f}, air {eng['air_mass_flow']:.1f} kg/s, "
        f"station 2 M {eng['mach_2']:.3f}, p {eng['pressure_2'] / 1e3:.2f} kPa, "
        f"T {eng['temperature_2']:.0f} K, p0 recovery {eng['total_pressure_recovery']:.3f}",
        f"  mode {eng['mode']}: {eng['reason']}",
        f"  fuel {eng['fuel_mass_flow']:.2f} kg/s, thrust {eng['thrust'] / 1e3:.1f} kN, "
        f"Isp {eng['specific_impulse']:.0f} s, combustion efficiency "
        f"{eng['combustion_efficiency']:.3f}, M4 {eng['mach_4']:.3f}, "
        f"Y_O2,5 {eng['oxygen_fraction_5']:.4f}",
        "",
        "Whole vehicle (full tanks, controls neutral), body axes about the cg",
        *(f"  {name:<10} force [kN] {', '.join(f'{v / 1e3:9.2f}' for v in part['force_b'])}"
          f"   M_y [kN m] {part['moment_b'][1] / 1e3:9.1f}"
          for name, part in eng["components"].items()),
        f"  total      force [kN] {', '.join(f'{v / 1e3:9.2f}' for v in eng['force_b'])}"
        f"   M_y [kN m] {eng['moment_b'][1] / 1e3:9.1f}",
        f"  rates: dV/dt {rates['speed_rate']:+.3f} m/s^2, dgamma/dt "
        f"{math.degrees(rates['flight_path_rate']):+.4f} deg/s, dQ/dt "
        f"{rates['pitch_acceleration']:+.4f} rad/s^2 (trim: `hyperascent trim`)",
        "",
        "The whole study (maps, surrogate, trajectories, time-domain check, report): "
        "hyperascent demo without --point.",
    ]
    return "\n".join(lines)
