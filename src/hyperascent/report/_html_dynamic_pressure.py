"""The report's dynamic-pressure section: the constant-q optima against q (paper Figs. 17-18).

No physics here. :func:`dynamic_pressure_section` tabulates the least fuel of
the study's optimisers at each constant q, with the ram-to-scram transition
of each path when the surrogate is given, draws them against q beside the
free-altitude paths (Fig. 17) and compares the best constant q with the
highest (Fig. 18). For MAX-1B from Mach 4.5 to 7 the paper's values
(:data:`PAPER_MAX1B`) are set beside ours.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from hyperascent.errors import HyperAscentError
from hyperascent.report._html_page import figure_tag, number, paragraph, table
from hyperascent.report._html_study import OPTIMA

__all__ = ["PAPER_MAX1B", "best_by_pressure", "dynamic_pressure_section", "node_modes"]

#: Dalle et al. §IV.D (as transcribed in PHYSICS.md §Trajectories): MAX-1B, Mach 4.5 -> 7,
#: fuel used [kg] at constant q [Pa] (Figs. 17-18: 898 kg at 55 kPa, the best of 11, against
#: 1019 kg at 100 kPa) and on the free-altitude paths of Fig. 19. The tank load is not given.
PAPER_MAX1B = {
    "vehicle": "MAX-1B",
    "mach": (4.5, 7.0),
    "constant": {55e3: 898.0, 100e3: 1019.0},
    "free": {"A": 826.0, "B": 936.0},
    "source": "paper",
}


def best_by_pressure(runs) -> list:
    """Return the least-fuel optimum (of :data:`OPTIMA`) at each dynamic pressure, by q.

    Parameters
    ----------
    runs : sequence of MethodRun
        The study's runs.

    Returns
    -------
    list of MethodRun
        One per dynamic pressure where an optimiser gave a trajectory, in increasing q.
    """
    best: dict = {}
    for run in runs:
        if run.method not in OPTIMA or run.trajectory is None or not math.isfinite(run.fuel_used):
            continue
        key = round(run.dynamic_pressure, 6)
        if key not in best or run.fuel_used < best[key].fuel_used:
            best[key] = run
    return [best[k] for k in sorted(best)]


def node_modes(surrogate, trajectory) -> list[str]:
    """Return the surrogate's engine mode at each node of a path (``""`` where it does not trim).

    Parameters
    ----------
    surrogate : Surrogate
        The fitted map the path was optimised on.
    trajectory : Trajectory
        The path.

    Returns
    -------
    list of str
    """
    q = np.broadcast_to(np.asarray(trajectory.dynamic_pressure, dtype=float),
                        np.shape(trajectory.mach))
    try:
        modes = surrogate.mode(trajectory.mach, trajectory.acceleration,
                               trajectory.fuel_fraction, q)
    except HyperAscentError:
        return [""] * len(trajectory.mach)
    return [str(m) for m in np.atleast_1d(modes)]


def _published(vehicle_name, first) -> dict | None:
    """Return the paper's values if the study is its case (MAX-1B, Mach 4.5 -> 7), else None."""
    start, end = PAPER_MAX1B["mach"]
    if (vehicle_name == PAPER_MAX1B["vehicle"] and math.isclose(first.mach_start, start)
            and math.isclose(first.mach_end, end)):
        return PAPER_MAX1B
    return None


def _compared(best: list) -> tuple[list, str]:
    """Return the best constant q and the highest (the lowest if the best is the highest)."""
    least = min(best, key=lambda r: r.fuel_used)
    other, which = (best[-1], "the highest") if least is not best[-1] else (best[0], "the lowest")
    return sorted([least, other], key=lambda r: r.dynamic_pressure), which


