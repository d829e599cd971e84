"""The ``hyperascent map`` subcommand: build an operating map into a store and a NetCDF file.

Command-line glue only (parses, calls :func:`hyperascent.maps.build_map`,
prints). :func:`add_map_parser` registers the subcommand on the main
parser's subparsers (``hyperascent.cli.build_parser`` calls it). It does not
import :mod:`hyperascent.cli`, so it can sit in its own layer just below it.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from hyperascent.errors import HyperAscentError

__all__ = ["SCHEDULER_VARIABLE", "add_map_parser"]

#: Environment variable naming a Dask scheduler when ``--scheduler`` is not given.
SCHEDULER_VARIABLE = "HYPERASCENT_SCHEDULER"


class MapCommandError(HyperAscentError):
    """A ``hyperascent map`` request that cannot be carried out; the message says why."""


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def _dest(option: str) -> str:
    """Return the argparse destination of an option (``--q-kpa`` -> ``q_kpa``)."""
    return option.lstrip("-").replace("-", "_")


def _seed(path: str, store: Path, vehicle) -> int:
    """Copy the finished points of the map file ``path`` into ``store``; return how many."""
    from hyperascent.maps import MapFileError
    from hyperascent.maps.seeding import seed_store_file

    try:
        return seed_store_file(store, vehicle, path)
    except (OSError, MapFileError) as error:
        raise MapCommandError(f"--seed-from {path}: {error}") from None


def _check_refinement(args: argparse.Namespace) -> None:
    """Refuse a bad ``--refine-envelope`` before the vehicle loads, naming the option."""
    from hyperascent.errors import InputError
    from hyperascent.maps.grid import refine_axis

    try:
        refine_axis([0.0, 1.0], args.refine_envelope)
    except InputError as error:
        raise MapCommandError(f"--refine-envelope {args.refine_envelope}: {error}") from None
    if args.refine_envelope and not args.stop_at_limit:
        raise MapCommandError(f"--refine-envelope {args.refine_envelope} needs --stop-at-limit "
                              "(it bisects between each line's last trim and its limit)")


def _command_map(args: argparse.Namespace) -> None:
    from hyperascent.errors import InputError
    from hyperascent.maps import build_map, parse_axis, save_map, summarize
    from hyperascent.maps.grid import DIMS, MapGrid

    options = {"dynamic_pressure": ("--q-kpa", 1e3), "fuel_fraction": ("--fuel", 1.0),
               "mach": ("--mach", 1.0), "acceleration": ("--accel", 1.0)}
    axes = {name: parse_axis(option, getattr(args, _dest(option)), scale=scale)
            for name, (option, scale) in options.items()}
    try:  # check the grid before loading the vehicle; name the option of a bad axis
        MapGrid.from_axes(**axes)
    except InputError as error:
        if error.name not in options:
            raise
        option = options[error.name][0]
        raise MapCommandError(f"{option} {getattr(args, _dest(option))}: {error}") from None
    _check_refinement(args)
    from hyperascent.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle, field="--vehicle")
    out = Path(args.out)
    store = Path(args.store) if args.store else out.with_suffix(".sqlite")
    scheduler = args.scheduler or os.environ.get(SCHEDULER_VARIABLE) or None
    executor = scheduler if scheduler else None
    seeded = _seed(args.seed_from, store, vehicle) if args.seed_from else 0
    if seeded and not args.json:
        print(f"seeded {store} with {seeded} finished points of {args.seed_from}")
    try:
        from hyperascent.flight.forces import ForceSettings

        ds = build_map(vehicle, **axes, store=store, executor=executor, workers=args.workers,
                       progress=not args.json, line=args.line,
                       warm_start=not args.no_warm_start, stop_at_limit=args.stop_at_limit,
                       refine_envelope=args.refine_envelope,
                       trim_options={"force_settings": ForceSettings(engine_mode=args.engine_mode)})
    except KeyboardInterrupt:
        raise MapCommandError(f"interrupted: the finished points are in {store}; "
                              "run the same command again to resume") from None
    try:
        if out.parent != Path(""):
            out.parent.mkdir(parents=True, exist_ok=True)
        save_map(ds, out)
    except OSError as error:
        raise MapCommandError(f"cannot write {out}: {error.strerror or error}") from None
    figures = []
    if args.figures:
        from hyperascent.report.map_figures import save_map_figures

        try:
            figures = [str(p) for p in save_map_figures(ds, args.figures)]
        except OSError as error:
            raise MapCommandError(f"cannot write figures to {args.figures}: "
                                  f"{error.strerror or error}") from None
    summary = summarize(ds)
    if args.json:
        payload = {
            "vehicle": vehicle.name, "vehicle_file_hash": vehicle.file_hash,
            "out": str(out), "store": str(store), "scheduler": scheduler,
            "seed_from": args.seed_from, "seeded": seeded,
            "refine_envelope": args.refine_envelope,
            "grid": {name: [float(v) for v in axes[name]] for name in DIMS},
            "figures": figures, "summary": summary.as_dict(),
        }
        print(json.dumps(payload, indent=2))
        return
    print(f"wrote {out} ({summary.total} points; store {store})")
    for path in figures:
        print(path)


def add_map_parser(subparsers, parser_class=None) -> argparse.ArgumentParser:
    """Add the ``map`` subcommand to the main parser's subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.
    parser_class : type, optional
        The CLI's parser class, for nested subcommands. ``map`` has none: the
        subparsers action already makes its parser of the main parser's class
        (one-line errors). Accepted for the uniform ``add_*_parser`` signature.

    Returns
    -------
    argparse.ArgumentParser
        The ``map`` parser; its ``handler`` default runs the command, raising
        :class:`~hyperascent.errors.HyperAscentError` on bad input.
    """
    parser = subparsers.add_parser(
        "map",
        help="trim the vehicle over a (q, fuel, Mach, acceleration) grid: resumable, parallel",
        description=(
            "Build an operating map: trim the vehicle at every grid point, in parallel "
            "(local processes, or a Dask cluster with --scheduler), committing each point "
            "to an SQLite store as it finishes (rerun the same command to resume), and "
            "write the map to NetCDF. Axes: START:STOP:NUM, a number, or a comma list."
        ),
    )
    parser.add_argument("--vehicle", default="max1a",
                        help="preset name (max1a, max1b) or .toml vehicle file (default max1a)")
    parser.add_argument("--q-kpa", default="100", metavar="AXIS",
                        help="dynamic pressure(s) [kPa] (default 100)")
    parser.add_argument("--mach", default="7:13:13", metavar="AXIS",
                        help="Mach numbers [-] (default 7:13:13)")
    parser.add_argument("--accel", default="0:6:7", metavar="AXIS",
                        help="accelerations dV/dt [m/s^2] (default 0:6:7)")
    parser.add_argument("--fuel", default="0:1:11", metavar="AXIS",
                        help="fuel fractions, 0 empty to 1 full (default 0:1:11)")
    parser.add_argument("--store", metavar="FILE",
                        help="SQLite store of finished trims (default: --out with .sqlite)")
    parser.add_argument("--out", default="map.nc", metavar="FILE",
                        help="NetCDF output file (default map.nc)")
    parser.add_argument("--figures", metavar="DIR",
                        help="also write the q-corridor (Fig. 7) and trim-contour (Fig. 8) "
                        "figures here")
    parser.add_argument("--seed-from", metavar="MAP",
                        help="first copy the finished points of this earlier map file (same "
                        "vehicle and version) into the store, so that a grid extending it "
                        "trims only the new points")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="Dask scheduler, e.g. tcp://HOST:8786 (default "
                        f"${SCHEDULER_VARIABLE}; needs the 'cluster' extra); "
                        "without it, local processes")
    parser.add_argument("--workers", type=_positive_int,
                        help="local worker processes (default: the number of CPUs)")
    parser.add_argument("--line", default="acceleration",
                        choices=("acceleration", "mach", "fuel_fraction", "dynamic_pressure"),
                        help="axis of the warm-started lines, one task each (default acceleration)")
    parser.add_argument("--engine-mode", choices=("auto", "scram"), default="auto",
                        help="auto: scram, else ram or unstart; scram: supersonic combustion "
                             "only, as in the paper's Mach 7-13 map (default auto)")
    parser.add_argument("--stop-at-limit", action="store_true",
                        help="along each acceleration line, record the accelerations past a "
                             "physical limit (control, ER, thrust, engine) as infeasible "
                             "without trimming them")
    parser.add_argument("--refine-envelope", type=int, default=0, metavar="LEVELS",
                        help="with --stop-at-limit: resolve each line's envelope to "
                             "(acceleration step)/2^LEVELS by bisection between its last "
                             "trimmed acceleration and its limit, LEVELS trims per line; the "
                             "points inside the envelope are recorded interior, not trimmed "
                             "(default 0; at most 4)")
    parser.add_argument("--no-warm-start", action="store_true",
                        help="start every trim from the default guess")
    parser.add_argument("--json", action="store_true", help="print JSON (no progress bar)")
    parser.set_defaults(handler=_command_map)
    return parser
