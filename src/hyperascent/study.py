"""The minimum-fuel ascent study end to end: vehicle, map, surrogate, optimisation, check, report.

:func:`run_ascent_study` is what ``hyperascent demo`` runs (paper §IV.B on a
coarse grid): it trims the vehicle over a constant-q grid of Mach number,
acceleration and fuel fraction (:func:`hyperascent.build_map`, scram mode only
as in the paper's Mach 7-13 map, every trim committed to a SQLite store in the
study folder so a killed run resumes), fits the response surfaces
(:class:`hyperascent.Surrogate`), runs the optimisers and baselines of
Table 2 (:func:`hyperascent.report.html.run_study`), flies the direct optimum
in time with a fresh trim at every node and midpoint
(:func:`hyperascent.simulate`), and writes the study folder:

======================  ==================================================
``vehicle.toml``        the vehicle file (``hyperascent report`` reads it)
``study.sqlite``        every finished trim (resume store)
``map.nc``              the operating map (NetCDF)
``surrogate.nc``        the fitted surrogate (NetCDF)
``study.json``          fuel and time of every method, the check, timings
``report/index.html``   the self-contained report page
======================  ==================================================
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hyperascent.errors import HyperAscentError, InputError, require_in_range
from hyperascent.maps.grid import MAX_ENVELOPE_LEVELS

__all__ = ["DEMO_GRID", "ENGINE_MODES", "StudyGrid", "run_ascent_study"]

#: Engine modes of a study map: scram only (paper §IV.B), or scram, else ram (§IV.D).
ENGINE_MODES = ("scram", "auto")


@dataclass(frozen=True)
class StudyGrid:
    """The grid and schedules of an ascent study at one or more dynamic pressures.

    Attributes
    ----------
    mach : tuple of float
        Map Mach numbers [-]; the ascent runs from the first to the last.
    acceleration : tuple of float
        Map accelerations [m/s^2].
    fuel_fraction : tuple of float
        Map fuel fractions [-] (fuel on board over the tank capacity).
    dynamic_pressure : float or tuple of float
        q of the ascents [Pa]: one constant-q ascent at each, all on one map.
    fuel_fraction_start : float or tuple of float
        Fuel on board at the first Mach number [-], one for all dynamic
        pressures or one per dynamic pressure (the paper's Table 2 starts
        with 70 % at 50 kPa, full tanks above); within the map's fuel
        fractions, so the whole ascent stays inside it.
    nodes : int
        Nodes of the optimised schedules [-].
    simulation_nodes : int
        Nodes of the schedule flown in time [-] (each segment costs two
        trims); the least-fuel constant-q optimum is flown. 0: no check.
    constant_accelerations : tuple of float
        Accelerations of the constant-acceleration baselines [m/s^2].
    engine_mode : str
        ``"scram"`` (supersonic combustion only, the paper's Mach 7-13 map,
        §IV.B) or ``"auto"`` (scram, else ram or unstart: the ram-scram
        ascent of §IV.D).
    stop_at_limit : bool
        Along each acceleration line of the map, record the accelerations past
        a physical limit as infeasible without trimming them
        (:func:`hyperascent.build_map`).
    refine_envelope : int
        Bisection levels of each line's envelope between the map's
        accelerations (``build_map(refine_envelope=...)``; needs
        ``stop_at_limit``), 0 to :data:`~hyperascent.maps.grid.MAX_ENVELOPE_LEVELS`.
    free_altitude_bounds : tuple of float, optional
        (lowest, highest) q [Pa] of the free-altitude paths A (ends free) and
        B (q at the highest at both ends) of the paper's Fig. 19; None: none.
        Needs two or more dynamic pressures.
    spacing : str
        Nodes evenly spaced in ``"speed"`` or ``"mach"`` number.
    lift_polar : bool
        Optimise on :class:`~hyperascent.trajectory.LiftPolar` of the surrogate (its
        fuel flow across the fuel fractions a drag polar in the lift, so that own turns
        are priced convex in the lift); needs two or more fuel fractions.
    solver : str
        Solver of every direct optimisation of the study (at each q, on own turns, the
        free-altitude paths and the schedule flown in time): ``"slsqp"`` (default) or
        ``"ipopt"`` (CasADi's Ipopt with exact derivatives; on MAX-1B's LiftPolar it
        converges free path A where SLSQP does not, session 28).
    """

    mach: tuple = (7.0, 8.5, 10.0)
    acceleration: tuple = (0.0, 1.0, 2.0)
    fuel_fraction: tuple = (0.0, 0.5)
    dynamic_pressure: float | tuple = 100e3
    fuel_fraction_start: float | tuple = 0.5
    nodes: int = 21
    simulation_nodes: int = 3
    constant_accelerations: tuple = field(default=(1.0, 2.0))
    engine_mode: str = "scram"
    stop_at_limit: bool = False
    refine_envelope: int = 0
    free_altitude_bounds: tuple | None = None
    spacing: str = "speed"
    lift_polar: bool = False
    solver: str = "slsqp"

    @property
    def dynamic_pressures(self) -> tuple[float, ...]:
        """The dynamic pressures of the ascents [Pa]."""
        return tuple(float(q) for q in np.atleast_1d(self.dynamic_pressure))

    @property
    def fuel_fraction_starts(self) -> tuple[float, ...]:
        """Fuel on board at the start of the ascent at each dynamic pressure [-]."""
        starts = tuple(float(f) for f in np.atleast_1d(self.fuel_fraction_start))
        return starts * len(self.dynamic_pressures) if len(starts) == 1 else starts

    @property
    def points(self) -> int:
        """Trims in the map [-]."""
        return (len(self.mach) * len(self.acceleration) * len(self.fuel_fraction)
                * len(self.dynamic_pressures))

    def check(self) -> None:
        """Raise :class:`~hyperascent.errors.InputError` naming the first field out of range."""
        if len(self.mach) < 2:
            raise InputError("grid.mach", self.mach, "at least 2 Mach numbers (start and end)")
        starts = np.atleast_1d(self.fuel_fraction_start)
        if len(starts) not in (1, len(self.dynamic_pressures)):
            raise InputError("grid.fuel_fraction_start", self.fuel_fraction_start,
                             f"one value, or one per dynamic pressure "
                             f"({len(self.dynamic_pressures)})")
        for start in self.fuel_fraction_starts:
            require_in_range("grid.fuel_fraction_start", start, min(self.fuel_fraction),
                             max(self.fuel_fraction))
        if self.engine_mode not in ENGINE_MODES:
            raise InputError("grid.engine_mode", self.engine_mode, " or ".join(ENGINE_MODES))
        if self.spacing not in ("speed", "mach"):
            raise InputError("grid.spacing", self.spacing, "speed or mach")
        from hyperascent.trajectory.optimize import SOLVERS

        if self.solver not in SOLVERS:
            raise InputError("grid.solver", self.solver, " or ".join(SOLVERS))
        if not isinstance(self.lift_polar, bool | np.bool_):
            raise InputError("grid.lift_polar", self.lift_polar, "True or False")
        if self.lift_polar and len(self.fuel_fraction) < 2:
            raise InputError("grid.fuel_fraction", self.fuel_fraction,
                             "two or more fuel fractions for lift_polar")
        if isinstance(self.refine_envelope, bool) or not isinstance(
                self.refine_envelope, int | np.integer) or not (
                0 <= self.refine_envelope <= MAX_ENVELOPE_LEVELS):
            raise InputError("grid.refine_envelope", self.refine_envelope,
                             f"an integer from 0 to {MAX_ENVELOPE_LEVELS} (bisection levels)")
        if self.refine_envelope and not self.stop_at_limit:
            raise InputError("grid.refine_envelope", self.refine_envelope,
                             "0 unless stop_at_limit is True")
        if self.simulation_nodes != 0 and self.simulation_nodes < 2:
            raise InputError("grid.simulation_nodes", self.simulation_nodes,
                             "0 (no time-domain check) or at least 2")
        if self.free_altitude_bounds is not None:
            low, high = (float(b) for b in self.free_altitude_bounds)
            if not 0.0 < low < high:
                raise InputError("grid.free_altitude_bounds", self.free_altitude_bounds,
                                 "(lowest, highest) dynamic pressure, 0 < lowest < highest [Pa]")
            if len(self.dynamic_pressures) < 2:
                raise InputError("grid.dynamic_pressure", self.dynamic_pressure,
                                 "two or more dynamic pressures for free-altitude paths")


#: The demo's grid: MAX-1A at q = 100 kPa over the Mach range it trims in with the
#: Table 1 cg (docs/vehicle-design.md), half-full tanks at the start.
DEMO_GRID = StudyGrid()


def _say(progress: bool, words: str) -> None:
    if progress:
        print(words, file=sys.stderr, flush=True)


def _simulate(vehicle, surrogate, grid: StudyGrid, best, force_settings, progress: bool,
              trim_function):
    """Fly the best ascent's direct optimum on ``simulation_nodes`` nodes.

    Returns (simulation, message, the schedule's fuel priced with its own turns [kg]
    by :func:`~hyperascent.trajectory.normal_balance.normal_balance`, or None).
    """
    from hyperascent.trajectory.normal_balance import turn_summary
    from hyperascent.trajectory.optimize import optimize_ascent
    from hyperascent.trajectory.simulate import simulate

    if grid.simulation_nodes == 0:
        return None, "The time-domain check was not asked for (grid.simulation_nodes = 0).", None
    if best is None:
        return None, "The time-domain check could not run: no optimum to fly.", None
    try:
        schedule = optimize_ascent(surrogate, grid.mach[0], grid.mach[-1], best.dynamic_pressure,
                                   best.fuel_fraction_start, method="direct",
                                   nodes=grid.simulation_nodes, spacing=grid.spacing,
                                   solver=grid.solver)
        flown = simulate(vehicle, schedule, progress=progress, trim_function=trim_function,
                         force_settings=force_settings)
    except HyperAscentError as error:
        return None, f"The time-domain check could not run: {error}", None
    turns = turn_summary(schedule, surrogate, empty_mass=vehicle.mass_properties(0.0).mass)
    return flown, "", turns["fuel_kg"]


def _best(runs):
    """Return the least-fuel run of an optimiser (direct, sequential, DP), or None."""
    from hyperascent.report._html_dynamic_pressure import best_by_pressure

    return min(best_by_pressure(runs), key=lambda r: r.fuel_used, default=None)


def _free_row(trajectory, message: str, surrogate=None, empty_mass=None) -> dict:
    if trajectory is None:
        return {"fuel_used_kg": None, "time_s": None, "message": message}
    row = {"fuel_used_kg": float(trajectory.fuel_used), "time_s": float(trajectory.total_time),
           "dynamic_pressure_Pa": [float(q) for q in trajectory.dynamic_pressure],
           "mach": [float(m) for m in trajectory.mach], "message": trajectory.message,
           "converged": bool(trajectory.converged)}
    if surrogate is not None:
        row.update(_with_turns(trajectory, surrogate, empty_mass))
    return row


def _with_turns(trajectory, surrogate, empty_mass) -> dict:
    """Price the path with its own turns' lift (:mod:`~hyperascent.trajectory.normal_balance`)."""
    from hyperascent.trajectory.normal_balance import turn_summary

    summary = turn_summary(trajectory, surrogate, empty_mass=empty_mass)
    if "error" in summary:
        return {"fuel_with_turns_kg": None, "turns_message": summary["error"]}
    return {"fuel_with_turns_kg": summary["fuel_kg"],
            "mass_ratio_range": summary["mass_ratio_range"],
            "nodes_off_the_map": summary["nodes_off_the_map"]}


