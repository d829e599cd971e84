"""The command-line contract (ARCHITECTURE.md, "Command line"), for every subcommand.

The subcommands and their options are discovered from the argparse parser, so
a new subcommand is held to the contract as soon as it is registered:

- ``--help`` exits 0 and shows the subcommand's usage;
- every subcommand that does work accepts ``--json``, and where a run is fast
  its ``--json`` output is valid JSON (the slow ones, listed in ``SLOW`` with
  the test that runs them, are only checked to accept it here);
- a wrong vehicle name, a missing vehicle file and an out-of-range value of
  every numeric option exit with status 2 and one line on stderr that names
  the option, with no traceback and nothing on stdout;
- docs/cli.md documents every subcommand and every option.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from importlib.resources import files
from pathlib import Path

import pytest

from hyperascent import cli, cli_demo
from hyperascent.errors import InputError

DOCS = Path(__file__).resolve().parents[2] / "docs" / "cli.md"


def _subcommands(parser: argparse.ArgumentParser) -> dict:
    action = next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)),
                  None)
    return {} if action is None else dict(action.choices)


def _walk(parser, path=()):
    yield path, parser
    for name, sub in _subcommands(parser).items():
        yield from _walk(sub, (*path, name))


PARSERS = dict(_walk(cli.build_parser()))
COMMANDS = [path for path in PARSERS if path]
#: Subcommands that run something (no further subcommands below them).
LEAVES = [path for path in COMMANDS if not _subcommands(PARSERS[path])]


def _ids(paths):
    return [" ".join(path) for path in paths]


def _options(path) -> dict:
    """Option string -> action of a subcommand (``--help`` left out)."""
    return {s: a for a in PARSERS[path]._actions for s in a.option_strings
            if s.startswith("--") and not isinstance(a, argparse._HelpAction)}


def _positionals(path) -> list:
    return [a for a in PARSERS[path]._actions
            if not a.option_strings and not isinstance(a, argparse._SubParsersAction)]


def _leaves_with(option: str) -> list:
    return [path for path in LEAVES if option in _options(path)]


def preset_file(tmp_path: Path) -> Path:
    path = tmp_path / "copy.toml"
    path.write_text((files("hyperascent.vehicle") / "presets" / "max1a.toml").read_text())
    return path


#: Arguments without which a subcommand does nothing (its required options included).
def needed(path, tmp_path: Path) -> list[str]:
    return {
        ("trim",): ["--mach", "8"],
        ("vehicle", "export"): ["--stl", str(tmp_path / "x.stl")],
        ("vehicle", "validate"): [str(preset_file(tmp_path))],
        ("map",): ["--out", str(tmp_path / "m.nc"), "--workers", "1"],
        ("atmosphere",): ["--altitude-km", "30"],
        ("optimize",): ["--map", str(tmp_path / "none.nc")],
        ("report",): [str(tmp_path / "study")],
        ("study",): ["demo", "--out", str(tmp_path / "study")],
    }.get(tuple(path), [])


#: Fast --json runs: subcommand -> a key the JSON object must have.
FAST_JSON = {
    ("atmosphere",): "pressure_Pa",
    ("vehicle", "show"): "flowpath",
    ("vehicle", "validate"): "valid",
    ("vehicle", "export"): "stl",
}
#: Slow subcommands: their --json output is checked by the test named here.
SLOW = {
    ("demo",): "tests/unit/maps/test_study_pipeline.py::test_demo_json_from_the_command_line",
    ("trim",): "tests/unit/test_cli.py::test_trim_json_on_a_vehicle_file",
    ("map",): "tests/unit/maps/test_map_cli.py::test_map_writes_the_netcdf_and_resumes",
    ("bench",): "tests/unit/test_cli.py::test_bench_runs_small_and_reports_json",
    ("chemistry", "build"): "tests/unit/test_cli.py::"
    "test_chemistry_build_writes_a_table_with_provenance",
    ("optimize",): "tests/unit/trajectory/test_cli_optimize.py::"
    "test_optimize_json_has_every_schedule_and_the_optima_agree",
    ("report",): "tests/unit/report/test_report_html.py::"
    "test_report_json_lists_the_page_and_the_table",
    ("modes",): "tests/unit/test_cli.py::test_modes_json_and_figure_scram_only",
    ("study",): "tests/unit/maps/test_studies.py::test_study_json_from_the_command_line",
}

#: A value out of the allowed range for every option that takes a number.
BAD_VALUES = {
    "--mach": ["-8"],
    "--q-kpa": ["-5"],
    "--q-bounds": ["100:50"],
    "--q-start": ["-5"],
    "--q-end": ["-5"],
    "--convergence": ["51,26", "1,5", "26"],
    "--accel": ["nan"],
    "--fuel": ["1.5"],
    "--altitude-km": ["-100"],
    "--alpha-deg": ["100"],
    "--er": ["-1"],
    "--size": ["0"],
    "--repeats": ["0"],
    "--dpi": ["0"],
    "--workers": ["0"],
    "--nodes": ["1"],
    "--starts": ["0"],
    "--tanks": ["0"],
    "--simulation-nodes": ["1"],
    "--er-max": ["0"],
    "--tolerance": ["0"],
    "--refine-envelope": ["5", "-1"],
    "--gamma-deg": ["95"],
    "--envelope-margin": ["-1", "nan"],
}
#: Reversed ranges of the map axes (START:STOP:NUM with START > STOP).
REVERSED_AXES = {"--mach": "13:7:7", "--accel": "6:0:7", "--fuel": "1:0:3", "--q-kpa": "100:50:2"}
#: Options that take something other than a number (files, names, choices) or nothing.
NOT_NUMERIC = {"--vehicle", "--stl", "--figures", "--format", "--output", "--store", "--out",
               "--scheduler", "--line", "--json", "--no-warm-start", "--version",
               "--map", "--surrogate", "--method", "--scram-only", "--point", "--no-climb-gravity",
               "--engine-mode", "--stop-at-limit", "--figure", "--seed-from", "--list",
               "--solver", "--own-turn", "--lift-polar"}


def run(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hyperascent.cli", *args], capture_output=True,
                          text=True, check=False, cwd=cwd)


def run_in_process(argv, capsys) -> tuple[int, str, str]:
    """``main(argv)`` as the entry point runs it; argparse's exits become statuses."""
    try:
        status = cli.main(argv)
    except SystemExit as exit_:
        status = exit_.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def assert_one_line_error(status, out, err, *words):
    assert status == cli.EXIT_BAD_INPUT, (status, err)
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert out == "", out
    for word in words:
        assert word in lines[0], (word, lines[0])


