"""The compiled NASA-7 species properties equal Cantera's, polynomial interval switch included."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from hyperascent.constants import DEFAULT_MECHANISM
from hyperascent.gas.mechanism import solution
from hyperascent.gas.species_thermo import SpeciesThermo

GAS = solution(DEFAULT_MECHANISM)
THERMO = SpeciesThermo.from_solution(GAS)
N = GAS.n_species
SETTINGS = settings(max_examples=300, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow])
#: Agreement with Cantera [-] (relative): round-off of the same operations.
TOLERANCE = 1e-14


def _close(a, b, scale=None):
    scale = np.maximum(np.abs(b), 1e-300) if scale is None else scale
    return np.all(np.abs(np.asarray(a) - np.asarray(b)) <= TOLERANCE * scale)


temperatures = st.floats(200.0, 6000.0)
#: Mass fractions with some negatives (the ODEs' round-off) and unnormalised sums.
fractions = st.lists(st.floats(-1e-6, 1.0), min_size=N, max_size=N).map(np.array).filter(
    lambda y: np.sum(y[y > 0]) > 1e-3 and np.dot(y, THERMO.inverse_molar_masses) > 1e-6)


@given(temperatures, fractions)
@example(1000.0, np.full(N, 1.0 / N))
@example(float(np.nextafter(1000.0, 2000.0)), np.full(N, 1.0 / N))
@SETTINGS
def test_unnormalised_state_equals_cantera(T, Y):
    GAS.set_unnormalized_mass_fractions(Y)
    GAS.TP = T, 1e5
    cp, h_k = THERMO.unnormalised(T, Y)
    h_ref = GAS.partial_molar_enthalpies * THERMO.inverse_molar_masses
    assert _close(cp, GAS.cp_mass)
    # h_k crosses zero for some species: relative to the species' own enthalpy scale
    assert _close(h_k, h_ref, scale=np.maximum(np.abs(h_ref), 1e3 * T))


@given(temperatures, fractions)
@SETTINGS
def test_normalised_state_equals_cantera(T, Y):
    GAS.TPY = T, 1e5, np.maximum(Y, 0.0)
    cp, cv, h = THERMO.normalised(T, Y)
    assert _close(cp, GAS.cp_mass)
    assert _close(cv, GAS.cv_mass)
    assert abs(h - GAS.enthalpy_mass) <= TOLERANCE * max(abs(GAS.enthalpy_mass), 1e3 * T)


@pytest.mark.parametrize("k", range(N))
def test_interval_switch_at_each_mid_temperature(k):
    """At T_mid,k the low polynomial, one ulp above it the high one (as Cantera)."""
    t_mid = float(THERMO.mid_temperature[k])
    Y = np.zeros(N)
    Y[k] = 1.0
    for T in (np.nextafter(t_mid, 0.0), t_mid, np.nextafter(t_mid, np.inf)):
        GAS.TPY = float(T), 1e5, Y
        cp, cv, h = THERMO.normalised(float(T), Y)
        assert _close(cp, GAS.cp_mass)
        assert _close(cv, GAS.cv_mass)
        assert abs(h - GAS.enthalpy_mass) <= TOLERANCE * max(abs(GAS.enthalpy_mass), 1e3 * T)