def _own_turn_rows(surrogate, grid: StudyGrid, runs) -> list[dict]:
    """Return the direct optimum at each q priced on its own turns inside the solver.

    ``optimize_ascent(own_turn=True)`` (the normal balance in the solver), beside the
    map-turn direct optimum of ``runs``, and the own-turn dynamic programme on the same
    nodes as its global check (``method="dynamic_programming", own_turn=True``: no
    starting point, so a direct optimum that is only local shows as a programme below
    it by more than its levels' resolution); empty if the surrogate has no empty mass.
    """
    from hyperascent.trajectory.optimize import optimize_ascent

    if not math.isfinite(getattr(surrogate, "empty_mass", math.nan)):
        return []
    rows = []
    for q, start in zip(grid.dynamic_pressures, grid.fuel_fraction_starts, strict=True):
        plain = next((run.fuel_used for run in runs if run.method == "direct"
                      and run.dynamic_pressure == q and run.trajectory is not None), None)
        row = {"dynamic_pressure_Pa": float(q), "fuel_fraction_start": float(start),
               "map_turn_fuel_used_kg": plain}
        common = {"nodes": grid.nodes, "spacing": grid.spacing, "own_turn": True}
        try:
            own = optimize_ascent(surrogate, grid.mach[0], grid.mach[-1], float(q), start,
                                  solver=grid.solver, **common)
        except HyperAscentError as error:
            row.update(fuel_used_kg=None, message=str(error))
        else:
            row.update(fuel_used_kg=float(own.fuel_used), converged=bool(own.converged),
                       message=own.message)
        try:
            programme = optimize_ascent(surrogate, grid.mach[0], grid.mach[-1], float(q),
                                        start, method="dynamic_programming", **common)
        except HyperAscentError as error:
            row.update(dynamic_programming_fuel_used_kg=None,
                       dynamic_programming_message=str(error))
        else:
            row.update(dynamic_programming_fuel_used_kg=float(programme.fuel_used),
                       dynamic_programming_message=programme.message)
        rows.append(row)
    return rows


