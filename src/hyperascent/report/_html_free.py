"""The report's free-altitude section: the path with a and q free, beside the constant-q optima.

No physics here. :func:`run_free_altitude` runs
:func:`hyperascent.trajectory.optimize.optimize_ascent` with
``dynamic_pressure="free"`` (paper §IV.D) on a surrogate that spans two or
more dynamic pressures; :func:`free_altitude_section` shows it beside the
direct optimum at each constant q of the study, and :func:`plot_free_altitude`
draws its q(M) and a(M) over theirs (like the paper's Fig. 19).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from hyperascent.errors import HyperAscentError
from hyperascent.report._html_page import figure_tag, number, paragraph, table

__all__ = ["FREE_BOUNDS", "free_altitude_section", "plot_free_altitude", "run_fixed_ends",
           "run_free_altitude"]

#: The paper's dynamic-pressure corridor of a free-altitude path [Pa] (§IV.D).
FREE_BOUNDS = (50e3, 100e3)


def run_free_altitude(surrogate, *, mach, fuel_fraction_start: float, nodes: int,
                      bounds=FREE_BOUNDS, dynamic_pressure_start: float | None = None,
                      dynamic_pressure_end: float | None = None, constant: bool = True,
                      solver: str = "slsqp", starts: int = 8, climb_gravity: bool = True,
                      own_turn: bool = False, map_turn_optimum=None):
    """Return (free path or None, constant-q direct runs, message) of a study.

    Parameters
    ----------
    surrogate : Surrogate
        The fitted map; it needs two or more dynamic pressures.
    mach : tuple of float
        (start, end) Mach numbers [-].
    fuel_fraction_start : float
        Fuel on board at the start over the tank capacity [-].
    nodes : int
        Nodes of the paths [-].
    bounds : tuple of float
        (lowest, highest) q of the free path [Pa], clipped to the surrogate's
        range; default :data:`FREE_BOUNDS`.
    dynamic_pressure_start, dynamic_pressure_end : float, optional
        q fixed at the first / last node [Pa]; None: free.
    constant : bool
        Also run the direct optimum at each map q inside the bounds (default).
    solver : {"slsqp", "ipopt"}
        Solver of every direct run (:func:`~hyperascent.trajectory.optimize.optimize_ascent`).
    starts : int
        Starts of every direct run (the free path's first is the grid optimum).
    climb_gravity : bool
        The free path's model at the acceleration of its own γ
        (:func:`~hyperascent.trajectory.optimize.optimize_ascent`).
    own_turn : bool
        Price every run, constant q and free, on its own turns (``own_turn`` of
        :func:`~hyperascent.trajectory.optimize.optimize_ascent`; the labels say so).
    map_turn_optimum : Trajectory, optional
        With ``own_turn``: the free path of the same arguments without it, reused as
        the own-turn problem's map-turn start instead of solved again
        (``map_turn_optimum`` of :func:`~hyperascent.trajectory.optimize.optimize_ascent`).

    Returns
    -------
    tuple
        (Trajectory or None, list of MethodRun, message). The runs are the
        direct optima at each map q inside them, on the same nodes evenly
        spaced in Mach number as the free path (so the fuels compare without a
        discretisation difference); the message says why there is no path.
    """
    from hyperascent.report._html_study import MethodRun
    from hyperascent.trajectory.optimize import optimize_ascent

    levels = np.asarray(surrogate.dynamic_pressures, dtype=float)
    if levels.size < 2:
        return None, [], ("Free altitude needs a map at two or more dynamic pressures; this "
                          f"one has {levels.size}.")
    low = max(float(bounds[0]), float(levels[0]))
    high = min(float(bounds[1]), float(levels[-1]))
    if not high > low:
        return None, [], (f"The dynamic-pressure bounds {bounds[0] / 1e3:g}-{bounds[1] / 1e3:g} "
                          f"kPa are outside the map's dynamic pressures {levels[0] / 1e3:g}-"
                          f"{levels[-1] / 1e3:g} kPa.")
    start, end = float(mach[0]), float(mach[1])
    runs = []
    for q in levels[(levels >= low) & (levels <= high)] if constant else ():
        common = {"label": f"direct at q = {q / 1e3:g} kPa" + (" (own turn)" if own_turn
                                                               else ""), "method": "direct",
                  "dynamic_pressure": float(q), "mach_start": start, "mach_end": end,
                  "fuel_fraction_start": float(fuel_fraction_start)}
        try:
            runs.append(MethodRun(**common, trajectory=optimize_ascent(
                surrogate, start, end, float(q), fuel_fraction_start=fuel_fraction_start,
                method="direct", nodes=nodes, spacing="mach", solver=solver,
                starts=starts, own_turn=own_turn)))
        except HyperAscentError as error:
            runs.append(MethodRun(**common, error=str(error)))
    try:
        trajectory = optimize_ascent(surrogate, start, end, "free",
                                     fuel_fraction_start=fuel_fraction_start, method="direct",
                                     nodes=nodes, dynamic_pressure_bounds=(low, high),
                                     dynamic_pressure_start=dynamic_pressure_start,
                                     dynamic_pressure_end=dynamic_pressure_end, solver=solver,
                                     starts=starts, climb_gravity=climb_gravity,
                                     own_turn=own_turn, map_turn_optimum=map_turn_optimum)
    except HyperAscentError as error:
        return None, runs, f"The free-altitude optimiser could not fly this ascent: {error}"
    return trajectory, runs, ""


def run_fixed_ends(surrogate, *, mach, fuel_fraction_start: float, nodes: int,
                   bounds=FREE_BOUNDS, own_turn: bool = False, map_turn_optimum=None,
                   solver: str = "slsqp"):
    """Return (free path with q at the top bound at both ends, or None; message).

    The paper's trajectory B (§IV.D, Fig. 19): a and q free at every inner
    node, q fixed at the highest of ``bounds`` (clipped to the surrogate's
    range) at the first and last node.

    Parameters
    ----------
    surrogate : Surrogate
        The fitted map; it needs two or more dynamic pressures.
    mach : tuple of float
        (start, end) Mach numbers [-].
    fuel_fraction_start : float
        Fuel on board at the start over the tank capacity [-].
    nodes : int
        Nodes of the path [-].
    bounds : tuple of float
        (lowest, highest) q of the path [Pa]; default :data:`FREE_BOUNDS`.
    own_turn : bool
        Price it on its own turns (:func:`run_free_altitude`).
    map_turn_optimum : Trajectory, optional
        With ``own_turn``: this function's path without it, reused
        (:func:`run_free_altitude`).
    solver : {"slsqp", "ipopt"}
        Solver of the path (:func:`run_free_altitude`).

    Returns
    -------
    tuple
        (Trajectory or None, message saying why there is none).
    """
    levels = np.asarray(surrogate.dynamic_pressures, dtype=float)
    high = min(float(bounds[1]), float(levels[-1]))
    trajectory, _, message = run_free_altitude(
        surrogate, mach=mach, fuel_fraction_start=fuel_fraction_start, nodes=nodes,
        bounds=bounds, dynamic_pressure_start=high, dynamic_pressure_end=high,
        constant=False, own_turn=own_turn, map_turn_optimum=map_turn_optimum, solver=solver)
    return trajectory, message


def plot_free_altitude(trajectory, constant_runs=(), figsize=(12.0, 4.4), *,
                       fixed_ends=None) -> Figure:
    """Draw q(M) and a(M) of the free-altitude path over the constant-q direct optima.

    Parameters
    ----------
    trajectory : Trajectory
        The free-altitude path.
    constant_runs : sequence of MethodRun
        Direct optima at constant q to draw beside it (those without a
        trajectory are left out).
    figsize : tuple of float
        Figure size [in].
    fixed_ends : Trajectory, optional
        A second free-altitude path, with q fixed at both ends (the paper's
        trajectory B), drawn beside the first (A).

    Returns
    -------
    matplotlib.figure.Figure
        Left: dynamic pressure [kPa] against Mach number. Right: acceleration
        [m/s^2] against Mach number. The legend gives each path's fuel [kg].
    """
    figure = Figure(figsize=figsize, layout="constrained")
    left, right = figure.subplots(1, 2)
    for k, run in enumerate(r for r in constant_runs if r.trajectory is not None):
        t = run.trajectory
        colour = f"C{k + 1}"
        label = f"q = {run.dynamic_pressure / 1e3:g} kPa: {t.fuel_used:.1f} kg"
        left.plot(t.mach, np.asarray(t.dynamic_pressure) / 1e3, color=colour, linestyle="--",
                  linewidth=1.2, label=label)
        right.plot(t.mach, t.acceleration, color=colour, linestyle="--", linewidth=1.2)
    paths = [(trajectory, "free altitude", "C0")]
    if fixed_ends is not None:
        paths = [(trajectory, "free altitude A (ends free)", "C0"),
                 (fixed_ends, "free altitude B (ends fixed)", "0.2")]
    for t, label, colour in paths:
        left.plot(t.mach, np.asarray(t.dynamic_pressure) / 1e3, color=colour, linewidth=2.4,
                  marker="o", markersize=3, label=f"{label}: {t.fuel_used:.1f} kg")
        right.plot(t.mach, t.acceleration, color=colour, linewidth=2.4, marker="o",
                   markersize=3)
    left.set_xlabel("Mach number [-]")
    left.set_ylabel("dynamic pressure q [kPa]")
    left.set_title("dynamic pressure q(M)")
    right.set_xlabel("Mach number [-]")
    right.set_ylabel("acceleration a [m/s^2]")
    right.set_title("acceleration schedule a(M)")
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
    figure.legend(loc="outside right upper", fontsize=8, title="fuel used")
    figure.suptitle("free altitude against constant dynamic pressure")
    return figure


def free_altitude_section(trajectory, runs, message: str = "", dpi: int = 90, *,
                          fixed_ends=None, fixed_ends_message: str = "") -> str:
    """Show the free-altitude path beside the direct optimum at each constant q.

    Parameters
    ----------
    trajectory : Trajectory or None
        The free-altitude path (:func:`run_free_altitude`); None if not computed.
    runs : sequence of MethodRun
        The constant-q direct optima to compare with (:func:`run_free_altitude`'s).
    message : str
        Why there is no path, when ``trajectory`` is None.
    dpi : int
        Resolution of the figure.
    fixed_ends : Trajectory, optional
        The free-altitude path with q fixed at both ends (:func:`run_fixed_ends`,
        the paper's trajectory B).
    fixed_ends_message : str
        Why there is no such path, when ``fixed_ends`` is None.

    Returns
    -------
    str
        Escaped HTML.
    """
    if trajectory is None:
        return paragraph(message or "No free-altitude path was computed for this study "
                         "(hyperascent report computes one when the map spans two or more "
                         "dynamic pressures).", "note")
    constant = [run for run in runs if run.trajectory is not None]
    q = np.asarray(trajectory.dynamic_pressure, dtype=float)
    rows = [[run.label, number(run.fuel_used, 1), number(run.total_time, 1), ""]
            if run.trajectory is not None else [run.label, "not flyable", "", run.error[:120]]
            for run in runs]
    rows.append(["free altitude" if fixed_ends is None else "free altitude A (ends free)",
                 number(trajectory.fuel_used, 1), number(trajectory.total_time, 1),
                 f"q from {q.min() / 1e3:.1f} to {q.max() / 1e3:.1f} kPa"])
    if fixed_ends is not None:
        q_fixed = np.asarray(fixed_ends.dynamic_pressure, dtype=float)
        rows.append(["free altitude B (ends fixed)", number(fixed_ends.fuel_used, 1),
                     number(fixed_ends.total_time, 1),
                     f"q from {q_fixed.min() / 1e3:.1f} to {q_fixed.max() / 1e3:.1f} kPa, "
                     f"{q_fixed[0] / 1e3:g} kPa at both ends"])
    elif fixed_ends_message:
        rows.append(["free altitude B (ends fixed)", "not flyable", "",
                     fixed_ends_message[:160]])
    best = min((r.fuel_used for r in constant), default=math.nan)
    words = ("The acceleration and the dynamic pressure chosen at every node (paper §IV.D), "
             "|flight-path angle| <= 4 deg, q within the 50-100 kPa corridor where the map "
             "covers it, ends free; the path only visits dynamic pressures where the vehicle "
             "trims with the starting fuel.")
    if math.isfinite(best):
        change = 100.0 * (trajectory.fuel_used / best - 1.0)
        words += f" Against the best constant q: {change:+.2f} % fuel."
    parts = [paragraph(words),
             table(["path", "fuel used [kg]", "time [s]", "note"], rows,
                   table_id="free-altitude"),
             figure_tag(plot_free_altitude(trajectory, constant, fixed_ends=fixed_ends),
                        "Free-altitude path: q(M) and a(M) against the constant-q optima "
                        "(cf. the paper's Fig. 19).", dpi)]
    return "".join(parts)
