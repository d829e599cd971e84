"""The paper's studies by name (``hyperascent.studies``, ``hyperascent study``), on the toy trim.

``map_toy_trim.toy_trim`` stands in for the trim (a TEST DOUBLE, not physics):
these tests are about the plumbing of a study over several dynamic pressures
(one map, the optima at each q, free altitude, the check of the least-fuel
optimum, the paper's values beside ours), not about its numbers.
"""

from __future__ import annotations

import json
import math
import re

import pytest
from map_toy_trim import toy_trim

from hyperascent.errors import InputError
from hyperascent.maps import runner as runner_module
from hyperascent.studies import PAPER_STUDIES, paper_comparison, run_paper_study
from hyperascent.study import StudyGrid, run_ascent_study

#: A small grid spanning three dynamic pressures, with free altitude.
GRID = StudyGrid(mach=(8.0, 9.0, 10.0), acceleration=(0.5, 1.0, 2.0, 3.0),
                 fuel_fraction=(0.0, 0.5, 1.0), dynamic_pressure=(60e3, 80e3, 100e3),
                 fuel_fraction_start=(1.0, 0.5, 1.0), nodes=9, simulation_nodes=2,
                 free_altitude_bounds=(60e3, 100e3), spacing="mach")


def toy(out, grid=GRID, **kwargs):
    return run_ascent_study(out, "max1a", grid, executor="serial", progress=False,
                            trim_function=toy_trim, **kwargs)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    return out, toy(out)


def test_one_map_the_optima_at_every_q_and_the_least_fuel_one_flown(study):
    out, result = study
    assert result["trims"] == GRID.points == 108
    assert result["dynamic_pressures_Pa"] == [60e3, 80e3, 100e3]
    starts = {m["dynamic_pressure_Pa"]: m["fuel_fraction_start"] for m in result["methods"]}
    assert starts == {60e3: 1.0, 80e3: 0.5, 100e3: 1.0}
    optima = [m for m in result["methods"] if m["method"] in ("direct", "sequential",
                                                              "dynamic_programming")
              and m["fuel_used_kg"] is not None]
    assert {m["dynamic_pressure_Pa"] for m in optima} == {60e3, 80e3, 100e3}
    least = min(optima, key=lambda m: m["fuel_used_kg"])
    assert result["best"]["fuel_used_kg"] == least["fuel_used_kg"]
    assert result["best"]["dynamic_pressure_Pa"] == least["dynamic_pressure_Pa"]
    check = result["simulation"]
    assert check["dynamic_pressure_Pa"] == least["dynamic_pressure_Pa"]
    assert check["trims"] == 3 == check["converged"]
    assert result["dynamic_pressure_Pa"] == least["dynamic_pressure_Pa"]
    assert json.loads((out / "study.json").read_text()) == result


def test_free_altitude_paths_stay_in_the_corridor_and_b_holds_the_top_at_both_ends(study):
    _, result = study
    a, b = result["free_altitude"]["A"], result["free_altitude"]["B"]
    for path in (a, b):
        assert path["fuel_used_kg"] is not None, path["message"]
        assert all(60e3 - 1e-6 <= q <= 100e3 + 1e-6 for q in path["dynamic_pressure_Pa"])
    assert b["dynamic_pressure_Pa"][0] == pytest.approx(100e3)
    assert b["dynamic_pressure_Pa"][-1] == pytest.approx(100e3)
    assert a["fuel_used_kg"] <= b["fuel_used_kg"] * (1 + 1e-6)  # fewer constraints
    for path in (a, b):  # each priced with its own turns' lift too (MAX-1A's empty mass)
        assert "mass_ratio_range" in path, path.get("turns_message")
        low, high = path["mass_ratio_range"]  # the toy's paths turn hard: some nodes off it
        assert 0.0 < low <= high and path["nodes_off_the_map"] >= 0
        assert (path["fuel_with_turns_kg"] is None) == (path["nodes_off_the_map"] > 0)
    # and both optimised on their own turns (the normal balance inside the solver): the
    # fuel is its own normal balance, every node within the map's reach. (On this coarse
    # toy map SLSQP may not improve on its first start, the own-turn optimum at 100 kPa,
    # which is then the answer, not converged; the solver's optimality is checked on the
    # synthetic vehicle, tests/unit/trajectory/test_free_own_turn.py.)
    for name in ("A (own turn)", "B (own turn)"):
        path = result["free_altitude"][name]
        assert path["fuel_used_kg"] is not None, path["message"]
        assert "at the top q" in path["message"]
        assert path["nodes_off_the_map"] == 0
        assert path["fuel_with_turns_kg"] == pytest.approx(path["fuel_used_kg"], rel=1e-9)
        assert all(60e3 - 1e-6 <= q <= 100e3 + 1e-6 for q in path["dynamic_pressure_Pa"])
    assert result["free_altitude"]["B (own turn)"]["dynamic_pressure_Pa"][0] == pytest.approx(
        100e3)