# ---------------------------------------------------------------------- discovery


def test_the_parser_has_the_documented_subcommands():
    """The discovery finds what ARCHITECTURE.md promises (and cannot pass on an empty list)."""
    for expected in [("trim",), ("map",), ("optimize",), ("demo",), ("bench",),
                     ("vehicle", "show"),
                     ("vehicle", "validate"), ("vehicle", "export")]:
        assert expected in LEAVES
    assert ("vehicle",) in COMMANDS and ("vehicle",) not in LEAVES


# ---------------------------------------------------------------------- help and JSON


@pytest.mark.parametrize("path", [(), *COMMANDS], ids=["hyperascent", *_ids(COMMANDS)])
def test_help_exits_zero_with_the_usage(path, capsys):
    status, out, _ = run_in_process([*path, "--help"], capsys)
    assert status == 0
    assert out.startswith(f"usage: {' '.join(('hyperascent', *path))}")


def test_help_from_the_installed_entry_point():
    result = run("map", "--help")
    assert result.returncode == 0 and "usage: hyperascent map" in result.stdout


@pytest.mark.parametrize("path", LEAVES, ids=_ids(LEAVES))
def test_every_subcommand_accepts_json(path, capsys):
    assert "--json" in _options(path)
    _, out, _ = run_in_process([*path, "--help"], capsys)
    assert "--json" in out


@pytest.mark.parametrize("path", LEAVES, ids=_ids(LEAVES))
def test_every_subcommand_has_its_json_checked(path):
    """A new subcommand gets a fast --json case here, or a slow one run elsewhere."""
    assert (path in FAST_JSON) != (path in SLOW), f"add {' '.join(path)} to FAST_JSON or SLOW"


