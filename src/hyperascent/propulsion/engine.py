"""Isolator and combustor of the dual-mode engine, station 2 to 5: modes, Eq. (1), forces.

:func:`solve_engine` takes the inlet's one-dimensional station-2 state and
returns the combustor-exit state for the nozzle, the mode (scram, ram,
unstart), the combustion efficiency and the forces on the isolator and
combustor walls (paper §II.B and §II.E; Torrez et al., J. Propulsion and Power
27(2) 371-382, 2011).

Physics (details in docs/engine.md and the kernel modules)
----------------------------------------------------------
- Quasi-1-D reacting flow along the duct
  (:func:`~hyperascent.propulsion.combustor.integrate_duct`; Shapiro 1953,
  Vol. 1, Ch. 8): area A(s) of the flowpath, Van Driest II wall friction,
  adiabatic walls, the hydrogen added at the injector row over one port
  diameter (normal injection: no axial momentum; total enthalpy of H2 at its
  stagnation temperature).
- Eq. (1), dY/dx = (1/u) ∬ Ydot(x, y, z) dy dz / A: the Cantera-built
  progress-variable table evaluated on the jet-in-crossflow mixture-fraction
  field (:mod:`._engine_closure`).
- Scram mode: a purely supersonic solution from 2 to 5 (no shock train in the
  isolator; thermal choking means none exists at this ER).
- Ram mode: shooting on the combustor-entrance Mach number M3 with the Heiser
  & Pratt isolator (:mod:`._engine_ram`); incipient unstart when even the
  normal-shock rise at M2 is not enough.

Fuel flow: mdot_f = ER f_st mdot_air with the stoichiometric fuel/air ratio
of the project air, f_st = 0.029160
(:func:`~._engine_closure.stoichiometric_fuel_air_ratio`; PHYSICS.md's
0.029359 is for O2 + 3.76 N2 air without argon).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from hyperascent.constants import AIR_MOLE_FRACTIONS, DEFAULT_MECHANISM
from hyperascent.errors import HyperAscentError, InputError, require_in_range
from hyperascent.gas.mechanism import solution
from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion._engine_closure import (
    CLOSURES,
    DEFAULT_PROGRESS_SEED,
    DuctClosure,
    WallFriction,
    stoichiometric_fuel_air_ratio,
)
from hyperascent.propulsion._engine_output import assemble
from hyperascent.propulsion._engine_ram import (
    SUPERSONIC_MARGIN,
    Segment,
    SegmentRunner,
    shoot_ram,
)
from hyperascent.propulsion._isolator_lead_in import IsolatorLeadIn, waltrup_billig_length
from hyperascent.propulsion.combustor import (
    DuctInlet,
    MassAddition,
    duct_area_from_flowpath,
)
from hyperascent.propulsion.mixing import JetInCrossflow
from hyperascent.propulsion.surfaces import SurfaceForce
from hyperascent.propulsion.waves.states import FlowState
from hyperascent.vehicle.flowpath import Flowpath

__all__ = [
    "MODES",
    "EngineProfiles",
    "EngineResult",
    "StationState",
    "isolator_air_mass_flow",
    "solve_engine",
]

#: Modes accepted by :func:`solve_engine`.
MODES = ("auto", "scram", "ram")
#: Where the burning starts (see :func:`solve_engine`).
IGNITION_MODELS = ("anchored", "autoignition")
#: Largest equivalence ratio accepted [-].
EQUIVALENCE_RATIO_MAX = 5.0
#: Largest relative mismatch between air_mass_flow and rho2 u2 A2 accepted [-].
MASS_FLOW_TOLERANCE = 0.05
#: Output spacing of the profiles [m].
PROFILE_SPACING = 0.01


@dataclass(frozen=True, eq=False)
class StationState:
    """Mean (core, in ram mode) flow state at one engine station.

    Attributes
    ----------
    x_b : float
        Body x of the station [m].
    temperature, pressure, velocity, mach, density : float
        T [K], p [Pa], u [m/s], frozen M [-], rho [kg/m^3].
    mass_fractions : numpy.ndarray
        Y [-] over ``species``.
    species : tuple of str
        Species of the mechanism.
    """

    x_b: float
    temperature: float
    pressure: float
    velocity: float
    mach: float
    density: float
    mass_fractions: np.ndarray
    species: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class EngineProfiles:
    """Profiles along the duct, station 2 to 5 (body x decreasing downstream).

    Attributes
    ----------
    x_b : numpy.ndarray
        Body x [m].
    mach, pressure, temperature, velocity, density : numpy.ndarray
        M [-], p [Pa] (the wall pressure), T [K], u [m/s], rho [kg/m^3] of the core flow.
    area : numpy.ndarray
        Flow (core) area [m^2].
    water_fraction : numpy.ndarray
        Y_H2O [-].
    efficiency : numpy.ndarray
        Combustion efficiency eta_c [-].
    mass_fractions : numpy.ndarray
        Y [-], (n, n_species).
    shear_body, shear_cowl : numpy.ndarray
        Wall shear stress tau_w = cf rho u^2/2 on the body side and cowl [Pa].
    mass_flow, total_enthalpy : numpy.ndarray
        mdot [kg/s] and h0 [J/kg] of the duct flow.
    """

    x_b: np.ndarray
    mach: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    velocity: np.ndarray
    density: np.ndarray
    area: np.ndarray
    water_fraction: np.ndarray
    efficiency: np.ndarray
    mass_fractions: np.ndarray
    shear_body: np.ndarray
    shear_cowl: np.ndarray
    mass_flow: np.ndarray
    total_enthalpy: np.ndarray


@dataclass(frozen=True, eq=False)
class EngineResult:
    """Result of :func:`solve_engine`.

    Attributes
    ----------
    mode : str
        ``"scram"``, ``"ram"``, ``"unstart"`` or ``"none"`` (no solution in
        the mode asked for).
    reason : str
        Why the solve ended, in words.
    feasible : bool
        True if a solution from 2 to 5 was found (scram or ram).
    converged : bool
        True if the mode logic finished (the shooting converged, or the scram
        integration reached station 5); equals ``feasible`` except for an
        unstart, which is a converged finding without a solution.
    states : dict of int to StationState
        Stations 2, 3, 4, 5 (the reached ones only if infeasible).
    station_5 : FlowState or None
        The combustor-exit state for the nozzle (flow angle 0, along the duct axis).
    gas_5 : ThermallyPerfectGas or None
        The frozen exit composition.
    mach_3, mach_4, mach_5 : float
        Mach numbers at stations 3 (core), 4 and 5 [-] (NaN if not reached).
    oxygen_fraction_5 : float
        Y_O2 at station 5 [-].
    combustion_efficiency : float
        eta_c at station 5 [-]: the water formed over that of complete
        combustion of the limiting reactant.
    heat_release_fraction : float
        eta_q at station 5 [-]: the heat released (formation enthalpy of the
        unburnt mixture less that of the station-5 mixture, both at 298.15 K)
        over that of complete combustion of the limiting reactant. Below eta_c
        when radicals (H, O, OH) hold formation enthalpy, above it when H2O2 or
        HO2 would.
    fuel_mass_flow : float
        mdot_f = ER f_st mdot_air [kg/s].
    air_mass_flow : float
        As given [kg/s].
    equivalence_ratio : float
        ER [-].
    isolator_pressure_ratio : float
        p3/p2 of the shock train (1 in scram mode) [-].
    sonic_x : float
        Body x of the sonic point in ram mode [m] (NaN otherwise).
    sonic_slopes : tuple of float
        dM/ds just upstream and downstream of the sonic point [1/m] (ram mode).
    profiles : EngineProfiles or None
        Profiles along x_b.
    surfaces : dict of str to SurfaceForce
        Isolator and combustor walls between stations 2 and 5.
    force_b, moment_b : numpy.ndarray
        Sums of ``surfaces`` [N], [N m] about the body origin.
    n_rhs : int
        ODE right-hand-side evaluations (all integrations).
    n_table_lookups : int
        Cross-section evaluations of the chemistry table.
    iterations : int
        Engine integrations (1 or 2 in scram mode, plus the shooting trials).
    wall_time : float
        Run time [s].
    mass_flow_mismatch : float
        rho2 u2 A2 / air_mass_flow - 1 [-].
    shock_train_length : float
        Waltrup-Billig length of the ram-mode shock train for the isolator's
        pressure rise [m] (:func:`~hyperascent.propulsion.isolator.shock_train_length`;
        NaN outside ram mode).
    isolator_length : float
        Station 2 to 3 [m].
    """

    mode: str
    reason: str
    feasible: bool
    converged: bool
    states: dict
    station_5: FlowState | None
    gas_5: ThermallyPerfectGas | None
    mach_3: float
    mach_4: float
    mach_5: float
    oxygen_fraction_5: float
    combustion_efficiency: float
    heat_release_fraction: float
    fuel_mass_flow: float
    air_mass_flow: float
    equivalence_ratio: float
    isolator_pressure_ratio: float
    sonic_x: float
    sonic_slopes: tuple
    profiles: EngineProfiles | None
    surfaces: dict[str, SurfaceForce] = field(default_factory=dict)
    force_b: np.ndarray = field(default_factory=lambda: np.zeros(3))
    moment_b: np.ndarray = field(default_factory=lambda: np.zeros(3))
    n_rhs: int = 0
    n_table_lookups: int = 0
    iterations: int = 0
    wall_time: float = 0.0
    mass_flow_mismatch: float = 0.0
    shock_train_length: float = math.nan
    isolator_length: float = math.nan

    @property
    def shock_train_fits(self) -> bool | None:
        """Whether the Waltrup-Billig shock train fits in the isolator (None outside ram mode).

        PHYSICS.md: the correlation "checks the length". A train longer than the
        isolator would stand in the inlet, a second sign of unstart besides the
        normal-shock limit; it is reported, not enforced.
        """
        if math.isnan(self.shock_train_length):
            return None
        return bool(self.shock_train_length <= self.isolator_length)


def _scalar(name, value, *args, **kwargs) -> float:
    array = require_in_range(name, value, *args, **kwargs)
    if array.ndim != 0:
        raise InputError(name, value, "a scalar")
    return float(array)


def _station_2_air(gas, station_2: FlowState) -> tuple[np.ndarray, float, float]:
    """Air of the project composition at the station-2 state: (Y [-], rho [kg/m^3], u [m/s]).

    Ideal gas of frozen composition: rho = p/(R T), u = M sqrt(gamma R T),
    gamma = cp/cv of the mechanism's air at T (``gas`` is set to that state).
    """
    gas.TPX = station_2.temperature, station_2.pressure, AIR_MOLE_FRACTIONS
    R = gas.cp_mass - gas.cv_mass
    u2 = station_2.mach * math.sqrt(gas.cp_mass / gas.cv_mass * R * station_2.temperature)
    return gas.Y.copy(), station_2.pressure / (R * station_2.temperature), u2


def isolator_air_mass_flow(flowpath: Flowpath, station_2: FlowState,
                           mechanism: str = DEFAULT_MECHANISM) -> float:
    """Air mass flow rho2 u2 A2 [kg/s] of a station-2 state through the isolator entrance.

    The flow :func:`solve_engine` carries (A2 = width x duct height at
    station 2); its ``air_mass_flow`` must be within 5 % of this.

    Parameters
    ----------
    flowpath : Flowpath
        The vehicle flowpath.
    station_2 : FlowState
        Isolator-entrance state of air (M [-], T [K], p [Pa]).
    mechanism : str, optional
        Cantera mechanism of the air's thermodynamics.

    Returns
    -------
    float
        rho2 u2 A2 [kg/s].
    """
    _, rho2, u2 = _station_2_air(solution(mechanism), station_2)
    x2 = float(flowpath.stations[2])
    return rho2 * u2 * float(flowpath.width) * float(flowpath.duct_height(x2))


def _ignition(runner, dc, inlet, s_inj, s5) -> float:
    """s_ign [m] from the induction integral along the non-reacting, fuelled flow."""
    dc.set_ignition(math.inf)
    return dc.ignition_point_along(runner.run(inlet, s_inj, s5, margin=SUPERSONIC_MARGIN))


def _default_injector():
    from hyperascent.vehicle.vehicle import Vehicle

    return Vehicle.from_preset("max1a").config.engine.injectors


def solve_engine(
    flowpath: Flowpath,
    station_2: FlowState,
    air_mass_flow: float,
    equivalence_ratio: float,
    *,
    reference_pressure: float,
    table=None,
    mode: str = "auto",
    wall_temperature: float | None = None,
    friction: bool = True,
    injector=None,
    closure: str = "field",
    progress_seed: float = DEFAULT_PROGRESS_SEED,
    rtol: float = 1e-6,
    mechanism: str = DEFAULT_MECHANISM,
    ignition: str = "anchored",
) -> EngineResult:
    """Solve the isolator and combustor from station 2 to 5.

    Parameters
    ----------
    flowpath : Flowpath
        The vehicle flowpath (stations, injector position, walls, width).
    station_2 : FlowState
        One-dimensional isolator-entrance state of air (M [-] > 1, T [K],
        p [Pa]; the flow angle is not used: the flow is taken along the duct).
    air_mass_flow : float
        Captured air mass flow over the full width [kg/s], > 0; within 5 % of
        rho2 u2 A2 (u2 = M2 a(T2)). The ODEs carry rho2 u2 A2; the fuel flow
        is ER f_st times ``air_mass_flow``.
    equivalence_ratio : float
        ER [-], in [0, 5]; 0: no fuel (friction only).
    reference_pressure : float
        p_ref [Pa] subtracted from the wall pressure in the forces (the
        freestream static pressure), >= 0.
    table : ChemistryTable, optional
        Chemistry table; default :func:`hyperascent.chemistry.store.default_table`.
    mode : {"auto", "scram", "ram"}, optional
        ``"auto"``: scram if a supersonic solution exists, else ram (or unstart).
    wall_temperature : float or None, optional
        Wall temperature for the Van Driest II friction [K], in [100, 4000];
        None: adiabatic wall.
    friction : bool, optional
        Wall friction on (default) or off.
    injector : InjectorConfig, optional
        The injector row; default the MAX-1A preset's (paper §II.B: d = 3.45 cm,
        14 ports per metre, sonic, T0 = 298 K).
    closure : {"field", "beta", "mean"}, optional
        Cross-section mean of Eq. (1) (see :mod:`._engine_closure`).
    progress_seed : float, optional
        Seed of the progress variable c [-], in (0, 0.5].
    rtol : float, optional
        Relative tolerance of the ODE solver, in [1e-10, 1e-3].
    mechanism : str, optional
        Cantera mechanism (that of the table).
    ignition : {"anchored", "autoignition"}, optional
        Where burning starts. ``"anchored"`` (default): a flame held at the
        injectors, burning from the end of the fuel addition on, as a steady
        burning-flamelet model assumes (the paper's combustor model, Torrez et
        al. 2011, has no induction delay); in a real combustor the hot wall
        boundary layer, the jets' bow shocks or a cavity hold it.
        ``"autoignition"``: only downstream of the Livengood-Wu induction
        point of the core flow (``._engine_closure``), which at MAX-1A's
        Mach-8 combustor temperatures (about 680 K) is never reached.

    Returns
    -------
    EngineResult

    Raises
    ------
    InputError
        On an input out of range, named with its value and allowed range.
    """
    start = time.perf_counter()
    if not isinstance(flowpath, Flowpath):
        raise InputError("flowpath", flowpath, "a hyperascent.vehicle.flowpath.Flowpath")
    if not isinstance(station_2, FlowState):
        raise InputError("station_2", station_2, "a hyperascent.propulsion.waves.FlowState")
    _scalar("station_2.mach", station_2.mach, 1.0, 20.0, low_inclusive=False)
    mdot_air = _scalar("air_mass_flow", air_mass_flow, 0.0, low_inclusive=False, unit="kg/s")
    ER = _scalar("equivalence_ratio", equivalence_ratio, 0.0, EQUIVALENCE_RATIO_MAX)
    p_ref = _scalar("reference_pressure", reference_pressure, 0.0, unit="Pa")
    if mode not in MODES:
        raise InputError("mode", mode, f"one of {MODES}")
    if closure not in CLOSURES:
        raise InputError("closure", closure, f"one of {CLOSURES}")
    if ignition not in IGNITION_MODELS:
        raise InputError("ignition", ignition, f"one of {IGNITION_MODELS}")
    anchored = ignition == "anchored"
    if wall_temperature is not None:
        wall_temperature = _scalar("wall_temperature", wall_temperature, 100.0, 4000.0,
                                   unit="K")
    seed = _scalar("progress_seed", progress_seed, 0.0, 0.5, low_inclusive=False)
    rtol = _scalar("rtol", rtol, 1e-10, 1e-3)
    if table is None:
        from hyperascent.chemistry.store import default_table

        table = default_table(mechanism=mechanism)
    injector = _default_injector() if injector is None else injector

    st = flowpath.stations
    x2, x3, x5 = float(st[2]), float(st[3]), float(st[5])
    x_inj = float(flowpath.injector_x)
    if not x3 >= x_inj > x5:
        raise InputError("flowpath.injector_x", x_inj,
                         f"between stations 3 and 5: ({x5:.6g}, {x3:.6g}] m")
    area = duct_area_from_flowpath(flowpath, x2, x5)
    s3, s5, s_inj = x2 - x3, x2 - x5, x2 - x_inj

    gas = solution(mechanism)
    Y_air, rho2, u2 = _station_2_air(gas, station_2)
    duct_mdot = rho2 * u2 * float(area(0.0)[0])
    mismatch = duct_mdot / mdot_air - 1.0
    if abs(mismatch) > MASS_FLOW_TOLERANCE:
        raise InputError("air_mass_flow", mdot_air,
                         f"within {MASS_FLOW_TOLERANCE:.0%} of rho2 u2 A2 = {duct_mdot:.6g} kg/s "
                         f"(the station-2 state times the duct area)")
    f_st = stoichiometric_fuel_air_ratio(mechanism)
    fuel_ratio = ER * f_st
    fuel_duct = fuel_ratio * duct_mdot
    fuel = []
    if fuel_duct > 0.0:
        fuel = [MassAddition.from_stagnation_temperature(
            fuel_duct, s_inj, s_inj + injector.diameter, {"H2": 1.0},
            injector.fuel_stagnation_temperature, velocity=0.0, mechanism=mechanism)]
    walls = WallFriction(flowpath, x2, wall_temperature, solution(mechanism)) if friction \
        else None
    dc = DuctClosure(table, walls, mechanism)
    grid = np.arange(0.0, s5, PROFILE_SPACING)[1:]
    injector_area = float(area(s_inj)[0])
    runner = SegmentRunner(dc, area, mechanism, fuel, grid, friction, rtol)

    def set_mixing(T, p, u, Y, density=None):
        if fuel_duct <= 0.0:
            dc.clear_mixing()
            return
        gas.TPY = T, p, Y
        rho = p / ((gas.cp_mass - gas.cv_mass) * T) if density is None else density
        jic = JetInCrossflow.from_flowpath(flowpath, injector, crossflow_density=rho,
                                           crossflow_velocity=u, fuel_mass_flow=fuel_duct)
        dc.set_mixing(jic, s_inj, s5 - s_inj, closure, seed, injector.diameter)

    context = {
        "flowpath": flowpath, "area": area, "closure": dc, "walls": walls, "x2": x2,
        "reference_pressure": p_ref, "fuel_mass_flow": fuel_ratio * mdot_air,
        "air_mass_flow": mdot_air, "equivalence_ratio": ER, "mismatch": mismatch,
        "species": tuple(gas.species_names), "mechanism": mechanism, "start": start,
        "pressure_2": station_2.pressure,
    }
    segments, reason, iterations = [], "", 0
    status = "none"
    if mode in ("auto", "scram"):
        dc.clear_mixing()
        inlet = DuctInlet(station_2.temperature, station_2.pressure, u2, Y_air)
        iso = runner.run(inlet, 0.0, s_inj, margin=SUPERSONIC_MARGIN)
        segments = [Segment(iso, "attached", friction)]
        iterations = 1
        if not iso.completed:
            reason = f"scram: upstream of the injectors, {iso.reason}"
        else:
            set_mixing(iso.temperature[-1], iso.pressure[-1], iso.velocity[-1],
                       iso.mass_fractions[-1])
            inlet = DuctInlet(float(iso.temperature[-1]), float(iso.pressure[-1]),
                              float(iso.velocity[-1]), iso.mass_fractions[-1])
            if fuel_duct <= 0.0:
                dc.set_ignition(math.inf)
            else:
                dc.set_ignition(-math.inf if anchored else _ignition(runner, dc, inlet, s_inj, s5))
            comb = runner.run(inlet, s_inj, s5, margin=SUPERSONIC_MARGIN)
            segments.append(Segment(comb, "attached", friction))
            iterations = 2
            if comb.completed:
                status = "scram"
                reason = "scram mode: supersonic from station 2 to 5"
            else:
                reason = f"no scram solution: {comb.reason}"
    if status == "scram" or mode == "scram":
        return assemble(context, status, reason, segments, None, iterations, runner)
    scram_reason = reason
    air_tp = ThermallyPerfectGas.from_mass_fractions(Y_air, mechanism)
    def prepare(T, p, u, Y):
        # ram mode: mixing from the isolator exit state at the section-mean mass flux
        # (the core fills only A3c of the injector section: at the core density the field
        # would hold less fuel than the flow); ignition along the constant-pressure,
        # non-reacting core, where the air temperature stays T3
        set_mixing(T, p, u, Y, density=duct_mdot / (u * injector_area))
        s_grid = np.linspace(s_inj, s5, 401)
        if fuel_duct <= 0.0:
            dc.set_ignition(math.inf)
        else:
            dc.set_ignition(-math.inf if anchored else dc.ignition_point(s_grid, u, p, T))

    runner.prepare = prepare
    # the attached, fuel-free isolator flow ahead of the shock train: the scram pass's
    # if it ran past station 3, else integrated here
    if segments and segments[0].solution.distance[-1] >= s3 - 1e-12:
        ahead = segments[0].solution
    else:
        dc.clear_mixing()
        ahead = runner.run(DuctInlet(station_2.temperature, station_2.pressure, u2, Y_air),
                           0.0, s3, margin=SUPERSONIC_MARGIN)
    lead_in = IsolatorLeadIn(ahead, s3, air_tp, waltrup_billig_length(flowpath, walls, x2))
    try:
        status, outcome, n = shoot_ram(runner, air_tp, station_2, Y_air, s3, s5, duct_mdot,
                                       lead_in)
    except HyperAscentError as error:  # no subsonic isolator exit to shoot on
        reason = f"{scram_reason}; ram mode: {error}" if scram_reason else f"ram mode: {error}"
        return assemble(context, "none", reason, segments if mode == "auto" else [], None,
                        iterations, runner)
    iterations += n
    reason = outcome.reason if not scram_reason else f"{scram_reason}; {outcome.reason}"
    return assemble(context, status, reason, [s for s in outcome.segments if s is not None],
                    outcome, iterations, runner)