def test_the_report_holds_the_dynamic_pressure_and_free_altitude_sections(study):
    out, _ = study
    page = (out / "report" / "index.html").read_text()
    assert 'id="fuel-against-q"' in page and 'id="dynamic-pressure"' in page
    assert "free altitude B" in page
    assert "surrogate error between q lines" in page
    assert re.search(r"80 kPa \d+\.\d %", page)  # its one interior q line, held out


def test_a_larger_study_seeded_from_a_smaller_map_trims_only_its_new_points(study, tmp_path):
    small_out, _ = study
    calls = []

    def counting(*args, **kwargs):
        calls.append((kwargs["dynamic_pressure"], kwargs["mach"]))
        return toy_trim(*args, **kwargs)

    wider = StudyGrid(**{**GRID.__dict__, "dynamic_pressure": (60e3, 80e3, 100e3, 120e3),
                         "fuel_fraction_start": 1.0, "simulation_nodes": 0})
    result = run_ascent_study(tmp_path, "max1a", wider, executor="serial", progress=False,
                              trim_function=counting, seed_from=small_out / "map.nc")
    assert result["seeded"] == 108 and result["trims"] == 144
    assert {q for q, _ in calls} == {120e3} and len(calls) == 36
    assert result["simulation"] is None and "not asked for" in result["simulation_message"]


def test_the_paper_studies_are_the_papers_grids():
    table2 = PAPER_STUDIES["table2"].grid
    assert table2.dynamic_pressures == (50e3, 75e3, 100e3, 125e3)
    assert table2.fuel_fraction_starts == (0.7, 1.0, 1.0, 1.0)
    assert (table2.mach[0], table2.mach[-1], len(table2.mach)) == (7.0, 13.0, 13)
    assert table2.points == 4004 and table2.engine_mode == "scram"
    figure17 = PAPER_STUDIES["dynamic-pressure"].grid
    assert len(figure17.dynamic_pressures) == 11 and figure17.engine_mode == "auto"
    assert figure17.dynamic_pressures[1] == pytest.approx(55e3)
    assert figure17.free_altitude_bounds == (50e3, 100e3)
    # taller than the paper's a <= 6 m/s^2: our 100 kPa envelope reaches 9 m/s^2 (docs/studies.md)
    assert figure17.acceleration[-1] == 10.0 and figure17.points == 1452
    # another q keeps the paper's tank load where it has one
    changed = PAPER_STUDIES["table2"].with_grid(dynamic_pressure=(50e3, 60e3, 100e3))
    assert changed.grid.fuel_fraction_starts == (0.7, 0.7, 1.0)
    for study in PAPER_STUDIES.values():
        study.grid.check()


