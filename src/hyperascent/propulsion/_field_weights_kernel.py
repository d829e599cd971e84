"""Compiled node weights of the modelled mixture-fraction field, and NumPy's sums (numba).

:func:`~._engine_closure.mixing_weights` with the ``"field"`` closure turns the
section's Z field (160 x 64 midpoints of one jet cell) into the weights w_i of
the table's mixture-fraction nodes (the docstring of :mod:`._engine_closure`,
"Evaluation" and "No unmixing"): the field's mean and variance, the variance
cap (deviations from the mean scaled by sqrt(V_cap/V)), then each point's
hat-function weights on its two nodes (its interval walked to from the previous
point's: the field is smooth), summed and normalised,

    w_i = sum_points phi_i(Z) / sum_i sum_points phi_i(Z).

:func:`field_weights` is that NumPy code compiled, with NumPy's own order of
additions (:func:`pairwise_sum`, the pairwise summation of ``ndarray.sum``
and ``np.mean``; ``np.bincount``'s running sums in point order), so that it
returns the same bits (``tests/unit/propulsion/test_field_weights_kernel.py``).
It runs at every x node of every mixing set-up (49 per ram-mode shooting trial).
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: Terms summed by eight running sums before NumPy's pairwise sum splits an array in two.
PAIRWISE_BLOCK = 128


@numba.njit(cache=True)
def _block_sum(a, start, n):
    """NumPy's pairwise-sum leaf: a[start:start + n] with n <= 128, as ``ndarray.sum`` adds it.

    Below 8 terms one running sum; from 8 terms eight running sums
    r_j = a_j + a_(j+8) + ..., combined as ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7)),
    then the rest added in order.
    """
    if n < 8:
        total = 0.0
        for i in range(n):
            total += a[start + i]
        return total
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - (n % 8):
        k = start + i
        r0 += a[k]
        r1 += a[k + 1]
        r2 += a[k + 2]
        r3 += a[k + 3]
        r4 += a[k + 4]
        r5 += a[k + 5]
        r6 += a[k + 6]
        r7 += a[k + 7]
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        total += a[start + i]
        i += 1
    return total


@numba.njit(cache=True)
def pairwise_sum(a):
    """Sum of a contiguous 1-D array in NumPy's order (``ndarray.sum``: the same bits).

    Blocks of at most 128 terms (:func:`_block_sum`); a longer span is split
    at n2 = n/2 rounded down to a multiple of 8 and its two halves' sums added.
    The recursion is unrolled with an explicit stack of (start, n, partial sums).
    """
    n_total = a.size
    if n_total <= PAIRWISE_BLOCK:
        return _block_sum(a, 0, n_total)
    # depth-first: each span is either a leaf (summed) or split; sums combine as the tree
    starts = np.empty(128, dtype=np.int64)
    sizes = np.empty(128, dtype=np.int64)
    stage = np.zeros(128, dtype=np.int64)  # 0: not split yet, 1: left summed
    partial = np.zeros(128)
    result = np.zeros(128)
    depth = 0
    starts[0], sizes[0], stage[0] = 0, n_total, 0
    value = 0.0
    while depth >= 0:
        start, n = starts[depth], sizes[depth]
        if n <= PAIRWISE_BLOCK:
            value = _block_sum(a, start, n)
            depth -= 1
            if depth >= 0:
                result[depth] = value
            continue
        n2 = n // 2
        n2 -= n2 % 8
        if stage[depth] == 0:  # sum the left half first
            stage[depth] = 1
            starts[depth + 1], sizes[depth + 1], stage[depth + 1] = start, n2, 0
            depth += 1
        elif stage[depth] == 1:  # the left half's sum is in result[depth]; now the right
            partial[depth] = result[depth]
            stage[depth] = 2
            starts[depth + 1], sizes[depth + 1], stage[depth + 1] = start + n2, n - n2, 0
            depth += 1
        else:
            value = partial[depth] + result[depth]
            depth -= 1
            if depth >= 0:
                result[depth] = value
    return value


@numba.njit(cache=True)
def field_weights(field, nodes, variance_cap):
    """(w_i [-] normalised, the section variance of Z before the cap [-]) of a Z field.

    Parameters
    ----------
    field : numpy.ndarray
        Z at the midpoints of the section, contiguous 1-D [-].
    nodes : numpy.ndarray
        Ascending mixture-fraction nodes of the table [-].
    variance_cap : float
        Largest section variance [-] (module docstring); ``inf`` for none.

    Returns
    -------
    weights : numpy.ndarray
        (n_nodes,) non-negative, sum 1.
    variance : float
        mean((Z - mean Z)^2) of the field as given [-].
    """
    n = field.size
    mean = pairwise_sum(field) / n
    deviation = field - mean
    variance = pairwise_sum(deviation * deviation) / n
    if variance > variance_cap:
        field = mean + math.sqrt(variance_cap / variance) * (field - mean)
    n_nodes = nodes.size
    w_low = np.zeros(n_nodes)
    w_high = np.zeros(n_nodes)
    last = -1  # searchsorted(nodes, z, side="right") - 1, walked from the previous point's
    for k in range(n):
        z = field[k]
        if z != z:  # NaN sorts last, as in NumPy
            last = n_nodes - 1
        else:
            while last + 1 < n_nodes and nodes[last + 1] <= z:
                last += 1
            while last >= 0 and nodes[last] > z:
                last -= 1
        i = min(max(last, 0), n_nodes - 2)
        t = (z - nodes[i]) / (nodes[i + 1] - nodes[i])
        t = min(max(t, 0.0), 1.0)
        w_low[i] += 1.0 - t
        w_high[i + 1] += t
    w = w_low + w_high
    return w / pairwise_sum(w), variance
