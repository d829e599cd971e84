"""The ascent study end to end (``hyperascent demo``): its plumbing, on the analytic trim double.

``map_toy_trim.toy_trim`` stands in for the trim (a TEST DOUBLE, not physics),
so every stage runs in seconds: map into a SQLite store, surrogate, the
optimisers and baselines, the time-domain check, the report and study.json.
The real demo on MAX-1A is the slow test at the end.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from map_toy_trim import toy_trim

from hyperascent import cli_demo
from hyperascent.errors import InputError
from hyperascent.maps import load_map
from hyperascent.study import DEMO_GRID, StudyGrid, run_ascent_study

GRID = StudyGrid(mach=(8.0, 9.0, 10.0), acceleration=(0.5, 1.0, 2.0, 3.0),
                 fuel_fraction=(0.0, 0.5, 1.0), fuel_fraction_start=1.0, nodes=9,
                 simulation_nodes=3)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    result = run_ascent_study(out, "max1a", GRID, executor="serial", progress=False,
                              trim_function=toy_trim)
    return out, result


def test_the_folder_holds_every_product(study):
    out, result = study
    for name in ("vehicle.toml", "study.sqlite", "map.nc", "surrogate.nc", "study.json",
                 "report/index.html"):
        assert (out / name).is_file(), name
    assert json.loads((out / "study.json").read_text())["trims"] == 36
    ds = load_map(out / "map.nc")
    assert ds.sizes["mach"] == 3 and ds.sizes["acceleration"] == 4
    assert result["trims"] == 36 and 0 < result["trimmed"] <= 36


def test_every_method_flies_and_the_optima_are_no_worse_than_the_baselines(study):
    _, result = study
    fuel = {run["label"]: run["fuel_used_kg"] for run in result["methods"]}
    optima = [v for k, v in fuel.items() if k in ("direct", "sequential")]
    assert len(optima) == 2 and all(np.isfinite(optima))
    assert abs(optima[0] - optima[1]) <= 1e-3 * optima[0]
    baselines = [v for k, v in fuel.items() if k.startswith("constant") and v is not None]
    assert baselines and min(optima) <= min(baselines) * (1 + 1e-6)


def test_the_time_domain_check_agrees_with_the_surrogate(study):
    """The toy's fuel flow is linear in ER, hence smooth: Simpson in time and Eq. 15 agree."""
    _, result = study
    check = result["simulation"]
    assert check["trims"] == 2 * GRID.simulation_nodes - 1 == check["converged"]
    assert check["fuel_used_kg"] == pytest.approx(check["predicted_fuel_used_kg"], rel=0.02)
    assert check["time_s"] == pytest.approx(check["predicted_time_s"], rel=1e-3)


def test_the_report_shows_the_check(study):
    out, result = study
    page = (out / "report" / "index.html").read_text()
    assert 'id="simulation-summary"' in page and 'id="simulation-samples"' in page
    assert f"{result['simulation']['fuel_used_kg']:.1f}" in page


def test_a_rerun_resumes_from_the_store(study, monkeypatch):
    """Nothing is recomputed: the trim function is not called for the map again."""
    out, first = study
    calls = []

    def counting(*args, **kwargs):
        calls.append(kwargs.get("mach"))
        return toy_trim(*args, **kwargs)

    again = run_ascent_study(out, "max1a", GRID, executor="serial", progress=False,
                             trim_function=counting)
    assert len(calls) == 2 * GRID.simulation_nodes - 1  # the check's trims only
    assert again["methods"] == first["methods"]