@pytest.mark.parametrize("path", list(FAST_JSON), ids=_ids(FAST_JSON))
def test_json_output_is_valid_json(path, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = run_in_process([*path, *needed(path, tmp_path), "--json"], capsys)
    assert status == 0, err
    payload = json.loads(out)
    assert isinstance(payload, dict)
    assert FAST_JSON[path] in payload


# ---------------------------------------------------------------------- bad input


VEHICLE_LEAVES = _leaves_with("--vehicle")


@pytest.mark.parametrize("path", VEHICLE_LEAVES, ids=_ids(VEHICLE_LEAVES))
def test_a_wrong_vehicle_name_is_one_line_naming_the_option(path, tmp_path, capsys,
                                                            monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = run_in_process([*path, *needed(path, tmp_path), "--vehicle", "max9"],
                                      capsys)
    assert_one_line_error(status, out, err, "--vehicle", "'max9'", "max1a", "max1b")


@pytest.mark.parametrize("path", VEHICLE_LEAVES, ids=_ids(VEHICLE_LEAVES))
def test_a_missing_vehicle_file_is_one_line_naming_the_option(path, tmp_path, capsys,
                                                              monkeypatch):
    monkeypatch.chdir(tmp_path)
    missing = tmp_path / "nowhere" / "vehicle.toml"
    status, out, err = run_in_process(
        [*path, *needed(path, tmp_path), "--vehicle", str(missing)], capsys)
    assert_one_line_error(status, out, err, "--vehicle", str(missing), "existing")


def test_a_missing_vehicle_file_to_validate_is_one_line(tmp_path, capsys):
    missing = tmp_path / "vehicle.toml"
    status, out, err = run_in_process(["vehicle", "validate", str(missing)], capsys)
    assert_one_line_error(status, out, err, "vehicle file", str(missing), "existing")


@pytest.mark.parametrize("path", LEAVES, ids=_ids(LEAVES))
def test_every_numeric_option_has_a_bad_value_here(path):
    """A new numeric option must get an out-of-range value in BAD_VALUES."""
    numeric = set(_options(path)) - NOT_NUMERIC
    assert numeric <= set(BAD_VALUES), numeric - set(BAD_VALUES)


BAD_CASES = [(path, option, value) for path in LEAVES for option in _options(path)
             for value in BAD_VALUES.get(option, [])]
BAD_CASES += [(path, option, value) for path in _leaves_with("--mach")
              for option, value in REVERSED_AXES.items()
              if option in _options(path) and _options(path)[option].metavar == "AXIS"]


@pytest.mark.parametrize(("path", "option", "value"), BAD_CASES,
                         ids=[f"{' '.join(p)} {o} {v}" for p, o, v in BAD_CASES])
def test_a_bad_value_is_one_line_naming_the_option(path, option, value, tmp_path, capsys,
                                                   monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, out, err = run_in_process([*path, *needed(path, tmp_path), f"{option}={value}"],
                                      capsys)
    assert_one_line_error(status, out, err, option)
    assert list(tmp_path.glob("*.nc")) == []  # nothing was written


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["trim", "--mach=-8"], ["--mach -8", "mach = -8", "> 1"]),
        (["map", "--mach", "13:7:7"], ["--mach 13:7:7", "strictly increasing"]),
        (["demo", "--vehicle", "max9"], ["--vehicle = 'max9'"]),
        (["vehicle", "show", "--vehicle", "no/such/file.toml"], ["--vehicle", "no/such/file.toml"]),
    ],
)
def test_bad_input_from_the_real_entry_point(args, words, tmp_path):
    """End to end through a new interpreter: the exit status and stderr a user sees."""
    result = run(*args, cwd=tmp_path)
    assert_one_line_error(result.returncode, result.stdout, result.stderr, *words)


def test_the_option_is_named_only_when_the_value_is_the_users(monkeypatch, capsys):
    """An error about another value of the same quantity (deep in a model) is not blamed
    on the option."""
    raised = []

    def fail(args):
        raise raised[-1]

    monkeypatch.setattr(cli_demo, "_command_demo", fail)
    raised.append(InputError("dynamic_pressure", -3000.0, "> 0 Pa"))
    _, _, err = run_in_process(["demo", "--q-kpa", "-3"], capsys)
    assert err.startswith("hyperascent demo: error: --q-kpa -3: dynamic_pressure = -3000 ")
    raised.append(InputError("mach", 29.9, "below the model's limit"))
    _, _, err = run_in_process(["demo", "--mach", "8"], capsys)
    assert err == "hyperascent demo: error: mach = 29.9 is outside the allowed range: " \
                  "below the model's limit\n"


def test_an_unexpected_error_is_one_line_with_status_1(monkeypatch, capsys):
    def fail(args):
        raise ValueError("math domain error\nsecond line")

    monkeypatch.setattr(cli, "_command_atmosphere", fail)
    monkeypatch.delenv(cli.TRACEBACK_VARIABLE, raising=False)
    status, _, err = run_in_process(["atmosphere", "--altitude-km", "1"], capsys)
    assert status == cli.EXIT_INTERNAL_ERROR != cli.EXIT_BAD_INPUT
    assert err.strip().splitlines() == [
        "hyperascent atmosphere: internal error: ValueError: math domain error second line "
        f"(set {cli.TRACEBACK_VARIABLE}=1 for the traceback; please report it)"]
    monkeypatch.setenv(cli.TRACEBACK_VARIABLE, "1")
    with pytest.raises(ValueError, match="math domain error"):
        cli.main(["atmosphere", "--altitude-km", "1"])


# ---------------------------------------------------------------------- docs/cli.md


def _doc_sections() -> dict:
    """``## `hyperascent ...` `` heading -> the text of that section of docs/cli.md."""
    text = DOCS.read_text(encoding="utf-8")
    parts = re.split(r"^#{2,3} `hyperascent ?([a-z -]*)`\s*$", text, flags=re.MULTILINE)
    return {tuple(name.split()): body for name, body in zip(parts[1::2], parts[2::2],
                                                            strict=True)}


def test_the_docs_have_a_section_per_subcommand():
    sections = _doc_sections()
    missing = [" ".join(path) for path in [(), *COMMANDS] if path not in sections]
    assert not missing, f"docs/cli.md has no section for: {missing}"


@pytest.mark.parametrize("path", [(), *LEAVES], ids=["hyperascent", *_ids(LEAVES)])
def test_the_docs_list_every_option_of_a_subcommand(path):
    body = _doc_sections().get(path, "")
    names = list(_options(path)) + [a.metavar or a.dest for a in _positionals(path)]
    missing = [name for name in names if f"`{name}" not in body]
    assert not missing, f"docs/cli.md, section hyperascent {' '.join(path)}: missing {missing}"
