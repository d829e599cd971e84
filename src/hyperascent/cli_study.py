"""The ``hyperascent study`` subcommand: one of the paper's studies end to end, by name.

Command-line glue only: picks a study of :data:`hyperascent.studies.PAPER_STUDIES`,
applies the grid options, runs :func:`hyperascent.studies.run_paper_study` into a
study folder (map into a resumable store, surrogate, optimisers and baselines at
every dynamic pressure, free altitude, the time-domain check, the report) and
prints our fuel beside the paper's. :func:`add_study_parser` registers it.
"""

from __future__ import annotations

import argparse
import json
import math
import os

from hyperascent.errors import HyperAscentError

__all__ = ["add_study_parser"]


class StudyCommandError(HyperAscentError):
    """A ``hyperascent study`` request that cannot be carried out; the message says why."""


#: Grid options: option -> (StudyGrid field, scale to SI).
AXES = {"--q-kpa": ("dynamic_pressure", 1e3), "--mach": ("mach", 1.0),
        "--accel": ("acceleration", 1.0), "--fuel": ("fuel_fraction", 1.0)}


def _study(args):
    """Return the study with the command line's grid changes; errors name the option."""
    from hyperascent.errors import InputError
    from hyperascent.maps import MapGrid, parse_axis
    from hyperascent.maps.grid import MAX_ENVELOPE_LEVELS
    from hyperascent.studies import PAPER_STUDIES

    study = PAPER_STUDIES[args.name]
    changes = {}
    for option, (name, scale) in AXES.items():
        text = getattr(args, option[2:].replace("-", "_"))
        if text is not None:
            changes[name] = tuple(float(v) for v in parse_axis(option, text, scale=scale))
    grid = study.grid
    axes = {"mach": changes.get("mach", grid.mach),
            "acceleration": changes.get("acceleration", grid.acceleration),
            "fuel_fraction": changes.get("fuel_fraction", grid.fuel_fraction),
            "dynamic_pressure": changes.get("dynamic_pressure", grid.dynamic_pressures)}
    try:
        MapGrid.from_axes(**axes)
    except InputError as error:
        option = next((o for o, (n, _) in AXES.items() if n == error.name), None)
        if option is None:
            raise
        raise StudyCommandError(f"{option} {getattr(args, option[2:].replace('-', '_'))}: "
                                f"{error}") from None
    if args.tanks is not None:
        if not (math.isfinite(args.tanks) and 0.0 < args.tanks <= 1.0):
            raise StudyCommandError(f"--tanks {args.tanks:g}: a fuel fraction in (0, 1] "
                                    "(fuel on board at the start)")
        changes["fuel_fraction_start"] = args.tanks
    if args.refine_envelope is not None:
        if not 0 <= args.refine_envelope <= MAX_ENVELOPE_LEVELS:
            raise StudyCommandError(f"--refine-envelope {args.refine_envelope}: 0 to "
                                    f"{MAX_ENVELOPE_LEVELS} bisection levels")
        if not study.grid.stop_at_limit:
            raise StudyCommandError(f"--refine-envelope {args.refine_envelope}: the study "
                                    f"{args.name} does not stop its lines at a limit")
        changes["refine_envelope"] = args.refine_envelope
    if args.lift_polar:
        changes["lift_polar"] = True
    if args.solver is not None:
        changes["solver"] = args.solver
    for option, name, low in (("--nodes", "nodes", 2), ("--simulation-nodes",
                                                        "simulation_nodes", 0)):
        value = getattr(args, name)
        if value is not None:
            if value < low or (name == "simulation_nodes" and value == 1):
                allowed = "at least 2" if low == 2 else "0 (no check) or at least 2"
                raise StudyCommandError(f"{option} {value}: {allowed}")
            changes[name] = value
    study = study.with_grid(**changes) if changes else study
    try:
        study.grid.check()
    except InputError as error:
        if error.name == "grid.fuel_fraction_start":
            raise StudyCommandError(f"--tanks: {error} (the map's fuel fractions, --fuel)") \
                from None
        raise
    return study


def _programme_text(row: dict) -> str:
    """Return the own-turn dynamic programme's fuel and its gap to the own-turn direct optimum."""
    fuel, direct = row["dynamic_programming_fuel_used_kg"], row["fuel_used_kg"]
    if fuel is None:
        return f"not flown: {row['dynamic_programming_message']}"
    return f"{fuel:10.1f}" + (f"  ({fuel - direct:+.2g} kg against the direct optimum: the "
                              f"global check)" if direct is not None else "")