def dynamic_pressure_section(runs, *, free_paths=None, vehicle_name: str | None = None,
                             surrogate=None, dpi: int = 90) -> str:
    """Show the constant-q optima against q and the best q beside the highest.

    Parameters
    ----------
    runs : sequence of MethodRun
        The study's runs (:func:`hyperascent.report.html.run_study`).
    free_paths : mapping of str to Trajectory, optional
        Free-altitude paths (``{"A": ..., "B": ...}``) to show beside them.
    vehicle_name : str, optional
        The study's vehicle: the paper's values are shown for its MAX-1B case.
    surrogate : Surrogate, optional
        The fitted map: the engine mode along each path, and its ram-to-scram
        transition.
    dpi : int
        Resolution of the figures.

    Returns
    -------
    str
        Escaped HTML.
    """
    from hyperascent.report.ascent_figures import (
        plot_ascent_comparison,
        plot_fuel_against_dynamic_pressure,
        plot_schedules_and_mode_boundary,
        ram_to_scram_mach,
    )

    best = best_by_pressure(runs)
    if len(best) < 2:
        return paragraph("The fuel against dynamic pressure needs optima at two or more "
                         "constant dynamic pressures; this study has "
                         f"{len(best)}.", "note")
    free_paths = {k: v for k, v in (free_paths or {}).items() if v is not None}
    published = _published(vehicle_name, best[0])
    least = min(r.fuel_used for r in best)
    modes = {} if surrogate is None else {
        r.dynamic_pressure: node_modes(surrogate, r.trajectory) for r in best}
    header = ["q [kPa]", "optimiser", "fuel [kg]", "time [s]", "against the best q"]
    if surrogate is not None:
        header.append("ram → scram at Mach")
    if published:
        header.append("paper [kg]")
    def row(where, what, trajectory, node_mode, paper):
        cells = [where, what, (number(trajectory.fuel_used), "num"),
                 (number(trajectory.total_time), "num"),
                 f"{100.0 * (trajectory.fuel_used / least - 1.0):+.1f} %"]
        if surrogate is not None:
            switch = ram_to_scram_mach(trajectory.mach, node_mode)
            cells.append(number(switch, 2) if math.isfinite(switch) else "none")
        if published:
            cells.append("" if paper is None else f"{paper:g}")
        return cells

    rows = [row(f"{r.dynamic_pressure / 1e3:g}", r.label, r.trajectory,
                modes.get(r.dynamic_pressure),
                published["constant"].get(r.dynamic_pressure) if published else None)
            for r in best]
    for label, path in free_paths.items():
        q = np.asarray(path.dynamic_pressure, dtype=float)
        rows.append(row(f"{q.min() / 1e3:.0f}–{q.max() / 1e3:.0f}", f"free altitude {label}",
                        path, None if surrogate is None else node_modes(surrogate, path),
                        published["free"].get(label) if published else None))
    words = ("The least fuel of the optimisers at each constant dynamic pressure of the map "
             "(the paper's Fig. 17), and the free-altitude paths beside them. Against the "
             "best: the change from the least fuel at constant q.")
    if published:
        words += (" The paper's values are Dalle et al.'s for MAX-1B from Mach 4.5 to 7 "
                  "(their tank load is not given); the vehicle here is the project's "
                  "MAX-1B preset, so they compare as findings, not digits.")
    compared, which = _compared(best)
    labelled = [dataclasses.replace(r, label=f"q = {r.dynamic_pressure / 1e3:g} kPa")
                for r in compared]
    compared_modes = None if surrogate is None else {
        n.label: modes[r.dynamic_pressure] for n, r in zip(labelled, compared, strict=True)}
    parts = [paragraph(words),
             table(header, rows, table_id="fuel-against-q"),
             figure_tag(plot_fuel_against_dynamic_pressure(best, free_paths=free_paths,
                                                           published=published),
                        "Fuel of the ascent against the constant dynamic pressure, the "
                        "free-altitude paths beside it (cf. the paper's Fig. 17).", dpi),
             figure_tag(plot_ascent_comparison(labelled, modes=compared_modes),
                        f"The best constant q beside {which}: "
                        "cumulative fuel, fuel mass flow in time and the integrand of "
                        "Eq. (14) (cf. the paper's Fig. 18).", dpi)]
    if surrogate is not None and surrogate.modes:
        parts.append(figure_tag(plot_schedules_and_mode_boundary(labelled, surrogate),
                                "The same two ascents: a(M) between the largest trimmed a "
                                "and the ram–scram boundary, ram nodes filled, scram nodes "
                                "open (cf. the paper's Fig. 16).", dpi))
    return "".join(parts)
