"""Compiled image sums of the jet-in-crossflow profiles (numba).

:class:`hyperascent.propulsion.mixing.JetInCrossflow` sums each Gaussian
profile over its wall images (period 2H across the duct height, the jet spacing
across the span) and finds the peak of the height profile on every station where
the plume's width is solved (a golden-section search: the profile is unimodal,
:func:`peak_height_profile`). The combustor's mixing set-up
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


#: (sqrt(5) - 1) / 2, the golden section's interval ratio [-].
_GOLDEN = 0.5 * (math.sqrt(5.0) - 1.0)
#: Width of the golden-section search's last interval, in units of min(sigma, H) [-]:
#: the peak's sampling error is about (width / sigma)^2 / 8, below 1e-13.
_PEAK_WIDTH = 1e-6


@numba.njit(cache=True)
def peak_height_profile(y_c, sigma, height):
    """Largest F_y over [0, H]: golden-section search on a unimodal profile [-].

    F_y(y) = S(y - y_c) + S(y + y_c) with S of period 2H is the heat kernel of
    [0, H] with insulated walls (Neumann conditions) from a source at y_c after
    the time t = sigma^2 / 2. Its slope dF_y/dy obeys the same heat equation with
    F_y' = 0 at both walls and starts as delta'(y - y_c), which changes sign once;
    the number of sign changes of a solution of the heat equation never grows
    (Sturm 1836; the zero number, Angenent, J. reine angew. Math. 390, 1988), so
    F_y' changes sign at most once in (0, H): F_y rises to one maximum and falls
    (the maximum at a wall when the plume has spread onto it). A golden-section
    search on [0, H] therefore finds the global maximum: its interval shrinks by
    0.618 per evaluation to ``_PEAK_WIDTH`` min(sigma, H): 30-50 evaluations
    where a 201-point grid, a second 201-point grid around its best node and a
    parabola took 403 (10 against 100 us a peak; the peaks agree to 1e-10,
    tests/unit/propulsion/test_mixing_kernel.py). Both walls are evaluated too.
    """
    low, high = 0.0, height
    inner_low = high - _GOLDEN * (high - low)
    inner_high = low + _GOLDEN * (high - low)
    f_low = height_profile(inner_low, y_c, sigma, height)
    f_high = height_profile(inner_high, y_c, sigma, height)
    width = _PEAK_WIDTH * min(sigma, height)
    while high - low > width:
        if f_low >= f_high:  # the maximum lies in [low, inner_high]
            high, inner_high, f_high = inner_high, inner_low, f_low
            inner_low = high - _GOLDEN * (high - low)
            f_low = height_profile(inner_low, y_c, sigma, height)
        else:  # in [inner_low, high]
            low, inner_low, f_low = inner_low, inner_high, f_high
            inner_high = low + _GOLDEN * (high - low)
            f_high = height_profile(inner_high, y_c, sigma, height)
    best = max(f_low, f_high)
    best = max(best, height_profile(0.0, y_c, sigma, height))
    return max(best, height_profile(height, y_c, sigma, height))