def _format(result: dict) -> str:
    pressures = ", ".join(f"{q / 1e3:g}" for q in result["dynamic_pressures_Pa"])
    lines = [f"{result['study_name']}: {result['study_title']}",
             f"ascent: Mach {result['mach'][0]:g} -> {result['mach'][1]:g} at q = {pressures} kPa"
             f" ({'scram mode' if result['engine_mode'] == 'scram' else 'scram, else ram'})"
             + ("; the fuel flow a drag polar in the lift" if result.get("lift_polar") else "")
             + (f"; solver {result['solver']}" if result.get("solver", "slsqp") != "slsqp"
                else ""),
             f"map: {result['trimmed']} of {result['trims']} points trimmed"
             + (f" ({result['seeded']} seeded from an earlier map)" if result["seeded"] else ""),
             f"{'q [kPa]':>8s} {'tanks':>6s}  {'schedule':30s} {'fuel [kg]':>10s} "
             f"{'time [s]':>9s}"]
    for run in result["methods"]:
        fuel = run["fuel_used_kg"]
        shown = (f"{fuel:10.1f} {run['time_s']:9.1f}" if fuel is not None
                 else f"not flown: {run['error']}")
        lines.append(f"{run['dynamic_pressure_Pa'] / 1e3:8g} {run['fuel_fraction_start']:6.0%}  "
                     f"{run['label']:30s} {shown}")
    for path, row in result.get("free_altitude", {}).items():
        shown = (f"{row['fuel_used_kg']:10.1f} {row['time_s']:9.1f}"
                 if row["fuel_used_kg"] is not None else row["message"])
        if row["fuel_used_kg"] is not None and "nodes_off_the_map" in row:
            turns = row["fuel_with_turns_kg"]
            shown += (f"  with its turns' lift {turns:.1f} kg" if turns is not None else
                      f"  its turns off the map at {row['nodes_off_the_map']} nodes")
            if row["mass_ratio_range"]:
                shown += " (ν {:.3f}-{:.3f})".format(*row["mass_ratio_range"])
        if row["fuel_used_kg"] is not None and row.get("converged") is False:
            shown += "  (not converged: see study.json)"
        lines.append(f"{'free':>8s} {'':6s}  {'free altitude ' + path:30s} {shown}")
    for row in result.get("own_turn", []):
        fuel, plain = row["fuel_used_kg"], row["map_turn_fuel_used_kg"]
        shown = (f"{fuel:10.1f}" + (f"  ({fuel / plain - 1:+.2%} over the map's turn)"
                                    if plain else "")
                 if fuel is not None else f"not flown: {row['message']}")
        lines.append(f"{row['dynamic_pressure_Pa'] / 1e3:8g} {row['fuel_fraction_start']:6.0%}  "
                     f"{'direct, on its own turns':30s} {shown}")
        if "dynamic_programming_fuel_used_kg" in row:
            lines.append(f"{row['dynamic_pressure_Pa'] / 1e3:8g} "
                         f"{row['fuel_fraction_start']:6.0%}  "
                         f"{'dynamic programming, own turns':30s} {_programme_text(row)}")
    best = result["best"]
    if best:
        lines.append(f"least fuel at a constant q: {best['fuel_used_kg']:.1f} kg at q = "
                     f"{best['dynamic_pressure_Pa'] / 1e3:g} kPa ({best['label']})")
    check = result["simulation"]
    if check:
        lines.append(f"time-domain check at q = {check['dynamic_pressure_Pa'] / 1e3:g} kPa "
                     f"({check['trims']} trims, {check['converged']} converged): "
                     f"{check['fuel_used_kg']:.1f} kg flown against "
                     f"{check['predicted_fuel_used_kg']:.1f} kg predicted"
                     + (f" ({check['predicted_with_turns_kg']:.1f} kg with its turns' lift)"
                        if check.get("predicted_with_turns_kg") is not None else ""))
    elif result["simulation_message"]:
        lines.append(result["simulation_message"])
    if result["paper"]:
        lines.append("beside the paper (the project's vehicle, not the paper's digits):")
        for row in result["paper"]:
            ours = ("not computed" if row["ours_kg"] is None
                    else f"{row['ours_kg']:.1f} kg ({100 * row['difference']:+.0f} %)")
            lines.append(f"  {row['what']:44s} paper {row['paper_kg']:7.1f} kg, ours {ours}")
    lines.append("wall time: " + ", ".join(f"{k} {v:.0f} s" for k, v in result["seconds"].items()))
    lines.append(f"report: {result['report']}")
    return "\n".join(lines)