def _summary(runs, best, simulation, message, seconds, with_turns=None) -> dict:
    methods = [{"label": run.label, "method": run.method,
                "dynamic_pressure_Pa": run.dynamic_pressure,
                "fuel_fraction_start": run.fuel_fraction_start, "fuel_used_kg": run.fuel_used,
                "time_s": run.total_time, "error": run.error} for run in runs]
    check = None
    if simulation is not None:
        check = {"fuel_used_kg": simulation.fuel_used,
                 "predicted_fuel_used_kg": simulation.predicted_fuel_used,
                 "predicted_with_turns_kg": with_turns,
                 "time_s": simulation.total_time,
                 "predicted_time_s": simulation.predicted_total_time,
                 "dynamic_pressure_Pa": best.dynamic_pressure,
                 "trims": int(simulation.converged.size),
                 "converged": int(np.sum(simulation.converged))}
    least = None if best is None else {"label": best.label,
                                       "dynamic_pressure_Pa": best.dynamic_pressure,
                                       "fuel_used_kg": best.fuel_used}
    return {"methods": methods, "best": least, "simulation": check,
            "simulation_message": message, "seconds": seconds}


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def _seed(store: Path, vehicle, seed_from, progress: bool) -> int:
    """Copy an earlier map's finished points into the study's store; return how many."""
    if seed_from is None:
        return 0
    from hyperascent.maps.seeding import seed_store_file

    seeded = seed_store_file(store, vehicle, seed_from)
    source = "the given map" if hasattr(seed_from, "attrs") else seed_from
    _say(progress, f"    seeded the store with {seeded} finished points of {source}")
    return seeded


