"""Elevons of constant chord (an unswept hinge, the MAX-1A preset's) beside chord-fraction ones.

A rotation delta about a hinge swept by Lambda changes the streamwise incidence of the
surface by about delta cos(Lambda). Elevons that are the aft 30 % of MAX-1A's wing (root
chord 9 m, tip chord 2 m, 78.7 deg leading-edge sweep over its 1.4 m semi-span, a
trailing edge swept 0.3 deg) have a hinge swept 56.4 deg; an elevon of constant chord
(the preset's 1.8 m) has its hinge parallel to the trailing edge.
"""

from __future__ import annotations

import math
import re
from importlib.resources import files

import numpy as np
import pytest
import trimesh

from hyperascent import Vehicle
from hyperascent.aero.panel import control_surface_deflections, external_forces
from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76
from hyperascent.vehicle import VehicleFileError

PRESET = (files("hyperascent.vehicle") / "presets" / "max1a.toml").read_text()
CHORD_LINE = re.search(r"^elevon_chord = .*$", PRESET, re.MULTILINE).group(0)
HALF_ANGLE = math.degrees(math.atan(0.04))  # diamond of 4 % thickness, ridge at mid-chord


def _sweep(fraction: float) -> float:
    """Sweep of the line at a chord fraction of the MAX-1A wing [rad]."""
    wing = Vehicle.from_preset("max1a").config.wing
    semi_span = 0.5 * (6.00 - 3.2)
    offset = semi_span * math.tan(math.radians(wing.leading_edge_sweep_deg))
    return math.atan((offset + fraction * (wing.tip_chord - wing.root_chord)) / semi_span)


def _with(extra: str) -> Vehicle:
    """The preset with its elevon_chord line replaced by ``extra``."""
    return Vehicle.from_toml(PRESET.replace(CHORD_LINE, extra), source="test vehicle")


#: The preset's elevons as the aft 30 % of the local chord (a swept hinge).
FRACTION = _with("")


@pytest.fixture(scope="module")
def constant_chord():
    return _with("elevon_chord = 1.5")


def test_the_hinge_is_unswept_and_the_mesh_closed(constant_chord):
    mesh = constant_chord.mesh()
    assert mesh.to_trimesh().is_watertight
    for side in ("left", "right"):
        axis = mesh.control_surfaces[f"elevon {side}"].hinge_axis_b
        sweep = math.atan2(abs(axis[0]), abs(axis[1]))
        assert sweep == pytest.approx(_sweep(1.0), abs=1e-9)  # parallel to the trailing edge
        assert math.degrees(sweep) < 0.5
        part = trimesh.Trimesh(mesh.vertices, mesh.faces[mesh.component_mask(f"elevon {side}")],
                               process=False)
        part.remove_unreferenced_vertices()
        assert part.is_volume
    deflected = mesh.deflected({"elevon right": 0.3})
    assert deflected.to_trimesh().is_watertight


def test_a_chord_fraction_hinge_is_swept_56_deg():
    axis = FRACTION.mesh().control_surfaces["elevon right"].hinge_axis_b
    sweep = math.atan2(abs(axis[0]), abs(axis[1]))
    assert sweep == pytest.approx(_sweep(0.7), abs=1e-9)
    assert math.degrees(sweep) == pytest.approx(56.4, abs=0.05)


def test_the_preset_hinge_is_unswept():
    assert Vehicle.from_preset("max1a").config.wing.elevon_chord == 1.8
    axis = Vehicle.from_preset("max1a").mesh().control_surfaces["elevon right"].hinge_axis_b
    assert math.degrees(math.atan2(abs(axis[0]), abs(axis[1]))) < 0.5


def _elevon_face_deflections(vehicle, elevon_deg):
    """Local deflections of the left elevon's panels at Mach 8, alpha 0 [deg], and the result."""
    mesh = vehicle.mesh()
    altitude = float(altitude_for_dynamic_pressure(100e3, 8.0))
    air = us76(altitude)
    result = external_forces(mesh, 8.0, float(air.pressure), float(air.temperature), 0.0, 0.0,
                             deflections=control_surface_deflections(math.radians(elevon_deg)),
                             cg_b=vehicle.mass_properties(1.0).cg_b)
    group = list(mesh.group_names).index("elevon left")
    selected = mesh.group[result.faces] == group
    return np.degrees(result.deflection[selected]), result


@pytest.mark.parametrize("delta", [-20.0, -10.0])
def test_incidence_change_is_delta_cos_sweep(constant_chord, delta):
    """Trailing edge up by |delta|: the upper faces turn into the flow by |delta| cos(sweep).

    The constant-chord elevon covers the aft diamond face (slope -2.29 deg) at the root
    and, near the tip, part of the forward face (+2.29 deg); the 30 % chord-fraction one
    covers only the aft face.
    """
    unswept, _ = _elevon_face_deflections(constant_chord, delta)
    for face in (-HALF_ANGLE, HALF_ANGLE):
        expected = math.degrees(math.asin(math.sin(math.radians(-delta) + math.radians(face))))
        assert np.min(np.abs(unswept - expected)) < 0.05
    swept, _ = _elevon_face_deflections(FRACTION, delta)
    # a panel's deflection is that of its normal: rotating about the swept hinge tilts it
    # streamwise by asin(sin(delta) cos(sweep)) (small thickness slope added)
    tilt = math.degrees(math.asin(math.sin(math.radians(-delta)) * math.cos(_sweep(0.7))))
    assert swept.max() == pytest.approx(tilt - HALF_ANGLE, abs=0.3)


def test_constant_chord_elevons_have_more_pitch_power():
    """At equal deflection, the unswept hinge gives more pitching moment despite less area."""
    def power(vehicle):
        _, up = _elevon_face_deflections(vehicle, -20.0)
        _, neutral = _elevon_face_deflections(vehicle, 0.0)
        return up.moment_b[1] - neutral.moment_b[1]

    assert power(_with("elevon_chord = 1.5")) > 2.0 * power(FRACTION) > 0.0


def test_an_elevon_longer_than_the_tip_chord_is_refused():
    with pytest.raises(VehicleFileError, match="elevon_chord"):
        _with("elevon_chord = 2.5")


def test_a_lee_side_expanded_to_near_vacuum_has_no_friction():
    """Mach 10, alpha -1 deg, elevons 24 deg trailing edge up: lee faces turned close to the
    Prandtl-Meyer limit reach an edge Mach number of 338, beyond the friction model's range
    (it raised an InputError there, inside a trim); the panel method now treats them as
    vacuum (no shear)."""
    from hyperascent.gas.friction import MACH_EDGE_MAX

    constant_chord = _with("elevon_chord = 1.5")
    assert constant_chord.config.wing.elevon_deflection_limit_deg >= 24.0
    mesh = constant_chord.mesh()
    altitude = float(altitude_for_dynamic_pressure(100e3, 10.0))
    air = us76(altitude)
    result = external_forces(mesh, 10.0, float(air.pressure), float(air.temperature),
                             math.radians(-1.0), 0.0,
                             deflections=control_surface_deflections(math.radians(-24.0)),
                             cg_b=constant_chord.mass_properties(1.0).cg_b)
    assert np.all(np.isfinite(result.force_b))
    group = list(mesh.group_names).index("elevon left")
    lee = (mesh.group[result.faces] == group) & (result.deflection < math.radians(-24.0))
    assert lee.any()
    assert np.any(result.skin_friction_coefficient[lee] == 0.0)  # the near-vacuum faces
    assert MACH_EDGE_MAX == 100.0
