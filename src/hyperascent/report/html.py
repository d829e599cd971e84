"""The study report: one self-contained HTML page (``hyperascent report``).

:func:`write_report` writes ``index.html`` with the vehicle (pictures and
summary), the operating map (Figs. 7 and 8, the fuel flow, the points by
outcome and reason), the optimised trajectories against the baselines (a(M),
cumulative fuel, fuel and time of each method), the paper's Table 2 beside
ours, the fuel against dynamic pressure (Figs. 17 and 18) and the
free-altitude paths A and B against the constant-q optima (Fig. 19; maps at
two or more dynamic pressures), the model settings and provenance, and the
validation summary. Figures are embedded as base64 PNG, the style sheet is
inline: the page needs no network and no JavaScript. All text is escaped.

:func:`run_study` runs the optimisers and baselines the page shows.
"""

from __future__ import annotations

import datetime
import platform
from pathlib import Path

from hyperascent.report._html_dynamic_pressure import dynamic_pressure_section
from hyperascent.report._html_free import free_altitude_section, run_fixed_ends, run_free_altitude
from hyperascent.report._html_page import page
from hyperascent.report._html_sections import (
    map_section,
    paper_section,
    provenance_section,
    trajectory_section,
    validation_section,
    vehicle_section,
)
from hyperascent.report._html_simulation import simulation_section
from hyperascent.report._html_study import MethodRun, as_runs, run_study

__all__ = ["REPORT_FILE", "MethodRun", "cached_chemistry_provenance", "run_fixed_ends",
           "run_free_altitude", "run_study", "write_report"]

#: Name of the page inside the output folder.
REPORT_FILE = "index.html"


def cached_chemistry_provenance():
    """Return (description, provenance) of the chemistry table in the cache, or None.

    The map does not record which table its trims used; the newest table in
    this machine's cache (``hyperascent chemistry build``) is the one a map
    built here would have used.

    Returns
    -------
    tuple of (str, dict) or None
    """
    from hyperascent.chemistry.store import ChemistryTableError, cache_directory, load_table

    tables = sorted(cache_directory().glob("h2-air-v*.npz"), key=lambda p: p.stat().st_mtime)
    for path in reversed(tables):
        try:
            record = dict(load_table(path, check_provenance=False).provenance)
        except (ChemistryTableError, OSError, ValueError, KeyError):  # unreadable: not shown
            continue
        return (f"The table in this machine's cache, {path} (the map does not record which "
                "table its trims used).", record)
    return None