def test_table2_cells_come_from_the_matching_runs(tmp_path):
    """A coarse Table 2 on the toy: every cell of ours is the run of that row and case.

    (Both engine modes: the toy calls its points below Mach 8 ram.)"""
    study = PAPER_STUDIES["table2"].with_grid(
        mach=(7.0, 10.0, 13.0), acceleration=(0.5, 1.0, 2.0, 3.0), fuel_fraction=(0.5, 0.7, 1.0),
        dynamic_pressure=(50e3, 100e3), nodes=9, simulation_nodes=0, engine_mode="auto")
    result = run_paper_study("table2", tmp_path, study=study, executor="serial",
                             progress=False, trim_function=toy_trim)
    rows = {row["what"]: row for row in result["paper"]}
    assert rows["minimum fuel, 100 kPa, tanks 100%"]["ours_kg"] == min(
        m["fuel_used_kg"] for m in result["methods"] if m["dynamic_pressure_Pa"] == 100e3
        and m["method"] in ("direct", "sequential", "dynamic_programming"))
    assert rows["a = 2 m/s^2, 50 kPa, tanks 70%"]["ours_kg"] == next(
        m["fuel_used_kg"] for m in result["methods"] if m["dynamic_pressure_Pa"] == 50e3
        and m["label"] == "constant a = 2 m/s^2")
    assert rows["minimum fuel, 75 kPa, tanks 100%"]["ours_kg"] is None  # not in this run
    row = rows["maximum a, 100 kPa, tanks 100%"]
    assert row["difference"] == pytest.approx(row["ours_kg"] / row["paper_kg"] - 1.0)
    assert json.loads((tmp_path / "study.json").read_text())["paper"] == result["paper"]


def test_paper_values_are_not_set_beside_another_mach_range():
    result = {"mach": [7.0, 10.0], "methods": [
        {"dynamic_pressure_Pa": 100e3, "fuel_fraction_start": 1.0, "method": "direct",
         "label": "direct", "fuel_used_kg": 5000.0}]}
    assert all(row["ours_kg"] is None for row in paper_comparison("table2", result))
    result["mach"] = [4.5, 6.5]
    assert all(row["ours_kg"] is None for row in paper_comparison("dynamic-pressure", result))
    result["mach"] = [4.5, 7.0]  # the paper's Fig. 17 range: the 100 kPa optimum is set beside
    rows = {row["what"]: row["ours_kg"] for row in paper_comparison("dynamic-pressure", result)}
    assert rows == {"optimum at constant q = 55 kPa": None,
                    "optimum at constant q = 100 kPa": 5000.0,
                    "free altitude, path A": None, "free altitude, path B": None}
    assert paper_comparison("demo", result) == []


def test_bad_grids_are_named():
    with pytest.raises(InputError, match=r"grid\.fuel_fraction_start"):
        StudyGrid(dynamic_pressure=(50e3, 100e3), fuel_fraction_start=(0.5, 0.5, 0.5)).check()
    with pytest.raises(InputError, match=r"grid\.engine_mode"):
        StudyGrid(engine_mode="ram").check()
    with pytest.raises(InputError, match=r"grid\.solver.*slsqp or ipopt"):
        StudyGrid(solver="newton").check()
    with pytest.raises(InputError, match=r"grid\.dynamic_pressure"):
        StudyGrid(free_altitude_bounds=(50e3, 100e3)).check()
    with pytest.raises(InputError, match=r"grid\.simulation_nodes"):
        StudyGrid(simulation_nodes=1).check()
    with pytest.raises(InputError, match=r"grid\.refine_envelope.*stop_at_limit"):
        StudyGrid(refine_envelope=1).check()
    with pytest.raises(InputError, match=r"grid\.refine_envelope.*0 to 4"):
        StudyGrid(refine_envelope=5, stop_at_limit=True).check()
    with pytest.raises(InputError, match="study"):
        run_paper_study("table3", "unused")