def _command_study(args: argparse.Namespace) -> None:
    from hyperascent.studies import PAPER_STUDIES, run_paper_study

    if args.list or args.name is None:
        if args.json:
            print(json.dumps({name: {"title": s.title, "vehicle": s.vehicle,
                                     "points": s.grid.points}
                              for name, s in PAPER_STUDIES.items()}, indent=2))
            return
        for name, s in PAPER_STUDIES.items():
            print(f"{name:18s} {s.title} [{s.grid.points} trims]")
        return
    if args.workers is not None and args.workers < 1:
        raise StudyCommandError(f"--workers {args.workers}: at least 1 process")
    study = _study(args)
    out = args.out or f"hyperascent-study-{args.name}"
    scheduler = args.scheduler or os.environ.get("HYPERASCENT_SCHEDULER") or None
    try:
        result = run_paper_study(args.name, out, study=study, workers=args.workers,
                                 executor=scheduler, progress=not args.json,
                                 seed_from=args.seed_from)
    except KeyboardInterrupt:
        raise StudyCommandError(f"interrupted: the finished trims are in {out}/study.sqlite; "
                                "run the same command again to resume") from None
    except OSError as error:
        where = f"--out {out}" if args.seed_from is None else f"--out {out} or --seed-from " \
            f"{args.seed_from}"
        raise StudyCommandError(f"{where}: {error.strerror or error}") from None
    print(json.dumps(result, indent=2) if args.json else _format(result))


def add_study_parser(subparsers, parser_class=None) -> argparse.ArgumentParser:
    """Add the ``study`` subcommand to the main parser's subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.
    parser_class : type, optional
        Accepted for the uniform ``add_*_parser`` signature (no nested subcommands).

    Returns
    -------
    argparse.ArgumentParser
        The ``study`` parser; its ``handler`` default runs the command.
    """
    from hyperascent.studies import PAPER_STUDIES

    parser = subparsers.add_parser(
        "study",
        help="one of the paper's studies end to end (Table 2, Figs. 16-19), by name",
        description=(
            "Run one of the paper's studies end to end into a study folder: the operating "
            "map over its grid (resumable: rerun the same command), the surrogate, the "
            "direct, sequential and dynamic-programming optima and the maximum- and "
            "constant-acceleration baselines at every dynamic pressure, free altitude, the "
            "time-domain check and the report; our fuel is printed beside the paper's. "
            "The paper's grids take hours to days on two cores: --q-kpa, --mach, --accel "
            "and --fuel run a smaller one, --seed-from reuses an earlier map's trims."
        ),
    )
    parser.add_argument("name", nargs="?", choices=tuple(PAPER_STUDIES), metavar="NAME",
                        help="the study: " + ", ".join(PAPER_STUDIES) + " (--list says "
                        "what each is)")
    parser.add_argument("--list", action="store_true", help="list the studies and stop")
    parser.add_argument("--out", metavar="DIR",
                        help="study folder (default hyperascent-study-NAME)")
    parser.add_argument("--q-kpa", metavar="AXIS",
                        help="dynamic pressures [kPa] instead of the study's")
    parser.add_argument("--mach", metavar="AXIS",
                        help="map Mach numbers [-] instead of the study's (the ascent runs "
                        "from the first to the last)")
    parser.add_argument("--accel", metavar="AXIS",
                        help="map accelerations [m/s^2] instead of the study's")
    parser.add_argument("--fuel", metavar="AXIS",
                        help="map fuel fractions [-] instead of the study's")
    parser.add_argument("--tanks", type=float,
                        help="fuel on board at the start [-], in (0, 1], at every q "
                        "(default the study's)")
    parser.add_argument("--nodes", type=int, help="nodes of the schedules (default the study's)")
    parser.add_argument("--simulation-nodes", type=int,
                        help="nodes of the schedule flown in time, 0: no check (default the "
                        "study's)")
    parser.add_argument("--refine-envelope", type=int, metavar="LEVELS",
                        help="resolve each map line's envelope to (acceleration step)/2^LEVELS "
                        "by bisection, LEVELS trims per line (0-4; default 0)")
    parser.add_argument("--lift-polar", action="store_true",
                        help="optimise on the surrogate's fuel flow across fuel fractions "
                        "written as a drag polar in the lift (hyperascent.trajectory."
                        "LiftPolar), so that own turns are priced convex in the lift "
                        "(needs two or more map fuel fractions)")
    parser.add_argument("--solver", choices=("slsqp", "ipopt"),
                        help="solver of every direct optimisation (at each q, on own turns, "
                        "the free-altitude paths, the schedule flown): slsqp (default) or "
                        "ipopt (CasADi's Ipopt, exact derivatives)")
    parser.add_argument("--seed-from", metavar="MAP",
                        help="copy the finished points of an earlier map file (same vehicle "
                        "and version) into the study's store first")
    parser.add_argument("--workers", type=int,
                        help="local worker processes (default: the number of CPUs)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="Dask scheduler (default $HYPERASCENT_SCHEDULER); without it, "
                        "local processes")
    parser.add_argument("--json", action="store_true", help="print JSON (no progress)")
    parser.set_defaults(handler=_command_study)
    return parser
