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

__all__ = ["DEMO_GRID", "StudyGrid", "run_ascent_study"]


@dataclass(frozen=True)
class StudyGrid:
    """The grid and schedule of an ascent study at one dynamic pressure.

    Attributes
    ----------
    mach : tuple of float
        Map Mach numbers [-]; the ascent runs from the first to the last.
    acceleration : tuple of float
        Map accelerations [m/s^2].
    fuel_fraction : tuple of float
        Map fuel fractions [-] (fuel on board over the tank capacity).
    dynamic_pressure : float
        q of the ascent [Pa].
    fuel_fraction_start : float
        Fuel on board at the first Mach number [-]: the largest fraction of
        the map, so the whole ascent stays inside it.
    nodes : int
        Nodes of the optimised schedules [-].
    simulation_nodes : int
        Nodes of the schedule flown in time [-] (each segment costs two trims).
    constant_accelerations : tuple of float
        Accelerations of the constant-acceleration baselines [m/s^2].
    """

    mach: tuple = (7.0, 8.5, 10.0)
    acceleration: tuple = (0.0, 1.0, 2.0)
    fuel_fraction: tuple = (0.0, 0.5)
    dynamic_pressure: float = 100e3
    fuel_fraction_start: float = 0.5
    nodes: int = 21
    simulation_nodes: int = 3
    constant_accelerations: tuple = field(default=(1.0, 2.0))

    @property
    def points(self) -> int:
        """Trims in the map [-]."""
        return len(self.mach) * len(self.acceleration) * len(self.fuel_fraction)


#: The demo's grid: MAX-1A at q = 100 kPa over the Mach range it trims in with the
#: Table 1 cg (docs/vehicle-design.md), half-full tanks at the start.
DEMO_GRID = StudyGrid()


def _say(progress: bool, words: str) -> None:
    if progress:
        print(words, file=sys.stderr, flush=True)


def _simulate(vehicle, surrogate, grid: StudyGrid, force_settings, progress: bool,
              trim_function):
    """Fly the direct optimum on ``simulation_nodes`` nodes in time; (simulation, message)."""
    from hyperascent.trajectory.optimize import optimize_ascent
    from hyperascent.trajectory.simulate import simulate

    try:
        schedule = optimize_ascent(surrogate, grid.mach[0], grid.mach[-1], grid.dynamic_pressure,
                                   grid.fuel_fraction_start, method="direct",
                                   nodes=grid.simulation_nodes)
        return simulate(vehicle, schedule, progress=progress, trim_function=trim_function,
                        force_settings=force_settings), ""
    except HyperAscentError as error:
        return None, f"The time-domain check could not run: {error}"


def _summary(runs, simulation, message, seconds) -> dict:
    methods = [{"label": run.label, "method": run.method, "fuel_used_kg": run.fuel_used,
                "time_s": run.total_time, "error": run.error} for run in runs]
    check = None
    if simulation is not None:
        check = {"fuel_used_kg": simulation.fuel_used,
                 "predicted_fuel_used_kg": simulation.predicted_fuel_used,
                 "time_s": simulation.total_time,
                 "predicted_time_s": simulation.predicted_total_time,
                 "trims": int(simulation.converged.size),
                 "converged": int(np.sum(simulation.converged))}
    return {"methods": methods, "simulation": check, "simulation_message": message,
            "seconds": seconds}


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def run_ascent_study(out_dir, vehicle="max1a", grid: StudyGrid = DEMO_GRID, *,
                     workers: int | None = None, executor=None, progress: bool = True,
                     trim_function=None) -> dict:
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

    Returns
    -------
    dict
        The files written, the fuel [kg] and time [s] of every method (None
        for a method that could not fly the ascent), the time-domain check,
        and the wall time of each stage [s]; also written to ``study.json``.

    Raises
    ------
    InputError
        If the grid or the starting fuel fraction is out of range.
    """
    from hyperascent.flight.forces import ForceSettings
    from hyperascent.maps import build_map, save_map, summarize
    from hyperascent.report.html import run_study, write_report
    from hyperascent.trajectory.surrogate import Surrogate
    from hyperascent.vehicle import Vehicle, load_vehicle

    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(str(vehicle))
    if len(grid.mach) < 2:
        raise InputError("grid.mach", grid.mach, "at least 2 Mach numbers (start and end)")
    require_in_range("grid.fuel_fraction_start", grid.fuel_fraction_start,
                     min(grid.fuel_fraction), max(grid.fuel_fraction))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    force_settings = ForceSettings(engine_mode="scram")
    seconds = {}

    start = time.perf_counter()
    _say(progress, f"1/4 operating map: {grid.points} trims of {vehicle.name} at "
                   f"q = {grid.dynamic_pressure / 1e3:g} kPa (scram mode), store "
                   f"{out / 'study.sqlite'}")
    ds = build_map(vehicle, mach=list(grid.mach), acceleration=list(grid.acceleration),
                   fuel_fraction=list(grid.fuel_fraction),
                   dynamic_pressure=grid.dynamic_pressure, store=out / "study.sqlite",
                   executor=executor, workers=workers, progress=progress,
                   trim_function=trim_function, trim_options={"force_settings": force_settings})
    save_map(ds, out / "map.nc")
    seconds["map"] = time.perf_counter() - start

    start = time.perf_counter()
    _say(progress, "2/4 surrogate and optimisers (direct, sequential, dynamic programming, "
                   "maximum and constant acceleration)")
    surrogate = Surrogate.from_map(ds, scram_only=True)
    surrogate.save(out / "surrogate.nc")
    runs = run_study(surrogate, mach=(grid.mach[0], grid.mach[-1]),
                     dynamic_pressures=[grid.dynamic_pressure],
                     fuel_fraction_start=grid.fuel_fraction_start, nodes=grid.nodes,
                     accelerations=grid.constant_accelerations)
    seconds["optimisation"] = time.perf_counter() - start

    start = time.perf_counter()
    _say(progress, f"3/4 time-domain check: the direct optimum on {grid.simulation_nodes} "
                   f"nodes flown with {2 * grid.simulation_nodes - 1} trims")
    simulation, message = _simulate(vehicle, surrogate, grid, force_settings, progress,
                                    trim_function)
    seconds["simulation"] = time.perf_counter() - start

    start = time.perf_counter()
    _say(progress, f"4/4 report: {out / 'report' / 'index.html'}")
    (out / "vehicle.toml").write_text(_vehicle_text(vehicle), encoding="utf-8")
    fit = surrogate.cross_validation()
    page = write_report(
        out / "report", vehicle, ds, runs,
        provenance={"study folder": str(out.resolve()),
                    "surrogate leave-one-out RMS of fuel flow [kg/s]":
                        f"{fit['fuel_mass_flow'].rms:.4g}" if "fuel_mass_flow" in fit else "-"},
        settings={"engine mode": "scram only (paper §IV.B)", "surrogate degree in a": 2,
                  "starting fuel fraction": grid.fuel_fraction_start},
        simulation=simulation, simulation_message=message)
    seconds["report"] = time.perf_counter() - start

    counts = summarize(ds)
    result = {
        "study": str(out), "report": str(page), "map": str(out / "map.nc"),
        "vehicle": vehicle.name, "dynamic_pressure_Pa": grid.dynamic_pressure,
        "mach": [grid.mach[0], grid.mach[-1]], "fuel_fraction_start": grid.fuel_fraction_start,
        "trims": counts.total, "trimmed": counts.trimmed,
        **_summary(runs, simulation, message, seconds),
    }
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