def test_study_json_from_the_command_line(tmp_path, capsys, monkeypatch):
    """``hyperascent study demo --json`` on a small grid (toy trims, one worker: in-process)."""
    from hyperascent.cli import main

    monkeypatch.setattr(runner_module, "_default_trim_function", lambda: toy_trim)
    argv = ["study", "demo", "--out", str(tmp_path / "s"), "--q-kpa", "80,100",
            "--mach", "8:10:3", "--accel", "0.5,1,2", "--fuel", "0,0.5,1", "--tanks", "1",
            "--nodes", "9", "--simulation-nodes", "0", "--workers", "1"]
    assert main([*argv, "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["study_name"] == "demo" and payload["trims"] == 54
    assert payload["dynamic_pressures_Pa"] == [80e3, 100e3] and payload["paper"] == []
    assert all(m["fuel_fraction_start"] == 1.0 for m in payload["methods"])
    assert main(argv) == 0  # again, human output, from the store
    out = capsys.readouterr().out
    assert "least fuel at a constant q:" in out and "map: 54 of 54 points trimmed" in out
    assert "ascent: Mach 8 -> 10 at q = 80, 100 kPa" in out
    assert math.isfinite(payload["best"]["fuel_used_kg"])
    assert [row["dynamic_pressure_Pa"] for row in payload["own_turn"]] == [80e3, 100e3]
    assert out.count("direct, on its own turns") == 2 and "over the map's turn" in out
    assert out.count("dynamic programming, own turns") == 2 and "the global check" in out
    assert main([*argv, "--solver", "ipopt"]) == 0  # the store again, the optima on Ipopt
    assert "solver ipopt" in capsys.readouterr().out.splitlines()[1]


def test_the_list_and_a_wrong_name(capsys):
    from hyperascent.cli import main

    assert main(["study", "--list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in PAPER_STUDIES) and "4004 trims" in out
    with pytest.raises(SystemExit) as exit_:
        main(["study", "table3"])
    assert exit_.value.code == 2
    assert "invalid choice" in capsys.readouterr().err


def test_a_folder_that_cannot_be_written_is_named(tmp_path, capsys):
    from hyperascent.cli import main

    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert main(["study", "demo", "--out", str(blocker / "study"), "--simulation-nodes",
                 "0"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and f"--out {blocker / 'study'}" in err


def test_a_refined_study_maps_the_inserted_accelerations(tmp_path, capsys, monkeypatch):
    """``refine_envelope`` reaches the study's map: every line of this grid trims to its top
    (the toy's ER stays below its 1.5 limit), so the inserted accelerations are all interior
    and the optima are those of the unrefined map."""
    import dataclasses

    from hyperascent.cli import main
    from hyperascent.maps import load_map

    grid = dataclasses.replace(GRID, stop_at_limit=True, refine_envelope=1, simulation_nodes=0,
                               free_altitude_bounds=None)
    refined = toy(tmp_path / "refined", grid)
    plain = toy(tmp_path / "plain", dataclasses.replace(grid, refine_envelope=0))
    ds = load_map(refined["map"])
    assert ds.sizes["acceleration"] == 7 and refined["refine_envelope"] == 1
    assert int((ds["status"] == "interior").sum()) == 3 * 27 and refined["trimmed"] == 108
    assert refined["best"]["fuel_used_kg"] == pytest.approx(plain["best"]["fuel_used_kg"],
                                                            rel=1e-9)
    monkeypatch.setattr(runner_module, "_default_trim_function", lambda: toy_trim)
    assert main(["study", "demo", "--out", str(tmp_path / "s"), "--refine-envelope", "1"]) == 2
    assert "does not stop its lines at a limit" in capsys.readouterr().err


def test_each_q_has_its_direct_optimum_on_its_own_turns(study):
    """The study prices the direct optimum at each q on its own turns inside the solver too
    (the toy map records MAX-1A's empty mass): one row per q, beside the map-turn optimum."""
    _, result = study
    rows = result["own_turn"]
    assert [row["dynamic_pressure_Pa"] for row in rows] == result["dynamic_pressures_Pa"]
    direct = {m["dynamic_pressure_Pa"]: m["fuel_used_kg"] for m in result["methods"]
              if m["method"] == "direct"}
    for row in rows:
        assert row["map_turn_fuel_used_kg"] == direct[row["dynamic_pressure_Pa"]]
        assert row["fuel_used_kg"] is not None, row["message"]
        assert row["fuel_used_kg"] == pytest.approx(row["map_turn_fuel_used_kg"], rel=0.05)


def test_each_own_turn_optimum_has_its_dynamic_programme_as_global_check(study):
    """The own-turn dynamic programme on the same nodes needs no start: it lies above the
    own-turn direct optimum by no more than its levels' resolution and never below it (a
    direct optimum that is only local would show as a programme below it). Every line of
    the toy map trims to its top, so both ride the envelope at the acceleration axis's
    top, where the programme's envelope level lies on it only to round-off (it found no
    feasible path before ENVELOPE_TOLERANCE)."""
    _, result = study
    for row in result["own_turn"]:
        programme, direct = row["dynamic_programming_fuel_used_kg"], row["fuel_used_kg"]
        assert programme is not None, row["dynamic_programming_message"]
        assert direct - 1e-7 * direct <= programme <= direct * (1.0 + 1e-4), row
        assert "fuel committed" in row["dynamic_programming_message"]


def test_the_study_on_ipopt(study, tmp_path):
    """grid.solver = "ipopt": every direct optimisation of the study on CasADi's Ipopt (the
    map seeded from the SLSQP study's, so nothing is trimmed). The direct optimum at each q
    is the library's Ipopt optimum on the saved surrogate, the same optimum as SLSQP's; the
    free paths fly, and study.json and the command line's header say which solver."""
    import dataclasses

    from hyperascent.trajectory import Surrogate, optimize_ascent

    out, plain = study
    grid = dataclasses.replace(GRID, solver="ipopt", simulation_nodes=0)
    result = toy(tmp_path / "ipopt", grid, seed_from=out / "map.nc")
    assert result["solver"] == "ipopt" and plain["solver"] == "slsqp"
    assert result["seeded"] == result["trims"] == GRID.points
    surrogate = Surrogate.load(tmp_path / "ipopt" / "surrogate.nc")
    direct = {m["dynamic_pressure_Pa"]: m["fuel_used_kg"] for m in result["methods"]
              if m["method"] == "direct"}
    slsqp = {m["dynamic_pressure_Pa"]: m["fuel_used_kg"] for m in plain["methods"]
             if m["method"] == "direct"}
    for q, start in zip(GRID.dynamic_pressures, GRID.fuel_fraction_starts, strict=True):
        expected = optimize_ascent(surrogate, 8.0, 10.0, q, start, nodes=GRID.nodes,
                                   spacing="mach", solver="ipopt")
        assert direct[q] == pytest.approx(expected.fuel_used, rel=1e-9)
        assert direct[q] == pytest.approx(slsqp[q], rel=1e-4)
    for name in ("A", "B", "A (own turn)", "B (own turn)"):
        path = result["free_altitude"][name]
        assert path["fuel_used_kg"] is not None, path["message"]
        assert all(60e3 - 1e-6 <= q <= 100e3 + 1e-6 for q in path["dynamic_pressure_Pa"])
    assert (result["free_altitude"]["A"]["fuel_used_kg"]
            <= result["free_altitude"]["B"]["fuel_used_kg"] * (1 + 1e-6))
    assert 'solver of the direct optimisations' in (
        tmp_path / "ipopt" / "report" / "index.html").read_text()
    others = {(m["label"], m["dynamic_pressure_Pa"]): m["fuel_used_kg"]
              for m in plain["methods"] if m["method"] != "direct"}
    for m in result["methods"]:  # the other methods have their own solvers: unchanged
        if m["method"] != "direct":
            assert m["fuel_used_kg"] == others[m["label"], m["dynamic_pressure_Pa"]]