def _optimise(surrogate, grid: StudyGrid) -> tuple[list, dict]:
    """Run the optimisers and baselines at each q, and the free-altitude paths A and B.

    ``free`` holds ``"A"`` and ``"B"`` as (path or None, message) and ``"constant"``,
    the direct optima at each q on the free paths' nodes (evenly spaced in Mach number).
    """
    from hyperascent.report.html import run_fixed_ends, run_free_altitude, run_study

    mach = (grid.mach[0], grid.mach[-1])
    runs = []
    for q, start in zip(grid.dynamic_pressures, grid.fuel_fraction_starts, strict=True):
        runs += run_study(surrogate, mach=mach, dynamic_pressures=[q],
                          fuel_fraction_start=start, nodes=grid.nodes,
                          accelerations=grid.constant_accelerations, spacing=grid.spacing,
                          solver=grid.solver)
    free = {}
    if grid.free_altitude_bounds is not None:
        start = grid.fuel_fraction_starts[-1]  # the paper's paths start at the highest q's load
        path, constant, message = run_free_altitude(
            surrogate, mach=mach, fuel_fraction_start=start, nodes=grid.nodes,
            bounds=grid.free_altitude_bounds, solver=grid.solver)
        free["A"] = (path, message)
        free["constant"] = constant
        free["B"] = run_fixed_ends(surrogate, mach=mach, fuel_fraction_start=start,
                                   nodes=grid.nodes, bounds=grid.free_altitude_bounds,
                                   solver=grid.solver)
        if math.isfinite(getattr(surrogate, "empty_mass", math.nan)):  # on their own turns
            # each started from its map-turn path above, not solved again
            own_a, _, message = run_free_altitude(
                surrogate, mach=mach, fuel_fraction_start=start, nodes=grid.nodes,
                bounds=grid.free_altitude_bounds, constant=False, own_turn=True,
                map_turn_optimum=free["A"][0], solver=grid.solver)
            free["A (own turn)"] = (own_a, message)
            free["B (own turn)"] = run_fixed_ends(
                surrogate, mach=mach, fuel_fraction_start=start, nodes=grid.nodes,
                bounds=grid.free_altitude_bounds, own_turn=True,
                map_turn_optimum=free["B"][0], solver=grid.solver)
    return runs, free


