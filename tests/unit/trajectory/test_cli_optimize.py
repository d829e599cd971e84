"""``hyperascent optimize``: a map file in, the fuel of every schedule out (Table 2 layout).

The map (``_closed_form_map``) has a fuel flow known in closed form, so the
optimisers' answers can be checked.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from _closed_form_map import A_MAX, C0, C1, C2, CAPACITY, K, closed_form_map

from hyperascent import cli
from hyperascent.maps import save_map

assert A_MAX > 2.0  # the constant schedule below stays inside the envelope


@pytest.fixture(scope="module")
def map_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("optimize") / "map.nc"
    save_map(closed_form_map(), path)
    return path


def run_json(capsys, *args):
    status = cli.main(["optimize", *args, "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    return json.loads(captured.out)


def test_optimize_json_has_every_schedule_and_the_optima_agree(map_file, capsys, tmp_path):
    out = tmp_path / "best.nc"
    payload = run_json(capsys, "--map", str(map_file), "--nodes", "21", "--out", str(out))
    fuel = {row["method"]: row["fuel_used_kg"] for row in payload["results"]}
    assert set(fuel) == {"direct", "sequential", "dynamic_programming", "max_acceleration",
                         "constant a = 1 m/s^2", "constant a = 2 m/s^2",
                         "constant a = 3 m/s^2", "constant a = 4 m/s^2"}
    best = fuel["direct"]
    assert fuel["sequential"] == pytest.approx(best, rel=5e-3)
    assert fuel["dynamic_programming"] == pytest.approx(best, rel=5e-3)
    assert all(best <= value * (1 + 1e-9) for value in fuel.values())
    assert payload["mach"] == [7.0, 9.0] and payload["dynamic_pressure_pa"] == 100e3
    assert payload["provenance"]["vehicle_name"] == "closed-form"
    assert out.is_file()


def test_ipopt_solver_finds_the_slsqp_optimum(map_file, capsys):
    pytest.importorskip("casadi")
    common = ["--map", str(map_file), "--nodes", "21", "--method", "direct"]
    slsqp = run_json(capsys, *common)["results"][0]
    ipopt = run_json(capsys, *common, "--solver", "ipopt")["results"][0]
    assert "Ipopt" in ipopt["message"] and "SLSQP" in slsqp["message"]
    assert ipopt["fuel_used_kg"] == pytest.approx(slsqp["fuel_used_kg"], rel=1e-8)


def test_convergence_reports_the_trapezoid_s_order(map_file, capsys):
    payload = run_json(capsys, "--map", str(map_file), "--method", "sequential",
                       "--nodes", "11", "--convergence", "6,11,21")
    study = payload["node_convergence"]
    assert study["method"] == "sequential" and study["nodes"] == [6, 11, 21]
    assert study["change_kg"][0] is None and study["observed_order"][:2] == [None, None]
    assert payload["results"][0]["fuel_used_kg"] == pytest.approx(study["fuel_used_kg"][1],
                                                                  rel=1e-12)
    status = cli.main(["optimize", "--map", str(map_file), "--method", "sequential",
                       "--convergence", "6,11,21"])
    out = capsys.readouterr().out
    assert status == 0 and "node convergence of sequential:" in out and "Richardson" in out


def test_the_constant_schedule_fuel_is_the_closed_form_integral(map_file, capsys):
    """At constant a, dm/dt = -c (1 + K m / C) (C the tank capacity): m(t) is exponential."""
    from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76

    payload = run_json(capsys, "--map", str(map_file), "--method", "constant", "--accel", "2",
                       "--fuel", "0.5")
    row = payload["results"][0]
    speeds = [m * float(us76(altitude_for_dynamic_pressure(100e3, m)).speed_of_sound)
              for m in (7.0, 9.0)]
    duration = (speeds[1] - speeds[0]) / 2.0
    c, capacity, m0 = C0 + 2.0 * C1 + 4.0 * C2, CAPACITY, 0.5 * CAPACITY
    m_end = (m0 + capacity / K) * np.exp(-c * K * duration / capacity) - capacity / K
    assert row["time_s"] == pytest.approx(duration, rel=1e-12)
    assert row["fuel_used_kg"] == pytest.approx(m0 - m_end, rel=1e-6)  # Eq. 15: O(dV^2)


def test_human_output_is_a_table(map_file, capsys):
    assert cli.main(["optimize", "--map", str(map_file), "--method", "max_acceleration"]) == 0
    out = capsys.readouterr().out
    assert "Mach 7 -> 9 at q = 100 kPa" in out and "max_acceleration" in out


@pytest.mark.parametrize(("args", "words"), [
    (["--mach", "9:7"], ["--mach 9:7", "START < END"]),
    (["--accel", "0"], ["--accel 0", "> 0"]),
    (["--nodes", "1"], ["--nodes 1", "at least 2"]),
    (["--envelope-margin", "-1"], ["--envelope-margin -1", ">= 0 m/s^2"]),
])
def test_bad_values_are_one_line_before_any_file_is_read(args, words, capsys, tmp_path):
    status = cli.main(["optimize", "--map", str(tmp_path / "none.nc"), *args])
    err = capsys.readouterr().err
    assert status == cli.EXIT_BAD_INPUT
    assert len(err.strip().splitlines()) == 1
    for word in words:
        assert word in err


def test_envelope_margin_lowers_the_maximum_acceleration_schedule(map_file, capsys, tmp_path):
    """--envelope-margin 0.5: the maximum-acceleration schedule flies 0.5 m/s² below the
    map's envelope at every node, and so takes longer."""
    import xarray as xr

    paths = {m: tmp_path / f"max{m}.nc" for m in ("0", "0.5")}
    rows = {m: run_json(capsys, "--map", str(map_file), "--method", "max_acceleration",
                        "--nodes", "11", "--envelope-margin", m, "--out", str(paths[m]))
            for m in paths}
    assert rows["0.5"]["envelope_margin_m_s2"] == 0.5
    with xr.open_dataset(paths["0"]) as full, xr.open_dataset(paths["0.5"]) as kept:
        np.testing.assert_allclose(kept.acceleration, full.acceleration - 0.5, atol=1e-9)
    times = {m: rows[m]["results"][0]["time_s"] for m in rows}
    assert times["0.5"] > times["0"]
    assert cli.main(["optimize", "--map", str(map_file), "--method", "max_acceleration",
                     "--envelope-margin", "0.5"]) == 0
    assert "0.5 m/s^2 below the map's envelope" in capsys.readouterr().out


