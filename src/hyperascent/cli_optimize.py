"""The ``hyperascent optimize`` subcommand: minimum-fuel schedules from an operating map.

Command-line glue only: reads a map (or a saved surrogate), fits
:class:`hyperascent.trajectory.surrogate.Surrogate`, runs
:func:`hyperascent.trajectory.optimize.optimize_ascent` with each requested
method and prints the fuel and time of each, like the paper's Table 2. With
``--q-kpa free`` the altitude is free as well (paper §IV.D): the direct method
chooses a and q at every node within ``--q-bounds`` and |gamma| <= 4 deg, and
the constant-q direct optimum at each map dynamic pressure inside the bounds is
printed beside it.
:func:`add_optimize_parser` registers it on the main parser's subparsers.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from pathlib import Path

from hyperascent.errors import HyperAscentError

__all__ = ["add_optimize_parser"]

#: The methods run by ``--method all``, in the order printed.
ALL_METHODS = ("direct", "sequential", "dynamic_programming", "max_acceleration", "constant")


class OptimizeCommandError(HyperAscentError):
    """A ``hyperascent optimize`` request that cannot be carried out; the message says why."""


def _float_list(option: str, text: str) -> list[float]:
    try:
        values = [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise OptimizeCommandError(f"{option} {text}: a comma list of numbers") from None
    if not values or not all(math.isfinite(v) and v > 0.0 for v in values):
        raise OptimizeCommandError(f"{option} {text}: accelerations > 0 m/s^2")
    return values


def _mach_range(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        start, end = (float(p) for p in text.split(":"))
    except ValueError:
        raise OptimizeCommandError(f"--mach {text}: START:END, two Mach numbers") from None
    if not (math.isfinite(start) and math.isfinite(end) and 1.0 < start < end):
        raise OptimizeCommandError(f"--mach {text}: 1 < START < END (an ascent)")
    return start, end


def _dynamic_pressure(text: str | None) -> float | str | None:
    """--q-kpa: None (the map's lowest), "free", or a dynamic pressure [Pa]."""
    if text is None or text.strip().lower() == "free":
        return None if text is None else "free"
    try:
        q = float(text)
    except ValueError:
        raise OptimizeCommandError(f"--q-kpa {text}: a dynamic pressure > 0 kPa, or free") \
            from None
    if not (math.isfinite(q) and q > 0.0):
        raise OptimizeCommandError(f"--q-kpa {text}: a dynamic pressure > 0 kPa, or free")
    return q * 1e3


def _q_bounds(text: str) -> tuple[float, float]:
    try:
        low, high = (float(p) for p in text.split(":"))
    except ValueError:
        raise OptimizeCommandError(f"--q-bounds {text}: LOW:HIGH, two dynamic pressures "
                                   "[kPa]") from None
    if not (math.isfinite(low) and math.isfinite(high) and 0.0 < low < high):
        raise OptimizeCommandError(f"--q-bounds {text}: 0 < LOW < HIGH [kPa]")
    return low * 1e3, high * 1e3


def _checked(args) -> dict:
    """Check every option before any file is read; name the option of a bad one."""
    q = _dynamic_pressure(args.q_kpa)
    if q == "free" and args.method not in ("all", "direct", "dynamic_programming"):
        raise OptimizeCommandError(f"--method {args.method} with --q-kpa free: free altitude "
                                   "is optimised by the direct method or dynamic_programming "
                                   "(its grid, with --method all or dynamic_programming)")
    if not (math.isfinite(args.fuel) and 0.0 < args.fuel <= 1.0):
        raise OptimizeCommandError(f"--fuel {args.fuel:g}: a fuel fraction in (0, 1] "
                                   "(fuel on board at the start)")
    if args.nodes < 2:
        raise OptimizeCommandError(f"--nodes {args.nodes}: at least 2 nodes")
    if args.starts < 1:
        raise OptimizeCommandError(f"--starts {args.starts}: at least 1 start")
    for option, value in (("--q-start", args.q_start), ("--q-end", args.q_end)):
        if value is not None and q != "free":
            raise OptimizeCommandError(f"{option} {value:g}: only with --q-kpa free")
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise OptimizeCommandError(f"{option} {value:g}: a dynamic pressure > 0 kPa")
    if args.own_turn and q == "free" and args.no_climb_gravity:
        raise OptimizeCommandError("--own-turn with --no-climb-gravity: the own-turn free path "
                                   "prices its own flight-path angle, and its gravity with it")
    if not (math.isfinite(args.envelope_margin) and args.envelope_margin >= 0.0):
        raise OptimizeCommandError(f"--envelope-margin {args.envelope_margin:g}: an "
                                   "acceleration >= 0 m/s^2")
    if args.no_climb_gravity and q != "free":
        raise OptimizeCommandError("--no-climb-gravity: only with --q-kpa free (at a constant "
                                   "q the path climbs as the map's trims did)")
    return {"mach": _mach_range(args.mach), "accelerations": _float_list("--accel", args.accel),
            "q": q, "q_bounds": _q_bounds(args.q_bounds),
            "convergence": _node_counts(args.convergence)}


def _node_counts(text) -> tuple[int, ...] | None:
    """``--convergence N1,N2,...``: two or more increasing node counts >= 2."""
    if text is None:
        return None
    try:
        counts = tuple(int(part) for part in text.split(","))
    except ValueError:
        counts = ()
    if len(counts) < 2 or min(counts) < 2 or any(b <= a for a, b in itertools.pairwise(counts)):
        raise OptimizeCommandError(f"--convergence {text}: two or more strictly increasing "
                                   "node counts >= 2, e.g. 26,51,101")
    return counts


def _surrogate(args):
    from hyperascent.trajectory.surrogate import Surrogate

    if bool(args.map) == bool(args.surrogate):
        raise OptimizeCommandError("give exactly one of --map FILE (an operating map) and "
                                   "--surrogate FILE (a saved surrogate)")
    path = Path(args.map or args.surrogate)
    option = "--map" if args.map else "--surrogate"
    if not path.is_file():
        raise OptimizeCommandError(f"{option} {path}: no such file")
    if args.surrogate:
        return Surrogate.load(path)
    from hyperascent.maps import load_map

    return Surrogate.from_map(load_map(path), scram_only=args.scram_only)


def _row(name, trajectory, surrogate=None) -> dict:
    row = {"method": name, "fuel_used_kg": float(trajectory.fuel_used),
           "time_s": float(trajectory.total_time), "converged": bool(trajectory.converged),
           "nodes": int(trajectory.nodes), "message": trajectory.message}
    if surrogate is not None and math.isfinite(surrogate.empty_mass):
        row.update(_normal_balance(trajectory, surrogate))
    return row


def _normal_balance(trajectory, surrogate) -> dict:
    """Price the schedule with its turns' lift (hyperascent.trajectory.normal_balance)."""
    from hyperascent.trajectory.normal_balance import turn_summary

    summary = turn_summary(trajectory, surrogate)
    if "error" in summary:
        return {"normal_balance_fuel_kg": None, "normal_balance_note": summary["error"]}
    return {"normal_balance_fuel_kg": summary["fuel_kg"],
            "normal_balance_uncovered_nodes": summary["nodes_off_the_map"],
            "normal_balance_mass_ratio": summary["mass_ratio_range"]}


def _failed_row(name, nodes, error) -> dict:
    return {"method": name, "fuel_used_kg": None, "time_s": None, "converged": False,
            "nodes": nodes, "message": f"not flyable: {error}"}


def _free_options(args) -> dict:
    """``--q-start``, ``--q-end`` [Pa] (None: free) and ``--no-climb-gravity`` as arguments."""
    return {"dynamic_pressure_start": None if args.q_start is None else args.q_start * 1e3,
            "dynamic_pressure_end": None if args.q_end is None else args.q_end * 1e3,
            "climb_gravity": not args.no_climb_gravity}


def _free_bounds(surrogate, bounds) -> tuple[float, float]:
    """``--q-bounds`` [Pa] clipped to the surrogate's dynamic pressures."""
    q_low, q_high = surrogate.dynamic_pressure_range
    return max(bounds[0], q_low), min(bounds[1], q_high)


def _free_altitude_runs(surrogate, mach_start, mach_end, args, bounds):
    """(rows, best): constant-q direct optima at the map's q within the bounds, then free q.

    The runs are :func:`hyperascent.report.html.run_free_altitude`'s.
    """
    from hyperascent.report.html import run_free_altitude

    ends = _free_options(args)
    best, runs, message = run_free_altitude(surrogate, mach=(mach_start, mach_end),
                                            fuel_fraction_start=args.fuel, nodes=args.nodes,
                                            bounds=bounds, solver=args.solver,
                                            starts=args.starts, own_turn=args.own_turn,
                                            **ends)
    if best is None and not runs:
        raise OptimizeCommandError(f"--q-bounds {bounds[0] / 1e3:g}:{bounds[1] / 1e3:g}: "
                                   f"{message}")
    rows = [_row(run.label, run.trajectory, surrogate) if run.trajectory is not None
            else _failed_row(run.label, args.nodes, run.error) for run in runs]
    if best is None:
        raise OptimizeCommandError(message)
    low, high = _free_bounds(surrogate, bounds)
    fixed = "".join(f", {name} {value / 1e3:g} kPa" for name, value in
                    (("start", ends["dynamic_pressure_start"]),
                     ("end", ends["dynamic_pressure_end"])) if value is not None)
    fixed += "" if ends["climb_gravity"] else ", without climb gravity"
    fixed += " (own turn)" if args.own_turn else ""
    row = _row(f"{_FREE_ROW} {low / 1e3:g}-{high / 1e3:g} kPa{fixed}", best, surrogate)
    row["dynamic_pressure_kpa"] = [float(v) / 1e3 for v in best.dynamic_pressure]
    rows.append(row)
    if args.method in ("all", "dynamic_programming"):
        from hyperascent.trajectory.optimize import optimize_ascent

        label = f"free altitude grid (dynamic programming), q in {low / 1e3:g}-{high / 1e3:g} kPa"
        try:
            grid = optimize_ascent(surrogate, mach_start, mach_end, "free", args.fuel,
                                   "dynamic_programming", nodes=args.nodes,
                                   dynamic_pressure_bounds=(low, high), **ends)
        except HyperAscentError as error:
            rows.append(_failed_row(label + fixed, args.nodes, str(error)))
        else:
            grid_row = _row(label + fixed, grid, surrogate)
            grid_row["dynamic_pressure_kpa"] = [float(v) / 1e3 for v in grid.dynamic_pressure]
            rows.append(grid_row)
    return rows, best


def _command_optimize(args: argparse.Namespace) -> None:
    checked = _checked(args)
    surrogate = _surrogate(args)
    if args.lift_polar:
        from hyperascent.errors import InputError
        from hyperascent.trajectory.lift_polar import LiftPolar

        try:
            surrogate = LiftPolar(surrogate)
        except InputError as error:
            raise OptimizeCommandError(f"--lift-polar: {error}") from None
    if args.envelope_margin > 0.0:
        from hyperascent.trajectory.margin import EnvelopeMargin

        surrogate = EnvelopeMargin(surrogate, args.envelope_margin)
    mach_start, mach_end = checked["mach"] or tuple(surrogate.mach_range)
    q = surrogate.dynamic_pressure_range[0] if checked["q"] is None else checked["q"]
    if q == "free":
        methods = ("direct",)
        rows, best = _free_altitude_runs(surrogate, mach_start, mach_end, args,
                                         checked["q_bounds"])
    else:
        methods = ALL_METHODS if args.method == "all" else (args.method,)
        rows, best = _constant_q_runs(surrogate, mach_start, mach_end, q, args, methods,
                                      checked["accelerations"])
    if all(row["fuel_used_kg"] is None for row in rows):
        raise OptimizeCommandError(f"no schedule can fly this ascent: {rows[0]['message']}")
    node_study = None
    if checked["convergence"] is not None:
        node_study = _node_study(surrogate, mach_start, mach_end, q, args, methods[0],
                                 checked["convergence"], checked["accelerations"],
                                 checked["q_bounds"])
    _write_and_print(args, surrogate, mach_start, mach_end, q, rows, best, methods, node_study)


def _constant_q_runs(surrogate, mach_start, mach_end, q, args, methods, accelerations):
    from hyperascent.trajectory.optimize import OWN_TURN_METHODS, optimize_ascent

    rows, best = [], None
    for method in methods:
        runs = ([(f"constant a = {a:g} m/s^2", {"acceleration": a}) for a in accelerations]
                if method == "constant" else [(method, {})])
        if args.own_turn and method in OWN_TURN_METHODS:
            runs = [(f"{name} (own turn)", {**extra, "own_turn": True}) for name, extra in runs]
        for name, extra in runs:
            try:
                trajectory = optimize_ascent(surrogate, mach_start, mach_end, q,
                                             fuel_fraction_start=args.fuel, method=method,
                                             nodes=args.nodes, **extra,
                                             **({"solver": args.solver, "starts": args.starts}
                                                if method == "direct" else {}))
            except HyperAscentError as error:  # this schedule cannot be flown: say why
                if len(methods) == 1 and len(runs) == 1:
                    raise
                rows.append(_failed_row(name, args.nodes, error))
                continue
            rows.append(_row(name, trajectory, surrogate))
            if method == methods[0] and best is None:
                best = trajectory
    return rows, best


def _node_study(surrogate, mach_start, mach_end, q, args, method, counts, accelerations,
                bounds=(50e3, 100e3)):
    """Run the first method at each node count (node_convergence); return a JSON-ready dict.

    With free altitude the path of each count is :func:`_free_altitude_runs`' free one
    (the same q bounds and fixed ends).
    """
    from hyperascent.trajectory.convergence import node_convergence
    from hyperascent.trajectory.optimize import OWN_TURN_METHODS

    extra = {"acceleration": accelerations[0]} if method == "constant" else {}
    if method == "direct":
        extra["solver"], extra["starts"] = args.solver, args.starts
    if q == "free":
        extra.update(_free_options(args), dynamic_pressure_bounds=_free_bounds(surrogate, bounds))
    own_turn = args.own_turn and method in OWN_TURN_METHODS
    if own_turn:
        extra["own_turn"] = True
    study = node_convergence(surrogate, mach_start, mach_end, q, args.fuel, method,
                             nodes=counts, **extra)
    return {"method": f"{method} (own turn)" if own_turn else method,
            "nodes": [int(n) for n in study.nodes],
            "fuel_used_kg": [float(v) for v in study.fuel_used],
            "change_kg": [None if math.isnan(v) else float(v) for v in study.change],
            "observed_order": [None if math.isnan(v) else float(v)
                               for v in study.observed_order],
            "extrapolated_kg": study.extrapolated, "table": study.table()}


#: How the direct method's free-altitude row is named (the grid's follows it).
_FREE_ROW = "free altitude, q in"


def _free_path_row(rows) -> dict:
    """Return the direct method's free-altitude row (not the grid's, which follows it)."""
    return next(row for row in rows if row["method"].startswith(_FREE_ROW))


def _write_and_print(args, surrogate, mach_start, mach_end, q, rows, best, methods,
                     node_study=None):
    if args.out and best is None:
        raise OptimizeCommandError(f"--out {args.out}: nothing to write, {methods[0]} could not "
                                   f"fly this ascent ({rows[0]['message']})")
    if args.out:
        out = Path(args.out)
        try:
            if out.parent != Path(""):
                out.parent.mkdir(parents=True, exist_ok=True)
            best.to_dataset().to_netcdf(out)
        except OSError as error:
            raise OptimizeCommandError(f"--out {out}: cannot write: "
                                       f"{error.strerror or error}") from None
    if args.json:
        payload = {"mach": [mach_start, mach_end], "dynamic_pressure_pa": q,
                   "fuel_fraction_start": args.fuel, "provenance": dict(surrogate.provenance),
                   "envelope_margin_m_s2": args.envelope_margin,
                   "lift_polar": bool(args.lift_polar),
                   "results": rows, "out": args.out}
        if node_study is not None:
            payload["node_convergence"] = {k: v for k, v in node_study.items() if k != "table"}
        print(json.dumps(payload, indent=2, default=str))
        return
    where = "free altitude" if q == "free" else f"q = {q / 1e3:g} kPa"
    margin = (f", {args.envelope_margin:g} m/s^2 below the map's envelope"
              if args.envelope_margin > 0.0 else "")
    if args.lift_polar:
        margin += ", the fuel flow a drag polar in the lift"
    print(f"Mach {mach_start:g} -> {mach_end:g} at {where}, "
          f"tanks {args.fuel:.0%} full ({args.nodes} nodes{margin})")
    width = max(32, *(len(row["method"]) for row in rows))
    balanced = any("normal_balance_fuel_kg" in row for row in rows)
    header = f" {'with turns [kg]':>15s}" if balanced else ""
    print(f"{'trajectory':{width}s} {'fuel [kg]':>10s} {'time [s]':>9s}{header}  converged")
    for row in rows:
        if row["fuel_used_kg"] is None:
            print(f"{row['method']:{width}s} {'-':>10s} {'-':>9s}{' ' * len(header)}  "
                  f"no: {row['message'][:70]}")
            continue
        turns = ""
        if balanced:
            value = row.get("normal_balance_fuel_kg")
            turns = f" {value:15.1f}" if value is not None else f" {'off the map':>15s}"
        print(f"{row['method']:{width}s} {row['fuel_used_kg']:10.1f} {row['time_s']:9.1f}{turns}  "
              f"{'yes' if row['converged'] else 'no: ' + row['message'][:60]}")
    if balanced:
        print("with turns: the nodes priced at the map points that hold their own turns "
              "(hyperascent.trajectory.normal_balance); off the map: a node's equivalent "
              "point lies past what the map holds")
    if q == "free":
        free = _free_path_row(rows)
        print("free-altitude q at the nodes [kPa]: "
              + " ".join(f"{v:.1f}" for v in free["dynamic_pressure_kpa"]))
        if "turn beyond" in free["message"]:
            print("free-altitude " + free["message"][free["message"].index("turn beyond"):])
    if node_study is not None:
        print(f"\nnode convergence of {node_study['method']}:")
        print(node_study["table"])
    if args.out:
        print(f"wrote {args.out} ({_free_path_row(rows)['method'] if q == 'free' else methods[0]})")


def add_optimize_parser(subparsers, parser_class=None) -> argparse.ArgumentParser:
    """Add the ``optimize`` subcommand to the main parser's subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.
    parser_class : type, optional
        Accepted for the uniform ``add_*_parser`` signature (no nested subcommands).

    Returns
    -------
    argparse.ArgumentParser
        The ``optimize`` parser; its ``handler`` default runs the command.
    """
    from hyperascent.trajectory.optimize import METHODS, SOLVERS

    parser = subparsers.add_parser(
        "optimize",
        help="minimum-fuel acceleration schedules from an operating map (Table 2)",
        description=(
            "Fit response surfaces to an operating map (hyperascent map --out FILE) and "
            "optimise the acceleration schedule of the ascent: the direct, sequential and "
            "dynamic-programming optima beside the maximum- and constant-acceleration "
            "schedules, fuel and time of each (the paper's Table 2)."
        ),
    )
    parser.add_argument("--map", metavar="FILE", help="operating map (NetCDF) to fit")
    parser.add_argument("--surrogate", metavar="FILE",
                        help="a saved surrogate (NetCDF) instead of --map")
    parser.add_argument("--mach", metavar="START:END",
                        help="Mach numbers of the ascent (default: the map's range)")
    parser.add_argument("--q-kpa", metavar="Q_KPA",
                        help="dynamic pressure [kPa] (default: the map's lowest), or 'free': "
                        "a and q chosen at every node (direct method, |gamma| <= 4 deg)")
    parser.add_argument("--q-bounds", default="50:100", metavar="LOW:HIGH",
                        help="dynamic-pressure bounds of --q-kpa free [kPa], clipped to the "
                        "map's range (default 50:100, the paper's corridor)")
    parser.add_argument("--q-start", type=float, metavar="KPA",
                        help="with --q-kpa free: q fixed at the first node [kPa] (default free)")
    parser.add_argument("--q-end", type=float, metavar="KPA",
                        help="with --q-kpa free: q fixed at the last node [kPa] (default free)")
    parser.add_argument("--fuel", type=float, default=1.0,
                        help="fuel fraction at the start, in (0, 1] (default 1)")
    parser.add_argument("--method", default="all", choices=("all", *METHODS),
                        help="optimiser (default all)")
    parser.add_argument("--accel", default="1,2,3,4",
                        help="accelerations of the constant schedules [m/s^2] "
                        "(default 1,2,3,4)")
    parser.add_argument("--nodes", type=int, default=31, help="nodes in speed (default 31)")
    parser.add_argument("--solver", default="slsqp", choices=SOLVERS,
                        help="solver of the direct method: slsqp (default) or ipopt "
                        "(CasADi; sparse, for hundreds of nodes and more at constant q)")
    parser.add_argument("--starts", type=int, default=8,
                        help="starts of the direct method (default 8; with --q-kpa free the "
                             "first is the dynamic-programming grid's optimum)")
    parser.add_argument("--no-climb-gravity", action="store_true",
                        help="with --q-kpa free: take the map's fuel flow at a itself, not at "
                             "the constant-q acceleration with the same thrust on the path's "
                             "own flight-path angle, a + g (sin gamma - sin gamma_q)")
    parser.add_argument("--own-turn", action="store_true",
                        help="price the direct, max_acceleration, constant and "
                             "dynamic_programming schedules on "
                             "their own turns inside the solver (the normal balance; the "
                             "direct method's end accelerations held at the map-turn "
                             "optimum's; slsqp or ipopt), --convergence too; "
                             "sequential keeps the map's turn. With --q-kpa free "
                             "(slsqp or ipopt): the free path and the constant-q rows beside "
                             "it, its end angles bounded by the own-turn optimum's at the "
                             "corridor's top q")
    parser.add_argument("--convergence", metavar="N1,N2,...",
                        help="also optimise the first method at these node counts and print "
                        "the change, the observed order and Richardson's error estimate "
                        "(e.g. 26,51,101)")
    parser.add_argument("--envelope-margin", type=float, default=0.0, metavar="A",
                        help="keep every schedule this acceleration [m/s^2] below the map's "
                        "envelope (a reserve: between the map's lines the vehicle's own "
                        "limit can lie below the interpolated one; default 0)")
    parser.add_argument("--lift-polar", action="store_true",
                        help="price the fuel flow across the map's fuel fractions as a drag "
                        "polar in the lift: the map's level and slope, the curvature from "
                        "drag due to lift (2 dalpha/dL at the engine's marginal cost), so "
                        "that own turns are priced convex in the lift (needs a map with "
                        "two or more fuel fractions and a fitted alpha)")
    parser.add_argument("--scram-only", action="store_true",
                        help="treat ram-mode points of the map as infeasible")
    parser.add_argument("--out", metavar="FILE",
                        help="write the first method's trajectory to this NetCDF file")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(handler=_command_optimize)
    return parser