def run_ascent_study(out_dir, vehicle="max1a", grid: StudyGrid = DEMO_GRID, *,
                     workers: int | None = None, executor=None, progress: bool = True,
                     trim_function=None, seed_from=None) -> dict:
    """Run the minimum-fuel ascent study and write its folder (map, surrogate, report).

    Parameters
    ----------
    out_dir : str or os.PathLike
        The study folder (created). A folder holding a study of the same
        vehicle resumes it: finished trims are read from ``study.sqlite``.
    vehicle : str or hyperascent.Vehicle
        A preset name, a vehicle file, or a vehicle.
    grid : StudyGrid
        The map grid and the schedules (default :data:`DEMO_GRID`).
    workers : int, optional
        Processes of the map (default ``os.cpu_count()``).
    executor : optional
        Where the map's lines run (see :func:`hyperascent.build_map`).
    progress : bool
        Progress bars and one line per stage on stderr.
    trim_function : callable, optional
        Replaces :func:`hyperascent.trim` in the map and the time-domain check
        (same signature and result attributes; tests use an analytic double).
    seed_from : str, os.PathLike or xarray.Dataset, optional
        An earlier map of the same vehicle and version (a file or a dataset):
        its finished points go into the store first and are not trimmed again
        (:func:`hyperascent.maps.seed_store`).

    Returns
    -------
    dict
        The files written; the fuel [kg] and time [s] of every method at each
        dynamic pressure (None for a method that could not fly the ascent),
        the least-fuel optimum, the free-altitude paths when asked for, the
        time-domain check of the least-fuel optimum, and the wall time of
        each stage [s]; also written to ``study.json``.

    Raises
    ------
    InputError
        If the grid or the starting fuel fraction is out of range.
    """
    from hyperascent.flight.forces import ForceSettings
    from hyperascent.maps import build_map, save_map, summarize
    from hyperascent.report.html import write_report
    from hyperascent.trajectory.surrogate import Surrogate
    from hyperascent.vehicle import Vehicle, load_vehicle

    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(str(vehicle))
    grid.check()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    force_settings = ForceSettings(engine_mode=grid.engine_mode)
    scram_only = grid.engine_mode == "scram"
    pressures = ", ".join(f"{q / 1e3:g}" for q in grid.dynamic_pressures)
    seconds = {}

    start = time.perf_counter()
    mode = "scram mode" if scram_only else "scram, else ram"
    _say(progress, f"1/4 operating map: {grid.points} trims of {vehicle.name} at "
                   f"q = {pressures} kPa ({mode}), store {out / 'study.sqlite'}")
    seeded = _seed(out / "study.sqlite", vehicle, seed_from, progress)
    ds = build_map(vehicle, mach=list(grid.mach), acceleration=list(grid.acceleration),
                   fuel_fraction=list(grid.fuel_fraction),
                   dynamic_pressure=list(grid.dynamic_pressures), store=out / "study.sqlite",
                   executor=executor, workers=workers, progress=progress,
                   trim_function=trim_function, stop_at_limit=grid.stop_at_limit,
                   refine_envelope=grid.refine_envelope,
                   trim_options={"force_settings": force_settings})
    save_map(ds, out / "map.nc")
    seconds["map"] = time.perf_counter() - start

    start = time.perf_counter()
    _say(progress, "2/4 surrogate and optimisers (direct, sequential, dynamic programming, "
                   "maximum and constant acceleration"
                   + (", free altitude)" if grid.free_altitude_bounds else ")"))
    surrogate = Surrogate.from_map(ds, scram_only=scram_only)
    surrogate.save(out / "surrogate.nc")
    model = surrogate
    if grid.lift_polar:
        from hyperascent.trajectory.lift_polar import LiftPolar

        model = LiftPolar(surrogate)
    runs, free = _optimise(model, grid)
    best = _best(runs)
    own_turn = _own_turn_rows(model, grid, runs)
    seconds["optimisation"] = time.perf_counter() - start

    start = time.perf_counter()
    where = "" if best is None else f" at q = {best.dynamic_pressure / 1e3:g} kPa"
    _say(progress, f"3/4 time-domain check: the direct optimum{where} on "
                   f"{grid.simulation_nodes} nodes flown with {2 * grid.simulation_nodes - 1} "
                   "trims" if grid.simulation_nodes else "3/4 time-domain check: not asked for")
    simulation, message, with_turns = _simulate(vehicle, model, grid, best, force_settings,
                                                progress, trim_function)
    seconds["simulation"] = time.perf_counter() - start

    start = time.perf_counter()
    _say(progress, f"4/4 report: {out / 'report' / 'index.html'}")
    (out / "vehicle.toml").write_text(_vehicle_text(vehicle), encoding="utf-8")
    fit = surrogate.cross_validation()
    held = surrogate.hold_out("dynamic_pressure")
    free_a, message_a = free.get("A", (None, ""))
    free_b, message_b = free.get("B", (None, ""))
    page = write_report(
        out / "report", vehicle, ds, runs,
        provenance={"study folder": str(out.resolve()),
                    "surrogate leave-one-out RMS of fuel flow [kg/s]":
                        f"{fit['fuel_mass_flow'].rms:.4g}" if "fuel_mass_flow" in fit else "-",
                    "surrogate error between q lines (each interior q line predicted without "
                    "it: RMS over the line's RMS fuel flow)":
                        ", ".join(f"{q / 1e3:g} kPa {100 * e.relative_rms:.1f} %"
                                  for q, e in held.items()) or "-"},
        settings={"engine mode": "scram only (paper §IV.B)" if scram_only
                  else "scram, else ram or unstart (paper §IV.D)",
                  "surrogate degree in a": surrogate.degree,
                  "starting fuel fraction": ", ".join(f"{f:g}"
                                                      for f in grid.fuel_fraction_starts),
                  "nodes": f"{grid.nodes}, evenly spaced in {grid.spacing}",
                  "fuel flow across fuel fractions": (
                      "a drag polar in the lift (LiftPolar: curvature from drag due to lift)"
                      if grid.lift_polar else "the surrogate's"),
                  "solver of the direct optimisations": grid.solver},
        simulation=simulation, simulation_message=message,
        free_altitude=free_a, free_altitude_message=message_a,
        free_altitude_runs=free.get("constant", ()),
        free_altitude_fixed_ends=free_b, free_altitude_fixed_ends_message=message_b,
        surrogate=surrogate)
    seconds["report"] = time.perf_counter() - start

    counts = summarize(ds)
    result = {
        "study": str(out), "report": str(page), "map": str(out / "map.nc"),
        "vehicle": vehicle.name,
        "dynamic_pressure_Pa": (best.dynamic_pressure if best is not None
                                else grid.dynamic_pressures[0]),
        "dynamic_pressures_Pa": list(grid.dynamic_pressures),
        "mach": [grid.mach[0], grid.mach[-1]],
        "fuel_fraction_start": (best.fuel_fraction_start if best is not None
                                else grid.fuel_fraction_starts[0]),
        "engine_mode": grid.engine_mode, "refine_envelope": grid.refine_envelope,
        "lift_polar": grid.lift_polar, "solver": grid.solver,
        "trims": counts.total, "trimmed": counts.trimmed,
        "seeded": seeded,
        **_summary(runs, best, simulation, message, seconds, with_turns),
        "own_turn": own_turn,
    }
    if free:
        empty = vehicle.mass_properties(0.0).mass
        result["free_altitude"] = {name: _free_row(*free[name], model, empty)
                                   for name in ("A", "B", "A (own turn)", "B (own turn)")
                                   if name in free}
    result = _finite(result)  # NaN (a method that could not fly) -> None: strict JSON
    (out / "study.json").write_text(json.dumps(result, indent=2, allow_nan=False),
                                    encoding="utf-8")
    return result


def _vehicle_text(vehicle) -> str:
    """Return the vehicle file's text: the preset's, or that of the file it was read from."""
    from importlib import resources

    source = str(vehicle.source)
    if source.startswith("preset "):
        name = source.split(" ", 1)[1]
        return resources.files("hyperascent.vehicle.presets").joinpath(f"{name}.toml").read_text(
            encoding="utf-8")
    path = Path(source)
    if path.is_file():
        return path.read_text(encoding="utf-8")
    raise InputError("vehicle", source, "a preset or a vehicle read from a file "
                     "(its text goes into the study folder)")