def test_a_missing_map_names_the_option(capsys, tmp_path):
    missing = tmp_path / "none.nc"
    assert cli.main(["optimize", "--map", str(missing)]) == cli.EXIT_BAD_INPUT
    assert f"--map {missing}: no such file" in capsys.readouterr().err


@pytest.fixture(scope="module")
def multi_q_map_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("optimize_free") / "map.nc"
    save_map(closed_form_map(dynamic_pressure=(50e3, 75e3, 100e3)), path)
    return path


def test_free_altitude_is_no_worse_than_any_constant_q(multi_q_map_file, capsys):
    payload = run_json(capsys, "--map", str(multi_q_map_file), "--q-kpa", "free",
                       "--nodes", "9", "--fuel", "0.5")
    rows = payload["results"]
    assert [row["method"] for row in rows] == [
        "direct at q = 50 kPa", "direct at q = 75 kPa", "direct at q = 100 kPa",
        "free altitude, q in 50-100 kPa",
        "free altitude grid (dynamic programming), q in 50-100 kPa"]
    free = rows[-2]
    assert free["converged"]
    assert all(50.0 - 1e-9 <= q <= 100.0 + 1e-9 for q in free["dynamic_pressure_kpa"])
    # a constant-q path is one of the free-altitude paths (its climb stays within 4 deg
    # here), so the free optimum is no worse
    assert all(free["fuel_used_kg"] <= row["fuel_used_kg"] * (1 + 1e-6) for row in rows[:-1])


