"""Trim of the whole vehicle at (Mach, q, acceleration, fuel load) by Broyden's method (Eqs. 6-8).

With the flight state xi = [L, lambda, h, V, beta, gamma, sigma, P, Q, R]
fixed, the trim solves the six equations

    V_dot = a,  gamma_dot = gamma_dot*,  sigma_dot = sigma_dot*,
    P_dot = Q_dot = R_dot = 0

for v = [alpha, phi, ER, delta_e, delta_a, delta_r] (paper Eqs. 6-8). On a
constant-q trajectory (Eqs. 9-12) h = h(V), gamma = arcsin(a h'(V)/V) and
gamma_dot follows Eq. (12) (:mod:`hyperascent.flight.constant_q`); both may be
given instead. The body rates are those of steady flight
(:func:`~hyperascent.flight.rates.steady_body_rates`: the body turns with its
velocity vector, so alpha_dot = beta_dot = phi_dot = 0), updated with every
trial alpha and phi.

The solver (:mod:`hyperascent.flight._broyden`) starts from a forward-
difference Jacobian (6 evaluations after the first) and updates it by
Broyden's formula; steps are bounded by the control limits and halved when
they do not reduce the residual. The force model caches the inlet (per alpha)
and the engine (per alpha and ER), so the Jacobian columns of phi, delta_e,
delta_a and delta_r cost one panel-method evaluation each.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hyperascent.errors import InputError, require_in_range
from hyperascent.flight._broyden import EDGE_REASON, broyden_solve
from hyperascent.flight._trim_start import tangential_start
from hyperascent.flight.condition import Controls, FlightCondition
from hyperascent.flight.constant_q import flight_path_angle as constant_q_gamma
from hyperascent.flight.constant_q import flight_path_rate as constant_q_gamma_rate
from hyperascent.flight.eom import derivatives
from hyperascent.flight.forces import (
    RUNNING_MODES,
    ForceSettings,
    VehicleForces,
    vehicle_forces,
)
from hyperascent.flight.kinematics import steady_body_rates

__all__ = ["RESTARTED_REASONS", "START_EQUIVALENCE_RATIOS", "UNKNOWNS", "TrimResult",
           "TrimSettings", "trim"]

#: The trim unknowns v, in order (Eq. 7).
UNKNOWNS = ("alpha", "roll_angle", "equivalence_ratio", "elevon", "aileron", "rudder")
#: Default aileron range [rad]: a small share of the elevon hinge limit (symmetric flight).
_AILERON_SHARE = math.radians(2.0)
#: Equivalence ratios tried, in order, when the default start (ER 0.5) has no engine solution
#: (a dual-mode engine can have none between its scram limit and its ram band, e.g. MAX-1B at
#: Mach 4.5, ER 0.5: docs/engine.md); the first with a solution starts the trim [-].
START_EQUIVALENCE_RATIOS = (0.3, 0.2, 0.7, 1.0, 0.1, 1.5)
#: Verdicts of a trim from the default start that restart it once from the tangential
#: balance in ER (:mod:`hyperascent.flight._trim_start`): the solver stopped, not a limit.
RESTARTED_REASONS = ("stalled", "no convergence")
#: The trim equations, in order (Eq. 8).
EQUATIONS = ("speed_rate", "flight_path_rate", "heading_rate", "roll_acceleration",
             "pitch_acceleration", "yaw_acceleration")


@dataclass(frozen=True)
class TrimSettings:
    """Limits, tolerances and steps of the trim.

    Attributes
    ----------
    alpha_limits : tuple of float
        [rad]; default (-4, 10) deg.
    roll_limits : tuple of float
        [rad]; default (-30, 30) deg.
    equivalence_ratio_limits : tuple of float
        [-]; default (0, 3).
    elevon_limits, aileron_limits, rudder_limits : tuple of float or None
        [rad]. None (default) takes them from the vehicle's hinge limits
        delta_max (the vehicle file): aileron +-2 deg, elevon +-(delta_max_e - 2
        deg), so that each elevon, deflected by delta_e -+ delta_a, stays
        within its hinge limit; rudder +-delta_max_r.
    tolerance : tuple of float
        Per equation: V_dot [m/s^2], gamma_dot and sigma_dot [rad/s], P_dot,
        Q_dot, R_dot [rad/s^2]. Default (1e-3, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4):
        1e-4 g in acceleration, a lift error of about 1e-3 g, and moments of
        order 10-100 N m on MAX-1A's inertias.
    step : tuple of float
        Forward-difference steps of the unknowns (their units).
    max_evaluations : int
        Budget of force evaluations per trim.
    stop_at_edge : bool
        Give up where the solver has reached the edge of the engine's (or the
        model's) solutions within one difference step and an equation cannot
        reach zero before it (:mod:`hyperascent.flight._broyden`, "At the
        model's edge"); False creeps on to the edge and refreshes the Jacobian
        there first. Default True.
    stop_at_bound : bool
        Give up after a stall where the refreshed Jacobian's Newton step holds a
        control (ER, say) at its limit and still leaves an equation short
        (:mod:`hyperascent.flight._broyden`, "Held at a bound"); False iterates on
        until the budget or a second stall. Default True.
    """

    alpha_limits: tuple[float, float] = (math.radians(-4.0), math.radians(10.0))
    roll_limits: tuple[float, float] = (math.radians(-30.0), math.radians(30.0))
    equivalence_ratio_limits: tuple[float, float] = (0.0, 3.0)
    elevon_limits: tuple[float, float] | None = None
    aileron_limits: tuple[float, float] | None = None
    rudder_limits: tuple[float, float] | None = None
    tolerance: tuple[float, ...] = (1e-3, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4)
    step: tuple[float, ...] = (2e-4, 1e-3, 2e-3, 1e-3, 1e-3, 1e-3)
    max_evaluations: int = 60
    stop_at_edge: bool = True
    stop_at_bound: bool = True

    def bounds(self, mesh) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of the six unknowns, the control ones from the vehicle mesh."""
        surfaces = mesh.control_surfaces
        elevon_max = min(surfaces["elevon left"].deflection_limit,
                         surfaces["elevon right"].deflection_limit)
        rudder_max = min(surfaces["rudder left"].deflection_limit,
                         surfaces["rudder right"].deflection_limit)
        aileron = self.aileron_limits or (-_AILERON_SHARE, _AILERON_SHARE)
        share = max(abs(aileron[0]), abs(aileron[1]))
        elevon = self.elevon_limits or (-(elevon_max - share), elevon_max - share)
        rudder = self.rudder_limits or (-rudder_max, rudder_max)
        limits = (self.alpha_limits, self.roll_limits, self.equivalence_ratio_limits,
                  elevon, aileron, rudder)
        return np.array([lo for lo, _ in limits]), np.array([hi for _, hi in limits])


@dataclass(frozen=True)
class TrimResult:
    """A trimmed (or failed) flight condition.

    Attributes
    ----------
    converged : bool
    reason : str
        ``"converged"``, or why not (engine mode, control at a limit, no convergence).
    alpha, roll_angle, elevon, aileron, rudder : float
        [rad].
    equivalence_ratio : float
        [-].
    fuel_mass_flow : float
        [kg/s].
    residual : dict of str to float
        The six equation residuals, in their units (module docstring).
    evaluations : int
        Force evaluations used.
    engine : EnginePerformance
        The engine at the final point.
    condition : FlightCondition
        The trimmed condition (alpha, bank, body rates included).
    controls : Controls
        The trimmed controls.
    forces : VehicleForces
        Forces at the final point.
    targets : dict of str to float
        acceleration [m/s^2], flight_path_angle [rad], flight_path_rate and
        heading_rate [rad/s], dynamic_pressure [Pa], fuel_fraction [-].
    """

    converged: bool
    reason: str
    alpha: float
    roll_angle: float
    equivalence_ratio: float
    elevon: float
    aileron: float
    rudder: float
    fuel_mass_flow: float
    residual: dict
    evaluations: int
    engine: object
    condition: FlightCondition
    controls: Controls
    forces: VehicleForces = field(repr=False)
    targets: dict = field(default_factory=dict)


def _display(name: str, value: float) -> str:
    """Format an unknown for people: degrees for the angles, plain for ER."""
    if name == "equivalence_ratio":
        return f"{value:.4g}"
    return f"{math.degrees(value):.3g} deg"


def _condition(base: FlightCondition, v: np.ndarray, gamma_rate: float,
               heading_rate: float) -> FlightCondition:
    trial = base.with_(alpha=float(v[0]), roll_angle=float(v[1]))
    p, q, r = steady_body_rates(trial, gamma_rate, heading_rate)
    return trial.with_(roll_rate=float(p), pitch_rate=float(q), yaw_rate=float(r))


def _controls(v: np.ndarray) -> Controls:
    return Controls(equivalence_ratio=max(float(v[2]), 0.0), elevon=float(v[3]),
                    aileron=float(v[4]), rudder=float(v[5]))


def _thrust_limit(solved, v, upper, tolerance) -> str:
    """Say "thrust-limited" when a stalled trim is short of its acceleration and ER cannot help.

    The trim is thrust-limited when the acceleration falls short of its target
    by Δa > 0 and even the linear extrapolation of the last Jacobian to the
    ER limit, (∂V̇/∂ER)(ER_max − ER), does not make up Δa: the engine is near
    the top of its thrust curve (mixing- or choking-limited) or past it.
    Returns an empty string otherwise.
    """
    if solved.jacobian is None:
        return ""
    shortfall = -float(solved.residual[0]) * tolerance[0]
    slope = float(solved.jacobian[0, 2]) * tolerance[0]
    er, er_max = float(v[2]), float(upper[2])
    if shortfall <= tolerance[0] or slope * (er_max - er) >= shortfall:
        return ""
    return (f"thrust-limited: dV/dt is {shortfall:.3g} m/s^2 short of the target, and at "
            f"ER {er:.3g} it changes by {slope:.3g} m/s^2 per unit ER (the ER limit "
            f"{er_max:g} cannot make up the difference) ({solved.reason})")


def _engine_limit(failures, v, reason: str) -> str:
    """Say where the engine stops a stalled trim: steps to a higher ER found no engine solution.

    In scram-only operation (``ForceSettings.engine_mode="scram"``) this is
    the thermal-choking limit of the paper's scram map (the maximum
    acceleration at low Mach, §IV.B). Returns an empty string when no step
    above the final ER failed.
    """
    above = [(er, why) for er, why in failures if er > float(v[2])]
    if not above:
        return ""
    er, why = min(above)
    return (f"engine limit: no engine solution at ER {er:.3g} just above the last trimmed "
            f"{float(v[2]):.3g}: {why} ({reason})")


def _restart_from_balance(first, solve, residual, lower, upper, engine_failures):
    """Trim once more from where the first solve stopped, its ER at the tangential balance.

    :mod:`hyperascent.flight._trim_start` says why and measures it.

    Returns the restart's result where it converges, else the first one (with
    the engine failures of the first solve, which its verdict reads), and the
    evaluations the scan and the restart spent.
    """
    failures = list(engine_failures)
    count = 0

    def speed_residual(v):
        nonlocal count
        count += 1
        return residual(np.clip(v, lower, upper))[0]

    balanced = tangential_start(speed_residual, first.x, lower, upper)
    if balanced is None:
        engine_failures[:] = failures
        return first, count
    second = solve(balanced)
    if second.converged:
        return second, count + first.evaluations
    engine_failures[:] = failures
    return first, count + second.evaluations


def trim(vehicle, mach: float, dynamic_pressure: float, acceleration: float = 0.0,
         fuel_fraction: float = 1.0, *, flight_path_angle: float | None = None,
         flight_path_rate: float | None = None, heading_rate: float = 0.0,
         initial=None, settings: TrimSettings | None = None,
         force_settings: ForceSettings | None = None, **position) -> TrimResult:
    """Trim the vehicle at a Mach number, dynamic pressure, acceleration and fuel load.

    Parameters
    ----------
    vehicle : hyperascent.Vehicle
    mach : float
        Flight Mach number [-], > 1.
    dynamic_pressure : float
        q [Pa], > 0; the altitude follows from US 1976.
    acceleration : float
        Target V_dot [m/s^2].
    fuel_fraction : float
        Fuel on board [-], in [0, 1].
    flight_path_angle : float, optional
        gamma [rad]; default the constant-q value arcsin(a h'(V)/V) (Eq. 11).
    flight_path_rate : float, optional
        gamma_dot target [rad/s]; default Eq. (12) with constant a.
    heading_rate : float
        sigma_dot target [rad/s]; default 0 (great-circle flight due east on the equator).
    initial : TrimResult or sequence of float, optional
        Starting point: a nearby trim (continuation) or v = [alpha, phi, ER,
        delta_e, delta_a, delta_r]. Default alpha = 2 deg, ER = 0.5, rest 0; where
        the engine has no solution at that ER, the first of
        :data:`START_EQUIVALENCE_RATIOS` that has one (the failed starts count
        as evaluations). A trim from the default start that stalls or runs out of
        evaluations starts once more from where it stopped, with the ER of the
        tangential balance there (:mod:`hyperascent.flight._trim_start`); the
        restart's result is returned where it converges, the first verdict
        otherwise, and ``evaluations`` counts both.
    settings : TrimSettings, optional
    force_settings : ForceSettings, optional
    **position
        latitude, longitude, heading [rad] of the FlightCondition (default due
        east on the equator).

    Returns
    -------
    TrimResult
        ``converged`` and ``reason`` say whether and why not; the trimmed
        ``condition`` and ``controls`` re-evaluate it.
    """
    settings = settings or TrimSettings()
    force_settings = force_settings or ForceSettings()
    mach = float(require_in_range("mach", mach, 1.0, low_inclusive=False))
    q = float(require_in_range("dynamic_pressure", dynamic_pressure, 0.0,
                               low_inclusive=False, unit="Pa"))
    a = float(require_in_range("acceleration", acceleration, unit="m/s^2"))
    fuel_fraction = float(require_in_range("fuel_fraction", fuel_fraction, 0.0, 1.0))
    base = FlightCondition.from_dynamic_pressure(mach=mach, dynamic_pressure=q, **position)
    speed = base.speed
    gamma = (float(constant_q_gamma(speed, a, q)) if flight_path_angle is None
             else float(require_in_range("flight_path_angle", flight_path_angle,
                                         -math.pi / 2, math.pi / 2, unit="rad")))
    gamma_rate = (float(constant_q_gamma_rate(speed, a, q)) if flight_path_rate is None
                  else float(require_in_range("flight_path_rate", flight_path_rate,
                                              unit="rad/s")))
    base = base.with_(flight_path_angle=gamma)
    targets = np.array([a, gamma_rate, heading_rate, 0.0, 0.0, 0.0])
    mass = vehicle.mass_properties(fuel_fraction)

    if initial is None:
        v0 = np.array([math.radians(2.0), 0.0, 0.5, 0.0, 0.0, 0.0])
    elif isinstance(initial, TrimResult):
        v0 = np.array([initial.alpha, initial.roll_angle, initial.equivalence_ratio,
                       initial.elevon, initial.aileron, initial.rudder])
    else:
        v0 = np.asarray(initial, dtype=float)
        if v0.shape != (6,) or not np.all(np.isfinite(v0)):
            raise InputError("initial", initial, f"a TrimResult or 6 finite values {UNKNOWNS}")

    evaluated: dict = {}  # v -> (condition, forces): the solver ends on an evaluated point
    engine_failures: list = []  # (ER, reason) of the evaluations without an engine solution

    def residual(v):
        cond = _condition(base, v, gamma_rate, heading_rate)
        forces = vehicle_forces(vehicle, cond, _controls(v), fuel_fraction, force_settings)
        evaluated[tuple(v)] = (cond, forces)
        if not np.all(np.isfinite(forces.force_b)):  # unstart, or no engine solution
            engine_failures.append((float(v[2]), forces.engine.reason))
            return np.full(6, np.nan)
        rates = derivatives(cond, forces.force_b, forces.moment_b, mass)
        values = np.array([getattr(rates, name) for name in EQUATIONS])
        return values - targets

    lower, upper = settings.bounds(vehicle.mesh())
    starts = 0
    if initial is None:  # a default start without an engine solution: try other fuel flows
        for er in (v0[2], *START_EQUIVALENCE_RATIOS):
            v0[2] = er
            starts += 1
            if np.all(np.isfinite(residual(np.clip(v0, lower, upper)))):
                break
        engine_failures.clear()  # those were at the start's alpha, not steps of the solver
    def solve(start):
        return broyden_solve(residual, start, tolerance=settings.tolerance, step=settings.step,
                             lower=lower, upper=upper,
                             max_evaluations=settings.max_evaluations,
                             stop_at_edge=settings.stop_at_edge,
                             stop_at_bound=settings.stop_at_bound)

    solved = solve(v0)
    if initial is None and solved.reason.startswith(RESTARTED_REASONS):
        solved, extra = _restart_from_balance(solved, solve, residual, lower, upper,
                                              engine_failures)
        starts += extra
    v = solved.x
    cond, forces = evaluated[tuple(v)]
    reason = solved.reason
    if not solved.converged:
        if forces.engine.mode not in RUNNING_MODES or not np.all(np.isfinite(solved.residual)):
            reason = f"engine: {forces.engine.reason} ({reason})"
        else:
            beyond = (solved.wanted < lower - 1e-12) | (solved.wanted > upper + 1e-12)
            limited = beyond if np.any(beyond) else solved.at_bound
            at_edge = reason == EDGE_REASON and _engine_limit(engine_failures, v, reason)
            if at_edge:  # stopped where the engine has no solution: that is the limit
                reason = at_edge
            elif np.any(limited):
                names = ", ".join(
                    f"{n} (the Newton step asks for {_display(n, w)}, limits "
                    f"{_display(n, lo)} to {_display(n, hi)})"
                    for n, w, lo, hi, b in zip(UNKNOWNS, solved.wanted, lower, upper, limited,
                                               strict=True) if b)
                reason = f"at a limit: {names} ({reason})"
            else:
                reason = (_thrust_limit(solved, v, upper, settings.tolerance)
                          or _engine_limit(engine_failures, v, reason) or reason)
    residual_units = solved.residual * np.asarray(settings.tolerance)
    engine = forces.engine
    return TrimResult(
        converged=solved.converged, reason=reason,
        alpha=float(v[0]), roll_angle=float(v[1]), equivalence_ratio=float(v[2]),
        elevon=float(v[3]), aileron=float(v[4]), rudder=float(v[5]),
        fuel_mass_flow=float(engine.fuel_mass_flow),
        residual=dict(zip(EQUATIONS, (float(r) for r in residual_units), strict=True)),
        evaluations=solved.evaluations + max(starts - 1, 0), engine=engine, condition=cond,
        controls=_controls(v), forces=forces,
        targets={"acceleration": a, "flight_path_angle": gamma,
                 "flight_path_rate": gamma_rate, "heading_rate": heading_rate,
                 "dynamic_pressure": q, "fuel_fraction": fuel_fraction},
    )
