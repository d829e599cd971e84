"""The ``hyperascent demo`` subcommand: the README's main job.

Command-line glue only. By default the minimum-fuel ascent study end to end
on a coarse grid (:func:`hyperascent.study.run_ascent_study`: map, surrogate,
optimisers and baselines, time-domain check, report) into a study folder;
with ``--point`` the single-condition summary of every stage
(:func:`hyperascent.demo.study_demo`: shocks, external forces, engine and
vehicle rates).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math

import numpy as np

from hyperascent.errors import HyperAscentError, InputError

__all__ = ["DemoCommandError", "add_demo_parser"]

#: Default study folder of ``hyperascent demo``.
DEFAULT_OUT = "hyperascent-demo"
#: Options of the single-point summary only, with their defaults.
POINT_OPTIONS = {"--mach": 8.0, "--alpha-deg": 0.0, "--er": 0.5}


class DemoCommandError(HyperAscentError):
    """A demo request that cannot be carried out; the message says why."""


def _json_default(value):
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot serialise {type(value).__name__}")


def _check(args) -> None:
    """Reject out-of-range numbers and point options given to the study, before any work."""
    if not args.point and not (math.isfinite(args.q_kpa) and args.q_kpa > 0.0):
        raise DemoCommandError(f"--q-kpa {args.q_kpa:g}: a dynamic pressure > 0 kPa")
    if args.workers is not None and args.workers < 1:
        raise DemoCommandError(f"--workers {args.workers}: at least 1 process")
    if not args.point:
        given = [o for o in POINT_OPTIONS if getattr(args, o[2:].replace("-", "_")) is not None]
        if given:
            raise DemoCommandError(f"{given[0]} applies to the single-point summary: add "
                                   f"--point (the study runs over its own grid)")


def _point(args, vehicle_name: str) -> None:
    from hyperascent.demo import format_study_demo, study_demo

    values = {o: getattr(args, o[2:].replace("-", "_")) for o in POINT_OPTIONS}
    values = {o: d if values[o] is None else values[o] for o, d in POINT_OPTIONS.items()}
    try:
        result = study_demo(mach=values["--mach"], dynamic_pressure=args.q_kpa * 1e3,
                            alpha=np.radians(values["--alpha-deg"]), vehicle=vehicle_name,
                            equivalence_ratio=values["--er"])
    except InputError as error:
        if not error.name.startswith("deflection"):
            raise
        # the first ramp turns the flow by its angle plus alpha: out of range, alpha is to blame
        raise DemoCommandError(f"--alpha-deg {values['--alpha-deg']:g}: the flow turn at the "
                               f"first ramp is out of range: {error}") from None
    if args.json:
        print(json.dumps(result, indent=2, default=_json_default))
    else:
        print(format_study_demo(result))


def _format(result: dict) -> str:
    lines = [f"{result['vehicle']}, Mach {result['mach'][0]:g} to {result['mach'][1]:g} at "
             f"q = {result['dynamic_pressure_Pa'] / 1e3:g} kPa, tanks "
             f"{100 * result['fuel_fraction_start']:g} % full at the start",
             f"map: {result['trimmed']} of {result['trims']} points trimmed",
             "fuel used by each schedule:"]
    for run in result["methods"]:
        fuel = run["fuel_used_kg"]
        shown = (f"{fuel:9.1f} kg in {run['time_s']:6.1f} s" if fuel is not None
                 else f"not flown: {run['error']}")  # None: the study's results hold no NaN
        lines.append(f"  {run['label']:<28} {shown}")
    check = result["simulation"]
    if check:
        lines.append(f"time-domain check (direct optimum, {check['trims']} trims, "
                     f"{check['converged']} converged): {check['fuel_used_kg']:.1f} kg flown "
                     f"vs {check['predicted_fuel_used_kg']:.1f} kg predicted"
                     + (f" ({check['predicted_with_turns_kg']:.1f} kg with its turns' lift)"
                        if check.get("predicted_with_turns_kg") is not None else ""))
    elif result["simulation_message"]:
        lines.append(result["simulation_message"])
    seconds = result["seconds"]
    lines.append("wall time: " + ", ".join(f"{k} {v:.0f} s" for k, v in seconds.items()))
    lines.append(f"report: {result['report']}")
    return "\n".join(lines)


def _command_demo(args: argparse.Namespace) -> None:
    from hyperascent.vehicle import load_vehicle

    _check(args)
    vehicle = load_vehicle(args.vehicle, field="--vehicle")  # a bad --vehicle is named
    if args.point:
        _point(args, args.vehicle)
        return
    from hyperascent.study import DEMO_GRID, run_ascent_study

    grid = dataclasses.replace(DEMO_GRID, dynamic_pressure=args.q_kpa * 1e3)
    result = run_ascent_study(args.out, vehicle, grid, workers=args.workers,
                              progress=not args.json)
    if args.json:
        print(json.dumps(result, indent=2, default=_json_default))
    else:
        print(_format(result))


def add_demo_parser(subparsers, parser_class=None) -> argparse.ArgumentParser:
    """Register ``hyperascent demo`` on an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``ArgumentParser.add_subparsers``.
    parser_class : type, optional
        Accepted for the uniform ``add_*_parser`` signature (no nested subcommands).

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    parser = subparsers.add_parser(
        "demo",
        help="the main job: the minimum-fuel ascent study end to end on a coarse grid",
        description=(
            "Run the minimum-fuel ascent study end to end on a coarse grid: trim the vehicle "
            "over a constant-q map (scram mode, resumable store), fit the surrogate, run the "
            "optimisers and baselines, fly the optimum in time with the full model, and "
            "write a study folder with a self-contained report (OUT/report/index.html). "
            "With --point: the single-condition summary of every stage instead."),
    )
    parser.add_argument("--out", default=DEFAULT_OUT,
                        help=f"study folder (default {DEFAULT_OUT}); a rerun resumes it")
    parser.add_argument("--workers", type=int, default=None,
                        help="processes for the map (default: one per core)")
    parser.add_argument("--q-kpa", type=float, default=100.0,
                        help="dynamic pressure [kPa] (default 100)")
    parser.add_argument("--vehicle", default="max1a",
                        help="preset name or vehicle file (default max1a)")
    parser.add_argument("--point", action="store_true",
                        help="the single-condition summary (shocks, forces, engine, rates)")
    parser.add_argument("--mach", type=float, default=None,
                        help="with --point: flight Mach number [-] (default 8)")
    parser.add_argument("--alpha-deg", type=float, default=None,
                        help="with --point: angle of attack [deg] (default 0)")
    parser.add_argument("--er", type=float, default=None,
                        help="with --point: equivalence ratio of the engine solve [-] "
                             "(default 0.5)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(handler=_command_demo)
    return parser
