"""The sections of the report page, each a function returning escaped HTML.

No physics here: the vehicle's pictures and summary, the operating map's
figures and outcome counts, the trajectories of each method, the paper's
Table 2 beside ours, the settings and provenance, the validation summary.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from hyperascent.report._html_page import (
    NOT_COMPUTED,
    figure_tag,
    number,
    paragraph,
    table,
    text,
)

__all__ = ["map_section", "paper_section", "provenance_section", "trajectory_section",
           "validation_section", "vehicle_section"]


def _value(value) -> str:
    if isinstance(value, float | np.floating):
        return f"{float(value):.6g}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {_value(v)}" for k, v in value.items())
    if isinstance(value, list | tuple | np.ndarray):
        return ", ".join(_value(v) for v in value)
    return str(value)


def _key_value_table(items, table_id: str, header=("quantity", "value")) -> str:
    return table(list(header), [[k, _value(v)] for k, v in items], table_id=table_id)


# ---------------------------------------------------------------------- vehicle


def vehicle_section(vehicle, map_dataset, dpi: int) -> str:
    """Show the vehicle: its summary (``vehicle show``) and top, bottom, side, flowpath views."""
    if vehicle is None:
        return paragraph("No vehicle was given: pass one (hyperascent report --vehicle NAME, "
                         "or a vehicle.toml in the study folder) to see it here.", "note")
    from hyperascent.report.vehicle_figures import (
        plot_bottom_view,
        plot_flowpath,
        plot_side_view,
        plot_top_view,
    )
    from hyperascent.report.vehicle_summary import STATION_NAMES, vehicle_summary

    parts = []
    expected = None if map_dataset is None else map_dataset.attrs.get("vehicle_file_hash")
    if expected and not str(vehicle.file_hash).startswith(str(expected)):
        parts.append(paragraph(
            f"The map was built for vehicle {map_dataset.attrs.get('vehicle_name', '?')} "
            f"(file hash {str(expected)[:12]}), not this file (hash "
            f"{vehicle.file_hash[:12]}): the pictures show {vehicle.name}, the map and the "
            "trajectories belong to the other vehicle.", "note"))
    summary = vehicle_summary(vehicle)
    about = summary["vehicle"]
    parts.append(paragraph(f"{about['name']}: {about['description']} ({about['source']}, "
                           f"file hash {about['file_hash'][:12]})"))
    rows = []
    for group in ("dimensions", "flowpath", "mass"):
        rows += [(f"{group}: {k}", v) for k, v in summary[group].items()]
    rows += [(f"station {n}, {STATION_NAMES.get(int(n), '')}: distance_aft_m", d)
             for n, d in summary["stations_distance_aft_m"].items()]
    parts.append(_key_value_table(rows, "vehicle-summary"))
    mesh = vehicle.mesh()
    parts += [figure_tag(plot_top_view(vehicle, mesh), f"{vehicle.name}, upper view", dpi),
              figure_tag(plot_bottom_view(vehicle, mesh),
                         f"{vehicle.name}, lower view (propulsive surfaces shaded)", dpi),
              figure_tag(plot_side_view(vehicle, mesh), f"{vehicle.name}, side view", dpi),
              figure_tag(plot_flowpath(vehicle), f"{vehicle.name}, flowpath and stations", dpi)]
    return "\n".join(parts)


# ---------------------------------------------------------------------- maps


def _axis_rows(ds) -> list:
    rows = []
    for name, unit, factor in (("dynamic_pressure", "kPa", 1e-3), ("fuel_fraction", "-", 1.0),
                               ("mach", "-", 1.0), ("acceleration", "m/s^2", 1.0)):
        values = np.asarray(ds[name].values, dtype=float) * factor
        rows.append([f"{name} [{unit}]", int(values.size),
                     ", ".join(f"{v:g}" for v in values)])
    return rows


def _has_trim_variables(ds) -> bool:
    return all(name in ds and np.any(np.isfinite(np.asarray(ds[name].values, dtype=float)))
               for name in ("equivalence_ratio", "alpha", "elevon"))


def map_section(ds, dpi: int) -> str:
    """Show the map: its grid, its points by outcome and reason, Figs. 7 and 8, fuel flow."""
    if ds is None:
        return paragraph("No operating map was given.", "note")
    from hyperascent.maps.summary import summarize
    from hyperascent.report._html_figures import plot_fuel_flow_map
    from hyperascent.report.map_figures import (
        plot_dynamic_pressure_corridor,
        plot_operating_map,
    )

    summary = summarize(ds)
    parts = [table(["axis", "values", "grid"], _axis_rows(ds), table_id="map-grid")]
    rows = [["trimmed", "converged", summary.trimmed]]
    rows += [["infeasible", reason, count] for reason, count in summary.infeasible.items()]
    rows += [["failed", reason, count] for reason, count in summary.failed.items()]
    if summary.interior:
        rows.append(["interior", "envelope refinement inside the envelope (not trimmed)",
                     summary.interior])
    rows.append(["total", "", summary.total])
    parts.append(table(["outcome", "reason", "points"], rows, table_id="map-outcomes",
                       caption="points of the map by outcome and reason"))
    parts.append(figure_tag(plot_dynamic_pressure_corridor(ds=ds),
                            "dynamic-pressure corridor and the map's (Mach, altitude) points "
                            "(paper Fig. 7)", dpi))
    trim_variables = _has_trim_variables(ds)
    enough = ds.sizes["mach"] >= 2 and ds.sizes["acceleration"] >= 2
    for q in np.asarray(ds["dynamic_pressure"].values, dtype=float):
        if trim_variables and enough:
            parts.append(figure_tag(plot_operating_map(ds, dynamic_pressure=float(q)),
                                    f"trim at q = {q / 1e3:g} kPa: ER, alpha, elevon "
                                    "(paper Fig. 8)", dpi))
        parts.append(figure_tag(plot_fuel_flow_map(ds, float(q)),
                                f"fuel mass flow of the map at q = {q / 1e3:g} kPa", dpi))
    if not trim_variables:
        parts.append(paragraph("The map holds no angle of attack, equivalence ratio or elevon "
                               "values, so the Fig. 8 trim contours are not drawn.", "small"))
    return "\n".join(parts)


# ---------------------------------------------------------------------- trajectories


def _by_pressure(runs) -> dict:
    groups = defaultdict(list)
    for run in runs:
        groups[round(run.dynamic_pressure, 6)].append(run)
    return dict(sorted(groups.items()))


def _method_row(run) -> list:
    if run.trajectory is None:
        return [run.label, NOT_COMPUTED, NOT_COMPUTED, "", "", (run.error, "bad")]
    t = run.trajectory
    return [run.label, (number(t.fuel_used), "num"), (number(t.total_time), "num"),
            "yes" if t.converged else ("no", "bad"), t.nodes,
            f"{t.message} ({run.seconds:.1f} s)" if math.isfinite(run.seconds) else t.message]


def trajectory_section(runs, dpi: int) -> str:
    """Per dynamic pressure: a(M) and cumulative fuel of each method, and their fuel and time."""
    if not runs:
        return paragraph("No trajectories were given.", "note")
    from hyperascent.report._html_figures import plot_schedules

    parts = []
    for q, group in _by_pressure(runs).items():
        first = group[0]
        parts.append(f"<h3>q = {text(f'{q / 1e3:g}')} kPa, Mach {first.mach_start:g} → "
                     f"{first.mach_end:g}, tanks {first.fuel_fraction_start:.0%} full at the "
                     "start</h3>")
        parts.append(figure_tag(plot_schedules(group),
                                f"acceleration schedules and cumulative fuel at q = "
                                f"{q / 1e3:g} kPa", dpi))
        parts.append(table(["trajectory", "fuel [kg]", "time [s]", "converged", "nodes",
                            "optimiser"], [_method_row(r) for r in group],
                           table_id=f"methods-q{q / 1e3:g}kPa"))
    return "\n".join(parts)


# ---------------------------------------------------------------------- paper


def paper_section(runs, vehicle_name: str | None) -> str:
    """Show the paper's Table 2 with ours beside it where the study ran the same case."""
    from hyperascent.report._html_paper import PAPER_VEHICLE, table2_header, table2_rows

    parts = [paragraph(
        "Fuel used [kg], MAX-1A, Mach 7 → 13 (Dalle et al., Table 2; at 50 kPa the tanks "
        "start 70 % full). Ours are filled in only where the study ran the same case (the "
        "same dynamic pressure, Mach 7 → 13, the same fuel at the start); elsewhere "
        "\"not computed\". In brackets: ours against the paper's. \"–\": the paper has "
        "no value (the acceleration cannot be held).")]
    if vehicle_name and vehicle_name != PAPER_VEHICLE:
        parts.append(paragraph(f"The study's vehicle is {vehicle_name}, not the paper's "
                               f"{PAPER_VEHICLE}: its numbers are not a like-for-like "
                               "comparison.", "note"))
    parts.append(table(table2_header(), table2_rows(runs), table_id="table2"))
    return "\n".join(parts)


