"""Trim of the whole vehicle: converged trims re-evaluate to the six equations; failures say why.

The MAX-1A preset with the cg of the paper's Table 1 (x = -12.88 m), half-full
tanks, Mach 8, q = 100 kPa, a = 1 m/s^2: a point inside the envelope this
design trims (docs/vehicle-design.md). Failures are provoked with control
limits tighter than the vehicle's and must name the limit.
"""

from __future__ import annotations

import dataclasses
import importlib
import math

import numpy as np
import pytest

import hyperascent as ha
from hyperascent.errors import InputError
from hyperascent.flight.eom import derivatives
from hyperascent.flight.forces import vehicle_forces
from hyperascent.flight.trim import EQUATIONS, TrimSettings, trim

VEHICLE = ha.Vehicle.from_preset("max1a")
FUEL = 0.5


@pytest.fixture(scope="module")
def trimmed():
    return trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, acceleration=1.0, fuel_fraction=FUEL)


def test_trim_converges_in_few_evaluations(trimmed):
    print("trim:", trimmed.reason, trimmed.evaluations, math.degrees(trimmed.alpha),
          trimmed.equivalence_ratio, math.degrees(trimmed.elevon), trimmed.fuel_mass_flow,
          trimmed.engine.mode, trimmed.engine.specific_impulse)
    assert trimmed.converged, trimmed.reason
    # the paper: about 15 force evaluations per trim; from the cold default start
    # (elevon 0, the trim needs about -17 deg) this one takes 33, warm-started map trims 10-37
    assert trimmed.evaluations <= 40
    assert trimmed.engine.mode == "scram"
    assert trimmed.fuel_mass_flow > 0.0 and trimmed.engine.specific_impulse > 0.0
    assert 0.0 < trimmed.alpha < math.radians(5.0)
    # symmetric flight: the lateral unknowns stay at zero
    for value in (trimmed.roll_angle, trimmed.aileron, trimmed.rudder):
        assert abs(value) < 1e-6


def test_re_evaluated_trim_satisfies_the_six_equations(trimmed):
    forces = vehicle_forces(VEHICLE, trimmed.condition, trimmed.controls, FUEL)
    mass = VEHICLE.mass_properties(FUEL)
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
    rates = ha.state_derivatives(VEHICLE, trimmed.condition, trimmed.controls, fuel_fraction=FUEL)
    assert rates.speed_rate == pytest.approx(1.0, abs=TrimSettings().tolerance[0])
    assert rates.mass_rate == pytest.approx(-trimmed.fuel_mass_flow)
    out = VEHICLE.forces(trimmed.condition, trimmed.controls, fuel_fraction=FUEL)
    assert out.engine.mode == "scram"
    assert out.force_b == pytest.approx(trimmed.forces.force_b)


def test_forces_are_cached_across_control_changes(trimmed):
    """The inlet and engine do not depend on the control surfaces: the same objects come back."""
    cond = trimmed.condition
    a = vehicle_forces(VEHICLE, cond, trimmed.controls, FUEL)
    b = vehicle_forces(VEHICLE, cond, trimmed.controls.with_(elevon=trimmed.elevon + 0.01), FUEL)
    assert a.engine is b.engine
    assert not np.allclose(a.moment_b, b.moment_b)
    # the breakdown adds up to the total
    assert sum(f for f, _ in a.components.values()) == pytest.approx(a.force_b)
    assert sum(m for _, m in a.components.values()) == pytest.approx(a.moment_b)


def test_failure_at_a_control_limit_names_it(trimmed):
    """Elevons held to +-5 deg (the trim needs about -17): the trim stops there and says so."""
    limit = math.radians(5.0)
    result = trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, acceleration=1.0,
                  fuel_fraction=FUEL, initial=trimmed,
                  settings=TrimSettings(max_evaluations=24, elevon_limits=(-limit, limit)))
    print("limited trim:", result.reason, result.residual)
    assert trimmed.elevon < -limit  # the unlimited trim is beyond it
    assert not result.converged
    assert "elevon" in result.reason and "limits -5 deg to 5 deg" in result.reason
    assert result.elevon == pytest.approx(-limit, abs=1e-12)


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


def test_stalled_trim_where_the_engine_stops_names_the_engine():
    from hyperascent.flight.trim import _engine_limit

    x = np.array([0.02, 0.0, 0.72, -0.2, 0.0, 0.0])
    failures = [(0.9, "no scram solution: thermally choked at s = 2.9 m"),
                (0.75, "no scram solution: thermally choked at s = 3.0 m"),
                (0.5, "below: not the limit")]
    reason = _engine_limit(failures, x, "stalled: no step reduces the residual")
    assert reason.startswith("engine limit: no engine solution at ER 0.75 ")
    assert "thermally choked at s = 3.0 m" in reason
    assert _engine_limit([(0.5, "below")], x, "stalled") == ""


def test_a_default_start_without_an_engine_solution_tries_other_fuel_flows(trimmed, monkeypatch):
    """Where the engine has no solution at the default ER 0.5 (as MAX-1B at Mach 4.5 between its
    scram limit and its ram band), the trim starts from the next ER that has one and converges
    to the same trim; the failed start counts as an evaluation."""
    trim_module = importlib.import_module("hyperascent.flight.trim")  # the package exports trim()
    real = trim_module.vehicle_forces

    def without_a_solution_at_half(vehicle, condition, controls, *args, **kwargs):
        forces = real(vehicle, condition, controls, *args, **kwargs)
        if abs(controls.equivalence_ratio - 0.5) < 0.01:
            return dataclasses.replace(forces, force_b=np.full(3, np.nan))
        return forces

    monkeypatch.setattr(trim_module, "vehicle_forces", without_a_solution_at_half)
    result = trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, acceleration=1.0,
                  fuel_fraction=FUEL)
    assert result.converged, result.reason
    assert result.equivalence_ratio == pytest.approx(trimmed.equivalence_ratio, abs=2e-3)
    assert result.alpha == pytest.approx(trimmed.alpha, abs=math.radians(0.02))
    monkeypatch.setattr(trim_module, "vehicle_forces", lambda *a, **k: dataclasses.replace(
        real(*a, **k), force_b=np.full(3, np.nan)))
    nowhere = trim(VEHICLE, mach=8.0, dynamic_pressure=100e3, acceleration=1.0,
                   fuel_fraction=FUEL)
    assert not nowhere.converged and "starting point" in nowhere.reason
    assert nowhere.evaluations == 1 + len(trim_module.START_EQUIVALENCE_RATIOS)
