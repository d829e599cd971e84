"""The engine duct's compiled right-hand side (ClosureSystem) equals the Python path.

At random states (Hypothesis) in the isolator, the injector and the burning
zone, attached (with and without wall friction) and constant-pressure
(separated), the compiled right-hand side, its frozen Mach number and the
closure's side effects (cf, table lookups) are those of the Python path
(the closure's ``observe``, ``CanteraThermo.evaluate``, ``source`` and
``_balances``) to the last bit; and engine solves with and without it agree.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hyperascent as ha
from hyperascent.chemistry.store import default_table
from hyperascent.constants import AIR_MOLE_FRACTIONS, DEFAULT_MECHANISM
from hyperascent.gas.mechanism import solution
from hyperascent.propulsion import _closure_system
from hyperascent.propulsion._engine_closure import DuctClosure, WallFriction
from hyperascent.propulsion._quasi1d import CanteraThermo
from hyperascent.propulsion.combustor import (
    MassAddition,
    _injection_function,
    _ObservedSystem,
    duct_area_from_flowpath,
)
from hyperascent.propulsion.engine import _default_injector, solve_engine
from hyperascent.propulsion.mixing import JetInCrossflow

SETTINGS = settings(max_examples=150, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])
GAS = solution(DEFAULT_MECHANISM)
N = GAS.n_species


@pytest.fixture(scope="module")
def duct():
    """MAX-1A's duct from station 2 with its closure, mixing field and fuel stream."""
    flowpath = ha.Vehicle.from_preset("max1a").flowpath
    x2, x5, x_inj = (float(flowpath.stations[2]), float(flowpath.stations[5]),
                     float(flowpath.injector_x))
    area = duct_area_from_flowpath(flowpath, x2, x5)
    walls = WallFriction(flowpath, x2, None, solution(DEFAULT_MECHANISM))
    closure = DuctClosure(default_table(), walls, DEFAULT_MECHANISM)
    injector = _default_injector()
    s_inj, s5 = x2 - x_inj, x2 - x5
    jic = JetInCrossflow.from_flowpath(flowpath, injector, crossflow_density=0.1,
                                       crossflow_velocity=2000.0, fuel_mass_flow=0.05)
    closure.set_mixing(jic, s_inj, s5 - s_inj, "field", 0.02, injector.diameter)
    closure.set_ignition(s_inj + 2.0 * injector.diameter)
    fuel = [MassAddition.from_stagnation_temperature(
        0.05, s_inj, s_inj + injector.diameter, {"H2": 1.0}, 300.0)]
    return area, closure, fuel, s_inj, s5


def _systems(duct, constant_pressure, friction):
    """(compiled, Python) systems of the same inputs, as integrate_duct builds them."""
    area, closure, fuel, _, _ = duct
    closure.walls_on = friction
    thermo = CanteraThermo(solution(DEFAULT_MECHANISM), closure.source)
    injection, _ = _injection_function(fuel, N, lambda name, value: np.asarray(value))
    if constant_pressure:
        raw_area, raw_dh, functions = 0.01, 1.0, (lambda s: (0.01, 0.0), lambda s: 1.0)
    else:
        raw_area, raw_dh, functions = area, area.hydraulic_diameter, (area,
                                                                      area.hydraulic_diameter)
    cf = closure.friction if friction else 0.0
    functions = (*functions, closure.friction if friction else (lambda s: 0.0),
                 lambda s: 0.0, injection)
    fast = closure.compiled_system(thermo, raw_area, raw_dh, cf, 0.0, injection.streams,
                                   constant_pressure, functions)
    assert isinstance(fast, _closure_system.ClosureSystem)
    slow = _ObservedSystem(CanteraThermo(solution(DEFAULT_MECHANISM), closure.source),
                           *functions, constant_pressure)
    slow.observer = closure.observe
    return fast, slow


