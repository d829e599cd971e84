"""Held-out lines: the surrogate's interpolation error between the map's node lines.

Leave-one-out over points (:func:`~hyperascent.trajectory._surrogate_fit.leave_one_out`)
measures the fit in acceleration: the splines pass through every line, so a
left-out point is predicted by its own line's refit. What it cannot see is the
error *between* lines, where the splines carry the coefficients. Holding out a
whole line of one node axis (a dynamic pressure, a fuel fraction or a Mach
number), refitting the map without it and predicting its trimmed points
measures that error, at twice the map's node spacing there (so it is usually
larger than the error at the map's own spacing, though not a bound). Only
interior nodes are held out: the surrogate does not extrapolate.
"""

from __future__ import annotations

import numpy as np

from hyperascent.trajectory._surrogate_fit import FitError, fit_error, fit_lines, vandermonde
from hyperascent.trajectory._surrogate_interp import CardinalSpline

__all__ = ["hold_out_errors", "hold_out_line"]


def hold_out_line(y: np.ndarray, t: np.ndarray, terms: int, axes: tuple, degrees: tuple,
                  axis: int, index: int) -> np.ndarray:
    """Predict the line ``index`` of node axis ``axis`` from the map without it.

    Parameters
    ----------
    y : numpy.ndarray
        Data, shape (nq, nf, nM, m), NaN at holes (as :func:`fit_lines`).
    t : numpy.ndarray
        Normalised accelerations, shape (m,) [-].
    terms : int
        Coefficients per line (degree + 1).
    axes : tuple of numpy.ndarray
        (q [Pa], f [-], M [-]) node coordinates.
    degrees : tuple of int
        Spline degree along each node axis (the surrogate's ``AXIS_DEGREES``).
    axis : int
        0 (q), 1 (f) or 2 (M).
    index : int
        Interior node to hold out, 1 <= index <= n - 2.

    Returns
    -------
    numpy.ndarray
        Predictions at every acceleration of the held-out line, shape of
        ``np.take(y, index, axis)``: (other two node axes..., m).
    """
    kept = np.delete(y, index, axis=axis)
    kept_axes = tuple(np.delete(x, index) if i == axis else x for i, x in enumerate(axes))
    coefficients = fit_lines(t, kept, terms, kept_axes)
    spline = CardinalSpline(kept_axes[axis], degrees[axis])
    weights = spline.weights(np.array([axes[axis][index]]))[0]
    at_node = np.tensordot(weights, np.moveaxis(coefficients, axis, 0), axes=1)
    return at_node @ vandermonde(t, terms).T


def hold_out_errors(y: np.ndarray, t: np.ndarray, terms: int, axes: tuple, degrees: tuple,
                    axis: int) -> dict[float, FitError]:
    """:func:`hold_out_line` at every interior node of ``axis`` that has trimmed points.

    Returns
    -------
    dict of float to FitError
        Node value (in the axis' unit) -> error of the predictions at the
        line's used points (prediction − data; relative to the line's RMS).
    """
    result = {}
    for index in range(1, axes[axis].size - 1):
        data = np.take(y, index, axis=axis)
        if not np.isfinite(data).any():
            continue
        prediction = hold_out_line(y, t, terms, axes, degrees, axis, index)
        result[float(axes[axis][index])] = fit_error(prediction, data)
    return result
