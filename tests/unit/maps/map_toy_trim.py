"""A cheap analytic stand-in for ``hyperascent.flight.trim.trim``: a TEST DOUBLE, not physics.

The map runner only needs a callable with trim's signature returning an
object with TrimResult's attributes. ``toy_trim`` returns smooth, made-up
functions of (q, fuel, M, a) so tests can check the runner's bookkeeping
(resume, concurrency, warm starts, datasets) in milliseconds:

- it "converges" unless ER would exceed 1.5 (reason "at a limit: ...") or
  M > 12 with a > 5 (reason "engine: unstart ...");
- ``evaluations`` depends on the distance from ``initial`` to the solution,
  so warm starts change results the way they do in the real trim;
- with ``MAP_TOY_CALLS=FILE`` each call appends one line
  ``q fuel mach accel initial...`` to FILE (atomic appends: works across
  processes); with ``MAP_TOY_KILL_AFTER=N`` the process kills itself with
  SIGKILL at the call after N logged calls (a kill -9 mid-run; with
  ``MAP_TOY_KILL_PARENT=1`` a pool worker kills the run's main process instead,
  only if it is its parent and its pid is ``MAP_TOY_MAIN_PID``);
  with ``MAP_TOY_FAIL_MACH=M`` the trim raises at that Mach number; with
  ``MAP_TOY_STALL_MACH=M`` a cold start (no ``initial``) at that Mach number and
  a = 0 stalls ("stalled: ..."), as the real trim can far from its root; with
  ``MAP_TOY_SLEEP=S`` each call sleeps S seconds (to make runs overlap).
"""

from __future__ import annotations

import math
import os
import signal
import time
from dataclasses import dataclass, field

import numpy as np

from hyperascent.atmosphere import altitude_for_dynamic_pressure

CONTROLS = ("alpha", "roll_angle", "equivalence_ratio", "elevon", "aileron", "rudder")


@dataclass(frozen=True)
class ToyEngine:
    mode: str
    reason: str
    thrust: float
    specific_impulse: float
    combustion_efficiency: float
    mach_4: float
    oxygen_fraction_5: float
    fuel_mass_flow: float
    mass_capture_ratio: float
    air_mass_flow: float


@dataclass(frozen=True)
class ToyCondition:
    mach: float
    dynamic_pressure: float
    altitude: float
    alpha: float
    beta: float
    flight_path_angle: float


@dataclass(frozen=True)
class ToyForces:
    force_b: np.ndarray
    components: dict


@dataclass(frozen=True)
class ToyResult:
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
    engine: ToyEngine
    condition: ToyCondition
    controls: object
    forces: ToyForces = field(repr=False)
    targets: dict = field(default_factory=dict)


def solution(mach, dynamic_pressure, acceleration, fuel_fraction):
    """The toy's trimmed unknowns (alpha, phi, ER, elevon, aileron, rudder)."""
    qn = dynamic_pressure / 100e3
    alpha = 0.03 / qn - 0.001 * (mach - 7.0) + 0.004 * acceleration + 0.01 * fuel_fraction
    er = (0.2 + 0.15 * acceleration + 0.05 * (mach - 7.0)) * (0.8 + 0.2 * fuel_fraction)
    elevon = -0.5 * alpha + 0.02 * fuel_fraction
    return (alpha, 0.0, er, elevon, 1e-4 * fuel_fraction, 0.0)


def _as_vector(initial):
    if initial is None:
        return None
    if hasattr(initial, "alpha"):
        return tuple(float(getattr(initial, n)) for n in CONTROLS)
    return tuple(float(x) for x in initial)


def _log(line: str) -> int:
    path = os.environ.get("MAP_TOY_CALLS")
    if not path:
        return 0
    with open(path, "a", encoding="utf-8") as handle:
        handle.write(line + "\n")
    with open(path, encoding="utf-8") as handle:
        return sum(1 for _ in handle)


