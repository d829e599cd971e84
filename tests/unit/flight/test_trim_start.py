"""The restart of a stalled cold trim from the tangential balance in ER (flight._trim_start).

The balance is checked on speed residuals whose root is known; the restart's wiring on
the Mach 8 trim of test_trim.py with its first solve cut short; the case that motivated
it (MAX-1A, scram, Mach 12.5, a = 0, empty tanks: the default start stalls at ER 0.96)
as a slow test against the trim found from a start near it.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import hyperascent as ha
from hyperascent.flight._trim_start import SCAN_STEP, TOLERANCE, tangential_start
from hyperascent.flight.forces import ForceSettings
from hyperascent.flight.trim import RESTARTED_REASONS, trim

LOWER = np.array([-0.07, -0.5, 0.0, -0.5, -0.03, -0.3])
UPPER = np.array([0.17, 0.5, 3.0, 0.5, 0.03, 0.3])
START = np.array([0.02, 1e-5, 0.96, -0.31, 1e-4, -2e-4])


def _saturating(root: float):
    """V_dot - a rising with ER and flattening (tanh), zero at ``root`` [m/s^2]."""
    return lambda v: math.tanh(1.5 * (v[2] - root)) * 1.3


@given(root=st.floats(0.05, 2.95), er=st.floats(0.0, 3.0))
def test_the_balance_is_the_root_of_the_speed_equation_the_rest_kept(root, er):
    start = START.copy()
    start[2] = er
    balanced = tangential_start(_saturating(root), start, LOWER, UPPER)
    assert balanced is not None
    assert balanced[2] == pytest.approx(root, abs=TOLERANCE)
    np.testing.assert_array_equal(np.delete(balanced, 2), np.delete(start, 2))


def test_scan_steps_towards_the_balance_and_counts_its_evaluations():
    calls = []

    def residual(v):
        calls.append(float(v[2]))
        return v[2] - 1.75

    balanced = tangential_start(residual, START, LOWER, UPPER)
    assert balanced[2] == pytest.approx(1.75, abs=TOLERANCE)
    assert calls[:3] == pytest.approx([0.96, 0.96 + SCAN_STEP, 0.96 + 2 * SCAN_STEP])
    calls.clear()
    too_much = START.copy()
    too_much[2] = 2.5
    balanced = tangential_start(residual, too_much, LOWER, UPPER)
    assert balanced[2] == pytest.approx(1.75, abs=TOLERANCE)
    assert calls[1] == pytest.approx(2.5 - SCAN_STEP)  # downwards: the residual is positive


def test_no_balance_where_the_engine_stops_or_the_limit_comes_first():
    # thrust-limited: short at every ER up to the limit of 3
    assert tangential_start(lambda v: -1.0 + 0.1 * v[2], START, LOWER, UPPER) is None
    # the engine has no solution above ER 1.2 (thermal choking) before the balance at 2
    choking = lambda v: math.nan if v[2] > 1.2 else v[2] - 2.0  # noqa: E731
    assert tangential_start(choking, START, LOWER, UPPER) is None
    # a gap without solutions inside the bracket
    gap = lambda v: math.nan if 1.6 < v[2] < 1.9 else v[2] - 1.7  # noqa: E731
    assert tangential_start(gap, START, LOWER, UPPER) is None
    # no solution at the start itself
    assert tangential_start(lambda v: math.nan, START, LOWER, UPPER) is None


def test_a_cold_trim_cut_short_restarts_from_the_balance_and_converges(monkeypatch):
    """The Mach 8 trim of test_trim.py with its first solve given 8 evaluations (it needs
    more): the restart from where it stopped converges to the same trim, and the result
    counts the first solve's, the scan's and the restart's evaluations."""
    trim_module = importlib.import_module("hyperascent.flight.trim")
    real = trim_module.broyden_solve
    runs = []

    def first_cut_short(fun, x0, **options):
        if not runs:
            options["max_evaluations"] = 8
        runs.append(real(fun, x0, **options))
        return runs[-1]

    vehicle = ha.Vehicle.from_preset("max1a")
    reference = trim(vehicle, mach=8.0, dynamic_pressure=100e3, acceleration=1.0,
                     fuel_fraction=0.5)
    monkeypatch.setattr(trim_module, "broyden_solve", first_cut_short)
    result = trim(vehicle, mach=8.0, dynamic_pressure=100e3, acceleration=1.0,
                  fuel_fraction=0.5)
    assert runs[0].reason.startswith(RESTARTED_REASONS) and not runs[0].converged
    assert len(runs) == 2 and runs[1].converged
    assert result.converged, result.reason
    assert result.equivalence_ratio == pytest.approx(reference.equivalence_ratio, abs=2e-3)
    assert result.alpha == pytest.approx(reference.alpha, abs=math.radians(0.02))
    assert result.elevon == pytest.approx(reference.elevon, abs=math.radians(0.1))
    scan = result.evaluations - runs[0].evaluations - runs[1].evaluations
    assert 2 <= scan <= 12  # the bracket and Brent's steps


def test_warm_started_and_converged_trims_are_not_restarted(monkeypatch):
    trim_module = importlib.import_module("hyperascent.flight.trim")
    real = trim_module.broyden_solve
    runs = []

    def counted(fun, x0, **options):
        runs.append(real(fun, x0, **options))
        return runs[-1]

    monkeypatch.setattr(trim_module, "broyden_solve", counted)
    vehicle = ha.Vehicle.from_preset("max1a")
    settings = trim_module.TrimSettings(max_evaluations=8)
    warm = trim(vehicle, mach=8.0, dynamic_pressure=100e3, acceleration=1.0, fuel_fraction=0.5,
                initial=[math.radians(2.0), 0.0, 0.5, 0.0, 0.0, 0.0], settings=settings)
    assert not warm.converged and warm.reason.startswith(RESTARTED_REASONS)
    assert len(runs) == 1  # a given start is the caller's: no restart
    cold = trim(vehicle, mach=8.0, dynamic_pressure=100e3, acceleration=1.0, fuel_fraction=0.5)
    assert cold.converged and len(runs) == 2  # converged from the default start: one solve


@pytest.mark.slow
def test_mach_12_5_empty_tanks_trims_from_the_default_start():
    """MAX-1A, scram only, q = 100 kPa, a = 0, empty tanks (session 28: stalled at ER 0.96).

    Measured: the first solve stalls after 54 evaluations; the balance at its stop is ER
    1.75; the restart converges in 12 (73 in all) at alpha 1.10 deg, ER 2.429, elevon
    -21.0 deg, the trim found from a start at ER 2.5.
    """
    vehicle = ha.Vehicle.from_preset("max1a")
    options = {"force_settings": ForceSettings(engine_mode="scram")}
    cold = trim(vehicle, 12.5, 100e3, 0.0, 0.0, **options)
    near = trim(vehicle, 12.5, 100e3, 0.0, 0.0,
                initial=[math.radians(2.0), 0.0, 2.5, 0.0, 0.0, 0.0], **options)
    print("cold:", cold.reason, cold.evaluations, math.degrees(cold.alpha),
          cold.equivalence_ratio, math.degrees(cold.elevon))
    assert near.converged and cold.converged, cold.reason
    assert cold.equivalence_ratio == pytest.approx(near.equivalence_ratio, abs=2e-3)
    assert cold.alpha == pytest.approx(near.alpha, abs=math.radians(0.02))
    assert cold.elevon == pytest.approx(near.elevon, abs=math.radians(0.1))