# ---------------------------------------------------------------------- provenance


def provenance_section(rows, settings, chemistry) -> str:
    """Model settings, provenance (version, vehicle hash, map attributes) and chemistry table."""
    parts = ["<h3>model settings</h3>",
             _key_value_table(settings.items(), "settings", ("setting", "value"))
             if settings else paragraph("No settings were recorded.", "small"),
             "<h3>provenance</h3>", _key_value_table(rows, "provenance", ("item", "value")),
             "<h3>chemistry table</h3>"]
    if chemistry is None:
        parts.append(paragraph("Not known: the map does not record the chemistry table its "
                               "trims used, and no table was found in this machine's cache.",
                               "small"))
    else:
        where, record = chemistry
        parts.append(paragraph(where, "small"))
        parts.append(_key_value_table(sorted(record.items()), "chemistry", ("item", "value")))
    return "\n".join(parts)


# ---------------------------------------------------------------------- validation


def validation_section() -> str:
    """Show the headline validation results, each with its reference and its test."""
    from hyperascent.report._html_validation import VALIDATION, VALIDATION_DOC

    rows = [[v.model, v.reference, v.tolerance, v.measured, (v.test, "code")]
            for v in VALIDATION]
    return "\n".join([
        paragraph(f"Selected rows of {VALIDATION_DOC} (every model, with its data files and "
                  "their citations, is there). The tests named assert the tolerances."),
        table(["model", "reference", "tolerance asserted", "measured", "test"], rows,
              table_id="validation")])
