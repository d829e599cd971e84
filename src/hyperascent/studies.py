"""The paper's studies by name: the vehicle, map grid and schedules of each (§IV.B-D).

:data:`PAPER_STUDIES` holds them; :func:`run_paper_study` runs one end to end
(:func:`hyperascent.study.run_ascent_study`: map into a resumable store,
surrogate, optimisers and baselines at every dynamic pressure, free altitude,
the time-domain check, the report) and sets the paper's published fuel beside
ours. ``hyperascent study NAME`` is the command line of it.

======================  ======================================================
``table2``              MAX-1A, Mach 7 -> 13 at q = 50 (tanks 70 %), 75, 100
                        and 125 kPa (full tanks), scram mode on the paper's
                        map grid (Mach 7:13:13, a 0:6:7, fuel 0:1:11): Table 2
``dynamic-pressure``    MAX-1B, Mach 4.5 -> 7 through the ram-scram transition
                        at the 11 dynamic pressures 50-100 kPa of Fig. 17, with
                        the free-altitude paths A and B of Fig. 19 (Figs. 16-19)
``demo``                what ``hyperascent demo`` runs (MAX-1A, 100 kPa, Mach 7
                        -> 10, half tanks, a coarse grid)
======================  ======================================================

The full grids are the paper's and take hours to days on two cores (a ram-mode
trim takes 1-2 minutes); a smaller grid (fewer dynamic pressures, Mach numbers
or accelerations) is a :func:`dataclasses.replace` of the study's ``grid``, and
an earlier map of the same vehicle seeds the store (``seed_from``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from hyperascent.errors import InputError
from hyperascent.study import DEMO_GRID, StudyGrid, run_ascent_study

__all__ = ["PAPER_STUDIES", "PaperStudy", "paper_comparison", "run_paper_study"]


@dataclass(frozen=True)
class PaperStudy:
    """One of the paper's studies.

    Attributes
    ----------
    name : str
        Its name (``hyperascent study NAME``).
    title : str
        One line: what it flies and which of the paper's tables or figures it is.
    vehicle : str
        The preset it flies.
    grid : StudyGrid
        The map grid and the schedules.
    tanks : dict
        Fuel fraction at the start [-] by dynamic pressure [Pa] where the paper
        gives one; other dynamic pressures start with ``grid.fuel_fraction_start``.
    """

    name: str
    title: str
    vehicle: str
    grid: StudyGrid
    tanks: dict = field(default_factory=dict)

    def with_grid(self, **changes) -> PaperStudy:
        """Return the study on a changed grid (fields of :class:`StudyGrid`).

        A new ``dynamic_pressure`` without a ``fuel_fraction_start`` takes the
        paper's tank load at each q (:attr:`tanks`), else the grid's first one.
        """
        grid = dataclasses.replace(self.grid, **changes)
        if "dynamic_pressure" in changes and "fuel_fraction_start" not in changes:
            default = self.grid.fuel_fraction_starts[0]
            grid = dataclasses.replace(grid, fuel_fraction_start=tuple(
                self.tanks.get(q, default) for q in grid.dynamic_pressures))
        return dataclasses.replace(self, grid=grid)


def _axis(start: float, stop: float, num: int) -> tuple:
    return tuple(float(x) for x in np.linspace(start, stop, num))


#: The paper's Table 2 loads: 70 % at 50 kPa (the vehicle cannot accelerate full), else full.
_TABLE2_TANKS = {50e3: 0.7, 75e3: 1.0, 100e3: 1.0, 125e3: 1.0}

PAPER_STUDIES = {
    "table2": PaperStudy(
        "table2", "MAX-1A, Mach 7 -> 13 at q = 50 (tanks 70 %), 75, 100, 125 kPa, scram mode "
        "(Table 2)", "max1a",
        StudyGrid(mach=_axis(7.0, 13.0, 13), acceleration=_axis(0.0, 6.0, 7),
                  fuel_fraction=_axis(0.0, 1.0, 11),
                  dynamic_pressure=tuple(_TABLE2_TANKS),
                  fuel_fraction_start=tuple(_TABLE2_TANKS.values()), nodes=31,
                  simulation_nodes=3, constant_accelerations=(1.0, 2.0, 3.0, 4.0),
                  engine_mode="scram", stop_at_limit=True),
        tanks=_TABLE2_TANKS),
    "dynamic-pressure": PaperStudy(
        "dynamic-pressure", "MAX-1B, Mach 4.5 -> 7 through the ram-scram transition at 11 "
        "dynamic pressures 50-100 kPa, free altitude A and B (Figs. 16-19)", "max1b",
        # a to 10 m/s^2: at 100 kPa the envelope reaches 9 m/s^2 (docs/studies.md)
        StudyGrid(mach=_axis(4.5, 7.0, 6), acceleration=_axis(0.0, 10.0, 11),
                  fuel_fraction=(0.3, 0.5), dynamic_pressure=_axis(50e3, 100e3, 11),
                  fuel_fraction_start=0.5, nodes=26, simulation_nodes=6,
                  constant_accelerations=(1.0, 2.0), engine_mode="auto", stop_at_limit=True,
                  free_altitude_bounds=(50e3, 100e3), spacing="mach")),
    "demo": PaperStudy(
        "demo", "MAX-1A, Mach 7 -> 10 at q = 100 kPa, half tanks, a coarse grid (what "
        "hyperascent demo runs)", "max1a", DEMO_GRID),
}


def _study(name: str) -> PaperStudy:
    if name not in PAPER_STUDIES:
        raise InputError("study", name, "one of " + ", ".join(PAPER_STUDIES))
    return PAPER_STUDIES[name]


def _ours(result: dict, q: float, fuel: float | None, label) -> float | None:
    """Our fuel [kg] of the methods at (q, tanks; None: any): the least optimum, or one label."""
    from hyperascent.report._html_study import OPTIMA

    rows = [m for m in result["methods"] if math.isclose(m["dynamic_pressure_Pa"], q)
            and (fuel is None or math.isclose(m["fuel_fraction_start"], fuel))
            and m["fuel_used_kg"] is not None]
    if label == "optimum":
        rows = [m for m in rows if m["method"] in OPTIMA]
    else:
        rows = [m for m in rows if m["label"] == label]
    return min((m["fuel_used_kg"] for m in rows), default=None)


def paper_comparison(name: str, result: dict) -> list[dict]:
    """Set the paper's published fuel beside ours, for a study's result.

    Parameters
    ----------
    name : str
        The study (:data:`PAPER_STUDIES`).
    result : dict
        What :func:`run_paper_study` (or :func:`~hyperascent.study.run_ascent_study`
        on the study's grid) returned.

    Returns
    -------
    list of dict
        One row per published value: ``what`` (the row and column of the
        paper's table or figure), ``paper_kg``, ``ours_kg`` (None where this
        run does not have the case: another Mach range, q or tank load, or a
        schedule the vehicle cannot fly) and ``difference`` (ours over the
        paper's minus one). Empty for a study without published values.
    """
    from hyperascent.report._html_dynamic_pressure import PAPER_MAX1B
    from hyperascent.report._html_paper import PAPER_CASES, PAPER_TABLE2

    rows = []

    def add(what, paper, ours):
        difference = None if ours is None else ours / paper - 1.0
        rows.append({"what": what, "paper_kg": paper, "ours_kg": ours, "difference": difference})

    if name == "table2":
        labels = {"minimum fuel": "optimum", "maximum a": "max_acceleration"}
        for row, published in PAPER_TABLE2.items():
            for paper, (q, fuel, start, end) in zip(published, PAPER_CASES, strict=True):
                if paper is None:
                    continue
                same = result["mach"] == [start, end]
                label = labels.get(row, row.replace("a = ", "constant a = "))
                ours = _ours(result, q, fuel, label) if same else None
                add(f"{row}, {q / 1e3:g} kPa, tanks {fuel:.0%}", paper, ours)
    elif name == "dynamic-pressure":
        same = result["mach"] == list(PAPER_MAX1B["mach"])
        for q, paper in PAPER_MAX1B["constant"].items():  # the paper gives no tank load
            ours = _ours(result, q, None, "optimum") if same else None
            add(f"optimum at constant q = {q / 1e3:g} kPa", paper, ours)
        for path, paper in PAPER_MAX1B["free"].items():
            ours = result.get("free_altitude", {}).get(path, {}).get("fuel_used_kg")
            add(f"free altitude, path {path}", paper, ours if same else None)
    return rows


def run_paper_study(name: str, out_dir, *, study: PaperStudy | None = None, **options) -> dict:
    """Run one of the paper's studies end to end and set the paper's values beside ours.

    Parameters
    ----------
    name : str
        A key of :data:`PAPER_STUDIES`.
    out_dir : str or os.PathLike
        The study folder (created; an earlier run there resumes from its store).
    study : PaperStudy, optional
        The study with a changed grid (:meth:`PaperStudy.with_grid`); default
        the paper's.
    **options
        Passed to :func:`hyperascent.study.run_ascent_study` (``workers``,
        ``executor``, ``progress``, ``trim_function``, ``seed_from``).

    Returns
    -------
    dict
        The study's result (:func:`~hyperascent.study.run_ascent_study`) with
        ``study`` (its name and title) and ``paper`` (:func:`paper_comparison`).

    Raises
    ------
    InputError
        If ``name`` is not a study, or the grid is out of range.
    """
    import json
    from pathlib import Path

    study = study or _study(name)
    if study.name != name:
        raise InputError("study", study.name, f"the study named {name!r}")
    result = run_ascent_study(out_dir, study.vehicle, study.grid, **options)
    result["study_name"] = study.name
    result["study_title"] = study.title
    result["paper"] = paper_comparison(study.name, result)
    (Path(out_dir) / "study.json").write_text(json.dumps(result, indent=2, allow_nan=False),
                                              encoding="utf-8")
    return result