def test_free_altitude_grid_row_and_ipopt_polish(multi_q_map_file, capsys):
    """--method all adds the dynamic-programming grid; both solvers polish it to one fuel,
    no more than the grid's (its schedule is feasible for the direct method)."""
    rows = {solver: run_json(capsys, "--map", str(multi_q_map_file), "--q-kpa", "free",
                             "--nodes", "9", "--fuel", "0.5", "--solver", solver)["results"]
            for solver in ("slsqp", "ipopt")}
    grid, free = rows["slsqp"][-1], rows["slsqp"][-2]
    assert grid["method"].startswith("free altitude grid (dynamic programming)")
    assert free["method"].startswith("free altitude, q in")
    assert free["fuel_used_kg"] <= grid["fuel_used_kg"] * (1 + 1e-9)
    assert rows["ipopt"][-2]["fuel_used_kg"] == pytest.approx(free["fuel_used_kg"], rel=1e-6)


def test_one_start_at_free_altitude_is_the_polished_grid_optimum(multi_q_map_file, capsys):
    """--starts 1: only the grid start; on this map it reaches the 8-start optimum (1e-9)."""
    common = ("--map", str(multi_q_map_file), "--q-kpa", "free", "--nodes", "9", "--fuel",
              "0.5", "--method", "direct")
    one = run_json(capsys, *common, "--starts", "1")["results"][-1]
    eight = run_json(capsys, *common)["results"][-1]
    assert "from 1 starts" in one["message"] and "from 8 starts" in eight["message"]
    assert one["fuel_used_kg"] == pytest.approx(eight["fuel_used_kg"], rel=1e-9)


def test_free_altitude_node_convergence_is_reported(multi_q_map_file, capsys):
    """--convergence with --q-kpa free: the free path at each count, its first count's fuel the
    free row's when the counts start at --nodes (same bounds, ends and solver)."""
    payload = run_json(capsys, "--map", str(multi_q_map_file), "--q-kpa", "free", "--nodes", "5",
                       "--fuel", "0.5", "--method", "direct", "--convergence", "5,9,17",
                       "--q-start", "100")
    study = payload["node_convergence"]
    assert study["nodes"] == [5, 9, 17]
    assert study["fuel_used_kg"][0] == pytest.approx(payload["results"][-1]["fuel_used_kg"],
                                                     rel=1e-12)
    changes = [abs(v) for v in study["change_kg"][1:]]
    assert changes[1] < changes[0]  # converging


def test_the_human_output_s_q_and_turn_are_the_direct_path_s_not_the_grid_s(multi_q_map_file,
                                                                            capsys):
    common = ["optimize", "--map", str(multi_q_map_file), "--q-kpa", "free", "--nodes", "9",
              "--fuel", "0.5"]
    rows = run_json(capsys, *common[1:])["results"]
    assert cli.main(common) == 0
    out = capsys.readouterr().out
    direct = next(r for r in rows if r["method"] == "free altitude, q in 50-100 kPa")
    listed = out.split("free-altitude q at the nodes [kPa]: ")[1].splitlines()[0]
    assert listed == " ".join(f"{v:.1f}" for v in direct["dynamic_pressure_kpa"])
    assert "free-altitude turn beyond the map's constant-q climb" in out


