"""Ascents compared across dynamic pressure: figures (Figs. 17-18) and the report section.

The study is the closed-form map of :mod:`hyperascent.bench.trajectory` over
MAX-1B's Mach 4.5 -> 7 at 55, 75 and 100 kPa: fit and optimisers take seconds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_report_html import parse  # the page parser of the report tests (same folder)

from hyperascent.bench.trajectory import closed_form_map
from hyperascent.report._html_dynamic_pressure import (
    PAPER_MAX1B,
    best_by_pressure,
    dynamic_pressure_section,
)
from hyperascent.report.ascent_figures import (
    plot_ascent_comparison,
    plot_fuel_against_dynamic_pressure,
    plot_schedules_and_mode_boundary,
    ram_to_scram_mach,
)
from hyperascent.report.html import run_fixed_ends, run_free_altitude, run_study
from hyperascent.trajectory import Surrogate

PRESSURES = (55e3, 75e3, 100e3)


@pytest.fixture(scope="module")
def study():
    ds = closed_form_map(mach=np.linspace(4.5, 7.0, 6), acceleration=np.arange(0.0, 6.0),
                         fuel_fraction=(0.0, 0.5, 1.0), dynamic_pressure=PRESSURES)
    surrogate = Surrogate.from_map(ds)
    runs = run_study(surrogate, mach=(4.5, 7.0), dynamic_pressures=PRESSURES,
                     fuel_fraction_start=0.5, nodes=11, accelerations=(2.0,))
    return surrogate, runs


def _tables(text: str, tmp_path):
    """Parse an HTML fragment with the report tests' page parser."""
    path = tmp_path / "section.html"
    path.write_text(text, encoding="utf-8")
    return parse(path)


@pytest.mark.parametrize(("modes", "expected"), [
    (["ram", "ram", "scram", "scram"], 6.0),
    (["ram", "", "scram", "scram"], 6.0),
    (["scram", "ram", "ram", "scram"], 7.0),
    (["scram", "scram", "scram", "scram"], math.nan),
    (["ram", "ram", "ram", ""], math.nan),
])
def test_ram_to_scram_is_the_first_scram_node_after_a_ram_one(modes, expected):
    got = ram_to_scram_mach([4.5, 5.0, 6.0, 7.0], modes)
    assert (math.isnan(got) and math.isnan(expected)) or got == expected


def test_the_fuel_against_q_line_is_the_runs_fuel_and_the_star_their_least(study):
    _, runs = study
    best = best_by_pressure(runs)
    assert [r.dynamic_pressure for r in best] == list(PRESSURES)
    for r in best:  # the least fuel of the optimisers at that q
        same_q = [o.fuel_used for o in runs if o.dynamic_pressure == r.dynamic_pressure
                  and o.method in ("direct", "sequential", "dynamic_programming")]
        assert r.fuel_used == min(same_q)
    figure = plot_fuel_against_dynamic_pressure(best, published=PAPER_MAX1B)
    line, star, paper = figure.axes[0].get_lines()[:3]
    np.testing.assert_array_equal(line.get_xdata(), np.array(PRESSURES) / 1e3)
    np.testing.assert_array_equal(line.get_ydata(), [r.fuel_used for r in best])
    assert star.get_ydata()[0] == min(r.fuel_used for r in best)
    np.testing.assert_array_equal(paper.get_ydata(), [898.0, 1019.0])


def test_the_integrand_panel_integrates_to_the_fuel_used(study):
    """Fig. 18c is mdot_f / a over Mach; its trapezoid over V is Eq. (15), the fuel used."""
    _, runs = study
    best = best_by_pressure(runs)
    figure = plot_ascent_comparison(best)
    cumulative, in_time, integrand = figure.axes[:3]
    for k, run in enumerate(best):
        t = run.trajectory
        per_speed = integrand.get_lines()[k].get_ydata()
        np.testing.assert_allclose(per_speed, t.fuel_mass_flow / t.acceleration, rtol=1e-12)
        trapezoid = np.sum(0.5 * (per_speed[1:] + per_speed[:-1]) * np.diff(t.speed))
        np.testing.assert_allclose(trapezoid, t.fuel_used, rtol=1e-9)
        np.testing.assert_allclose(cumulative.get_lines()[k].get_ydata()[-1], t.fuel_used,
                                   rtol=1e-12)
        np.testing.assert_array_equal(in_time.get_lines()[k].get_xdata(), t.time)


