"""Reading vehicle files: clear errors naming the field, stable identity, valid perturbations."""

from __future__ import annotations

import itertools
import tomllib
from importlib import resources

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from hyperascent import InputError, Vehicle
from hyperascent.vehicle import PRESETS, VehicleConfig, VehicleFileError


def _preset_text(name: str) -> str:
    return resources.files("hyperascent.vehicle.presets").joinpath(f"{name}.toml").read_text()


@pytest.mark.parametrize("name", PRESETS)
def test_presets_load_from_file_and_by_name_identically(name, tmp_path):
    path = tmp_path / f"{name}.toml"
    path.write_text(_preset_text(name))
    by_file = Vehicle.from_file(path)
    by_name = Vehicle.from_preset(name.upper())
    assert by_file.file_hash == by_name.file_hash
    assert len(by_file.file_hash) == 64


def test_a_comment_does_not_change_the_identity_but_a_value_does():
    text = _preset_text("max1a")
    assert (
        Vehicle.from_toml(text + "\n# a comment\n").file_hash == Vehicle.from_toml(text).file_hash
    )
    assert "base_height = 0.7232" in text
    changed = text.replace("base_height = 0.7232", "base_height = 0.7332")
    assert Vehicle.from_toml(changed).file_hash != Vehicle.from_toml(text).file_hash


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        (lambda t: t.replace("length = 28.5", "length = = 28.5"), ["TOML syntax"]),
        (lambda t: t.replace("nose_width = 2.14", ""), ["body.nose_width", "missing"]),
        (
            lambda t: t.replace("ramp_angles_deg = [4.7, 11.9]", "ramp_angles_deg = [4.7, 45.0]"),
            ["engine.inlet.ramp_angles_deg[1]", "45", "less than 30"],
        ),
        (
            lambda t: t.replace("ramp_angles_deg = [4.7, 11.9]", "ramp_angles_deg = [11.9, 4.7]"),
            ["engine.inlet", "must increase"],
        ),
        (
            lambda t: t.replace("cowl_thickness", "cowl_thicknes"),
            ["cowl_thicknes", "no such field"],
        ),
        (lambda t: t.replace('wall = "body"', 'wall = "left"'), ["engine.injectors.wall", "left"]),
        (
            lambda t: t.replace("fuselage_width = 3.2", "fuselage_width = 7.0"),
            ["body", "maximum_width"],
        ),
        (
            lambda t: t.replace(
                "center_of_mass_b = [-12.88, 0.0, 0.17]", "center_of_mass_b = [5.0, 0.0, 0.17]"
            ),
            ["center_of_mass_b", "5.0"],
        ),
        (
            lambda t: t.replace("xx = 2.33", "xx = 80.0"),
            ["specific_inertia", "triangle"],
        ),
        (
            lambda t: t.replace(
                "distance_from_combustor_entrance = 0.14", "distance_from_combustor_entrance = 4.2"
            ),
            ["injectors.distance_from_combustor_entrance", "4.2", "station 5", "= 4.2)"],
        ),
    ],
)
def test_invalid_files_name_the_field(edit, words, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(edit(_preset_text("max1a")))
    with pytest.raises(VehicleFileError) as caught:
        Vehicle.from_file(path)
    message = str(caught.value)
    assert str(path) in message
    assert "\n" not in message.strip()
    for word in words:
        assert word in message, message


def test_missing_file_and_unknown_preset():
    with pytest.raises(VehicleFileError, match=r"no-such\.toml"):
        Vehicle.from_file("no-such.toml")
    with pytest.raises(VehicleFileError, match="max1a, max1b"):
        Vehicle.from_preset("max2")
    assert issubclass(VehicleFileError, InputError)


_BASE = tomllib.loads(_preset_text("max1a"))


@given(
    ramp_scale=st.floats(0.8, 1.2),
    lip_shift=st.floats(-0.3, 0.3),
    isolator_height=st.floats(0.15, 0.4),
    upper=st.floats(0.5, 1.5),
    divergence=st.floats(1.0, 8.0),
    nozzle_angle=st.floats(5.0, 20.0),
)
def test_valid_perturbations_give_a_consistent_flowpath(
    ramp_scale, lip_shift, isolator_height, upper, divergence, nozzle_angle
):
    data = {
        key: (dict(value) if isinstance(value, dict) else value) for key, value in _BASE.items()
    }
    engine = {k: (dict(v) if isinstance(v, dict) else v) for k, v in _BASE["engine"].items()}
    engine["inlet"]["ramp_lengths"] = [
        length * ramp_scale for length in engine["inlet"]["ramp_lengths"]
    ]
    engine["inlet"]["cowl_lip_distance"] = (
        engine["inlet"]["cowl_lip_distance"] * ramp_scale + lip_shift
    )
    engine["inlet"]["cowl_lip_depth"] = engine["inlet"]["cowl_lip_depth"] * ramp_scale
    engine["isolator"]["height"] = isolator_height
    engine["combustor"]["divergence_angle_deg"] = divergence
    engine["nozzle"]["body_angle_deg"] = nozzle_angle
    data["engine"] = engine
    data["body"]["upper_surface_height"] = upper
    try:
        vehicle = Vehicle(VehicleConfig.model_validate(data))
    except (InputError, ValueError):
        assume(False)
    flowpath = vehicle.flowpath
    x = [flowpath.stations[k] for k in range(1, 8)]
    assert all(a > b for a, b in itertools.pairwise(x))
    assert flowpath.isolator_height == pytest.approx(isolator_height)
    assert flowpath.contraction_ratio > 1.0
