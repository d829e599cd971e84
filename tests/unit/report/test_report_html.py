"""The study report page (``hyperascent.report.html``) and ``hyperascent report``, no browser.

The study is the closed-form map of :mod:`hyperascent.bench.trajectory`
(Mach 7-13 at 75 and 100 kPa): fit and optimisers take a few seconds.
"""

from __future__ import annotations

import base64
import html
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from hyperascent import cli
from hyperascent.bench.trajectory import closed_form_map
from hyperascent.maps import save_map
from hyperascent.report._html_paper import PAPER_TABLE2
from hyperascent.report._html_validation import VALIDATION, VALIDATION_DOC
from hyperascent.report.html import MethodRun, run_free_altitude, run_study, write_report
from hyperascent.trajectory import Surrogate

REPOSITORY = Path(__file__).resolve().parents[3]
SECTIONS = ("vehicle", "maps", "trajectories", "table2", "dynamic-pressure", "free-altitude",
            "provenance", "validation")
VOID = {"meta", "img", "br", "hr", "link", "input"}


class _Page(HTMLParser):
    """Tag balance, ids, images, links and the cell texts of every table with an id."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.ids, self.images, self.links = [], [], set(), [], []
        self.tables, self.scripts = {}, 0
        self._table = self._row = self._cell = None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag not in VOID:
            self.stack.append(tag)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        if tag == "a":
            self.links.append(attrs.get("href", ""))
        if tag == "script":
            self.scripts += 1
        if tag == "table":
            self._table = self.tables.setdefault(attrs.get("id", f"table{len(self.tables)}"), [])
        elif tag == "tr" and self._table is not None:
            self._row = []
            self._table.append(self._row)
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
        else:
            self.stack.pop()
        if tag in ("td", "th") and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "table":
            self._table = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def parse(path: Path) -> _Page:
    parser = _Page()
    parser.feed(path.read_text(encoding="utf-8"))
    parser.close()
    return parser


def study_map():
    return closed_form_map(mach=np.linspace(7.0, 13.0, 13), acceleration=np.arange(0.0, 7.0),
                           fuel_fraction=np.linspace(0.0, 1.0, 6),
                           dynamic_pressure=(75e3, 100e3))


@pytest.fixture(scope="module")
def study():
    ds = study_map()
    runs = run_study(Surrogate.from_map(ds), dynamic_pressures=ds["dynamic_pressure"].values,
                     nodes=21)
    return ds, runs


@pytest.fixture(scope="module")
def report(study, tmp_path_factory):
    ds, runs = study
    out = tmp_path_factory.mktemp("report")
    path = write_report(out, map_dataset=ds, trajectories=runs,
                        provenance={"study <folder>": "<script>alert('x')</script> & co"},
                        settings={"nodes": 21}, chemistry=None)
    return path, parse(path), runs


def test_the_page_parses_and_has_every_section(report):
    path, page, _ = report
    assert path.name == "index.html"
    assert page.errors == [] and page.stack == []
    assert set(SECTIONS) <= page.ids
    assert {f"#{s}" for s in SECTIONS} <= set(page.links)  # the table of contents


def test_the_page_is_self_contained(report):
    path, page, _ = report
    text = path.read_text(encoding="utf-8")
    assert page.scripts == 0
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text)
    assert page.images, "no figures"
    for src in page.images:
        prefix = "data:image/png;base64,"
        assert src.startswith(prefix)
        assert base64.b64decode(src[len(prefix):])[:8] == b"\x89PNG\r\n\x1a\n"


def test_text_is_escaped(report):
    path, page, _ = report
    text = path.read_text(encoding="utf-8")
    assert "<script>" not in text and page.scripts == 0
    assert "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt; &amp; co" in text
    assert ["study <folder>", "<script>alert('x')</script> & co"] in page.tables["provenance"]


def test_the_method_tables_hold_the_fuel_and_time_of_each_run(report):
    _, page, runs = report
    for q in (75, 100):
        rows = {row[0]: row for row in page.tables[f"methods-q{q}kPa"][1:]}
        at_q = [r for r in runs if r.dynamic_pressure == q * 1e3]
        assert len(at_q) == 8 and set(rows) == {r.label for r in at_q}
        for run in at_q:
            assert rows[run.label][1] == f"{run.trajectory.fuel_used:.1f}"
            assert rows[run.label][2] == f"{run.trajectory.total_time:.1f}"


def test_table2_shows_ours_only_where_the_study_has_them(report):
    _, page, runs = report
    header, *rows = page.tables["table2"]
    assert header[1:3] == ["paper, 50 kPa, tanks 70%", "ours, 50 kPa, tanks 70%"]
    table = {row[0]: row[1:] for row in rows}
    assert set(table) == set(PAPER_TABLE2)
    best = min(r.fuel_used for r in runs if r.dynamic_pressure == 100e3
               and r.method in ("direct", "sequential", "dynamic_programming"))
    for row, published in PAPER_TABLE2.items():
        paper = table[row][0::2]
        ours = table[row][1::2]
        assert paper == ["–" if v is None else f"{v:.1f}" for v in published]
        assert ours[0] == "not computed" and ours[3] == "not computed"  # 50, 125 kPa
        assert ours[1] != "not computed" and ours[2] != "not computed"  # 75, 100 kPa
    assert table["minimum fuel"][5].startswith(f"{best:.1f} (")
    assert html.escape("closed-form, not the paper's MAX-1A") in report[0].read_text(
        encoding="utf-8")


def test_an_empty_report_says_what_is_missing(tmp_path):
    path = write_report(tmp_path / "empty", chemistry=None)
    page = parse(path)
    text = path.read_text(encoding="utf-8")
    assert page.errors == [] and set(SECTIONS) <= page.ids
    assert "No vehicle was given" in text and "No operating map was given" in text
    assert "No trajectories were given" in text and page.images == []
    ours = [cell for row in page.tables["table2"][1:] for cell in row[2::2]]
    assert ours == ["not computed"] * 4 * len(PAPER_TABLE2)
    assert "Not known: the map does not record the chemistry table" in text


def test_trajectories_by_label_and_a_method_that_could_not_run(study, tmp_path):
    _, runs = study
    best = next(r for r in runs if r.method == "direct" and r.dynamic_pressure == 100e3)
    path = write_report(tmp_path, trajectories={"mine": best.trajectory}, chemistry=None)
    rows = parse(path).tables["methods-q100kPa"][1:]
    assert rows[0][:2] == ["mine", f"{best.trajectory.fuel_used:.1f}"]
    refused = MethodRun(label="constant a = 9 m/s^2", method="constant",
                        dynamic_pressure=100e3, mach_start=7.0, mach_end=13.0,
                        fuel_fraction_start=1.0, acceleration=9.0,
                        error="acceleration = 9 is outside the allowed range: <= 4")
    path = write_report(tmp_path / "refused", trajectories=[best, refused], chemistry=None)
    row = parse(path).tables["methods-q100kPa"][2]
    assert row[:3] == ["constant a = 9 m/s^2", "not computed", "not computed"]
    assert row[-1] == refused.error


def test_the_vehicle_section_has_its_pictures_and_summary(tmp_path):
    from hyperascent.vehicle import Vehicle

    path = write_report(tmp_path, vehicle=Vehicle.from_preset("max1a"),
                        map_dataset=closed_form_map(), chemistry=None)
    page = parse(path)
    summary = dict(page.tables["vehicle-summary"][1:])
    assert summary["dimensions: length_m"] == "28.5"
    assert len(page.images) >= 4 + 2  # four views; Fig. 7 and the fuel-flow map
    assert "The map was built for vehicle closed-form" in path.read_text(encoding="utf-8")


# ---------------------------------------------------------------------- validation data


def _doc_rows() -> list[list[str]]:
    """The rows of the first table of docs/validation.md, the model carried down blank cells."""
    rows, model = [], ""
    for line in (REPOSITORY / VALIDATION_DOC).read_text(encoding="utf-8").splitlines():
        if not line.startswith("| ") or line.startswith("|---"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or cells[0] == "model":
            continue
        model = cells[0] or model
        rows.append([model, *cells[1:]])
    return rows


@pytest.mark.parametrize("entry", VALIDATION, ids=[v.test.split("::")[-1] for v in VALIDATION])
def test_each_validation_entry_is_a_row_of_the_docs_and_its_test_exists(entry):
    assert [entry.model, entry.reference, entry.tolerance, entry.measured] in _doc_rows()
    file, name = entry.test.split("::")
    assert re.search(rf"^def {name}\(", (REPOSITORY / file).read_text(encoding="utf-8"),
                     flags=re.MULTILINE), entry.test


# ---------------------------------------------------------------------- the command


def test_report_json_lists_the_page_and_the_table(tmp_path, capsys):
    study = tmp_path / "study"
    study.mkdir()
    save_map(closed_form_map(), study / "map.nc")
    status = cli.main(["report", str(study), "--nodes", "11", "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    payload = json.loads(captured.out)
    page = Path(payload["report"])
    assert page == study / "report" / "index.html" and page.is_file()
    assert payload["vehicle"] is None  # "closed-form" is not a preset and there is no file
    assert len(payload["results"]) == 8
    tables = parse(page).tables["methods-q100kPa"][1:]
    for row, result in zip(tables, payload["results"], strict=True):
        assert row[:2] == [result["method"], f"{result['fuel_used_kg']:.1f}"]


def test_the_study_vehicle_file_is_used(tmp_path):
    from importlib.resources import files

    from hyperascent.cli_report import _study_vehicle

    (tmp_path / "vehicle.toml").write_text(
        (files("hyperascent.vehicle") / "presets" / "max1b.toml").read_text())
    assert _study_vehicle(tmp_path, closed_form_map()).name == "MAX-1B"
    (tmp_path / "vehicle.toml").unlink()
    ds = closed_form_map()
    assert _study_vehicle(tmp_path, ds) is None
    ds.attrs["vehicle_name"] = "MAX-1A"
    assert _study_vehicle(tmp_path, ds).name == "MAX-1A"


@pytest.mark.parametrize("make", ["missing", "no map"])
def test_a_bad_study_folder_is_one_line(make, tmp_path, capsys):
    study = tmp_path / "study"
    if make == "no map":
        study.mkdir()
    status = cli.main(["report", str(study)])
    err = capsys.readouterr().err
    assert status == cli.EXIT_BAD_INPUT
    assert len(err.strip().splitlines()) == 1 and f"STUDY {study}" in err


def test_an_out_folder_that_cannot_be_written_is_refused_first(tmp_path, capsys, monkeypatch):
    study = tmp_path / "study"
    study.mkdir()
    save_map(closed_form_map(), study / "map.nc")
    (tmp_path / "a file").write_text("")

    def never(*args, **kwargs):
        raise AssertionError("the optimisers ran")

    monkeypatch.setattr("hyperascent.report.html.run_study", never)
    status = cli.main(["report", str(study), "--out", str(tmp_path / "a file" / "report")])
    err = capsys.readouterr().err
    assert status == cli.EXIT_BAD_INPUT and err.count("\n") == 1
    assert "--out" in err and "cannot write" in err


def test_free_altitude_section_beside_the_constant_q_optima(study, tmp_path):
    """A map at 75 and 100 kPa: the free path (q within 75-100 kPa) is no worse than either."""
    ds, runs = study
    surrogate = Surrogate.from_map(ds)
    free, constant, message = run_free_altitude(surrogate, mach=(7.0, 9.0),
                                                fuel_fraction_start=1.0, nodes=9)
    assert message == "" and free is not None
    assert [r.dynamic_pressure for r in constant] == [75e3, 100e3]
    assert all(free.fuel_used <= r.fuel_used * (1 + 1e-6) for r in constant)
    assert np.all((free.dynamic_pressure >= 75e3 - 1e-6) & (free.dynamic_pressure <= 100e3 + 1e-6))
    path = write_report(tmp_path, map_dataset=ds, trajectories=runs, chemistry=None,
                        free_altitude=free, free_altitude_runs=constant)
    page = parse(path)
    rows = page.tables["free-altitude"][1:]
    assert [row[0] for row in rows] == ["direct at q = 75 kPa", "direct at q = 100 kPa",
                                        "free altitude"]
    assert rows[-1][1] == f"{free.fuel_used:.1f}"
    assert rows[0][1] == f"{constant[0].fuel_used:.1f}"
    assert len(page.images) >= 1


def test_a_single_q_map_says_why_there_is_no_free_path(tmp_path):
    surrogate = Surrogate.from_map(closed_form_map())
    free, constant, message = run_free_altitude(surrogate, mach=(7.0, 9.0),
                                                fuel_fraction_start=1.0, nodes=5)
    assert free is None and constant == []
    assert "two or more dynamic pressures" in message
    path = write_report(tmp_path, chemistry=None, free_altitude_message=message)
    assert "two or more dynamic pressures" in path.read_text(encoding="utf-8")


def test_report_json_has_the_free_path_of_a_multi_q_map(tmp_path, capsys):
    study = tmp_path / "study"
    study.mkdir()
    save_map(study_map(), study / "map.nc")
    status = cli.main(["report", str(study), "--nodes", "7", "--mach", "7:9", "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    result = json.loads(captured.out)
    free, fixed = result["free_altitude"], result["free_altitude_fixed_ends"]
    assert free["computed"] and free["fuel_used_kg"] > 0.0
    assert len(free["dynamic_pressure_kpa"]) == 7
    # trajectory B: q at the top of the corridor at both ends, no less fuel than A
    assert fixed["computed"] and fixed["fuel_used_kg"] >= free["fuel_used_kg"] * (1 - 1e-6)
    assert fixed["dynamic_pressure_kpa"][0] == pytest.approx(100.0)
    assert fixed["dynamic_pressure_kpa"][-1] == pytest.approx(100.0)
    page = parse(Path(result["report"]))
    rows = page.tables["fuel-against-q"][1:]
    assert [row[0] for row in rows[:2]] == ["75", "100"]
    assert [row[1] for row in rows[2:]] == ["free altitude A", "free altitude B"]
    assert [row[0] for row in page.tables["free-altitude"][-2:]] == [
        "free altitude A (ends free)", "free altitude B (ends fixed)"]
