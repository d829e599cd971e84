"""Where the engine runs in scram mode, in ram mode, or unstarts: the mode boundaries in ER.

For one isolator-entrance state (station 2) the mode logic of
:func:`~hyperascent.propulsion.engine.solve_engine` (paper §II.E) divides the
equivalence ratio into three bands:

- **scram** for ER up to the *scram limit*: a supersonic solution from
  station 2 to 5 exists. Above it the heat release thermally chokes the
  supersonic flow (Heiser & Pratt, *Hypersonic Airbreathing Propulsion*, AIAA
  1994, §8.2: the Rayleigh-line limit of heat addition).
- **ram** between the scram limit and the *unstart limit*: a shock train in
  the isolator makes the combustor entrance subsonic and the flow passes
  smoothly through M = 1 downstream. (Some ER in this band can also give
  "none": no smooth sonic passage, :mod:`._engine_ram`.)
- **unstart** from the unstart limit up: even a normal shock at the isolator
  entrance leaves too little pressure rise (the incipient unstart of the
  paper's Figs. 10 and 16).

Both limits are found by bisection on the mode returned by the engine model
(feasibility is monotone in ER across each limit: more fuel, more heat, more
pressure rise); nothing here has a coefficient of its own.
:func:`mode_boundaries_at_flight` puts the MAX-1A inlet in front, so the
boundaries become functions of flight Mach number at a dynamic pressure.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76
from hyperascent.errors import InputError, require_in_range
from hyperascent.propulsion.engine import solve_engine
from hyperascent.propulsion.inlet import solve_inlet
from hyperascent.propulsion.waves.states import FlowState

__all__ = ["ModeBoundaries", "mode_boundaries", "mode_boundaries_at_flight"]


@dataclass(frozen=True)
class ModeBoundaries:
    """The scram limit and the unstart limit in ER for one station-2 state.

    Attributes
    ----------
    station_2 : FlowState
        The isolator-entrance state.
    scram_limit : float
        Largest ER with a scram solution [-], within ``tolerance``; the upper
        end of ``equivalence_ratio_range`` if scram never chokes there, NaN if
        even the lower end chokes.
    unstart_limit : float
        Smallest ER at which the engine unstarts [-], within ``tolerance``;
        NaN if it does not unstart in the range (or ``ram=False``).
    equivalence_ratio_range : tuple of float
        The ER interval searched [-].
    tolerance : float
        Bracket width at which the bisections stop [-].
    samples : tuple of (float, str, str)
        Every engine solve: (ER [-], mode, reason), in the order they ran.
    sample_searches : tuple of str
        For each sample, the search that ran it: ``"scram"`` (the scram-limit
        bisection, which asks for scram mode only: its "none" means no scram
        solution) or ``"auto"`` (the unstart bisection: scram, else ram, else
        unstart or "none", no steady solution at all).
    seconds : float
        Wall time of all the solves [s].
    flight_mach : float
        Flight Mach number [-] (NaN when the state was given directly).
    air_mass_flow : float
        Captured air mass flow the solves used [kg/s].
    reference_pressure : float
        Pressure the wall forces were measured from [Pa].
    """

    station_2: FlowState
    scram_limit: float
    unstart_limit: float
    equivalence_ratio_range: tuple[float, float]
    tolerance: float
    samples: tuple = field(default=(), repr=False)
    seconds: float = 0.0
    flight_mach: float = math.nan
    air_mass_flow: float = math.nan
    reference_pressure: float = math.nan
    sample_searches: tuple = field(default=(), repr=False)


def _bisect(low: float, high: float, above, tolerance: float) -> float:
    """Midpoint of [low, high] once narrower than tolerance; above(low) False, above(high) True."""
    while high - low > tolerance:
        middle = 0.5 * (low + high)
        if above(middle):
            high = middle
        else:
            low = middle
    return 0.5 * (low + high)


def mode_boundaries(flowpath, station_2: FlowState, air_mass_flow: float, *,
                    reference_pressure: float, equivalence_ratio_range=(0.05, 3.0),
                    tolerance: float = 0.02, ram: bool = True, flight_mach: float = math.nan,
                    **engine_options) -> ModeBoundaries:
    """Scram limit (thermal choking) and unstart limit in ER at one isolator entrance.

    Parameters
    ----------
    flowpath : Flowpath
        The engine flowpath.
    station_2 : FlowState
        Isolator-entrance state (M > 1).
    air_mass_flow : float
        Captured air mass flow [kg/s], > 0.
    reference_pressure : float
        Pressure [Pa] the wall forces are measured from (the freestream's).
    equivalence_ratio_range : tuple of float
        (low, high) ER searched [-], 0 < low < high.
    tolerance : float
        Width in ER at which each bisection stops [-], > 0.
    ram : bool
        Also find the unstart limit (ram-mode shooting: 20-80 s per solve);
        False finds the scram limit only (about 1 s per solve).
    flight_mach : float, optional
        Flight Mach number [-], recorded in the result.
    **engine_options
        Passed to :func:`~hyperascent.propulsion.engine.solve_engine`
        (``table=``, ``friction=``, ``wall_temperature=`` ...).

    Returns
    -------
    ModeBoundaries
    """
    low, high = (float(x) for x in equivalence_ratio_range)
    if not 0.0 < low < high:
        raise InputError("equivalence_ratio_range", equivalence_ratio_range,
                         "(low, high) with 0 < low < high")
    tolerance = float(require_in_range("tolerance", tolerance, 0.0, high - low,
                                       low_inclusive=False))
    samples, searches = [], []
    started = time.perf_counter()

    def solve(er: float, mode: str):
        result = solve_engine(flowpath, station_2, air_mass_flow, er,
                              reference_pressure=reference_pressure, mode=mode,
                              **engine_options)
        samples.append((er, result.mode, result.reason))
        searches.append(mode)
        return result

    def chokes(er: float) -> bool:
        return not solve(er, "scram").feasible

    if chokes(low):
        scram_limit = math.nan
    elif not chokes(high):
        scram_limit = high
    else:
        scram_limit = _bisect(low, high, chokes, tolerance)

    unstart_limit = math.nan
    if ram and not scram_limit >= high:

        def unstarts(er: float) -> bool:
            return solve(er, "auto").mode == "unstart"

        start = low if math.isnan(scram_limit) else scram_limit
        if unstarts(high):
            unstart_limit = start if unstarts(start) else _bisect(start, high, unstarts,
                                                                  tolerance)
    return ModeBoundaries(station_2, scram_limit, unstart_limit, (low, high), tolerance,
                          tuple(samples), time.perf_counter() - started, float(flight_mach),
                          float(air_mass_flow), float(reference_pressure), tuple(searches))


def mode_boundaries_at_flight(flowpath, mach: float, dynamic_pressure: float, *,
                              alpha: float = 0.0, fan_waves: int = 8, **options
                              ) -> ModeBoundaries:
    """:func:`mode_boundaries` behind the vehicle's inlet at a flight condition.

    Parameters
    ----------
    flowpath : Flowpath
        The vehicle flowpath (``Vehicle.flowpath``).
    mach : float
        Flight Mach number [-], > 1.
    dynamic_pressure : float
        Flight dynamic pressure [Pa] (US 1976 altitude where q = gamma p M^2 / 2).
    alpha : float
        Angle of attack [rad].
    fan_waves : int
        Waves per expansion fan of the inlet solve.
    **options
        Passed to :func:`mode_boundaries`.

    Returns
    -------
    ModeBoundaries
    """
    altitude = float(altitude_for_dynamic_pressure(dynamic_pressure, mach))
    air = us76(altitude)
    inlet = solve_inlet(flowpath, mach, float(air.pressure), float(air.temperature), alpha,
                        fan_waves=fan_waves)
    return mode_boundaries(flowpath, inlet.station_2, inlet.mass_flow,
                           reference_pressure=float(air.pressure), flight_mach=mach, **options)
