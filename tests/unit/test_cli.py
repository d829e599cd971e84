"""The command line: help, JSON, and one-line errors without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from hyperascent.cli import main


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hyperascent.cli", *args],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.mark.parametrize("command", [[], ["atmosphere"], ["demo"], ["bench"], ["trim"], ["map"]])
def test_every_subcommand_has_help(command):
    result = run(*command, "--help")
    assert result.returncode == 0
    assert "usage: hyperascent" in result.stdout


def test_atmosphere_prints_the_us76_state(capsys):
    assert main(["atmosphere", "--altitude-km", "20", "30"]) == 0
    out = capsys.readouterr().out
    assert "216.650" in out
    assert "226.509" in out


def test_atmosphere_json_is_machine_readable(capsys):
    assert main(["atmosphere", "--altitude-km", "30", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["pressure_Pa"] == pytest.approx([1197.03], rel=1e-5)


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["atmosphere", "--altitude-km", "200"], ["altitude", "200000"]),
        (["atmosphere", "--altitude-km", "nan"], ["altitude", "nan"]),
        (["demo", "--point", "--mach", "0.5"], ["mach", "0.5", "> 1"]),
        (["demo", "--point", "--q-kpa", "-3"], ["dynamic_pressure", "-3000"]),
        (["demo", "--q-kpa", "-3"], ["--q-kpa -3", "> 0 kPa"]),
        (["demo", "--mach", "9"], ["--mach", "--point"]),
        (["atmosphere", "--altitude-km", "ten"], ["invalid float value", "ten"]),
        (["bench", "--size", "0"], ["--size", "positive"]),
        (["no-such-command"], ["invalid choice"]),
        (["trim", "--vehicle", "max9", "--mach", "8"], ["--vehicle", "max9", "preset"]),
        (["trim", "--mach", "8", "--fuel", "1.5"], ["fuel_fraction", "1.5"]),
        (["trim", "--vehicle", "missing.toml", "--mach", "8"], ["missing.toml"]),
    ],
)
def test_bad_input_gives_one_line_and_a_nonzero_exit(args, words):
    result = run(*args)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    for word in words:
        assert word.lower() in lines[0].lower()


def test_demo_prints_freestream_and_both_ramps(capsys):
    assert main(["demo", "--point"]) == 0
    out = capsys.readouterr().out
    assert "Freestream at Mach 8" in out
    assert "Calorically perfect" in out
    assert "Thermally perfect" in out
    assert "capture ratio" in out
    assert "External surfaces" in out


def test_demo_json_round_trips(capsys):
    assert main(["demo", "--point", "--json", "--mach", "10", "--q-kpa", "50"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["forebody"]["freestream"]["mach"] == 10.0
    assert len(payload["forebody"]["thermally_perfect"]) == 2
    assert 0.0 < payload["inlet"]["capture_ratio"] <= 1.0
    assert payload["vehicle"]["name"] == "MAX-1A"


def test_bench_runs_small_and_reports_json(capsys, tmp_path):
    output = tmp_path / "bench.json"
    assert (
        main(["bench", "--size", "200", "--repeats", "2", "--json", "--output", str(output)]) == 0
    )
    payload = json.loads(capsys.readouterr().out)
    names = [entry["name"] for entry in payload["results"]]
    assert any("thermally perfect" in name for name in names)
    assert any("optimize_ascent dynamic_programming" in name for name in names)
    assert all(entry["per_second"] > 0 for entry in payload["results"] if "median" in entry)
    assert json.loads(output.read_text())["results"]


def test_chemistry_build_writes_a_table_with_provenance(tmp_path, capsys, monkeypatch):
    """The CLI builds the default table (a few seconds) where it is told to."""
    monkeypatch.setenv("HYPERASCENT_CACHE", str(tmp_path / "cache"))
    target = tmp_path / "table.npz"
    assert main(["chemistry", "build", "--output", str(target), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["path"] == str(target)
    assert target.stat().st_size > 0
    assert payload["mechanism"] == "h2o2.yaml"
    assert len(payload["mechanism_sha256"]) == 64


def test_trim_json_on_a_vehicle_file(tmp_path, capsys):
    """The trim command on a vehicle file (MAX-1A with its cg moved aft, which trims)."""
    from importlib.resources import files

    text = (files("hyperascent.vehicle") / "presets" / "max1a.toml").read_text()
    path = tmp_path / "aft_cg.toml"
    path.write_text(text.replace("center_of_mass_b = [-12.88, 0.0, 0.17]",
                                 "center_of_mass_b = [-19.0, 0.0, 0.17]"))
    assert main(["trim", "--vehicle", str(path), "--mach", "8", "--accel", "1", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["converged"] is True
    assert payload["mode"] == "scram"
    assert payload["fuel_mass_flow_kg_s"] > 0.0
    assert abs(payload["residual"]["speed_rate"]) <= 1e-3


def test_trim_engine_mode_reaches_the_trim(monkeypatch, capsys):
    import importlib

    from hyperascent.errors import HyperAscentError

    trim_module = importlib.import_module("hyperascent.flight.trim")  # the module, not ha.trim

    seen = []

    def fake(*args, force_settings=None, **kwargs):
        seen.append(force_settings.engine_mode)
        raise HyperAscentError("stop after the call")

    monkeypatch.setattr(trim_module, "trim", fake)
    assert main(["trim", "--mach", "8", "--engine-mode", "scram", "--json"]) == 2
    assert seen == ["scram"]
    assert "stop after the call" in capsys.readouterr().err


def test_modes_json_and_figure_scram_only(tmp_path, capsys):
    """Scram limits at two flight Mach numbers, the figure, and strict JSON (NaN -> null)."""
    figure = tmp_path / "modes.png"
    assert main(["modes", "--mach", "6,7", "--scram-only", "--tolerance", "0.2",
                 "--figure", str(figure), "--json"]) == 0
    captured = capsys.readouterr()
    payload = json.loads(captured.out)
    assert payload["vehicle"] == "MAX-1A" and payload["figure"] == str(figure)
    low, high = payload["results"]
    assert low["mach"] == 6.0 and high["mach"] == 7.0
    assert 0.05 < low["scram_limit"] < high["scram_limit"] < 3.0  # choking recedes with Mach
    assert low["unstart_limit"] is None  # not searched with --scram-only
    assert {s["mode"] for s in low["samples"]} <= {"scram", "none"}
    assert figure.stat().st_size > 10_000
    assert "Mach  6.000: scram up to ER" in captured.err


def test_modes_figure_needs_two_mach_numbers(tmp_path, capsys):
    status = main(["modes", "--mach", "7", "--scram-only", "--tolerance", "0.5",
                   "--figure", str(tmp_path / "one.png")])
    assert status == 2
    assert "--figure" in capsys.readouterr().err