def _provenance_rows(vehicle, map_dataset, provenance) -> list:
    from hyperascent.maps.store import package_version

    rows = [("hyperascent version", package_version()),
            ("Python", platform.python_version()),
            ("report written", datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"))]
    if vehicle is not None:
        rows += [("vehicle", vehicle.name), ("vehicle source", vehicle.source),
                 ("vehicle file hash (sha256)", vehicle.file_hash)]
    rows += [(str(k), v) for k, v in (provenance or {}).items()]
    if map_dataset is not None:
        rows += [(f"map: {k}", v) for k, v in map_dataset.attrs.items()]
    return rows


def _same_nodes(free_altitude_runs, runs) -> list:
    """Return the constant-q optima on the free paths' nodes if there are any, else the study's."""
    on_free_nodes = [r for r in free_altitude_runs if r.trajectory is not None]
    return on_free_nodes or runs


def _settings(runs, settings) -> dict:
    known = {}
    if runs:
        nodes = sorted({r.trajectory.nodes for r in runs if r.trajectory is not None})
        known["trajectory methods"] = ", ".join(dict.fromkeys(r.label for r in runs))
        if nodes:
            known["nodes per schedule"] = ", ".join(str(n) for n in nodes)
    return {**known, **(settings or {})}


def write_report(out_dir, vehicle=None, map_dataset=None, trajectories=None, provenance=None,
                 *, settings=None, chemistry="cache", title=None, dpi: int = 90,
                 simulation=None, simulation_message: str = "", free_altitude=None,
                 free_altitude_runs=(), free_altitude_message: str = "",
                 free_altitude_fixed_ends=None, free_altitude_fixed_ends_message: str = "",
                 surrogate=None) -> Path:
    """Write the study report, one self-contained HTML page.

    Parameters
    ----------
    out_dir : str or os.PathLike
        Folder to write ``index.html`` into (created).
    vehicle : hyperascent.Vehicle, optional
        The vehicle: its views and summary.
    map_dataset : xarray.Dataset, optional
        The operating map (:func:`hyperascent.maps.load_map`).
    trajectories : sequence of MethodRun, or mapping of str to Trajectory, optional
        The runs of :func:`run_study`, or label -> trajectory (its q, Mach
        range and starting fuel read off its nodes).
    provenance : dict, optional
        More provenance rows (the study folder, the surrogate's fit).
    settings : dict, optional
        Model settings to list (surrogate degree, scram only, ...); the
        methods and node counts of ``trajectories`` are added.
    chemistry : "cache", tuple of (str, dict), or None
        The chemistry table's (description, provenance); ``"cache"`` (default):
        the table in this machine's cache, if there is one
        (:func:`cached_chemistry_provenance`); None: not known.
    title : str, optional
        Page title; default from the vehicle or map name.
    dpi : int
        Resolution of the embedded figures [dots per inch].
    simulation : Simulation, optional
        A schedule flown in time (:func:`hyperascent.simulate`): the
        time-domain check section.
    simulation_message : str
        Why there is no simulation, or what stopped it.
    free_altitude : Trajectory, optional
        The free-altitude path (:func:`run_free_altitude`): the free-altitude section.
    free_altitude_runs : sequence of MethodRun
        The constant-q direct optima it is compared with (:func:`run_free_altitude`).
    free_altitude_message : str
        Why there is no free-altitude path.
    free_altitude_fixed_ends : Trajectory, optional
        The free-altitude path with q fixed at both ends (:func:`run_fixed_ends`,
        the paper's trajectory B).
    free_altitude_fixed_ends_message : str
        Why there is no such path.
    surrogate : Surrogate, optional
        The fitted map of the study: the engine mode along each path (the
        ram-to-scram transition in the dynamic-pressure section).

    Returns
    -------
    pathlib.Path
        The page written, ``out_dir/index.html``.
    """
    runs = as_runs(trajectories)
    if chemistry == "cache":
        chemistry = cached_chemistry_provenance()
    name = vehicle.name if vehicle is not None else (
        None if map_dataset is None else map_dataset.attrs.get("vehicle_name"))
    title = title or f"HyperAscent study report{f': {name}' if name else ''}"
    sections = [
        ("vehicle", "The vehicle", vehicle_section(vehicle, map_dataset, dpi)),
        ("maps", "The operating map", map_section(map_dataset, dpi)),
        ("trajectories", "Optimised trajectories and baselines", trajectory_section(runs, dpi)),
        ("table2", "Table 2: ours beside the paper's", paper_section(runs, name)),
        ("dynamic-pressure", "Fuel against dynamic pressure",
         dynamic_pressure_section(
             _same_nodes(free_altitude_runs, runs),
             free_paths={"A": free_altitude, "B": free_altitude_fixed_ends},
             vehicle_name=name, surrogate=surrogate, dpi=dpi)),
        ("free-altitude", "Free altitude",
         free_altitude_section(free_altitude, free_altitude_runs, free_altitude_message, dpi,
                               fixed_ends=free_altitude_fixed_ends,
                               fixed_ends_message=free_altitude_fixed_ends_message)),
        ("simulation", "Time-domain check", simulation_section(simulation, simulation_message)),
        ("provenance", "Model settings and provenance",
         provenance_section(_provenance_rows(vehicle, map_dataset, provenance),
                            _settings(runs, settings), chemistry)),
        ("validation", "Validation", validation_section()),
    ]
    subtitle = ("Minimum-fuel ascent from first principles (after Dalle, Torrez, Driscoll & "
                "Bolender). Written by hyperascent report.")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / REPORT_FILE
    path.write_text(page(title, subtitle, sections), encoding="utf-8")
    return path
