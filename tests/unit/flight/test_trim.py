"""Trim of the whole vehicle: converged trims re-evaluate to the six equations; failures say why.

The MAX-1A preset (cg of the paper's Table 1, x = -12.88 m) does not trim in
pitch with our reconstructed geometry: its nozzle and afterbody lift, aft of
the cg, give a nose-down moment the elevons cannot cancel (docs/status.md).
The trim machinery is therefore exercised on the same vehicle with its
centre of mass moved to x = -19.0 m, a different (test) vehicle file, and the
preset's failure is checked to name the elevon limit.
"""

from __future__ import annotations

import math
from importlib.resources import files

import numpy as np
import pytest

import hyperascent as ha
from hyperascent.errors import InputError
from hyperascent.flight.eom import derivatives
from hyperascent.flight.forces import vehicle_forces
from hyperascent.flight.trim import EQUATIONS, TrimSettings, trim

PRESET_CG = "center_of_mass_b = [-12.88, 0.0, 0.17]"


def _aft_cg_vehicle(x_cg: float = -19.0):
    text = (files("hyperascent.vehicle") / "presets" / "max1a.toml").read_text()
    assert PRESET_CG in text
    return ha.Vehicle.from_toml(text.replace(PRESET_CG, f"center_of_mass_b = [{x_cg}, 0.0, 0.17]"),
                                source="MAX-1A with its cg at x = -19 m (test vehicle)")


VEHICLE = _aft_cg_vehicle()


@pytest.fixture(scope="module")
def trimmed():
    return trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, acceleration=1.0, fuel_fraction=1.0)


def test_trim_converges_in_few_evaluations(trimmed):
    print("trim:", trimmed.reason, trimmed.evaluations, math.degrees(trimmed.alpha),
          trimmed.equivalence_ratio, math.degrees(trimmed.elevon), trimmed.fuel_mass_flow,
          trimmed.engine.mode, trimmed.engine.specific_impulse)
    assert trimmed.converged, trimmed.reason
    assert trimmed.evaluations <= 20  # the paper: about 15 force evaluations per trim
    assert trimmed.engine.mode == "scram"
    assert trimmed.fuel_mass_flow > 0.0 and trimmed.engine.specific_impulse > 0.0
    assert 0.0 < trimmed.alpha < math.radians(5.0)
    # symmetric flight: the lateral unknowns stay at zero
    for value in (trimmed.roll_angle, trimmed.aileron, trimmed.rudder):
        assert abs(value) < 1e-6


def test_re_evaluated_trim_satisfies_the_six_equations(trimmed):
    forces = vehicle_forces(VEHICLE, trimmed.condition, trimmed.controls, 1.0)
    mass = VEHICLE.mass_properties(1.0)
    rates = derivatives(trimmed.condition, forces.force_b, forces.moment_b, mass)
    targets = [trimmed.targets["acceleration"], trimmed.targets["flight_path_rate"],
               trimmed.targets["heading_rate"], 0.0, 0.0, 0.0]
    for name, target, tol in zip(EQUATIONS, targets, TrimSettings().tolerance, strict=True):
        assert getattr(rates, name) == pytest.approx(target, abs=tol), name
    # steady flight: the aerodynamic angles and the bank do not drift
    assert abs(rates.alpha_rate) < 1e-6 and abs(rates.beta_rate) < 1e-9
    # the constant-q flight-path angle of Eq. (11) is the one flown
    assert trimmed.condition.flight_path_angle == pytest.approx(
        trimmed.targets["flight_path_angle"], abs=1e-15)
    assert trimmed.condition.dynamic_pressure == pytest.approx(100e3, rel=1e-9)


def test_state_derivatives_public_api(trimmed):
    rates = ha.state_derivatives(VEHICLE, trimmed.condition, trimmed.controls, fuel_fraction=1.0)
    assert rates.speed_rate == pytest.approx(1.0, abs=TrimSettings().tolerance[0])
    assert rates.mass_rate == pytest.approx(-trimmed.fuel_mass_flow)
    out = VEHICLE.forces(trimmed.condition, trimmed.controls, fuel_fraction=1.0)
    assert out.engine.mode == "scram"
    assert out.force_b == pytest.approx(trimmed.forces.force_b)


def test_forces_are_cached_across_control_changes(trimmed):
    """The inlet and engine do not depend on the control surfaces: the same objects come back."""
    cond = trimmed.condition
    a = vehicle_forces(VEHICLE, cond, trimmed.controls, 1.0)
    b = vehicle_forces(VEHICLE, cond, trimmed.controls.with_(elevon=trimmed.elevon + 0.01), 1.0)
    assert a.engine is b.engine
    assert not np.allclose(a.moment_b, b.moment_b)
    # the breakdown adds up to the total
    assert sum(f for f, _ in a.components.values()) == pytest.approx(a.force_b)
    assert sum(m for _, m in a.components.values()) == pytest.approx(a.moment_b)


def test_preset_failure_names_the_elevon_limit():
    """MAX-1A with the Table 1 cg: the trim ends at the elevon limit and says so."""
    result = trim(ha.Vehicle.from_preset("max1a"), mach=8.0, dynamic_pressure=100e3,
                  acceleration=1.0, fuel_fraction=1.0,
                  settings=TrimSettings(max_evaluations=24))
    print("preset trim:", result.reason, result.residual)
    assert not result.converged
    assert "elevon" in result.reason
    assert result.residual["pitch_acceleration"] < 0.0  # nose down


def test_bad_trim_input_names_the_field():
    with pytest.raises(InputError, match="fuel_fraction"):
        trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, fuel_fraction=1.5)
    with pytest.raises(InputError, match="mach"):
        trim(VEHICLE, mach=0.5, dynamic_pressure=100e3)
    with pytest.raises(InputError, match="initial"):
        trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, initial=[0.0, 1.0])


def _stalled(shortfall, slope, er, tolerance):
    from hyperascent.flight._broyden import BroydenResult

    residual = np.zeros(6)
    residual[0] = -shortfall / tolerance[0]
    jac = np.eye(6)
    jac[0, 2] = slope / tolerance[0]
    x = np.array([0.03, 0.0, er, -0.3, 0.0, 0.0])
    return BroydenResult(x, residual, False, 40, "stalled: no step reduces the residual",
                         np.zeros(6, bool), x, jac), x


@pytest.mark.parametrize(("shortfall", "slope", "er", "limited"), [
    (0.5, 0.05, 1.3, True),    # 1.7 ER of headroom x 0.05 = 0.085 < 0.5: thrust-limited
    (0.5, -0.2, 1.3, True),    # past the top of the thrust curve
    (0.5, 1.0, 1.3, False),    # ER could still make it up: a plain stall
    (-0.5, 0.05, 1.3, False),  # too much acceleration is not a thrust limit
])
def test_stalled_trim_short_of_thrust_says_thrust_limited(shortfall, slope, er, limited):
    from hyperascent.flight.trim import _thrust_limit

    tolerance = TrimSettings().tolerance
    solved, x = _stalled(shortfall, slope, er, tolerance)
    upper = np.array([0.2, 0.5, 3.0, 0.5, 0.03, 0.3])
    reason = _thrust_limit(solved, x, upper, tolerance)
    assert reason.startswith("thrust-limited") == limited
    if limited:
        assert f"{shortfall:.3g} m/s^2 short" in reason
