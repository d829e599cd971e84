"""``hyperascent map``: a resumable run, JSON, and one-line errors (trims from the toy double)."""

from __future__ import annotations

import json
import sys

import pytest
from map_toy_trim import toy_trim

from hyperascent import cli
from hyperascent.cli_map import add_map_parser
from hyperascent.errors import HyperAscentError
from hyperascent.maps import load_map
from hyperascent.maps import runner as runner_module


def run_map(argv) -> int:
    """Run ``hyperascent map ...`` as cli.main does (main itself once it registers ``map``)."""
    parser = cli.build_parser()
    choices = next(a for a in parser._actions if a.dest == "command").choices
    if "map" in choices:
        try:
            return cli.main(["map", *argv])
        except SystemExit as exit_:
            return int(exit_.code)
    parser = cli._Parser(prog="hyperascent")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=cli._Parser)
    add_map_parser(sub, cli._Parser)
    try:
        args = parser.parse_args(["map", *argv])
    except SystemExit as exit_:
        return int(exit_.code)
    try:
        args.handler(args)
    except HyperAscentError as error:
        print(f"hyperascent map: error: {error}", file=sys.stderr)
        return cli.EXIT_BAD_INPUT
    return 0


@pytest.fixture(autouse=True)
def toy(monkeypatch):
    monkeypatch.setattr(runner_module, "_default_trim_function", lambda: toy_trim)
    monkeypatch.delenv("HYPERASCENT_SCHEDULER", raising=False)


GRID = ["--q-kpa", "50,100", "--mach", "7:8:3", "--accel", "0:6:2", "--fuel", "0:1:2"]


def test_map_writes_the_netcdf_and_resumes(tmp_path, capsys):
    out, store = tmp_path / "map.nc", tmp_path / "study.sqlite"
    argv = [*GRID, "--store", str(store), "--out", str(out), "--workers", "1", "--json"]
    assert run_map(argv) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["summary"]["total"] == 24 and payload["summary"]["computed"] == 24
    assert payload["grid"]["dynamic_pressure"] == [50e3, 100e3]
    assert payload["grid"]["mach"] == [7.0, 7.5, 8.0]
    ds = load_map(out)
    assert ds.sizes["mach"] == 3 and ds.attrs["vehicle_name"] == "MAX-1A"
    assert run_map(argv) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["summary"]["computed"] == 0 and payload["summary"]["from_store"] == 24


def test_map_human_output_and_default_store(tmp_path, capsys):
    out = tmp_path / "sub" / "m.nc"
    figures = tmp_path / "figs"
    assert run_map([*GRID, "--out", str(out), "--workers", "2", "--figures", str(figures)]) == 0
    captured = capsys.readouterr()
    assert f"wrote {out} (24 points; store {out.with_suffix('.sqlite')})" in captured.out
    assert str(figures / "operating_map_q100kPa.png") in captured.out
    assert "24 points: 24 trimmed" in captured.err
    assert out.with_suffix(".sqlite").exists()


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--mach", "7:13"], "--mach = '7:13' is outside the allowed range"),
        (["--fuel", "0:2:3"], "fuel_fraction = 2"),
        (["--mach", "0.5"], "mach = 0.5"),
        (["--accel", "6,0"], "acceleration = 0"),
        (["--q-kpa", "abc"], "--q-kpa = 'abc'"),
        (["--vehicle", "max9"], "max9"),
        (["--scheduler", "tcp://127.0.0.1:1"], "pip install 'hyperascent[cluster]'"),
        (["--workers", "0"], "must be a positive integer"),
        (["--refine-envelope", "1"], "--refine-envelope 1 needs --stop-at-limit"),
        (["--refine-envelope", "5", "--stop-at-limit"], "refine_envelope = 5"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, words):
    if "--scheduler" in argv:
        try:
            import distributed  # noqa: F401
        except ImportError:
            pass
        else:
            pytest.skip("dask.distributed is installed")
    status = run_map([*argv, "--out", str(tmp_path / "m.nc"), "--workers", "1"])
    err = capsys.readouterr().err
    assert status == 2
    assert len(err.strip().splitlines()) == 1, err
    assert words in err


def test_scheduler_from_the_environment(tmp_path, capsys, monkeypatch):
    try:
        import distributed  # noqa: F401
    except ImportError:
        pass
    else:
        pytest.skip("dask.distributed is installed")
    monkeypatch.setenv("HYPERASCENT_SCHEDULER", "tcp://127.0.0.1:1")
    assert run_map([*GRID, "--out", str(tmp_path / "m.nc")]) == 2
    assert "scheduler tcp://127.0.0.1:1" in capsys.readouterr().err


