"""The ``hyperascent report`` subcommand: a study folder's operating map to one HTML page.

Command-line glue only: reads ``STUDY/map.nc`` (from ``hyperascent map --out``)
and the vehicle (``--vehicle``, else ``STUDY/vehicle.toml``, else the map's
``vehicle_name`` if it is a preset), fits
:class:`hyperascent.trajectory.surrogate.Surrogate`, runs every optimiser and
baseline at each dynamic pressure of the map
(:func:`hyperascent.report.html.run_study`) and writes
``STUDY/report/index.html`` (:func:`hyperascent.report.html.write_report`).
:func:`add_report_parser` registers it on the main parser's subparsers.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from hyperascent.errors import HyperAscentError

__all__ = ["MAP_FILE", "VEHICLE_FILE", "add_report_parser"]

#: The operating map of a study folder.
MAP_FILE = "map.nc"
#: The optional vehicle file of a study folder.
VEHICLE_FILE = "vehicle.toml"


class ReportCommandError(HyperAscentError):
    """A ``hyperascent report`` request that cannot be carried out; the message says why."""


def _mach_range(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        start, end = (float(p) for p in text.split(":"))
    except ValueError:
        raise ReportCommandError(f"--mach {text}: START:END, two Mach numbers") from None
    if not (math.isfinite(start) and math.isfinite(end) and 1.0 < start < end):
        raise ReportCommandError(f"--mach {text}: 1 < START < END (an ascent)")
    return start, end


def _checked(args) -> tuple[float, float] | None:
    """Check the numeric options before any file is read; name the option of a bad one."""
    if args.fuel is not None and not (math.isfinite(args.fuel) and 0.0 < args.fuel <= 1.0):
        raise ReportCommandError(f"--fuel {args.fuel:g}: a fuel fraction in (0, 1] "
                                 "(fuel on board at the start)")
    if args.nodes < 2:
        raise ReportCommandError(f"--nodes {args.nodes}: at least 2 nodes")
    return _mach_range(args.mach)


def _study_vehicle(study: Path, ds):
    """Return the vehicle without ``--vehicle``: STUDY/vehicle.toml, else the map's preset."""
    from hyperascent.vehicle import PRESETS, Vehicle

    if (study / VEHICLE_FILE).is_file():
        return Vehicle.from_file(study / VEHICLE_FILE)
    name = str(ds.attrs.get("vehicle_name", ""))
    preset = name.lower().replace("-", "")
    return Vehicle.from_preset(preset) if preset in PRESETS else None


def _study_map(study: Path):
    from hyperascent.maps import load_map

    if not study.is_dir():
        raise ReportCommandError(f"STUDY {study}: no such folder (a folder holding "
                                 f"{MAP_FILE} from hyperascent map --out)")
    path = study / MAP_FILE
    if not path.is_file():
        raise ReportCommandError(f"STUDY {study}: no {MAP_FILE} in it (write one with "
                                 f"hyperascent map --out {path})")
    return load_map(path)


def _row(run) -> dict:
    t = run.trajectory
    return {"method": run.label, "dynamic_pressure_pa": run.dynamic_pressure,
            "fuel_used_kg": None if t is None else float(t.fuel_used),
            "time_s": None if t is None else float(t.total_time),
            "converged": False if t is None else bool(t.converged),
            "message": run.error if t is None else t.message}


def _free_row(trajectory, message: str) -> dict:
    if trajectory is None:
        return {"computed": False, "message": message}
    return {"computed": True, "fuel_used_kg": float(trajectory.fuel_used),
            "time_s": float(trajectory.total_time), "converged": bool(trajectory.converged),
            "dynamic_pressure_kpa": [float(q) / 1e3 for q in trajectory.dynamic_pressure],
            "message": trajectory.message}