def toy_trim(vehicle, mach, dynamic_pressure, acceleration=0.0, fuel_fraction=1.0, *,
             initial=None, settings=None, force_settings=None, flight_path_angle=None,
             flight_path_rate=None):
    # the toy's fuel flow does not depend on the turn (flight_path_angle, flight_path_rate:
    # accepted as the real trim's, which ha.simulate passes along)
    kill_after = os.environ.get("MAP_TOY_KILL_AFTER")
    path = os.environ.get("MAP_TOY_CALLS")
    if kill_after and path and os.path.exists(path):
        with open(path, encoding="utf-8") as handle:
            if sum(1 for _ in handle) >= int(kill_after):
                if not os.environ.get("MAP_TOY_KILL_PARENT"):
                    os.kill(os.getpid(), signal.SIGKILL)
                # only ever the run's own main process, never whoever adopts an orphan
                main = int(os.environ.get("MAP_TOY_MAIN_PID", "0"))
                if main > 1 and os.getppid() == main:
                    os.kill(main, signal.SIGKILL)
    start = _as_vector(initial)
    _log(" ".join(repr(float(x)) for x in (dynamic_pressure, fuel_fraction, mach, acceleration))
         + " | " + ("none" if start is None else " ".join(repr(x) for x in start)))
    if os.environ.get("MAP_TOY_SLEEP"):
        time.sleep(float(os.environ["MAP_TOY_SLEEP"]))
    if os.environ.get("MAP_TOY_FAIL_MACH") and float(os.environ["MAP_TOY_FAIL_MACH"]) == mach:
        raise RuntimeError(f"toy failure at Mach {mach}")
    v = solution(mach, dynamic_pressure, acceleration, fuel_fraction)
    if start is None:
        evaluations = 12
    else:
        evaluations = 3 + round(200.0 * math.dist(start, v))
    converged, reason = True, "converged"
    stall = os.environ.get("MAP_TOY_STALL_MACH")
    if stall and float(stall) == mach and start is None and acceleration == 0.0:
        converged, reason = False, "stalled: no step reduces the residual (toy, cold start)"
    mode = "scram" if mach >= 8.0 else "ram"
    if v[2] > 1.5:
        converged, reason = False, "at a limit: equivalence_ratio (no decrease)"
    if mach > 12.0 and acceleration > 5.0:
        converged, reason, mode = False, "engine: unstart (inlet) (nan residual)", "unstart"
    fuel_flow = 0.029 * v[2] * 50.0 * dynamic_pressure / 100e3
    thrust = 2e5 * v[2] * (1.0 if mode == "scram" else 0.8)
    altitude = float(altitude_for_dynamic_pressure(dynamic_pressure, mach))
    gamma = 0.001 * acceleration
    engine = ToyEngine(mode=mode, reason="toy", thrust=thrust,
                       specific_impulse=thrust / (fuel_flow * 9.80665),
                       combustion_efficiency=0.9 - 0.01 * mach, mach_4=1.0 + 0.2 * mach,
                       oxygen_fraction_5=0.23 * max(0.0, 1.0 - v[2]),
                       fuel_mass_flow=fuel_flow, mass_capture_ratio=0.95, air_mass_flow=50.0)
    condition = ToyCondition(mach=mach, dynamic_pressure=dynamic_pressure, altitude=altitude,
                             alpha=v[0], beta=0.0, flight_path_angle=gamma)
    external = np.array([-3e4 * (1 + v[0]), 0.0, -2e5 * v[0]])
    forces = ToyForces(force_b=external + np.array([thrust, 0.0, 0.0]),
                       components={"external": (external, np.zeros(3))})
    residual = {"speed_rate": 1e-4 * fuel_fraction, "flight_path_rate": 0.0,
                "heading_rate": 0.0, "roll_acceleration": 0.0, "pitch_acceleration": 1e-6,
                "yaw_acceleration": 0.0}
    return ToyResult(converged=converged, reason=reason, alpha=v[0], roll_angle=v[1],
                     equivalence_ratio=v[2], elevon=v[3], aileron=v[4], rudder=v[5],
                     fuel_mass_flow=fuel_flow, residual=residual, evaluations=evaluations,
                     engine=engine, condition=condition, controls=None, forces=forces,
                     targets={"acceleration": acceleration, "flight_path_angle": gamma,
                              "dynamic_pressure": dynamic_pressure,
                              "fuel_fraction": fuel_fraction})
