"""The ``hyperascent modes`` subcommand: where the engine runs scram, ram, or unstarts.

Command-line glue only: for each flight Mach number it runs
:func:`hyperascent.propulsion.modes.mode_boundaries_at_flight` (the vehicle's
inlet at the dynamic pressure, then bisections on the engine model's mode) and
prints the scram limit and the unstart limit in ER, optionally with the figure
of :func:`hyperascent.report.engine_figures.plot_mode_regions`.
:func:`add_modes_parser` registers it on the main parser's subparsers.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from hyperascent.errors import HyperAscentError

__all__ = ["add_modes_parser"]


class ModesCommandError(HyperAscentError):
    """A ``hyperascent modes`` request that cannot be carried out; the message says why."""


def _checked(args):
    """Check the numeric options before any solve; name the option of a bad one."""
    from hyperascent.maps.grid import parse_axis

    mach = parse_axis("--mach", args.mach)
    if mach.min() <= 1.0 or bool(np.any(np.diff(mach) <= 0.0)):
        raise ModesCommandError(f"--mach {args.mach}: increasing flight Mach numbers > 1")
    q = args.q_kpa
    if not (math.isfinite(q) and 0.0 < q <= 1000.0):
        raise ModesCommandError(f"--q-kpa {q:g}: a dynamic pressure in (0, 1000] kPa")
    if not (math.isfinite(args.alpha_deg) and -4.0 <= args.alpha_deg <= 10.0):
        raise ModesCommandError(f"--alpha-deg {args.alpha_deg:g}: an angle of attack in "
                                "[-4, 10] deg")
    if not (math.isfinite(args.er_max) and 0.1 < args.er_max <= 10.0):
        raise ModesCommandError(f"--er-max {args.er_max:g}: the largest ER searched, in "
                                "(0.1, 10]")
    if not (math.isfinite(args.tolerance) and 0.0 < args.tolerance <= 0.5):
        raise ModesCommandError(f"--tolerance {args.tolerance:g}: a bracket width in ER, "
                                "in (0, 0.5]")
    return [float(m) for m in mach]


def _number(value: float):
    return None if math.isnan(value) else float(value)


def _row(b) -> dict:
    return {"mach": b.flight_mach, "scram_limit": _number(b.scram_limit),
            "unstart_limit": _number(b.unstart_limit),
            "station_2": {"mach": b.station_2.mach, "temperature_K": b.station_2.temperature,
                          "pressure_Pa": b.station_2.pressure},
            "air_mass_flow_kg_s": b.air_mass_flow, "solves": len(b.samples),
            "seconds": b.seconds,
            "samples": [{"equivalence_ratio": er, "mode": mode, "reason": reason,
                         "search": search}
                        for (er, mode, reason), search in zip(b.samples, b.sample_searches,
                                                              strict=True)]}


def _command_modes(args: argparse.Namespace) -> None:
    from hyperascent.chemistry.store import default_table
    from hyperascent.propulsion.modes import mode_boundaries_at_flight
    from hyperascent.vehicle import load_vehicle

    machs = _checked(args)
    vehicle = load_vehicle(args.vehicle, field="--vehicle")
    figure = Path(args.figure) if args.figure else None
    if figure is not None and not figure.parent.is_dir():
        raise ModesCommandError(f"--figure {figure}: no such folder {figure.parent}")
    if figure is not None and len(machs) < 2:  # refused before any solve
        raise ModesCommandError(f"--figure {figure}: needs two or more --mach values")
    table = default_table()
    results = []
    for mach in machs:
        b = mode_boundaries_at_flight(
            vehicle.flowpath, mach, args.q_kpa * 1e3, alpha=math.radians(args.alpha_deg),
            equivalence_ratio_range=(0.05, args.er_max), tolerance=args.tolerance,
            ram=not args.scram_only, table=table)
        results.append(b)
        if math.isnan(b.scram_limit):
            scram = "scram chokes at every ER"
        elif b.scram_limit >= args.er_max:
            scram = f"scram up to ER {args.er_max:g} (no choking)"
        else:
            scram = f"scram up to ER {b.scram_limit:.3g}"
        if args.scram_only or b.scram_limit >= args.er_max:
            unstart = "unstart not searched"
        elif math.isnan(b.unstart_limit):
            unstart = f"no unstart up to ER {args.er_max:g}"
        else:
            unstart = f"unstart from ER {b.unstart_limit:.3g}"
        print(f"Mach {mach:6.3f}: {scram}; {unstart} ({len(b.samples)} solves, "
              f"{b.seconds:.1f} s)", file=sys.stderr, flush=True)
    if figure is not None:
        from hyperascent.report.engine_figures import plot_mode_regions

        fig = plot_mode_regions(results)
        try:
            fig.savefig(figure, dpi=110)
        except OSError as error:
            raise ModesCommandError(f"--figure {figure}: cannot write: "
                                    f"{error.strerror or error}") from None
    rows = [_row(b) for b in results]
    if args.json:
        print(json.dumps({"vehicle": vehicle.name, "dynamic_pressure_pa": args.q_kpa * 1e3,
                          "alpha_deg": args.alpha_deg, "scram_only": bool(args.scram_only),
                          "tolerance": args.tolerance,
                          "figure": None if figure is None else str(figure),
                          "results": rows}, indent=2))
        return
    print(f"{vehicle.name} engine modes behind its inlet, q = {args.q_kpa:g} kPa, "
          f"alpha = {args.alpha_deg:g} deg (ER within {args.tolerance:g})")
    print("  Mach   scram up to ER   unstart from ER")
    for row in rows:
        scram = "-" if row["scram_limit"] is None else f"{row['scram_limit']:.3g}"
        unstart = "-" if row["unstart_limit"] is None else f"{row['unstart_limit']:.3g}"
        print(f"  {row['mach']:5.2f}   {scram:>13}   {unstart:>15}")
    if figure is not None:
        print(f"figure: {figure}")


def add_modes_parser(subparsers, parser_class=None) -> argparse.ArgumentParser:
    """Add the ``modes`` subcommand to the main parser's subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.
    parser_class : type, optional
        Accepted for the uniform ``add_*_parser`` signature (``modes`` has no
        nested subcommands).

    Returns
    -------
    argparse.ArgumentParser
        The ``modes`` parser; its ``handler`` default runs the command, raising
        :class:`~hyperascent.errors.HyperAscentError` on bad input.
    """
    parser = subparsers.add_parser(
        "modes",
        help="scram limit (thermal choking) and unstart limit in ER over flight Mach",
        description=(
            "For each flight Mach number, solve the vehicle's inlet at the dynamic pressure "
            "and bisect on the engine model's mode: the largest ER with a scram solution "
            "(thermal choking above) and the smallest ER that unstarts (between them: ram "
            "mode, or no steady solution, 'none'; each solve is in the JSON samples). "
            "Scram solves take about 1 s, ram solves 3-35 s. --mach: START:STOP:NUM, a "
            "number, or a comma list."
        ),
    )
    parser.add_argument("--vehicle", default="max1a",
                        help="preset name (max1a, max1b) or .toml vehicle file (default max1a)")
    parser.add_argument("--mach", default="5:8:7", metavar="AXIS",
                        help="flight Mach numbers (default 5:8:7)")
    parser.add_argument("--q-kpa", type=float, default=100.0,
                        help="flight dynamic pressure [kPa] (default 100)")
    parser.add_argument("--alpha-deg", type=float, default=0.0,
                        help="angle of attack [deg] (default 0)")
    parser.add_argument("--er-max", type=float, default=3.0,
                        help="largest equivalence ratio searched (default 3)")
    parser.add_argument("--tolerance", type=float, default=0.05,
                        help="bracket width in ER at which the bisections stop (default 0.05)")
    parser.add_argument("--scram-only", action="store_true",
                        help="find the scram limit only (no ram-mode shooting: fast)")
    parser.add_argument("--figure", metavar="FILE",
                        help="also write the scram/ram/unstart figure (PNG) here")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(handler=_command_modes)
    return parser