def test_foreign_store_is_one_line(tmp_path, capsys):
    store = tmp_path / "s.sqlite"
    assert run_map([*GRID, "--store", str(store), "--out", str(tmp_path / "a.nc"),
                    "--workers", "1", "--json"]) == 0
    capsys.readouterr()
    status = run_map([*GRID, "--vehicle", "max1b", "--store", str(store),
                      "--out", str(tmp_path / "b.nc"), "--workers", "1"])
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1
    assert "belongs to vehicle 'MAX-1A'" in err


def test_help(capsys):
    assert run_map(["--help"]) == 0
    assert "usage: hyperascent map" in capsys.readouterr().out


@pytest.mark.parametrize("mode", ["auto", "scram"])
def test_engine_mode_reaches_every_trim(tmp_path, capsys, monkeypatch, mode):
    """--engine-mode scram: the paper's scram-only map; the setting is in each trim's options."""
    seen = []

    def recording(*args, force_settings=None, **kwargs):
        seen.append(force_settings.engine_mode)
        return toy_trim(*args, force_settings=force_settings, **kwargs)

    monkeypatch.setattr(runner_module, "_default_trim_function", lambda: recording)
    argv = ["--mach", "8", "--accel", "0,1", "--fuel", "1", "--out", str(tmp_path / "m.nc"),
            "--workers", "1", "--json", "--engine-mode", mode]
    assert run_map(argv) == 0
    assert seen == [mode, mode]


def test_seed_from_an_earlier_map_trims_only_the_new_points(tmp_path, capsys):
    small = tmp_path / "small.nc"
    assert run_map([*GRID, "--store", str(tmp_path / "a.sqlite"), "--out", str(small),
                    "--workers", "1", "--json"]) == 0
    capsys.readouterr()
    wider = ["--q-kpa", "50,75,100", *GRID[2:]]
    argv = [*wider, "--seed-from", str(small), "--store", str(tmp_path / "b.sqlite"),
            "--out", str(tmp_path / "b.nc"), "--workers", "1"]
    assert run_map([*argv, "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["seeded"] == 24 and payload["seed_from"] == str(small)
    assert payload["summary"]["from_store"] == 24 and payload["summary"]["computed"] == 12
    assert run_map(argv) == 0  # again, human output: the store already has them all
    out = capsys.readouterr().out
    assert "seeded" not in out and "36 points" in out


@pytest.mark.parametrize("seed", ["missing.nc", "vehicle"])
def test_a_bad_seed_map_is_one_line(tmp_path, capsys, seed):
    path = tmp_path / "missing.nc"
    if seed == "vehicle":  # a map of MAX-1A cannot seed a MAX-1B store
        assert run_map([*GRID, "--store", str(tmp_path / "a.sqlite"), "--out", str(path),
                        "--workers", "1", "--json"]) == 0
        capsys.readouterr()
    status = run_map([*GRID, "--vehicle", "max1b", "--seed-from", str(path),
                      "--store", str(tmp_path / "b.sqlite"), "--out", str(tmp_path / "b.nc"),
                      "--workers", "1"])
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1
    assert ("--seed-from" in err) if seed == "missing.nc" else ("only a map of the same" in err)


def test_refine_envelope_bisects_each_line_s_top(tmp_path, capsys):
    """The toy refuses ER > 1.5: at Mach 7, full tanks, its limit is a = 8.67 m/s^2; on the
    0:10:6 axis the line's last trim is 8, and two levels resolve it to 8.5."""
    out = tmp_path / "map.nc"
    argv = ["--q-kpa", "100", "--mach", "7", "--accel", "0:10:6", "--fuel", "1",
            "--stop-at-limit", "--refine-envelope", "2", "--out", str(out), "--workers", "1",
            "--json"]
    assert run_map(argv) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["refine_envelope"] == 2 and payload["summary"]["interior"] == 12
    assert payload["summary"]["computed"] == 6 + 2 + 12 + 1  # grid, bisection, interior, beyond
    line = load_map(out).squeeze()
    trimmed = line["acceleration"].values[line["status"].values == "trimmed"]
    assert trimmed.max() == 8.5 and line.attrs["refine_envelope"] == 2
