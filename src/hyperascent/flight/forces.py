"""The whole vehicle's force and moment: external aero + inlet + combustor + nozzle (paper §III).

``vehicle_forces(vehicle, condition, controls, fuel_fraction)`` (also the
method ``Vehicle.forces``) assembles, about the centre of mass and in body axes,

    F = F_external + F_inlet + F_isolator/combustor + F_nozzle,
    M_cg = sum_k (M_k,0 - r_cg x F_k)

where F_external is the panel method of :mod:`hyperascent.aero` on every
wetted, non-propulsive panel (controls deflected), and the engine terms are
the 2-D flowpath models of :mod:`hyperascent.propulsion` times the flowpath
width, each with its moment M_k,0 about the body origin (the nose). All
pressures are gauge pressures on the freestream static pressure, so that the
closed vehicle surface feels no net force from the ambient pressure.

The engine chain, per PHYSICS.md: the inlet (wave tracking from the nose to
station 2) gives the captured air and the station-2 state; the isolator and
combustor (quasi-1-D reacting flow, mode scram | ram | unstart) the station-5
state for the equivalence ratio; the nozzle (wave tracking from station 5 to
the trailing edge, plume boundary at the freestream pressure) the expansion
surfaces. The paper's thrust (§II, used for its specific impulse) is the
component of the propulsive-surface force along the isolator centreline,
pointing forward, T = F_propulsive . e, and I_sp = T / (mdot_fuel g0).

Caching. The inlet depends on (Mach, altitude, alpha) only; the combustor and
nozzle on those and the equivalence ratio; neither depends on the control
surfaces, the roll angle or the fuel load. Both are kept in small per-vehicle
caches (least recently used) so that a trim's finite-difference steps in the
controls reuse them.

An unstarted engine (no steady flow through the isolator), or one without a
steady solution, has no defined surface forces: the result then has
``engine.mode`` ``"unstart"`` or ``"none"``, its reason, and NaN forces,
which a trim reports as an infeasible point.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from hyperascent.aero.panel import control_surface_deflections, external_forces
from hyperascent.constants import STANDARD_GRAVITY
from hyperascent.errors import InputError
from hyperascent.flight.condition import Controls, FlightCondition
from hyperascent.propulsion.engine import solve_engine
from hyperascent.propulsion.inlet import solve_inlet
from hyperascent.propulsion.nozzle import solve_nozzle

__all__ = ["EnginePerformance", "ForceSettings", "VehicleForces", "vehicle_forces"]

#: Engine modes with a steady flow from inlet to nozzle (others: "unstart", "none").
RUNNING_MODES = ("scram", "ram")
#: Values of ForceSettings.engine_mode.
ENGINE_MODES = ("auto", "scram")
#: Number of inlet and engine solutions kept per vehicle.
CACHE_SIZE = 64


@dataclass(frozen=True)
class ForceSettings:
    """Model settings of the force evaluation.

    Attributes
    ----------
    fan_waves : int
        Discrete waves per expansion fan in the inlet and nozzle [-].
    wall_temperature : float or None
        Wall temperature [K] for every skin-friction model; None for adiabatic walls.
    viscous : bool
        Include skin friction (external panels and engine walls).
    min_strength : float
        Waves weaker than |ln(p2/p1)| = min_strength are dropped by the inlet and
        nozzle trackers [-]. 1e-3 (instead of the trackers' own 1e-4) changes the
        MAX-1A inlet's p2 by 0.2 %, its lift by 0.3 % and its pitching moment by
        0.5 % at Mach 8 and 13, alpha 1 deg, and makes it 7x (Mach 8) to 17x
        (Mach 13) faster (0.22 s and 1.8 s here).
    engine_mode : {"auto", "scram"}
        ``"auto"`` (default): scram if a supersonic solution exists, else ram or
        unstart. ``"scram"``: supersonic combustion only, as in the paper's
        Mach 7-13 map ("only scram-mode solutions are considered", §IV.B); a
        thermally choked combustor is then mode ``"none"`` (no engine force),
        which also skips the ram-mode shooting (20-80 s per solve).
    """

    fan_waves: int = 8
    wall_temperature: float | None = None
    viscous: bool = True
    min_strength: float = 1e-3
    engine_mode: str = "auto"

    def __post_init__(self):
        if self.engine_mode not in ENGINE_MODES:
            raise InputError("engine_mode", self.engine_mode, f"one of {ENGINE_MODES}")


@dataclass(frozen=True)
class EnginePerformance:
    """The engine's result at one flight condition and equivalence ratio.

    Attributes
    ----------
    mode : str
        ``"scram"``, ``"ram"``, ``"unstart"`` (the isolator cannot hold the
        pressure rise) or ``"none"`` (no steady solution, e.g. re-choking).
    reason : str
        How the engine solution ended, in words (why, when it has none).
    equivalence_ratio : float
        ER [-].
    air_mass_flow : float
        Captured air [kg/s].
    fuel_mass_flow : float
        Hydrogen injected [kg/s].
    thrust : float
        Propulsive-surface force along the isolator centreline, forward positive [N].
    specific_impulse : float
        thrust / (fuel_mass_flow g0) [s]; NaN without fuel.
    combustion_efficiency : float
        Fraction of the injected fuel burnt by station 5 [-].
    mach_4 : float
        Mach number at the end of the constant-area combustor [-].
    oxygen_fraction_5 : float
        O2 mass fraction at the combustor exit [-].
    mass_capture_ratio : float
        Captured over shock-on-lip air mass flow [-].
    inlet, combustor, nozzle : object
        The stage results (:class:`~hyperascent.propulsion.inlet.InletResult`,
        :class:`~hyperascent.propulsion.engine.EngineResult`,
        :class:`~hyperascent.propulsion.nozzle.NozzleResult`; nozzle None when unstarted).
    """

    mode: str
    reason: str
    equivalence_ratio: float
    air_mass_flow: float
    fuel_mass_flow: float
    thrust: float
    specific_impulse: float
    combustion_efficiency: float
    mach_4: float
    oxygen_fraction_5: float
    mass_capture_ratio: float
    inlet: object = field(repr=False)
    combustor: object = field(repr=False)
    nozzle: object = field(repr=False)


@dataclass(frozen=True)
class VehicleForces:
    """Total body-axis force and moment about the cg, with the breakdown by component.

    Attributes
    ----------
    force_b : numpy.ndarray
        Total non-gravitational force [N], (3,).
    moment_b : numpy.ndarray
        Total moment about the centre of mass [N m], (3,).
    components : dict of str to tuple
        ``"external"``, ``"inlet"``, ``"combustor"``, ``"nozzle"`` ->
        (force_b [N], moment_b about the cg [N m]).
    engine : EnginePerformance
        The engine result.
    external : hyperascent.aero.panel.ExternalForces
        The panel-method result (per-panel Cp, cf, by-group forces).
    cg_b : numpy.ndarray
        The moment reference point [m].
    """

    force_b: np.ndarray
    moment_b: np.ndarray
    components: dict
    engine: EnginePerformance
    external: object = field(repr=False)
    cg_b: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(3))


class _LRU(OrderedDict):
    """A small least-recently-used cache (key -> value)."""

    def get_or(self, key, make):
        if key in self:
            self.move_to_end(key)
            return self[key]
        value = make()
        self[key] = value
        if len(self) > CACHE_SIZE:
            self.popitem(last=False)
        return value


def _caches(vehicle) -> dict:
    caches = vehicle.__dict__.get("_force_caches")
    if caches is None:
        caches = {"inlet": _LRU(), "engine": _LRU()}
        vehicle.__dict__["_force_caches"] = caches
    return caches


def centreline_direction_b(flowpath) -> np.ndarray:
    """Return the unit vector along the isolator centreline, pointing forward, body axes.

    The isolator's body-side and cowl walls between stations 2 and 3 define
    the centreline: the mean of their directions (they are parallel in the
    presets).
    """
    x2, x3 = flowpath.stations[2], flowpath.stations[3]
    dz_body = float(flowpath.body_side_z(x2) - flowpath.body_side_z(x3))
    dz_cowl = float(flowpath.cowl_inner_z(x2) - flowpath.cowl_inner_z(x3))
    direction = np.array([x2 - x3, 0.0, 0.5 * (dz_body + dz_cowl)])
    return direction / np.linalg.norm(direction)


def _inlet(vehicle, condition: FlightCondition, settings: ForceSettings):
    key = (condition.mach, condition.altitude, condition.alpha, settings)
    return _caches(vehicle)["inlet"].get_or(key, lambda: solve_inlet(
        vehicle.flowpath, condition.mach, condition.pressure, condition.temperature,
        condition.alpha, fan_waves=settings.fan_waves, min_strength=settings.min_strength,
        wall_temperature=settings.wall_temperature, viscous=settings.viscous))


def _engine(vehicle, condition: FlightCondition, equivalence_ratio: float,
            settings: ForceSettings):
    key = (condition.mach, condition.altitude, condition.alpha, equivalence_ratio, settings)

    def make():
        inlet = _inlet(vehicle, condition, settings)
        combustor = solve_engine(
            vehicle.flowpath, inlet.station_2, inlet.mass_flow, equivalence_ratio,
            reference_pressure=condition.pressure, wall_temperature=settings.wall_temperature,
            friction=settings.viscous, mode=settings.engine_mode)
        nozzle = None
        if combustor.mode in RUNNING_MODES:
            nozzle = solve_nozzle(
                vehicle.flowpath, combustor.station_5, combustor.gas_5, condition.pressure,
                fan_waves=settings.fan_waves, min_strength=settings.min_strength,
                wall_temperature=settings.wall_temperature, viscous=settings.viscous)
        return _performance(vehicle, inlet, combustor, nozzle, equivalence_ratio)

    return _caches(vehicle)["engine"].get_or(key, make)


def _performance(vehicle, inlet, combustor, nozzle, equivalence_ratio) -> EnginePerformance:
    if nozzle is None:
        thrust = float("nan")
    else:
        force = inlet.force_b + combustor.force_b + nozzle.force_b
        thrust = float(force @ centreline_direction_b(vehicle.flowpath))
    fuel = float(combustor.fuel_mass_flow)
    isp = thrust / (fuel * STANDARD_GRAVITY) if fuel > 0.0 else float("nan")
    return EnginePerformance(
        mode=combustor.mode, reason=combustor.reason,
        equivalence_ratio=float(equivalence_ratio), air_mass_flow=float(inlet.mass_flow),
        fuel_mass_flow=fuel, thrust=thrust, specific_impulse=isp,
        combustion_efficiency=float(combustor.combustion_efficiency),
        mach_4=float(combustor.mach_4), oxygen_fraction_5=float(combustor.oxygen_fraction_5),
        mass_capture_ratio=float(inlet.mass_capture_ratio),
        inlet=inlet, combustor=combustor, nozzle=nozzle,
    )


def vehicle_forces(vehicle, condition: FlightCondition, controls: Controls | None = None,
                   fuel_fraction: float = 1.0, settings: ForceSettings | None = None,
                   ) -> VehicleForces:
    """Total force and moment of the vehicle about its centre of mass, body axes.

    Parameters
    ----------
    vehicle : hyperascent.Vehicle
        The vehicle (mesh, flowpath and mass properties).
    condition : FlightCondition
        Flight condition (Mach, altitude, alpha, beta, body rates).
    controls : Controls, optional
        ER and the control-surface deflections [rad]; default unfuelled, undeflected.
    fuel_fraction : float
        Fraction of the fuel on board [-], in [0, 1] (moves the cg).
    settings : ForceSettings, optional
        Model settings.

    Returns
    -------
    VehicleForces
        F = F_external + F_inlet + F_combustor + F_nozzle [N] and
        M_cg = sum (M_k,0 - r_cg x F_k) [N m] (module docstring).
    """
    if not isinstance(condition, FlightCondition):
        raise InputError("condition", condition, "a FlightCondition")
    controls = Controls() if controls is None else controls
    if not isinstance(controls, Controls):
        raise InputError("controls", controls, "a Controls")
    settings = settings or ForceSettings()
    mass = vehicle.mass_properties(fuel_fraction)
    cg = np.asarray(mass.cg_b, dtype=float)

    external = external_forces(
        vehicle.mesh(), condition.mach, condition.pressure, condition.temperature,
        condition.alpha, condition.beta,
        body_rates=(condition.roll_rate, condition.pitch_rate, condition.yaw_rate),
        deflections=control_surface_deflections(controls.elevon, controls.aileron,
                                                controls.rudder),
        cg_b=cg, wall_temperature=settings.wall_temperature, viscous=settings.viscous)
    engine = _engine(vehicle, condition, controls.equivalence_ratio, settings)

    components = {"external": (external.force_b, external.moment_b)}
    stages = {"inlet": engine.inlet, "combustor": engine.combustor, "nozzle": engine.nozzle}
    for name, stage in stages.items():
        if engine.mode not in RUNNING_MODES:
            nan = np.full(3, np.nan)
            components[name] = (nan, nan)
            continue
        force = np.asarray(stage.force_b, dtype=float)  # the stage's sum over its surfaces
        components[name] = (force, np.asarray(stage.moment_b) - np.cross(cg, force))
    force_b = sum(f for f, _ in components.values())
    moment_b = sum(m for _, m in components.values())
    return VehicleForces(force_b=np.asarray(force_b), moment_b=np.asarray(moment_b),
                         components=components, engine=engine, external=external, cg_b=cg)
