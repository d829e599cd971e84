"""node_convergence: the trapezoid's order 2 observed, Richardson's estimate checked."""

from __future__ import annotations

import numpy as np
import pytest
from _models import QuadraticModel

from hyperascent.errors import InputError
from hyperascent.trajectory import node_convergence, optimize_ascent

Q = 100e3
#: The optimum a* = sqrt(c0(M)/c2) varies with M and the flow with the fuel on board, so
#: the integrand of Eq. (15) is curved in V and the trapezoid has an h^2 error.
MODEL = QuadraticModel(mach_slope=0.4, mass_sensitivity=0.5)


@pytest.fixture(scope="module")
def study():
    return node_convergence(MODEL, 7.0, 13.0, Q, 1.0, "sequential", nodes=(6, 11, 21, 41))


def test_the_observed_order_is_the_trapezoid_s(study):
    assert np.all(np.isnan(study.observed_order[:2]))
    np.testing.assert_allclose(study.observed_order[2:], 2.0, atol=0.05)
    assert np.all(np.abs(study.change[2:]) < np.abs(study.change[1:-1]))  # changes shrink
    assert abs(study.change[-1]) < abs(study.change[1]) / 10


def test_richardson_is_closer_to_a_fine_solution_than_the_finest_count(study):
    fine = optimize_ascent(MODEL, 7.0, 13.0, Q, 1.0, "sequential", nodes=641).fuel_used
    assert abs(study.extrapolated - fine) < 0.05 * abs(study.fuel_used[-1] - fine)
    # the estimated error of each count is its actual error to within 5 %
    np.testing.assert_allclose(study.error_estimate, study.fuel_used - fine,
                               rtol=0.05, atol=1e-6 * fine)
    assert "Richardson" in study.table() and len(study.table().splitlines()) == 6


def test_a_schedule_with_no_discretisation_error_has_zero_change():
    """c0 constant: the optimum is one constant a*, and the trapezoid is exact."""
    result = node_convergence(QuadraticModel(), 7.0, 9.0, Q, 1.0, "direct",
                              nodes=(3, 5, 9), starts=2)
    np.testing.assert_allclose(result.change[1:], 0.0, atol=1e-8)
    assert np.all(np.isnan(result.observed_order))
    assert result.extrapolated == pytest.approx(result.fuel_used[-1], rel=1e-12)


@pytest.mark.parametrize("nodes", [(26,), (51, 26), (1, 5), (5.5, 9), "26,51", (26, 26)])
def test_bad_node_counts_name_the_field(nodes):
    with pytest.raises(InputError, match="nodes"):
        node_convergence(MODEL, 7.0, 9.0, Q, nodes=nodes)