def test_each_schedule_is_drawn_within_its_envelope_and_boundary(study):
    """Fig. 16: a(M) of each ascent under the envelope at its own q and fuel (scram-only map:
    the scram boundary is the envelope, every node is scram)."""
    surrogate, runs = study
    best = best_by_pressure(runs)[:2]
    figure = plot_schedules_and_mode_boundary(best, surrogate)
    assert len(figure.axes) == 2
    for axes, run in zip(figure.axes, best, strict=True):
        t = run.trajectory
        top, scram, path, scram_nodes = axes.get_lines()
        np.testing.assert_array_equal(path.get_ydata(), t.acceleration)
        np.testing.assert_allclose(top.get_ydata(), surrogate.max_acceleration(
            t.mach, t.fuel_fraction, run.dynamic_pressure), rtol=1e-12)
        np.testing.assert_array_equal(scram.get_ydata(), top.get_ydata())
        assert np.all(t.acceleration <= top.get_ydata() * (1 + 1e-9))
        assert len(scram_nodes.get_xdata()) == t.nodes


def test_ends_fixed_at_the_top_cost_no_less_than_ends_free(study):
    surrogate, _ = study
    free, constant, message = run_free_altitude(surrogate, mach=(4.5, 7.0),
                                                fuel_fraction_start=0.5, nodes=9)
    fixed, fixed_message = run_fixed_ends(surrogate, mach=(4.5, 7.0), fuel_fraction_start=0.5,
                                          nodes=9)
    assert message == fixed_message == ""
    q = np.asarray(fixed.dynamic_pressure)
    assert q[0] == pytest.approx(100e3, rel=1e-9) and q[-1] == pytest.approx(100e3, rel=1e-9)
    assert np.all((q >= 55e3 * (1 - 1e-9)) & (q <= 100e3 * (1 + 1e-9)))
    assert fixed.fuel_used >= free.fuel_used * (1 - 1e-6)
    assert all(free.fuel_used <= r.fuel_used * (1 + 1e-6) for r in constant)


def test_the_section_sets_the_papers_max1b_values_beside_ours(study, tmp_path):
    surrogate, runs = study
    text = dynamic_pressure_section(runs, vehicle_name="MAX-1B", surrogate=surrogate)
    page = _tables(text, tmp_path)
    header, *rows = page.tables["fuel-against-q"]
    assert header[-1] == "paper [kg]" and "ram → scram at Mach" in header
    assert [row[0] for row in rows] == ["55", "75", "100"]
    assert [row[-1] for row in rows] == ["898", "", "1019"]
    best = best_by_pressure(runs)
    assert [row[2] for row in rows] == [f"{r.fuel_used:.1f}" for r in best]
    assert sum(row[4] == "+0.0 %" for row in rows) >= 1  # the best q against itself
    assert all(row[5] == "none" for row in rows)  # the closed-form map is scram only
    assert len(page.images) == 3 and page.errors == []


def test_the_section_leaves_the_paper_out_for_another_case(study, tmp_path):
    _, runs = study
    page = _tables(dynamic_pressure_section(runs, vehicle_name="MAX-1A"), tmp_path)
    header = page.tables["fuel-against-q"][0]
    assert "paper [kg]" not in header and "ram → scram at Mach" not in header


def test_one_dynamic_pressure_says_what_is_missing(study):
    _, runs = study
    text = dynamic_pressure_section([r for r in runs if r.dynamic_pressure == 75e3])
    assert "two or more constant dynamic pressures" in text and "<table" not in text
