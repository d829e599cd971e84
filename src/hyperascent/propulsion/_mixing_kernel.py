"""Compiled image sums of the jet-in-crossflow profiles (numba).

:class:`hyperascent.propulsion.mixing.JetInCrossflow` sums each Gaussian
profile over its wall images (period 2H across the duct height, the jet spacing
across the span) and finds the peak of the height profile on every station where
the plume's width is solved. The combustor's mixing set-up
(:meth:`~hyperascent.propulsion._engine_closure.DuctClosure.set_mixing`) does
this at some fifty stations, once per engine solve and once per ram-mode shooting
trial; in NumPy, small arrays and Python calls made it 20–35 % of a solve. This
module is that arithmetic, compiled; it follows the NumPy code it replaced term
by term, in the same order (the images n = −count..count, the Fourier modes
m = 1..), so the results agree to the last bits of ``exp`` and ``cos``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: sqrt(2 pi) [-].
SQRT_2PI = math.sqrt(2.0 * math.pi)


@numba.njit(cache=True)
def image_sum(u, sigma, period):
    """sum_n exp(-(u - n period)^2 / (2 sigma^2)) at one u [-].

    The direct sum when sigma / period < 0.5 (u first brought into
    [-period/2, period/2], images to 8 sigma), else Poisson's summation:
    (sqrt(2 pi) sigma / L) [1 + 2 sum_m exp(-2 pi^2 m^2 sigma^2 / L^2) cos(2 pi m u / L)]
    with modes to exp(-20).
    """
    ratio = sigma / period
    if ratio < 0.5:
        u = u - period * np.round(u / period)
        count = math.ceil(8.0 * ratio) + 1
        total = 0.0
        for n in range(-count, count + 1):
            total += math.exp(-0.5 * ((u - n * period) / sigma) ** 2)
        return total
    modes = math.ceil(math.sqrt(40.0) / (math.sqrt(2.0) * math.pi * ratio)) + 1
    total = 1.0
    for m in range(1, modes + 1):
        total += (2.0 * math.exp(-2.0 * (math.pi * m * ratio) ** 2)
                  * math.cos(2.0 * math.pi * m * u / period))
    return (SQRT_2PI * ratio) * total


@numba.njit(cache=True)
def image_sums(u, sigma, period):
    """:func:`image_sum` at every entry of a 1-D array u [-]."""
    out = np.empty(u.size)
    for i in range(u.size):
        out[i] = image_sum(u[i], sigma, period)
    return out


@numba.njit(cache=True)
def height_profile(y, y_c, sigma, height):
    """F_y(y) = S(y - y_c) + S(y + y_c), S the image sum of period 2H [-] (one y)."""
    period = 2.0 * height
    return image_sum(y - y_c, sigma, period) + image_sum(y + y_c, sigma, period)


@numba.njit(cache=True)
def _grid(start, stop, num):
    """NumPy's linspace: i (stop - start) / (num - 1) + start, the last point exactly stop."""
    out = np.empty(num)
    step = (stop - start) / (num - 1)
    for i in range(num):
        out[i] = i * step + start
    out[num - 1] = stop
    return out


@numba.njit(cache=True)
def _best(grid, y_c, sigma, height):
    """(index of the largest F_y on the grid, the values) [-]."""
    values = np.empty(grid.size)
    best = 0
    for i in range(grid.size):
        values[i] = height_profile(grid[i], y_c, sigma, height)
        if values[i] > values[best]:
            best = i
    return best, values


@numba.njit(cache=True)
def peak_height_profile(y_c, sigma, height):
    """Largest F_y over [0, H]: grid, finer grid, parabola vertex [-].

    A 201-point grid plus y_c, a 201-point grid over one coarse step either side
    of its best node (within [0, H]), then the vertex of the parabola through
    the three fine points around the maximum: the peak to about 1e-10 relative.
    (The fine grid spanned the best node's neighbours until session 22; when y_c
    fell within round-off of a grid node, one neighbour was that node and the
    window missed the maximum, by 9e-7 relative at y_c = 0.75 H, sigma = H/8.)
    """
    coarse = np.unique(np.concatenate((_grid(0.0, height, 201), np.array([y_c]))))
    i, values = _best(coarse, y_c, sigma, height)
    step = height / 200.0
    lo, hi = max(coarse[i] - step, 0.0), min(coarse[i] + step, height)
    best = values[i]
    if hi > lo:
        fine = _grid(lo, hi, 201)
        k, fine_values = _best(fine, y_c, sigma, height)
        best = max(best, fine_values[k])
        if 0 < k < fine.size - 1:
            f0, f1, f2 = fine_values[k - 1], fine_values[k], fine_values[k + 1]
            curvature = f0 - 2.0 * f1 + f2
            if curvature < 0.0:
                shift = 0.5 * (f0 - f2) / curvature  # in grid steps, within (-1, 1)
                vertex = fine[k] + shift * (fine[1] - fine[0])
                best = max(best, height_profile(vertex, y_c, sigma, height))
    return best