def _command_report(args: argparse.Namespace) -> None:
    from hyperascent.report.html import run_fixed_ends, run_free_altitude, run_study, write_report
    from hyperascent.trajectory.surrogate import Surrogate
    from hyperascent.vehicle import load_vehicle

    mach = _checked(args)
    vehicle = None if args.vehicle is None else load_vehicle(args.vehicle, field="--vehicle")
    study = Path(args.study)
    ds = _study_map(study)
    if vehicle is None:
        vehicle = _study_vehicle(study, ds)
    out = Path(args.out) if args.out else study / "report"
    try:  # a folder that cannot be written is refused before the optimisers run
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ReportCommandError(f"--out {out}: cannot write: "
                                 f"{error.strerror or error}") from None
    surrogate = Surrogate.from_map(ds, scram_only=args.scram_only)
    fuel = float(ds["fuel_fraction"].max()) if args.fuel is None else args.fuel
    runs = run_study(surrogate, mach=mach, dynamic_pressures=ds["dynamic_pressure"].values,
                     fuel_fraction_start=fuel, nodes=args.nodes)
    free, free_runs, free_message = run_free_altitude(
        surrogate, mach=mach or tuple(surrogate.mach_range), fuel_fraction_start=fuel,
        nodes=args.nodes)
    fixed, fixed_message = (None, "") if free is None else run_fixed_ends(
        surrogate, mach=mach or tuple(surrogate.mach_range), fuel_fraction_start=fuel,
        nodes=args.nodes)
    settings = {"surrogate": f"polynomial of degree {surrogate.degree} in acceleration, "
                "cubic splines in Mach number and fuel fraction, linear in q",
                "scram only": "yes" if surrogate.scram_only else "no",
                "fuel at the start": f"{fuel:g}",
                "fuel capacity [kg]": f"{surrogate.fuel_capacity:g}"}
    provenance = {"study folder": str(study.resolve()), "map file": str(study / MAP_FILE)}
    try:
        page = write_report(out, vehicle=vehicle, map_dataset=ds, trajectories=runs,
                            provenance=provenance, settings=settings, free_altitude=free,
                            free_altitude_runs=free_runs, free_altitude_message=free_message,
                            free_altitude_fixed_ends=fixed,
                            free_altitude_fixed_ends_message=fixed_message, surrogate=surrogate)
    except OSError as error:
        raise ReportCommandError(f"--out {out}: cannot write: "
                                 f"{error.strerror or error}") from None
    rows = [_row(r) for r in runs]
    if args.json:
        print(json.dumps({"study": str(study), "map": str(study / MAP_FILE),
                          "report": str(page),
                          "vehicle": None if vehicle is None else vehicle.name,
                          "results": rows, "free_altitude": _free_row(free, free_message),
                          "free_altitude_fixed_ends": _free_row(fixed, fixed_message)},
                         indent=2))
        return
    print(f"{'q [kPa]':>8s}  {'trajectory':32s} {'fuel [kg]':>10s} {'time [s]':>9s}")
    for row in rows:
        fuel = "not computed" if row["fuel_used_kg"] is None else f"{row['fuel_used_kg']:.1f}"
        time = "" if row["time_s"] is None else f"{row['time_s']:.1f}"
        print(f"{row['dynamic_pressure_pa'] / 1e3:8g}  {row['method']:32s} {fuel:>10s} "
              f"{time:>9s}")
    if free is not None:
        q = free.dynamic_pressure
        print(f"{'free':>8s}  {'free altitude (direct)':32s} {free.fuel_used:10.1f} "
              f"{free.total_time:9.1f}  q {min(q) / 1e3:.1f}-{max(q) / 1e3:.1f} kPa")
    if fixed is not None:
        q = fixed.dynamic_pressure
        print(f"{'free':>8s}  {'free altitude, ends fixed':32s} {fixed.fuel_used:10.1f} "
              f"{fixed.total_time:9.1f}  q {min(q) / 1e3:.1f}-{max(q) / 1e3:.1f} kPa, "
              f"{q[0] / 1e3:g} kPa at both ends")
    print(f"wrote {page}")


def add_report_parser(subparsers, parser_class=None) -> argparse.ArgumentParser:
    """Add the ``report`` subcommand to the main parser's subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.
    parser_class : type, optional
        Accepted for the uniform ``add_*_parser`` signature (no nested subcommands).

    Returns
    -------
    argparse.ArgumentParser
        The ``report`` parser; its ``handler`` default runs the command.
    """
    parser = subparsers.add_parser(
        "report",
        help="the study report: one HTML page from a study folder's map.nc",
        description=(
            "Fit the operating map of a study folder (STUDY/map.nc from hyperascent map "
            "--out), run the direct, sequential and dynamic-programming optimisers and the "
            "maximum- and constant-acceleration baselines at each dynamic pressure of the map, "
            "and write one self-contained HTML page (STUDY/report/index.html): the vehicle, "
            "the map, the trajectories, the paper's Table 2 beside ours, the provenance and "
            "the validation summary."
        ),
    )
    parser.add_argument("study", metavar="STUDY",
                        help="folder holding map.nc (and optionally vehicle.toml)")
    parser.add_argument("--out", metavar="DIR",
                        help="write index.html into this folder (default STUDY/report)")
    parser.add_argument("--vehicle",
                        help="preset name or vehicle file (default STUDY/vehicle.toml, else "
                        "the map's vehicle if it is a preset)")
    parser.add_argument("--mach", metavar="START:END",
                        help="Mach numbers of the ascents (default: the map's range)")
    parser.add_argument("--fuel", type=float, default=None,
                        help="fuel fraction at the start, in (0, 1] (default: the map's "
                             "largest, 1 for a map up to full tanks)")
    parser.add_argument("--nodes", type=int, default=31,
                        help="nodes of each schedule, >= 2 (default 31)")
    parser.add_argument("--scram-only", action="store_true",
                        help="treat ram-mode points of the map as infeasible")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(handler=_command_report)
    return parser
