"""The attached isolator flow ahead of a ram-mode shock train (``_isolator_lead_in``).

A Fanno duct of air (constant area, cf = 0.002) stands in for the isolator:
its Mach number falls along it. The train length is a closed-form stand-in,
L = c (p3/p - 1), so the fixed point s_t = max(s3 - L, 0) is checked exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hyperascent.errors import InputError
from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion._isolator_lead_in import IsolatorLeadIn, waltrup_billig_length
from hyperascent.propulsion.combustor import DuctInlet, integrate_duct
from hyperascent.propulsion.isolator import UnstartError, isolator_exit_state, isolator_limit

AIR = ThermallyPerfectGas.air()
S3 = 0.6
AREA = 0.02


def fanno(friction=0.002, mach=3.0, temperature=900.0, pressure=70e3):
    u = mach * float(AIR.speed_of_sound(temperature))
    return integrate_duct(DuctInlet(temperature, pressure, u), AREA, (0.0, S3), gas=AIR,
                          friction_coefficient=friction, hydraulic_diameter=0.1,
                          s_eval=np.linspace(0.0, S3, 61))


def linear_length(per_unit_rise):
    return lambda s, state, ratio: per_unit_rise * (ratio - 1.0)


@pytest.fixture(scope="module")
def duct():
    return fanno()


def test_the_train_starts_where_its_length_ends_at_station_3(duct):
    lead = IsolatorLeadIn(duct, S3, AIR, linear_length(0.1))
    assert lead.exit_mach < duct.mach[0]  # friction slows the supersonic flow
    for mach_3 in (2.6, 2.3, 2.0):
        train = lead.train(mach_3)
        assert 0.0 < train.distance < S3
        assert train.distance + train.length == pytest.approx(S3, abs=1e-5)
        state = lead.state_at(train.distance)
        exact = isolator_exit_state(AIR, state["mach"], state["temperature"],
                                    state["pressure"], mach_3)
        assert train.isolator.pressure_3 == pytest.approx(exact.pressure_3, rel=1e-12)
        assert train.length == pytest.approx(0.1 * (exact.pressure_ratio - 1.0), rel=1e-12)


def test_a_weaker_train_starts_further_downstream(duct):
    lead = IsolatorLeadIn(duct, S3, AIR, linear_length(0.1))
    starts = [lead.train(m).distance for m in (2.0, 2.2, 2.4, 2.6)]
    assert np.all(np.diff(starts) > 0.0)


def test_a_core_faster_than_the_flow_at_station_3_is_refused(duct):
    lead = IsolatorLeadIn(duct, S3, AIR, linear_length(0.5))
    with pytest.raises(InputError) as error:
        lead.train(0.5 * (lead.exit_mach + duct.mach[0]))
    assert error.value.name == "mach_3" and "station 3" in str(error.value)


def test_a_train_longer_than_the_isolator_starts_at_station_2(duct):
    lead = IsolatorLeadIn(duct, S3, AIR, linear_length(100.0))
    train = lead.train(1.5)
    assert train.distance == 0.0 and train.length > S3
    exact = isolator_exit_state(AIR, duct.mach[0], duct.temperature[0], duct.pressure[0], 1.5)
    assert train.isolator.pressure_3 == pytest.approx(exact.pressure_3, rel=1e-12)
    assert lead.cut(train.distance) is None


def test_without_friction_the_lead_in_is_station_2(duct):
    """Frictionless constant area: the state ahead of the train is station 2 wherever it starts."""
    lead = IsolatorLeadIn(fanno(friction=0.0), S3, AIR, linear_length(0.5))
    train = lead.train(2.5)
    exact = isolator_exit_state(AIR, 3.0, 900.0, 70e3, 2.5)
    assert train.isolator.pressure_3 == pytest.approx(exact.pressure_3, rel=1e-6)
    assert lead.exit_mach == pytest.approx(3.0, rel=1e-6)


def test_the_cut_ends_at_the_train_start_on_the_attached_profile(duct):
    lead = IsolatorLeadIn(duct, S3, AIR, linear_length(0.5))
    s = 0.3712
    cut = lead.cut(s)
    assert cut.distance[-1] == s and np.all(np.diff(cut.distance) > 0.0)
    for name in ("mach", "pressure", "temperature", "velocity", "density"):
        assert getattr(cut, name)[-1] == pytest.approx(lead.state_at(s)[name], rel=1e-12)
        assert getattr(cut, name)[-1] == pytest.approx(
            np.interp(s, duct.distance, getattr(duct, name)), rel=1e-12)
    assert cut.mass_fractions.shape == (len(cut.distance), duct.mass_fractions.shape[1])
    assert cut.completed and not cut.choked


def test_more_than_a_normal_shock_from_station_2_is_unstart(duct):
    lead = IsolatorLeadIn(duct, S3, AIR, linear_length(0.5))
    limit = isolator_limit(AIR, duct.mach[0], duct.temperature[0])
    with pytest.raises(UnstartError):
        lead.train(0.98 * limit.mach_3)


def test_waltrup_billig_length_is_the_correlation_at_the_local_state():
    """No walls: theta from the running length to the nose (x = 0), D the duct height."""
    class Path:
        @staticmethod
        def duct_height(x):
            return np.array(0.1)

    length = waltrup_billig_length(Path(), None, x2=-5.0)
    state = {"mach": 2.5, "temperature": 900.0, "pressure": 70e3, "velocity": 1500.0,
             "density": 0.27}
    assert length(0.2, state, 1.0) == 0.0
    one, two = length(0.2, state, 2.0), length(0.2, state, 3.0)
    # 50 r + 170 r^2 at r = 1 and 2: 220 and 780
    assert two / one == pytest.approx(780.0 / 220.0, rel=1e-12)
    assert math.isfinite(one) and one > 0.0
