"""The compiled image sums of the jet-in-crossflow profiles (propulsion._mixing_kernel).

Checked against the sum written out over many more images than the kernel keeps,
and the height profile's peak against a brute-force search on a fine grid.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.propulsion._mixing_kernel import (
    height_profile,
    image_sum,
    image_sums,
    peak_height_profile,
)


def _reference(u, sigma, period, images=60):
    n = np.arange(-images, images + 1)
    return float(np.sum(np.exp(-0.5 * ((u - n * period) / sigma) ** 2)))


@settings(max_examples=200, deadline=None)
@given(u=st.floats(-3.0, 3.0), ratio=st.floats(0.005, 3.0))
def test_image_sum_equals_the_sum_over_every_image(u, ratio):
    """Both branches (direct below sigma/L = 0.5, Poisson above) to 1e-12 of the peak value."""
    period = 0.7
    sigma = ratio * period
    scale = max(1.0, np.sqrt(2.0 * np.pi) * ratio)  # the sum's size: about sqrt(2 pi) sigma/L
    assert abs(image_sum(u, sigma, period) - _reference(u, sigma, period)) <= 1e-12 * scale


def test_the_array_form_is_the_scalar_form():
    u = np.linspace(-2.0, 2.0, 41)
    expected = np.array([image_sum(v, 0.2, 0.5) for v in u])
    assert np.array_equal(image_sums(u, 0.2, 0.5), expected)


@settings(max_examples=60, deadline=None)
@given(y_c=st.floats(0.0, 1.0), ratio=st.floats(0.01, 2.0))
def test_the_peak_is_the_largest_value_on_a_fine_grid(y_c, ratio):
    """The golden-section search finds the maximum over [0, H] to 1e-10 relative.

    The brute force: a 20 001-point grid, then 2001 points over its best node's
    neighbours (sampling error (h / sigma)^2 / 8 < 1e-11 here). Found by this test
    in the grid search before it: y_c = 0.75 H fell within round-off of a grid node,
    and the fine window then missed the maximum by 9e-7.
    """
    height = 0.3
    y_c *= height
    sigma = ratio * height
    grid = np.linspace(0.0, height, 20001)
    values = np.array([height_profile(y, y_c, sigma, height) for y in grid])
    i = int(np.argmax(values))
    fine = np.linspace(grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)], 2001)
    brute = max(values[i], *(height_profile(y, y_c, sigma, height) for y in fine))
    peak = peak_height_profile(y_c, sigma, height)
    assert peak >= brute * (1.0 - 1e-10)
    assert peak <= brute * (1.0 + 1e-10)


@settings(max_examples=100, deadline=None)
@given(y_c=st.floats(0.0, 1.0), ratio=st.floats(0.005, 3.0))
def test_the_height_profile_has_one_maximum(y_c, ratio):
    """What the search relies on: F_y rises to one maximum over [0, H] and falls (the heat
    kernel with insulated walls; its slope changes sign at most once). Differences within
    round-off of the profile's size (a plume spread flat) are not counted."""
    height = 0.3
    y = np.linspace(0.0, height, 4001)
    values = np.array([height_profile(v, y_c * height, ratio * height, height) for v in y])
    steps = np.diff(values)
    signs = np.sign(steps[np.abs(steps) > 1e-12 * values.max()])
    assert np.count_nonzero(np.diff(signs)) <= 1
    assert signs.size == 0 or signs[-1] < 0 or signs[0] > 0  # never down then up