def test_the_study_on_the_lift_polar(study, tmp_path):
    """grid.lift_polar: the optimisers run on LiftPolar of the same surrogate (study.json says
    so), the map and surrogate files are the plain study's, the optima still agree, and the
    direct optimum is the library's on LiftPolar of the saved surrogate."""
    from dataclasses import replace

    from hyperascent.trajectory import LiftPolar, Surrogate, optimize_ascent

    out, plain = study
    result = run_ascent_study(tmp_path, "max1a", replace(GRID, lift_polar=True),
                              executor="serial", progress=False, trim_function=toy_trim,
                              seed_from=out / "map.nc")
    assert result["lift_polar"] is True and plain["lift_polar"] is False
    fuel = {run["label"]: run["fuel_used_kg"] for run in result["methods"]}
    assert abs(fuel["direct"] - fuel["sequential"]) <= 1e-3 * fuel["direct"]
    polar = LiftPolar(Surrogate.load(tmp_path / "surrogate.nc"))
    expected = optimize_ascent(polar, 8.0, 10.0, GRID.dynamic_pressures[0], 1.0, nodes=9)
    assert fuel["direct"] == pytest.approx(expected.fuel_used, rel=1e-6)


def test_bad_grid_is_named():
    with pytest.raises(InputError, match=r"grid\.fuel_fraction_start"):
        run_ascent_study("unused", "max1a", StudyGrid(fuel_fraction=(0.0, 0.5),
                                                      fuel_fraction_start=0.8))
    with pytest.raises(InputError, match=r"grid\.mach"):
        run_ascent_study("unused", "max1a", StudyGrid(mach=(8.0,)))
    with pytest.raises(InputError, match=r"grid\.fuel_fraction .*two or more fuel fractions"):
        run_ascent_study("unused", "max1a", StudyGrid(fuel_fraction=(0.5,),
                                                      fuel_fraction_start=0.5,
                                                      lift_polar=True))
    with pytest.raises(InputError, match=r"grid\.lift_polar"):
        run_ascent_study("unused", "max1a", StudyGrid(lift_polar="yes"))


def test_demo_json_from_the_command_line(tmp_path, capsys, monkeypatch):
    """``hyperascent demo --json``: the study's summary as JSON (toy trims, small grid)."""
    import hyperascent.study as study_module

    real = study_module.run_ascent_study

    def small(out, vehicle, grid, **kwargs):
        assert grid == DEMO_GRID
        return real(out, vehicle, GRID, executor="serial", progress=False,
                    trim_function=toy_trim)

    monkeypatch.setattr(study_module, "run_ascent_study", small)
    assert cli_demo._command_demo is not None
    from hyperascent.cli import main

    assert main(["demo", "--out", str(tmp_path / "d"), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["vehicle"] == "MAX-1A" and payload["trims"] == 36
    assert (tmp_path / "d" / "report" / "index.html").is_file()


@pytest.mark.slow
def test_the_real_demo_on_max1a(tmp_path):
    """The README's main job on the real model: the study trims and flies (minutes)."""
    result = run_ascent_study(tmp_path, "max1a", DEMO_GRID, progress=False)
    assert result["trimmed"] >= DEMO_GRID.points // 2
    fuel = {run["label"]: run["fuel_used_kg"] for run in result["methods"]}
    assert fuel["direct"] is not None and fuel["direct"] > 0
    assert result["simulation"] is not None


def test_a_method_that_cannot_fly_is_null_in_strict_json(tmp_path):
    """A schedule the library refuses (a constant deceleration: no ascent) reports None with
    its message, and study.json is strict JSON."""
    grid = StudyGrid(mach=(8.0, 9.0), acceleration=(0.5, 1.0), fuel_fraction=(0.0, 1.0),
                     fuel_fraction_start=1.0, nodes=5, simulation_nodes=2,
                     constant_accelerations=(1.0, -1.0))
    result = run_ascent_study(tmp_path, "max1a", grid, executor="serial", progress=False,
                              trim_function=toy_trim)
    text = (tmp_path / "study.json").read_text()
    assert "NaN" not in text
    loaded = json.loads(text)
    fuel = {run["label"]: run["fuel_used_kg"] for run in loaded["methods"]}
    assert fuel["direct"] is not None and fuel["direct"] > 0
    refused = [run for run in loaded["methods"] if run["fuel_used_kg"] is None]
    assert [run["label"] for run in refused] == ["constant a = -1 m/s^2"]
    assert refused[0]["error"] and refused[0]["time_s"] is None
    assert result["methods"] == loaded["methods"]