@st.composite
def states(draw, constant_pressure):
    """(s [m], y) from the duct's start to station 5, air with fuel, water and radicals."""
    GAS.TPX = 300.0, 1e5, AIR_MOLE_FRACTIONS
    Y = np.asarray(GAS.Y, dtype=float) * draw(st.floats(0.6, 1.0))
    extra = np.array(draw(st.lists(st.floats(0.0, 0.05), min_size=N, max_size=N)))
    Y = Y + extra
    Y[draw(st.integers(0, N - 1))] -= draw(st.sampled_from([0.0, 1e-13, 1e-10]))
    mdot = draw(st.floats(0.5, 5.0))
    u = draw(st.floats(200.0, 3000.0))
    p = draw(st.floats(2e4, 1e6))
    T = draw(st.floats(250.0, 3500.0))
    s = draw(st.floats(0.0, 1.0))
    y = [u, p, T, *(mdot * Y / Y.sum())]
    if constant_pressure:
        y.append(draw(st.floats(1e-3, 0.05)))
    return s, np.array(y)


def _compare(fast, slow, closure, s, y):
    s = s * fast.closure_length
    fast.set_window(0.0, fast.closure_length)
    slow.set_window(0.0, fast.closure_length)
    lookups = closure.n_lookups
    out_fast, mach2_fast = fast.derivatives(s, y)
    cf_fast, lookups_fast = closure.cf, closure.n_lookups - lookups
    out_slow, mach2_slow = slow.derivatives(s, y)
    assert np.array_equal(out_fast, out_slow)
    assert mach2_fast == mach2_slow
    assert closure.cf == cf_fast
    assert closure.n_lookups - lookups == 2 * lookups_fast
    assert fast.manifold == slow.manifold
    assert fast.mach(y) == slow.mach(y)
    assert fast.n_rhs == slow.n_rhs


@pytest.mark.parametrize("friction", [True, False])
@given(data=st.data())
@SETTINGS
def test_attached_right_hand_side_equals_the_python_path(duct, friction, data):
    fast, slow = _systems(duct, False, friction)
    fast.closure_length = duct[4]
    s, y = data.draw(states(False))
    _compare(fast, slow, duct[1], s, y)


@given(data=st.data())
@SETTINGS
def test_constant_pressure_right_hand_side_equals_the_python_path(duct, data):
    fast, slow = _systems(duct, True, False)
    fast.closure_length = duct[4]
    s, y = data.draw(states(True))
    _compare(fast, slow, duct[1], s, y)


def test_a_state_cantera_rejects_raises_its_error(duct):
    """T < 0: the compiled path hands the state to the Python path, which raises Cantera's."""
    fast, _ = _systems(duct, False, True)
    GAS.TPX = 300.0, 1e5, AIR_MOLE_FRACTIONS
    y = np.array([1000.0, 1e5, -10.0, *GAS.Y])
    with pytest.raises(Exception, match="emperature"):
        fast.derivatives(0.1, y)


def _solve(preset, mach, q, er):
    from hyperascent.flight import FlightCondition, ForceSettings
    from hyperascent.propulsion.inlet import solve_inlet

    s = ForceSettings()
    fp = ha.Vehicle.from_preset(preset).flowpath
    c = FlightCondition.from_dynamic_pressure(mach=mach, dynamic_pressure=q,
                                              alpha=math.radians(2.0))
    inlet = solve_inlet(fp, mach, c.pressure, c.temperature, c.alpha, fan_waves=s.fan_waves,
                        min_strength=s.min_strength)
    return solve_engine(fp, inlet.station_2, inlet.mass_flow, er, reference_pressure=c.pressure)


def test_engine_results_unchanged_by_the_compiled_path(monkeypatch):
    """MAX-1A scram at Mach 8 (ER 0.5): forces, stations, counts identical without it."""
    fast = _solve("max1a", 8.0, 100e3, 0.5)
    monkeypatch.setattr(DuctClosure, "compiled_system", lambda self, *args: None)
    slow = _solve("max1a", 8.0, 100e3, 0.5)
    assert fast.mode == slow.mode == "scram"
    assert (fast.n_rhs, fast.n_table_lookups) == (slow.n_rhs, slow.n_table_lookups)
    assert np.array_equal(fast.force_b, slow.force_b)
    assert np.array_equal(fast.moment_b, slow.moment_b)
    for k in (3, 4, 5):
        a, b = fast.states[k], slow.states[k]
        assert (a.temperature, a.pressure, a.velocity) == (b.temperature, b.pressure, b.velocity)
        assert np.array_equal(a.mass_fractions, b.mass_fractions)

