"""The shape-preserving interpolation of the surrogate's envelope (``_surrogate_interp``)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from hyperascent.trajectory._surrogate_interp import envelope_at, monotone_hermite

NODES = np.array([0.0, 1.0, 2.5, 3.0, 4.5])


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 4), st.integers(1, 30))
def test_rows_pick_the_same_cubic_as_their_own_copies(seed, sets, queries):
    """y with R sets and ``rows`` gives what y[rows] (one set per query) gives, bit for bit."""
    rng = np.random.default_rng(seed)
    y = rng.normal(size=(sets, 3, NODES.size))
    y[rng.uniform(size=y.shape) < 0.1] = np.nan
    rows = rng.integers(0, sets, queries)
    xq = rng.uniform(NODES[0], NODES[-1], queries)
    xq[: queries // 3] = rng.choice(NODES, queries // 3)  # exactly at nodes too
    np.testing.assert_array_equal(monotone_hermite(NODES, y, xq, rows),
                                  monotone_hermite(NODES, y[rows], xq))


@pytest.mark.parametrize("x", [np.arange(6.0), np.array([0.0, 0.7, 1.1, 2.5, 3.0, 4.6])])
def test_inside_it_is_scipy_s_pchip(x):
    """The Fritsch–Butland slopes (weighted harmonic mean of the secants, 0 at an extremum)
    are SciPy's PCHIP's at inner nodes; the end slopes differ (PCHIP's three-point end rule),
    so compare on the intervals between inner nodes. Monotone data stay monotone."""
    y = np.array([0.0, 0.3, 1.1, 1.2, 2.6, 2.9])
    xq = np.linspace(x[1], x[-2], 61)
    ours = monotone_hermite(x, y[None, :], xq)
    np.testing.assert_allclose(ours, PchipInterpolator(x, y)(xq), rtol=1e-12, atol=1e-14)
    assert np.all(np.diff(monotone_hermite(x, y[None, :], np.linspace(x[0], x[-1], 501))) >= 0)


def test_envelope_with_one_q_for_all_queries_equals_query_by_query():
    rng = np.random.default_rng(1)
    axes = (np.array([50e3, 75e3, 100e3]), np.array([0.0, 0.5, 1.0]),
            np.array([7.0, 8.0, 9.0, 10.0]))
    table = rng.uniform(1.0, 5.0, (3, 3, 4))
    q = np.full(20, 82e3)
    f, mach = rng.uniform(0.0, 1.0, 20), rng.uniform(7.0, 10.0, 20)
    together = envelope_at(table, axes, q, f, mach)
    alone = [envelope_at(table, axes, q[k:k + 1], f[k:k + 1], mach[k:k + 1])[0]
             for k in range(20)]
    np.testing.assert_array_equal(together, alone)
