"""Figures of maps (Fig. 7 corridor, Fig. 8 contours) from a toy-trim map: they draw and save."""

from __future__ import annotations

import numpy as np
import pytest
from map_toy_trim import toy_trim

import hyperascent as ha
from hyperascent.errors import InputError
from hyperascent.maps import build_map
from hyperascent.report.map_figures import (
    plot_dynamic_pressure_corridor,
    plot_operating_map,
    save_map_figures,
)


@pytest.fixture(scope="module")
def ds():
    return build_map(ha.Vehicle.from_preset("max1a"), mach=np.linspace(7, 13, 7),
                     acceleration=np.linspace(0, 6, 4), fuel_fraction=[0.0, 1.0],
                     dynamic_pressure=[50e3, 100e3], executor="serial", progress=False,
                     trim_function=toy_trim)


def test_corridor_figure(ds):
    figure = plot_dynamic_pressure_corridor(ds=ds)
    axes = figure.axes[0]
    assert axes.get_xlabel() == "Mach number [-]" and axes.get_ylabel() == "altitude [km]"
    assert len(axes.lines) == 2  # the map's points at the two dynamic pressures


def test_operating_map_figure_has_three_panels_solid_and_dashed(ds):
    figure = plot_operating_map(ds, dynamic_pressure=100e3)
    assert [a.get_title() for a in figure.axes] == [
        "equivalence ratio ER [-]", "angle of attack alpha [deg]", "elevon deflection [deg]"]
    labels = [t.get_text() for t in figure.axes[0].get_legend().get_texts()]
    assert labels == ["full tanks", "empty tanks", "ram-scram boundary"]


def test_operating_map_refuses_values_not_in_the_map(ds):
    with pytest.raises(InputError, match="dynamic_pressure = 70000"):
        plot_operating_map(ds, dynamic_pressure=70e3)
    with pytest.raises(InputError, match="map mach values"):
        plot_operating_map(ds.isel(mach=[0]))


def test_save_map_figures(ds, tmp_path):
    paths = save_map_figures(ds, tmp_path / "figs")
    assert [p.name for p in paths] == ["dynamic_pressure_corridor.png",
                                       "operating_map_q50kPa.png", "operating_map_q100kPa.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_the_legend_names_the_fuel_fractions_it_draws():
    from hyperascent.report.map_figures import _tanks

    assert [_tanks(f) for f in (1.0, 0.0, 0.5, 0.7)] == [
        "full tanks", "empty tanks", "tanks 50 % full", "tanks 70 % full"]
