"""The compiled field weights and pairwise sums equal the NumPy code they replace, bit for bit."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hyperascent.chemistry.store import default_table
from hyperascent.propulsion._field_weights_kernel import field_weights, pairwise_sum

SETTINGS = settings(max_examples=200, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow])
NODES = np.asarray(default_table().mixture_fraction, dtype=float)


def _numpy_weights(field, nodes, variance_cap):
    """The NumPy code of ``_engine_closure._weights_and_variance`` ("field") before compiling."""
    mean = float(field.mean())
    variance = float(np.mean((field - mean) ** 2))
    if variance > variance_cap:
        field = mean + math.sqrt(variance_cap / variance) * (field - mean)
    i = np.clip(np.searchsorted(nodes, field, side="right") - 1, 0, nodes.size - 2)
    t = np.clip((field - nodes[i]) / (nodes[i + 1] - nodes[i]), 0.0, 1.0)
    w = np.bincount(i, 1.0 - t, nodes.size) + np.bincount(i + 1, t, nodes.size)
    return w / w.sum(), variance


@given(st.integers(1, 40000), st.integers(0, 2**32 - 1), st.floats(-6.0, 6.0))
@SETTINGS
def test_pairwise_sum_is_numpys(n, seed, decades):
    a = np.random.default_rng(seed).standard_normal(n) * 10.0 ** decades
    assert pairwise_sum(a) == a.sum()


@given(st.integers(0, 2**32 - 1), st.floats(0.0, 1.0), st.floats(0.01, 1.0),
       st.sampled_from([math.inf, 1e-3, 1e-2, 0.05]))
@SETTINGS
def test_field_weights_are_the_numpy_weights(seed, peak, spread, cap):
    """A plume-like field on the 160 x 64 section (zeros, a peak, clipped at 1)."""
    rng = np.random.default_rng(seed)
    y = np.linspace(-1.0, 1.0, 160)[:, None]
    z = np.linspace(-1.0, 1.0, 64)[None, :]
    field = peak * np.exp(-(y - rng.uniform(-1, 1)) ** 2 / spread - z**2 / spread)
    field = np.clip(field + rng.uniform(0.0, 0.05), 0.0, 1.0).ravel()
    w, variance = field_weights(field, NODES, cap)
    w_ref, variance_ref = _numpy_weights(field, NODES, cap)
    assert variance == variance_ref
    assert np.array_equal(w, w_ref)
    assert abs(w.sum() - 1.0) < 1e-14