def test_free_altitude_human_output_lists_q_at_the_nodes(multi_q_map_file, capsys):
    assert cli.main(["optimize", "--map", str(multi_q_map_file), "--q-kpa", "free",
                     "--q-bounds", "60:100", "--nodes", "5", "--fuel", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "at free altitude" in out and "free altitude, q in 60-100 kPa" in out
    assert "direct at q = 75 kPa" in out and "direct at q = 50 kPa" not in out
    assert "free-altitude q at the nodes [kPa]:" in out


def test_no_climb_gravity_takes_the_map_at_a_itself(multi_q_map_file, capsys):
    """The closed-form flow does not depend on q: with the climb's gravity the open start goes
    high and the free path burns less than without it (the start's height is credited too),
    and the row says which it is."""
    common = ("--map", str(multi_q_map_file), "--q-kpa", "free", "--nodes", "9", "--fuel", "0.5",
              "--method", "direct")
    with_gravity = run_json(capsys, *common)["results"][-1]
    without = run_json(capsys, *common, "--no-climb-gravity")["results"][-1]
    assert without["method"].endswith(", without climb gravity")
    assert not with_gravity["method"].endswith("gravity")
    assert with_gravity["fuel_used_kg"] < without["fuel_used_kg"]


@pytest.mark.parametrize(("args", "words"), [
    (["--q-kpa", "high"], ["--q-kpa high", "or free"]),
    (["--q-kpa", "-5"], ["--q-kpa -5", "> 0 kPa"]),
    (["--q-kpa", "free", "--q-bounds", "100:50"], ["--q-bounds 100:50", "LOW < HIGH"]),
    (["--q-kpa", "free", "--method", "sequential"], ["--method sequential", "direct"]),
    (["--starts", "0"], ["--starts 0", "at least 1"]),
    (["--q-kpa", "100", "--no-climb-gravity"], ["--no-climb-gravity", "--q-kpa free"]),
])
def test_bad_free_altitude_options_are_named(args, words, capsys, tmp_path):
    status = cli.main(["optimize", "--map", str(tmp_path / "none.nc"), *args])
    err = capsys.readouterr().err
    assert status != 0
    assert all(word in err for word in words), err


def test_bounds_outside_the_map_are_refused(multi_q_map_file, capsys):
    status = cli.main(["optimize", "--map", str(multi_q_map_file), "--q-kpa", "free",
                       "--q-bounds", "120:150"])
    assert status != 0
    assert "outside the map's dynamic pressures 50-100 kPa" in capsys.readouterr().err


def test_fixed_ends_cost_no_less_than_free_ends(multi_q_map_file, capsys):
    free = run_json(capsys, "--map", str(multi_q_map_file), "--q-kpa", "free", "--nodes", "9",
                    "--fuel", "0.5", "--method", "direct")["results"][-1]
    fixed = run_json(capsys, "--map", str(multi_q_map_file), "--q-kpa", "free", "--nodes", "9",
                     "--fuel", "0.5", "--q-start", "100", "--q-end", "100",
                     "--method", "direct")["results"][-1]
    assert fixed["method"].endswith("start 100 kPa, end 100 kPa")
    assert fixed["dynamic_pressure_kpa"][0] == pytest.approx(100.0)
    assert fixed["dynamic_pressure_kpa"][-1] == pytest.approx(100.0)
    assert fixed["fuel_used_kg"] >= free["fuel_used_kg"] * (1 - 1e-9)


def test_fixed_ends_need_free_altitude(capsys, tmp_path):
    status = cli.main(["optimize", "--map", str(tmp_path / "none.nc"), "--q-end", "80"])
    assert status != 0
    assert "--q-end 80: only with --q-kpa free" in capsys.readouterr().err


def test_a_schedule_that_runs_out_of_fuel_is_a_row_not_the_end(map_file, capsys):
    """7.5 % tanks (1500 kg); constant 1 m/s^2 needs ~1800 kg: its row says why, the rest run."""
    payload = run_json(capsys, "--map", str(map_file), "--fuel", "0.075", "--nodes", "9")
    rows = {row["method"]: row for row in payload["results"]}
    slow = rows["constant a = 1 m/s^2"]
    assert slow["fuel_used_kg"] is None and not slow["converged"]
    assert slow["message"].startswith("not flyable: fuel_fraction_start = 0.075")
    assert rows["direct"]["converged"] and rows["direct"]["fuel_used_kg"] < 1500.0


def test_nothing_flyable_is_one_error_line(map_file, capsys):
    status = cli.main(["optimize", "--map", str(map_file), "--fuel", "0.01"])
    err = capsys.readouterr().err
    assert status != 0 and "no schedule can fly this ascent" in err
    assert "fuel_fraction_start = 0.01" in err


def test_a_map_with_its_empty_mass_prices_every_schedule_with_its_turns(capsys, tmp_path):
    """With m_e known (maps since session 22, or a preset's hash) each row gets the
    normal balance: a constant a at constant q flies the map's own turn, so the same
    fuel; the rows say how far ν strays from 1."""
    ds = closed_form_map()
    ds.attrs["empty_mass"] = 19300.0
    path = tmp_path / "with_mass.nc"
    save_map(ds, path)
    payload = run_json(capsys, "--map", str(path), "--nodes", "21")
    rows = {row["method"]: row for row in payload["results"]}
    constant = rows["constant a = 2 m/s^2"]
    assert constant["normal_balance_fuel_kg"] == pytest.approx(constant["fuel_used_kg"],
                                                               rel=1e-4)
    assert constant["normal_balance_mass_ratio"] == pytest.approx([1.0, 1.0], abs=1e-4)
    assert all(row["normal_balance_uncovered_nodes"] == 0 for row in rows.values())
    # on the map's top acceleration the stencil's ν − 1 asks for a' = a / ν a little past it
    top = rows["max_acceleration"]
    assert top["normal_balance_fuel_kg"] == pytest.approx(top["fuel_used_kg"], rel=1e-4)
    assert cli.main(["optimize", "--map", str(path), "--nodes", "21"]) == 0
    assert "with turns [kg]" in capsys.readouterr().out


def test_own_turn_rows_are_priced_on_their_own_turns(capsys, tmp_path):
    """``--own-turn``: the direct, max_acceleration, constant and dynamic-programming rows
    come from the own-turn solvers (their fuel is their normal balance); sequential keeps
    the map's turn, and the rows say which is which."""
    ds = closed_form_map()
    ds.attrs["empty_mass"] = 19300.0
    path = tmp_path / "with_mass.nc"
    save_map(ds, path)
    payload = run_json(capsys, "--map", str(path), "--nodes", "21", "--own-turn")
    rows = {row["method"]: row for row in payload["results"]}
    assert {"direct (own turn)", "max_acceleration (own turn)", "sequential",
            "dynamic_programming (own turn)", "constant a = 2 m/s^2 (own turn)"} <= set(rows)
    for name, row in rows.items():
        if name.endswith("(own turn)"):
            assert row["normal_balance_fuel_kg"] == pytest.approx(row["fuel_used_kg"],
                                                                  rel=1e-8)
    assert rows["direct (own turn)"]["fuel_used_kg"] <= rows[
        "max_acceleration (own turn)"]["fuel_used_kg"] * (1 + 1e-9)
    payload = run_json(capsys, "--map", str(path), "--method", "max_acceleration",
                       "--nodes", "11", "--own-turn", "--convergence", "6,11,21")
    study = payload["node_convergence"]
    assert study["method"] == "max_acceleration (own turn)"
    assert study["fuel_used_kg"][1] == pytest.approx(payload["results"][0]["fuel_used_kg"],
                                                     rel=1e-12)


def test_own_turn_direct_row_on_ipopt_is_slsqps(capsys, tmp_path):
    """``--own-turn --solver ipopt`` at constant q: the full-space own-turn solver gives the
    SLSQP row's fuel, priced on its own turns (its fuel is its normal balance)."""
    pytest.importorskip("casadi")
    ds = closed_form_map()
    ds.attrs["empty_mass"] = 19300.0
    path = tmp_path / "with_mass.nc"
    save_map(ds, path)
    common = ["--map", str(path), "--nodes", "21", "--method", "direct", "--own-turn"]
    slsqp = run_json(capsys, *common)["results"][0]
    ipopt = run_json(capsys, *common, "--solver", "ipopt")["results"][0]
    assert ipopt["method"] == "direct (own turn)" and "Ipopt" in ipopt["message"]
    assert ipopt["fuel_used_kg"] == pytest.approx(slsqp["fuel_used_kg"], rel=1e-8)
    assert ipopt["normal_balance_fuel_kg"] == pytest.approx(ipopt["fuel_used_kg"], rel=1e-8)


def test_free_altitude_own_turn_rows(capsys, tmp_path):
    """``--q-kpa free --own-turn``: the free path and the constant-q rows beside it are all
    priced on their own turns (each fuel is its normal balance), and say so. The map is the
    synthetic vehicle whose fuel flow depends only on its forces (the closed-form map's is
    independent of the mass, which no turn's equivalent mass can price)."""
    from _force_only_map import EMPTY, force_only_dataset, interior_flow

    ds = force_only_dataset(interior_flow, np.linspace(7.0, 9.0, 9), np.arange(6.0),
                            np.linspace(0.0, 1.0, 5), (50e3, 75e3, 100e3))
    ds.attrs["empty_mass"] = EMPTY
    path = tmp_path / "force_only.nc"
    save_map(ds, path)
    payload = run_json(capsys, "--map", str(path), "--q-kpa", "free", "--nodes", "6",
                       "--fuel", "0.5", "--starts", "4", "--method", "direct", "--own-turn")
    rows = payload["results"]
    assert rows[-1]["method"] == "free altitude, q in 50-100 kPa (own turn)"
    assert all(row["method"].endswith("(own turn)") for row in rows)
    assert rows[-1]["converged"]
    for row in rows:
        assert row["normal_balance_fuel_kg"] == pytest.approx(row["fuel_used_kg"], rel=1e-8)
    pytest.importorskip("casadi")  # and on Ipopt: the same rows, the same fuels
    ipopt = run_json(capsys, "--map", str(path), "--q-kpa", "free", "--nodes", "6", "--fuel",
                     "0.5", "--starts", "4", "--method", "direct", "--own-turn", "--solver",
                     "ipopt")["results"]
    assert [row["method"] for row in ipopt] == [row["method"] for row in rows]
    assert "Ipopt on its own turns" in ipopt[-1]["message"]
    for mine, theirs in zip(ipopt, rows, strict=True):
        assert mine["fuel_used_kg"] == pytest.approx(theirs["fuel_used_kg"], rel=1e-8)


@pytest.mark.parametrize(("args", "words"), [
    (["--q-kpa", "free", "--own-turn", "--no-climb-gravity"],
     "--own-turn with --no-climb-gravity"),
])
def test_bad_own_turn_options_are_named(args, words, capsys, tmp_path):
    status = cli.main(["optimize", "--map", str(tmp_path / "none.nc"), *args])
    assert status != 0 and words in capsys.readouterr().err


def test_lift_polar_prices_the_own_turn_optimum_on_the_polar(capsys, tmp_path):
    """--lift-polar: the schedule of the map's surrogate wrapped in LiftPolar, as the library
    gives it (a synthetic vehicle with a drag due to lift and its α recorded)."""
    from _force_only_map import EMPTY, force_only_dataset
    from test_lift_polar import polar_alpha, polar_flow

    from hyperascent.trajectory import LiftPolar, Surrogate, optimize_ascent

    ds = force_only_dataset(polar_flow, np.linspace(7.0, 9.0, 5), np.arange(6.0),
                            np.array([0.3, 0.5, 0.7]), (100e3,), alpha=polar_alpha)
    ds.attrs["empty_mass"] = EMPTY
    path = tmp_path / "polar.nc"
    save_map(ds, path)
    payload = run_json(capsys, "--map", str(path), "--method", "direct", "--own-turn",
                       "--nodes", "7", "--fuel", "0.5", "--lift-polar")
    assert payload["lift_polar"] is True
    expected = optimize_ascent(LiftPolar(Surrogate.from_map(ds)), 7.0, 9.0, 100e3, 0.5,
                               nodes=7, own_turn=True)
    assert payload["results"][0]["fuel_used_kg"] == pytest.approx(expected.fuel_used,
                                                                  rel=1e-9)


def test_lift_polar_on_a_map_without_alpha_is_one_line(map_file, capsys):
    assert cli.main(["optimize", "--map", str(map_file), "--lift-polar"]) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--lift-polar" in err and "alpha" in err
