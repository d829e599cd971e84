"""The symmetry-plane flowpath: geometry identities and the consistency checks of the file."""

from __future__ import annotations

import itertools
import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from hyperascent import InputError, Vehicle
from hyperascent.vehicle import VehicleConfig, VehicleFileError


def _preset_data(name: str) -> dict:
    text = resources.files("hyperascent.vehicle.presets").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


@pytest.fixture(scope="module", params=["max1a", "max1b"])
def vehicle(request):
    return Vehicle.from_preset(request.param)


def test_stations_are_in_order_along_the_vehicle(vehicle):
    x = [vehicle.flowpath.stations[k] for k in range(1, 8)]
    assert all(a > b for a, b in itertools.pairwise(x))
    assert vehicle.flowpath.stations[3] > vehicle.flowpath.injector_x > vehicle.flowpath.stations[5]


def test_duct_is_open_and_the_isolator_has_the_file_height(vehicle):
    flowpath = vehicle.flowpath
    x = np.linspace(flowpath.stations[1], flowpath.stations[6], 500)
    assert np.all(flowpath.duct_height(x) > 0.0)
    assert flowpath.isolator_height == pytest.approx(vehicle.config.engine.isolator.height)
    x2, x3 = flowpath.stations[2], flowpath.stations[3]
    assert flowpath.duct_height(x3) == pytest.approx(flowpath.duct_height(x2), rel=1e-12)


def test_contraction_ratio_is_capture_over_isolator_height(vehicle):
    flowpath = vehicle.flowpath
    inlet = vehicle.config.engine.inlet
    assert flowpath.capture_height == inlet.cowl_lip_depth
    assert flowpath.contraction_ratio == pytest.approx(
        inlet.cowl_lip_depth / vehicle.config.engine.isolator.height
    )
    assert flowpath.capture_area == pytest.approx(inlet.cowl_lip_depth * 2.14)
    assert 1.0 < flowpath.internal_contraction_ratio < flowpath.contraction_ratio


def test_body_side_segments_have_the_file_lengths_and_angles(vehicle):
    inlet = vehicle.config.engine.inlet
    pts = vehicle.flowpath.body_side
    angles = inlet.ramp_angles_deg + inlet.shoulder_angles_deg
    lengths = inlet.ramp_lengths + inlet.shoulder_lengths
    for i, (angle, length) in enumerate(zip(angles, lengths, strict=True)):
        dx = pts[i, 0] - pts[i + 1, 0]
        assert dx == pytest.approx(length, rel=1e-12)
        assert math.degrees(math.atan2(pts[i + 1, 1] - pts[i, 1], dx)) == pytest.approx(angle)


def test_nozzle_expands_and_the_afterbody_ends_at_the_trailing_edge(vehicle):
    flowpath = vehicle.flowpath
    assert flowpath.nozzle_area_ratio > 1.0
    assert flowpath.combustor_area_ratio > 1.0
    assert flowpath.body_side[-1, 0] == pytest.approx(-vehicle.config.body.length)
    assert flowpath.body_side[-1, 1] >= 0.0


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("engine", "inlet", "cowl_lip_distance"), 5.0, "cowl_lip_distance"),
        (("engine", "inlet", "cowl_lip_distance"), 20.0, "cowl_lip_distance"),
        (("engine", "inlet", "cowl_lip_depth"), 1.0, "cowl_lip_depth"),
        (("engine", "isolator", "height"), 1.0, "isolator.height"),
        (("engine", "nozzle", "afterbody_angle_deg"), 30.0, "afterbody_angle_deg"),
        (("engine", "nozzle", "internal_length"), 12.0, "internal_length"),
        (("engine", "inlet", "cowl_thickness"), 3.0, "cowl_thickness"),
    ],
)
def test_inconsistent_flowpaths_are_refused_naming_the_field(path, value, field):
    data = _preset_data("max1a")
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    config = VehicleConfig.model_validate(data)
    with pytest.raises(VehicleFileError) as caught:
        Vehicle(config, source="test")
    assert field in str(caught.value)
    assert isinstance(caught.value, InputError)


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        (("body", "nose_width"), 2.0, "body.nose_width"),
        (("engine", "sidewall_thickness"), 0.5, "sidewall_thickness"),
    ],
)
def test_an_engine_that_does_not_fit_the_body_is_refused(path, value, field):
    data = _preset_data("max1a")
    data[path[0]][path[1]] = value
    with pytest.raises(VehicleFileError, match=field):
        Vehicle(VehicleConfig.model_validate(data), source="test")


@pytest.mark.parametrize("cowl_angle", [0.0, 4.0, 8.0])
def test_the_cowl_outer_line_follows_a_diverging_cowl_at_constant_thickness(cowl_angle):
    """The lip wedge and the flat bottom do not depend on the cowl nozzle angle; in the
    nozzle the outer line runs parallel to the inner one, one cowl thickness below it,
    until the boattail closes the cowl at its trailing edge."""
    data = _preset_data("max1a")
    data["engine"]["nozzle"]["cowl_angle_deg"] = cowl_angle
    flowpath = Vehicle(VehicleConfig.model_validate(data), source="test").flowpath
    preset = Vehicle.from_preset("max1a").flowpath
    thickness = data["engine"]["inlet"]["cowl_thickness"]
    x5, x6 = flowpath.stations[5], flowpath.stations[6]
    np.testing.assert_allclose(flowpath.cowl_outer[:2], preset.cowl_outer[:2], atol=1e-12)
    assert np.allclose(flowpath.cowl_outer[-1], flowpath.cowl_inner[-1], atol=1e-12)  # closed
    inner_z = lambda x: np.interp(-x, -flowpath.cowl_inner[:, 0], flowpath.cowl_inner[:, 1])  # noqa: E731
    x_boattail = flowpath.cowl_outer[-2, 0]
    x = np.linspace(x5, x_boattail, 7)
    np.testing.assert_allclose(flowpath.cowl_outer_z(x) - inner_z(x), thickness, atol=1e-12)
    angle = math.degrees(math.atan2(flowpath.cowl_outer[-1, 1] - flowpath.cowl_outer[-2, 1],
                                    flowpath.cowl_outer[-2, 0] - x6))
    assert angle == pytest.approx(-data["engine"]["nozzle"]["cowl_boattail_angle_deg"], abs=1e-9)
