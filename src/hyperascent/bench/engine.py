"""Benchmarks of the engine stages and the whole-vehicle force: inlet, combustor, nozzle, forces.

MAX-1A at Mach 8, q = 100 kPa, alpha = 2 deg, ER = 0.5 (scram mode), with the
force model's default settings (:class:`hyperascent.flight.forces.ForceSettings`),
and one ram-mode solve with a sonic passage: the MAX-1B preset (its ram-capable
combustor, injector row 1.2 m into an 8-deg diverging section; docs/engine.md)
at Mach 4.5, q = 75 kPa, alpha = 2 deg, ER 0.6.
The engine entries carry the ODE right-hand sides and the chemistry-table
look-ups.
The paper quotes about 5 s per force evaluation on a 2.6 GHz core; the ratio is
reported as ``speedup_vs_paper``.
"""

from __future__ import annotations

import math

from hyperascent.bench.timing import time_call
from hyperascent.flight.condition import Controls, FlightCondition
from hyperascent.flight.forces import ForceSettings, vehicle_forces
from hyperascent.propulsion.engine import solve_engine
from hyperascent.propulsion.inlet import solve_inlet
from hyperascent.propulsion.nozzle import solve_nozzle
from hyperascent.vehicle.vehicle import Vehicle

__all__ = ["PAPER_FORCE_EVALUATION_TIME", "run_engine_benchmarks"]

#: Equivalence ratio of the ram-mode benchmark at Mach 4.5 (module docstring) [-].
RAM_ER = 0.6
#: Time of one force evaluation of the original code [s] (paper §III.B, a 2.6 GHz core).
PAPER_FORCE_EVALUATION_TIME = 5.0


def run_engine_benchmarks(repeats: int = 3) -> list[dict]:
    """Time one inlet, one scram and one ram combustor, one nozzle solve and one force evaluation.

    Parameters
    ----------
    repeats : int
        Timed repeats; the median is reported. Each full force evaluation
        starts from empty caches (a new vehicle object).

    Returns
    -------
    list of dict
        Timing entries (:func:`hyperascent.bench.timing.time_call`) with
        ``per_second`` and, for the inlet and nozzle, the numbers of waves
        and events.
    """
    settings = ForceSettings()
    vehicle = Vehicle.from_preset("max1a")
    flowpath = vehicle.flowpath
    cond = FlightCondition.from_dynamic_pressure(mach=8.0, dynamic_pressure=100e3,
                                                 alpha=math.radians(2.0))
    p0, t0 = cond.pressure, cond.temperature

    def inlet():
        return solve_inlet(flowpath, 8.0, p0, t0, cond.alpha, fan_waves=settings.fan_waves,
                           min_strength=settings.min_strength)

    inl = inlet()

    def combustor():
        return solve_engine(flowpath, inl.station_2, inl.mass_flow, 0.5, reference_pressure=p0)

    comb = combustor()

    ram_flowpath = Vehicle.from_preset("max1b").flowpath
    ram_condition = FlightCondition.from_dynamic_pressure(mach=4.5, dynamic_pressure=75e3,
                                                          alpha=math.radians(2.0))
    ram_inlet = solve_inlet(ram_flowpath, 4.5, ram_condition.pressure,
                            ram_condition.temperature, ram_condition.alpha,
                            fan_waves=settings.fan_waves, min_strength=settings.min_strength)

    def ram():
        return solve_engine(ram_flowpath, ram_inlet.station_2, ram_inlet.mass_flow, RAM_ER,
                            reference_pressure=ram_condition.pressure)

    def nozzle():
        return solve_nozzle(flowpath, comb.station_5, comb.gas_5, p0,
                            fan_waves=settings.fan_waves, min_strength=settings.min_strength)

    noz = nozzle()

    def forces():
        return vehicle_forces(Vehicle.from_preset("max1a"), cond, Controls(0.5), 1.0, settings)

    ram_result = ram()
    entries = [
        {"name": "MAX-1A inlet, wave tracking nose to station 2 (M 8, alpha 2 deg)",
         **time_call(inlet, repeats), "waves": len(inl.solution.waves),
         "events": int(sum(inl.solution.event_counts.values()))},
        {"name": "MAX-1A isolator + combustor, scram, ER 0.5 (Eq. 1 closure, LSODA)",
         **time_call(combustor, repeats), "mode": comb.mode, "ode_rhs": comb.n_rhs,
         "table_lookups": comb.n_table_lookups},
        {"name": f"MAX-1B ram-capable layout, isolator + combustor, ram, M 4.5, ER {RAM_ER:g} "
                 f"(shooting on M3)",
         **time_call(ram, 1, warmup=0), "mode": ram_result.mode, "ode_rhs": ram_result.n_rhs,
         "table_lookups": ram_result.n_table_lookups, "trials": ram_result.iterations},
        {"name": "MAX-1A nozzle, wave tracking station 5 to 7 with plume boundary",
         **time_call(nozzle, repeats), "waves": noz.n_waves,
         "events": int(sum(noz.event_counts.values()))},
        {"name": "MAX-1A full force evaluation (aero + inlet + combustor + nozzle), scram",
         **time_call(forces, repeats)},
    ]
    for entry in entries:
        entry["size"] = 1
        entry["per_second"] = 1.0 / entry["median"]
    entries[-1]["speedup_vs_paper"] = PAPER_FORCE_EVALUATION_TIME / entries[-1]["median"]
    return entries
