"""Every published fact of the paper's MAX-1 (PHYSICS.md §Vehicle, paper §II and Table 1).

Values are the paper's; each is compared at the precision it is printed with
(half a unit in the last printed digit) unless it is exact by construction.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hyperascent import Vehicle

PRESETS = ("max1a", "max1b")

#: The session-30 redesign candidate of MAX-1A (docs/vehicle-design.md): it keeps them all.
CANDIDATE = Path(__file__).resolve().parents[3] / "examples" / "vehicles" / "max1a_long_nozzle.toml"


def _vehicle(name) -> Vehicle:
    return Vehicle.from_file(name) if isinstance(name, Path) else Vehicle.from_preset(name)


@pytest.fixture(scope="module", params=(*PRESETS, CANDIDATE), ids=(*PRESETS, "candidate"))
def vehicle(request):
    return _vehicle(request.param)


def _angle_deg(p, q) -> float:
    """Angle below the body x axis (z down) of the segment p -> q, aft [deg]."""
    return math.degrees(math.atan2(q[1] - p[1], p[0] - q[0]))


def test_overall_dimensions(vehicle):
    body = vehicle.config.body
    flowpath = vehicle.flowpath
    assert body.length == 28.5
    assert flowpath.stations[7] == pytest.approx(-28.5, abs=1e-12)
    assert body.nose_width == 2.14
    assert body.maximum_width == 6.00
    assert vehicle.config.engine.width == 2.14
    maximum_height = float(flowpath.cowl_outer[:, 1].max()) + body.upper_surface_height
    assert maximum_height == pytest.approx(2.79, abs=0.005)


@pytest.mark.parametrize("name", ["max1a", CANDIDATE], ids=["max1a", "candidate"])
def test_max1a_ramp_angles_are_the_published_ones(name):
    vehicle = _vehicle(name)
    body_side = vehicle.flowpath.body_side
    assert _angle_deg(body_side[0], body_side[1]) == pytest.approx(4.7, abs=1e-9)
    assert _angle_deg(body_side[1], body_side[2]) == pytest.approx(11.9, abs=1e-9)
    assert vehicle.flowpath.body_side_names[:2] == ("ramp 1", "ramp 2")


def test_combustor_is_constant_area_then_diverges(vehicle):
    """MAX-1A: constant area, then 4 deg [published]; MAX-1B: the ram-capable design's 8 deg."""
    flowpath = vehicle.flowpath
    x3, x4, x5 = (flowpath.stations[k] for k in (3, 4, 5))
    assert flowpath.duct_height(x4) == pytest.approx(flowpath.duct_height(x3), rel=1e-12)
    divergence = math.degrees(
        math.atan((flowpath.duct_height(x5) - flowpath.duct_height(x4)) / (x4 - x5))
    )
    assert divergence == pytest.approx(4.0 if vehicle.name.startswith("MAX-1A") else 8.0, abs=1e-9)


def test_injectors(vehicle):
    injectors = vehicle.config.engine.injectors
    flowpath = vehicle.flowpath
    distance = 0.14 if vehicle.name.startswith("MAX-1A") else 1.2  # [published]; MAX-1B: our design
    assert flowpath.stations[3] - flowpath.injector_x == pytest.approx(distance, abs=1e-12)
    assert injectors.diameter == 0.0345
    assert injectors.ports_per_metre == 14.0
    assert round(injectors.ports_per_metre * vehicle.config.engine.width) == 30
    assert injectors.exit_mach == 1.0
    assert injectors.fuel_stagnation_temperature == 298.0
    assert injectors.wall in ("body", "cowl")


@pytest.mark.parametrize("fuel_fraction", [0.0, 0.3, 1.0])
def test_mass_properties_follow_table_1(vehicle, fuel_fraction):
    props = vehicle.mass_properties(fuel_fraction)
    assert vehicle.mass_properties(0.0).mass == pytest.approx(1.93e4, rel=0.5e-2 / 1.93)
    assert vehicle.mass_properties(1.0).mass - vehicle.mass_properties(0.0).mass == pytest.approx(
        2.38e4, rel=0.5e-2 / 2.38
    )
    assert vehicle.mass_properties(1.0).mass == pytest.approx(4.31e4, rel=0.5e-2 / 4.31)
    np.testing.assert_allclose(props.cg_b, [-12.88, 0.0, 0.17], atol=1e-12)
    specific = props.inertia_b / props.mass
    np.testing.assert_allclose(
        specific, [[2.33, 0.0, -0.54], [0.0, 36.23, 0.0], [-0.54, 0.0, 37.90]], atol=1e-12
    )


def test_the_max1b_engine_keeps_width_injectors_and_is_designed_lower(vehicle):
    a = Vehicle.from_preset("max1a").config
    b = Vehicle.from_preset("max1b").config
    assert b.engine.width == a.engine.width
    for name in ("diameter", "ports_per_metre", "wall", "exit_mach",
                 "fuel_stagnation_temperature"):  # "same injector diameter and ports"
        assert getattr(b.engine.injectors, name) == getattr(a.engine.injectors, name)
    assert b.body.length == a.body.length
    assert b.mass == a.mass
    assert b.engine.inlet.ramp_angles_deg != a.engine.inlet.ramp_angles_deg
