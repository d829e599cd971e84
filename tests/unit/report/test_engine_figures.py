"""The engine-profile figure writes a non-trivial PNG."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest

import hyperascent as ha
from hyperascent.chemistry.store import default_table
from hyperascent.errors import InputError
from hyperascent.propulsion.engine import isolator_air_mass_flow, solve_engine
from hyperascent.propulsion.jet_combustor import solve_jet_combustor
from hyperascent.propulsion.modes import ModeBoundaries
from hyperascent.propulsion.waves.states import FlowState
from hyperascent.report.engine_figures import (
    plot_engine_profiles,
    plot_heat_release,
    plot_mode_regions,
)


@pytest.fixture(scope="module")
def flowpath():
    return ha.Vehicle.from_preset("max1a").flowpath


def _solve(flowpath, mach, temperature, pressure, er):
    state = FlowState(mach, temperature, pressure, 0.0)
    return solve_engine(flowpath, state, isolator_air_mass_flow(flowpath, state), er,
                        table=default_table(), reference_pressure=0.0)


def test_png_has_content(flowpath, tmp_path):
    results = {"ER 1": _solve(flowpath, 4.0, 1000.0, 50e3, 1.0),
               "ER 0.5": _solve(flowpath, 4.0, 1000.0, 50e3, 0.5)}
    fig = plot_engine_profiles(results, flowpath=flowpath)
    path = tmp_path / "engine.png"
    fig.savefig(path, dpi=60)
    img = matplotlib.image.imread(path)
    assert img.shape[0] > 300 and img.shape[1] > 300
    colours = np.unique(img[..., :3].reshape(-1, 3).round(2), axis=0)
    assert len(colours) > 20
    assert len(fig.axes) == 5 and fig.axes[0].xaxis_inverted()


def test_rejects_results_without_profiles():
    with pytest.raises(InputError):
        plot_engine_profiles({"bad": object()})


def _boundaries(mach, scram, unstart):
    state = FlowState(3.0, 900.0, 50e3, 0.0)
    # a scram-search "none" (no scram solution) and the unstart search's ram and none
    samples = ((scram + 0.1, "none", ""), (scram + 0.01, "ram", ""), (scram + 0.05, "none", ""))
    return ModeBoundaries(state, scram, unstart, (0.05, 3.0), 0.02, samples=samples,
                          flight_mach=mach, sample_searches=("scram", "auto", "auto"))


def test_mode_regions_png_has_three_bands(tmp_path):
    items = [_boundaries(5.0, 0.24, 0.9), _boundaries(6.0, 0.43, 1.4),
             _boundaries(7.0, 0.75, float("nan")), _boundaries(10.0, 3.0, float("nan"))]
    fig = plot_mode_regions(items)
    ax = fig.axes[0]
    assert ax.get_ylim() == (0.0, 3.0) and ax.get_xlim() == (5.0, 10.0)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"scram", "ram", "unstart", "incipient unstart", "between the limits",
            "no steady solution (none)"} <= set(labels)
    # only the unstart search's solves are marked: one ram and one none per Mach number
    # below the top of the range (the scram search's "none" means no scram solution only)
    ram = [line for line in ax.lines if line.get_marker() == "o"
           and line.get_color() == "tab:orange" and len(line.get_xdata())]
    assert sum(len(line.get_ydata()) for line in ram) == 4  # one per Mach number
    crosses = [line for line in ax.lines if line.get_marker() == "x" and len(line.get_xdata())]
    assert sum(len(line.get_ydata()) for line in crosses) == 4  # one per Mach number
    path = tmp_path / "modes.png"
    fig.savefig(path, dpi=60)
    img = matplotlib.image.imread(path)
    assert len(np.unique(img[..., :3].reshape(-1, 3).round(2), axis=0)) > 20


@pytest.mark.parametrize("items", [[], [object(), object()]])
def test_mode_regions_need_two_boundaries(items):
    with pytest.raises(InputError):
        plot_mode_regions(items)


def test_mode_regions_need_increasing_mach():
    with pytest.raises(InputError):
        plot_mode_regions([_boundaries(7.0, 0.7, 1.0), _boundaries(6.0, 0.4, 1.0)])


def test_heat_release_figure_marks_curves_ignition_and_measurements(tmp_path):
    result = solve_jet_combustor(
        crossflow_temperature=1413.0, crossflow_density=0.62, crossflow_velocity=487.0,
        height=25.4e-3, width=38.1e-3, length=0.1, diameter=2.49e-3, jet_density=0.504,
        jet_velocity=1198.0)
    fig = plot_heat_release({"model": result},
                            measured={"90 % by 300 mm": (0.3, 0.9), "lift-off": (0.04, np.nan)})
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["model", "90 % by 300 mm", "lift-off"]
    ignition_lines = [line for line in ax.get_lines()
                      if np.allclose(line.get_xdata(), result.ignition_distance * 1e3)]
    assert len(ignition_lines) == 1
    path = tmp_path / "heat.png"
    fig.savefig(path, dpi=60)
    assert len(np.unique(matplotlib.image.imread(path)[..., :3].reshape(-1, 3).round(2),
                         axis=0)) > 20


@pytest.mark.parametrize("results", [{}, {"bad": object()}, [1, 2]])
def test_heat_release_needs_results(results):
    with pytest.raises(InputError, match="results"):
        plot_heat_release(results)
