"""The ``hyperascent`` command line: parses, calls the library, prints.

Every subcommand has ``--help``, prints for people by default and JSON with
``--json``, and on bad input exits non-zero with a one-line message (no
traceback).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from hyperascent.errors import HyperAscentError

__all__ = ["main"]

EXIT_BAD_INPUT = 2
#: Exit status of an unexpected error (a bug, or an input no model checks).
EXIT_INTERNAL_ERROR = 1
#: Set to 1 to see the traceback of an unexpected error instead of its one-line message.
TRACEBACK_VARIABLE = "HYPERASCENT_TRACEBACK"

#: Library quantity -> (option, factor from the option's unit to SI) for error messages.
_OPTION_OF_QUANTITY = {
    "mach": ("--mach", 1.0),
    "dynamic_pressure": ("--q-kpa", 1e3),
    "acceleration": ("--accel", 1.0),
    "fuel_fraction": ("--fuel", 1.0),
    "equivalence_ratio": ("--er", 1.0),
    "altitude": ("--altitude-km", 1e3),
}


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, without the usage block."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _naming_the_option(error: HyperAscentError, args: argparse.Namespace) -> str:
    """Return the error message, led by the option and value the user gave, if it is theirs.

    The library names its quantities in SI (``dynamic_pressure = -3000``); the
    option the user typed (``--q-kpa -3``) is put in front when the error is
    about that option's value (same quantity, same value in SI).
    """
    message = str(error)
    name = getattr(error, "name", None)
    if name not in _OPTION_OF_QUANTITY:
        return message
    option, factor = _OPTION_OF_QUANTITY[name]
    given = getattr(args, option.lstrip("-").replace("-", "_"), None)
    if option in message or not isinstance(given, float | int | list):
        return message
    try:
        value = float(getattr(error, "value", None))
    except (TypeError, ValueError):
        return message
    for item in given if isinstance(given, list) else [given]:
        if value == float(item) * factor or (math.isnan(value) and math.isnan(item)):
            return f"{option} {item:g}: {message}"
    return message


def _print_json(payload: dict) -> None:
    print(json.dumps(payload, indent=2, default=_json_default))


def _json_default(value):
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot serialise {type(value).__name__}")


def _command_atmosphere(args: argparse.Namespace) -> None:
    from hyperascent.atmosphere import us76

    state = us76(np.asarray(args.altitude_km, dtype=float) * 1e3)
    rows = {
        "altitude_m": state.altitude,
        "temperature_K": state.temperature,
        "pressure_Pa": state.pressure,
        "density_kg_m3": state.density,
        "speed_of_sound_m_s": state.speed_of_sound,
        "viscosity_Pa_s": state.viscosity,
    }
    if args.json:
        _print_json({"model": "US Standard Atmosphere 1976", **rows})
        return
    print("US Standard Atmosphere 1976 (geometric altitude)")
    print(
        f"{'h [km]':>8} {'T [K]':>9} {'p [Pa]':>12} {'rho [kg/m3]':>12} "
        f"{'a [m/s]':>9} {'mu [Pa s]':>11}"
    )
    for i in range(np.size(state.altitude)):
        print(
            f"{np.ravel(state.altitude)[i] / 1e3:8.3f} {np.ravel(state.temperature)[i]:9.3f} "
            f"{np.ravel(state.pressure)[i]:12.6g} {np.ravel(state.density)[i]:12.6g} "
            f"{np.ravel(state.speed_of_sound)[i]:9.3f} {np.ravel(state.viscosity)[i]:11.5g}"
        )


def _command_bench(args: argparse.Namespace) -> None:
    from hyperascent.bench.run import format_table, run_benchmarks

    results = run_benchmarks(size=args.size, repeats=args.repeats, progress=not args.json)
    if args.json:
        _print_json(results)
    else:
        print(format_table(results))
    if args.output:
        with open(args.output, "w", encoding="utf-8") as handle:
            json.dump(results, handle, indent=2, default=_json_default)


class _CommandError(HyperAscentError):
    """A command-line request that cannot be carried out; the message says why."""


def _load_vehicle(reference: str):
    """Load the vehicle named by ``--vehicle``: a preset name or the path of a TOML file."""
    from hyperascent.vehicle import load_vehicle

    return load_vehicle(reference, field="--vehicle")


def _format_vehicle_summary(summary: dict) -> str:
    """Format :func:`hyperascent.report.vehicle_summary.vehicle_summary` for people."""
    from hyperascent.report.vehicle_summary import STATION_NAMES

    about, size, duct = summary["vehicle"], summary["dimensions"], summary["flowpath"]
    stations, fuel, mass = (
        summary["stations_distance_aft_m"],
        summary["injectors"],
        summary["mass"],
    )

    def row(label: str, value: str) -> str:
        return f"  {label:<34} {value}"

    k = mass["specific_inertia_m2"]
    cg = mass["center_of_mass_b_m"]
    lines = [
        f"{about['name']}: {about['description']}" if about["description"] else about["name"],
        row("source", about["source"]),
        row("file hash (sha256)", about["file_hash"][:12]),
        "dimensions",
        row("length", f"{size['length_m']:.3f} m"),
        row("nose width", f"{size['nose_width_m']:.3f} m"),
        row("fuselage width", f"{size['fuselage_width_m']:.3f} m"),
        row("maximum width (span)", f"{size['maximum_width_m']:.3f} m"),
        row("engine width", f"{size['engine_width_m']:.3f} m"),
        row("maximum height without tails", f"{size['maximum_height_without_tails_m']:.3f} m"),
        "flowpath",
        row("ramp angles", ", ".join(f"{a:g}" for a in duct["ramp_angles_deg"]) + " deg"),
        row("capture height", f"{duct['capture_height_m']:.3f} m"),
        row("capture area", f"{duct['capture_area_m2']:.3f} m^2"),
        row(
            "contraction ratio (internal)",
            f"{duct['contraction_ratio']:.3f} ({duct['internal_contraction_ratio']:.3f})",
        ),
        row(
            "isolator height, length",
            f"{duct['isolator_height_m']:.3f} m, {duct['isolator_length_m']:.3f} m",
        ),
        row(
            "combustor area ratio A5/A3",
            f"{duct['combustor_area_ratio']:.3f} "
            f"(body wall diverging at {duct['combustor_divergence_angle_deg']:g} deg)",
        ),
        row("internal nozzle area ratio A6/A5", f"{duct['nozzle_area_ratio']:.3f}"),
        "stations (distance aft of the nose)",
        *(row(f"{n} {STATION_NAMES.get(int(n), '')}", f"{d:.3f} m") for n, d in stations.items()),
        "injectors",
        row(
            "row position",
            f"{fuel['distance_aft_m']:.3f} m aft ({fuel['distance_from_station_3_m']:g} m past "
            f"station 3), {fuel['wall']} wall",
        ),
        row(
            "ports",
            f"{fuel['port_count']} ({fuel['ports_per_metre_per_m']:g} per metre), "
            f"diameter {fuel['diameter_m'] * 100:.3g} cm, exit Mach {fuel['exit_mach']:g}, "
            f"T0 {fuel['fuel_stagnation_temperature_K']:g} K",
        ),
        "mass (paper Table 1)",
        row(
            "empty, fuel, gross",
            f"{mass['empty_mass_kg']:.0f} kg, {mass['fuel_mass_kg']:.0f} kg, "
            f"{mass['gross_mass_kg']:.0f} kg",
        ),
        row("centre of mass (body x, y, z)", f"({cg[0]:g}, {cg[1]:g}, {cg[2]:g}) m"),
        row(
            "specific inertia xx, yy, zz, xz",
            f"{k['xx']:g}, {k['yy']:g}, {k['zz']:g}, {k['xz']:g} m^2",
        ),
    ]
    mesh = summary.get("mesh")
    if mesh:
        lines += [
            "surface mesh",
            row("faces (propulsive)", f"{mesh['face_count']} ({mesh['propulsive_face_count']})"),
            row(
                "wetted area (propulsive)",
                f"{mesh['wetted_area_m2']:.2f} m^2 ({mesh['propulsive_area_m2']:.2f} m^2)",
            ),
            row("volume", f"{mesh['volume_m3']:.2f} m^3"),
            row(
                "extent: length, span, height",
                f"{mesh['length_m']:.3f} m, {mesh['span_m']:.3f} m, {mesh['height_m']:.3f} m",
            ),
            row("control surfaces", ", ".join(mesh["control_surfaces"]) or "none"),
        ]
    return "\n".join(lines)


def _command_vehicle_show(args: argparse.Namespace) -> None:
    from hyperascent.report.vehicle_summary import vehicle_summary

    summary = vehicle_summary(_load_vehicle(args.vehicle))
    if args.json:
        _print_json(summary)
    else:
        print(_format_vehicle_summary(summary))


def _command_vehicle_validate(args: argparse.Namespace) -> None:
    from hyperascent.vehicle import Vehicle

    try:
        vehicle = Vehicle.from_file(args.path)
        faces = len(vehicle.mesh().faces)
    except HyperAscentError as error:
        if args.json:
            _print_json({"path": args.path, "valid": False, "error": str(error)})
        raise
    if args.json:
        _print_json(
            {
                "path": args.path,
                "valid": True,
                "name": vehicle.name,
                "file_hash": vehicle.file_hash,
                "mesh_face_count": faces,
            }
        )
    else:
        print(f"{args.path}: valid ({vehicle.name}, hash {vehicle.file_hash[:12]}, {faces} faces)")


def _command_vehicle_export(args: argparse.Namespace) -> None:
    if args.stl is None and args.figures is None:
        raise _CommandError("nothing to export: give --stl FILE and/or --figures DIR")
    vehicle = _load_vehicle(args.vehicle)
    written = {"vehicle": vehicle.name, "stl": None, "figures": []}
    try:
        if args.stl is not None:
            Path(args.stl).parent.mkdir(parents=True, exist_ok=True)
            written["stl"] = str(vehicle.export_stl(args.stl))
        if args.figures is not None:
            from hyperascent.report.vehicle_figures import save_vehicle_figures

            paths = save_vehicle_figures(
                vehicle, args.figures, formats=tuple(args.format), dpi=args.dpi
            )
            written["figures"] = [str(p) for p in paths]
    except OSError as error:
        where = f" {error.filename}" if error.filename else ""
        raise _CommandError(f"cannot write{where}: {error.strerror or error}") from None
    if args.json:
        _print_json(written)
        return
    for path in ([written["stl"]] if written["stl"] else []) + written["figures"]:
        print(path)


def _add_vehicle_parser(sub) -> None:
    vehicle = sub.add_parser(
        "vehicle",
        help="show, validate and export a vehicle (a preset or a TOML vehicle file)",
        description="Show, validate and export a vehicle: a preset name "
        "(max1a, max1b) or a TOML vehicle file (format: docs/vehicle-file.md).",
    )
    actions = vehicle.add_subparsers(dest="action", required=True, parser_class=_Parser)
    reference = {
        "default": "max1a",
        "metavar": "NAME_OR_PATH",
        "help": "preset name (max1a, max1b) or path of a .toml vehicle file (default max1a)",
    }

    show = actions.add_parser("show", help="print the vehicle's dimensions, flowpath and masses")
    show.add_argument("--vehicle", **reference)
    show.add_argument("--json", action="store_true", help="print JSON")
    show.set_defaults(handler=_command_vehicle_show)

    validate = actions.add_parser("validate", help="read and check a vehicle file")
    validate.add_argument("path", help="the vehicle TOML file")
    validate.add_argument("--json", action="store_true", help="print JSON")
    validate.set_defaults(handler=_command_vehicle_validate)

    export = actions.add_parser("export", help="write the surface mesh (STL) and/or figures")
    export.add_argument("--vehicle", **reference)
    export.add_argument("--stl", metavar="FILE", help="write the surface mesh to this STL file")
    export.add_argument(
        "--figures", metavar="DIR", help="write the top, bottom, side and flowpath figures here"
    )
    export.add_argument(
        "--format",
        nargs="+",
        default=["png"],
        help="figure file formats (default png; e.g. png pdf svg)",
    )
    export.add_argument(
        "--dpi", type=_positive_int, default=150, help="raster figure resolution (default 150)"
    )
    export.add_argument("--json", action="store_true", help="print JSON")
    export.set_defaults(handler=_command_vehicle_export)


def _command_chemistry_build(args: argparse.Namespace) -> None:
    from hyperascent.chemistry.store import build_default_table, load_table

    if not args.json:
        print("building the default chemistry table (Cantera reactors) ...", flush=True)
    path = build_default_table(args.output)
    table = load_table(path)
    provenance = table.provenance
    summary = {"path": str(path), "shape": list(table.temperature.shape), **provenance}
    if args.json:
        _print_json(summary)
        return
    print(f"wrote {path}")
    print(f"  grid (Z, c, p, T_air): {tuple(table.temperature.shape)}")
    for key in ("mechanism", "thermo_data", "cantera_version", "hyperascent_version", "build_date"):
        if key in provenance:
            print(f"  {key}: {provenance[key]}")


def _trim_payload(result) -> dict:
    """Return the trim result as plain numbers: SI, with degree values named so."""
    engine = result.engine
    return {
        "converged": result.converged,
        "reason": result.reason,
        "mach": result.condition.mach,
        "altitude_m": result.condition.altitude,
        "dynamic_pressure_Pa": result.targets["dynamic_pressure"],
        "acceleration_m_s2": result.targets["acceleration"],
        "fuel_fraction": result.targets["fuel_fraction"],
        "flight_path_angle_deg": float(np.degrees(result.targets["flight_path_angle"])),
        "alpha_deg": float(np.degrees(result.alpha)),
        "roll_angle_deg": float(np.degrees(result.roll_angle)),
        "equivalence_ratio": result.equivalence_ratio,
        "elevon_deg": float(np.degrees(result.elevon)),
        "aileron_deg": float(np.degrees(result.aileron)),
        "rudder_deg": float(np.degrees(result.rudder)),
        "fuel_mass_flow_kg_s": result.fuel_mass_flow,
        "mode": engine.mode,
        "engine_reason": engine.reason,
        "thrust_N": engine.thrust,
        "specific_impulse_s": engine.specific_impulse,
        "combustion_efficiency": engine.combustion_efficiency,
        "mach_4": engine.mach_4,
        "oxygen_fraction_5": engine.oxygen_fraction_5,
        "mass_capture_ratio": engine.mass_capture_ratio,
        "evaluations": result.evaluations,
        "residual": result.residual,
    }


def _command_trim(args: argparse.Namespace) -> None:
    from hyperascent.errors import require_in_range
    from hyperascent.flight.condition import FlightCondition
    from hyperascent.flight.forces import ForceSettings
    from hyperascent.flight.trim import trim

    vehicle = _load_vehicle(args.vehicle)
    # check the inputs (with trim's own ranges) before printing that the trim has started
    require_in_range("mach", args.mach, 1.0, low_inclusive=False)
    FlightCondition.from_dynamic_pressure(mach=args.mach, dynamic_pressure=args.q_kpa * 1e3)
    require_in_range("acceleration", args.accel, unit="m/s^2")
    vehicle.mass_properties(args.fuel)
    angle = {}
    if args.gamma_deg is not None:
        angle["flight_path_angle"] = float(np.radians(require_in_range(
            "--gamma-deg", args.gamma_deg, -90.0, 90.0, low_inclusive=False,
            high_inclusive=False, unit="deg")))
    if not args.json:
        climb = "" if args.gamma_deg is None else f", gamma = {args.gamma_deg:g} deg"
        print(f"trimming {vehicle.name} at Mach {args.mach:g}, q = {args.q_kpa:g} kPa, "
              f"a = {args.accel:g} m/s^2{climb}, fuel {args.fuel:g} ...", flush=True)
    result = trim(vehicle, mach=args.mach, dynamic_pressure=args.q_kpa * 1e3,
                  acceleration=args.accel, fuel_fraction=args.fuel,
                  force_settings=ForceSettings(engine_mode=args.engine_mode), **angle)
    payload = _trim_payload(result)
    if args.json:
        _print_json(payload)
        return
    width = max(len(k) for k in payload)
    for key, value in payload.items():
        if isinstance(value, dict):
            value = ", ".join(f"{k} {v:.3g}" for k, v in value.items())
        elif isinstance(value, float):
            value = f"{value:.6g}"
        print(f"  {key:<{width}}  {value}")


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser of the ``hyperascent`` command.

    Returns
    -------
    argparse.ArgumentParser
        The parser, with one subparser per subcommand.
    """
    parser = _Parser(
        prog="hyperascent",
        description=(
            "Minimum-fuel ascent of an air-breathing hypersonic vehicle from first principles."
        ),
    )
    from hyperascent import __version__

    parser.add_argument("--version", action="version", version=f"hyperascent {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    atm = sub.add_parser("atmosphere", help="US 1976 standard atmosphere at given altitudes")
    atm.add_argument(
        "--altitude-km", type=float, nargs="+", required=True, help="geometric altitude(s) [km]"
    )
    atm.add_argument("--json", action="store_true", help="print JSON")
    atm.set_defaults(handler=_command_atmosphere)

    from hyperascent.cli_demo import add_demo_parser

    add_demo_parser(sub, _Parser)

    chemistry = sub.add_parser("chemistry", help="tabulated H2-air chemistry (Cantera)")
    chemistry_sub = chemistry.add_subparsers(dest="action", required=True, parser_class=_Parser)
    build = chemistry_sub.add_parser(
        "build", help="build the default chemistry table into the cache (or --output)"
    )
    build.add_argument("--output", help="write the table here instead of the user cache")
    build.add_argument("--json", action="store_true", help="print JSON")
    build.set_defaults(handler=_command_chemistry_build)

    bench = sub.add_parser("bench", help="run the performance benchmarks")
    bench.add_argument(
        "--size", type=_positive_int, default=100_000, help="problem size (default 1e5 pairs)"
    )
    bench.add_argument(
        "--repeats", type=_positive_int, default=7,
        help="timed repeats, median reported (default 7)",
    )
    bench.add_argument("--output", help="also write the JSON to this file")
    bench.add_argument("--json", action="store_true", help="print JSON")
    bench.set_defaults(handler=_command_bench)

    trim_parser = sub.add_parser(
        "trim", help="trim the vehicle at a Mach number, dynamic pressure, acceleration, fuel load"
    )
    trim_parser.add_argument("--vehicle", default="max1a",
                             help="preset name or vehicle file (default max1a)")
    trim_parser.add_argument("--mach", type=float, required=True, help="flight Mach number [-]")
    trim_parser.add_argument("--q-kpa", type=float, default=100.0,
                             help="dynamic pressure [kPa] (default 100)")
    trim_parser.add_argument("--accel", type=float, default=0.0,
                             help="acceleration dV/dt [m/s^2] (default 0)")
    trim_parser.add_argument("--fuel", type=float, default=1.0,
                             help="fuel fraction on board, 0 (empty) to 1 (full) (default 1)")
    trim_parser.add_argument("--gamma-deg", type=float, default=None,
                             help="flight-path angle [deg] (default: the constant-q climb's "
                                  "at this acceleration, Eq. 11)")
    trim_parser.add_argument("--engine-mode", choices=("auto", "scram"), default="auto",
                             help="auto: scram, else ram or unstart; scram: supersonic "
                                  "combustion only (default auto)")
    trim_parser.add_argument("--json", action="store_true", help="print JSON")
    trim_parser.set_defaults(handler=_command_trim)

    _add_vehicle_parser(sub)
    from hyperascent.cli_map import add_map_parser

    add_map_parser(sub, _Parser)
    from hyperascent.cli_optimize import add_optimize_parser

    add_optimize_parser(sub, _Parser)
    from hyperascent.cli_report import add_report_parser

    add_report_parser(sub, _Parser)
    from hyperascent.cli_modes import add_modes_parser

    add_modes_parser(sub, _Parser)
    from hyperascent.cli_study import add_study_parser

    add_study_parser(sub, _Parser)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``hyperascent`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        Exit status: 0 on success, 2 on bad input.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    handler: Callable[[argparse.Namespace], None] = args.handler
    command = " ".join(filter(None, (args.command, getattr(args, "action", None))))
    try:
        handler(args)
    except HyperAscentError as error:
        print(f"hyperascent {command}: error: {_naming_the_option(error, args)}",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as error:  # a bug or an input the models do not check: still one line
        if os.environ.get(TRACEBACK_VARIABLE) == "1":
            raise
        message = " ".join(str(error).split()) or "no message"
        print(f"hyperascent {command}: internal error: {type(error).__name__}: {message} "
              f"(set {TRACEBACK_VARIABLE}=1 for the traceback; please report it)",
              file=sys.stderr)
        return EXIT_INTERNAL_ERROR
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
