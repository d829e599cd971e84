"""Per-line polynomial fits in acceleration and their leave-one-out errors.

A line is the set of map points with the same (q, f, M): the accelerations
a_1 < ... < a_m of the map's acceleration axis, of which n trim (the others
are holes: NaN). On each line the variable y (fuel flow, alpha, ...) is fitted
by a polynomial in the normalised acceleration t = (a − a_c)/a_h,

    y(t) = Σ_{k=0}^{K-1} c_k t^k,    K = degree + 1,

(normalised so the least-squares problems stay well conditioned). The
coefficient c_k is *fitted* on lines with n >= k + 1 points and *borrowed*
(filled from the nearest lines where it is fitted) on the others, top down:

1. lines with n >= K: least squares for all K coefficients;
2. for k = K − 1 down to 0: on lines with n = k + 1 (< K) solve exactly for
   c_0..c_k with c_k+1..c_K-1 already borrowed; then fill c_k on the lines
   with n <= k from the lines with n >= k + 1.

So a line with one trimmed point keeps the slope and curvature of its
neighbours and passes through its point; an empty line (nothing trims) takes
all of its coefficients from its neighbours, so that the coefficient grid is
complete and the splines over (M, f, q) stay smooth. The filling is linear
interpolation along Mach between the nearest fitted lines (constant beyond
the last one), then along fuel fraction, then along dynamic pressure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["FitError", "fill", "fit_error", "fit_errors", "fit_lines", "leave_one_out",
           "vandermonde"]


def vandermonde(t: np.ndarray, terms: int) -> np.ndarray:
    """Return [t^0, t^1, ..., t^(terms-1)], shape t.shape + (terms,)."""
    return np.asarray(t, dtype=float)[..., None] ** np.arange(terms)


def _fill_axis(values: np.ndarray, known: np.ndarray, x: np.ndarray, axis: int):
    """Fill unknown entries along one axis by linear interpolation in x between known ones.

    Beyond the first or last known entry of a row the nearest known value is
    kept (np.interp's convention). Rows with nothing known stay unknown.
    Returns (values, known) with the filled entries marked known.
    """
    v = np.moveaxis(values, axis, -1)
    k = np.moveaxis(known, axis, -1)
    n = v.shape[-1]
    index = np.arange(n)
    left = np.maximum.accumulate(np.where(k, index, -1), axis=-1)
    right = np.flip(np.minimum.accumulate(np.flip(np.where(k, index, n), -1), axis=-1), -1)
    has_left, has_right = left >= 0, right < n
    li, ri = np.clip(left, 0, n - 1), np.clip(right, 0, n - 1)
    vl = np.take_along_axis(v, li, axis=-1)
    vr = np.take_along_axis(v, ri, axis=-1)
    xl, xr = x[li], x[ri]
    with np.errstate(invalid="ignore", divide="ignore"):
        w = np.where(xr > xl, (x - xl) / (xr - xl), 0.0)
    both = vl + w * (vr - vl)
    filled = np.where(has_left & has_right, both, np.where(has_left, vl, vr))
    filled = np.where(k, v, filled)
    new_known = k | has_left | has_right
    filled = np.where(new_known, filled, 0.0)
    return np.moveaxis(filled, -1, axis), np.moveaxis(new_known, -1, axis)


def fill(values: np.ndarray, known: np.ndarray, axes: tuple) -> np.ndarray:
    """Fill a (q, f, M) coefficient array where it is not fitted (see the module notes).

    Parameters
    ----------
    values : numpy.ndarray
        Shape (nq, nf, nM); entries where ``known`` is False are ignored.
    known : numpy.ndarray
        Bool, same shape: where the coefficient is fitted.
    axes : tuple of numpy.ndarray
        (q [Pa], f [-], M [-]) node coordinates.

    Returns
    -------
    numpy.ndarray
        The filled array: along M first, then f, then q; 0 if nothing is known.
    """
    v, k = np.where(known, values, 0.0), known.copy()
    for axis in (2, 1, 0):
        v, k = _fill_axis(v, k, axes[axis], axis)
    return v


def fit_lines(t: np.ndarray, y: np.ndarray, terms: int, axes: tuple) -> np.ndarray:
    """Fit every line's polynomial in t, borrowing the coefficients a line cannot fix.

    Parameters
    ----------
    t : numpy.ndarray
        Normalised accelerations of the map's axis, shape (m,) [-].
    y : numpy.ndarray
        Data, shape (nq, nf, nM, m); NaN where the point is not used (holes).
    terms : int
        Number of coefficients K (degree + 1).
    axes : tuple of numpy.ndarray
        (q, f, M) node coordinates, for the filling.

    Returns
    -------
    numpy.ndarray
        Coefficients c_k, shape (nq, nf, nM, K), of Σ c_k t^k.
    """
    used = np.isfinite(y)
    count = used.sum(axis=-1)
    lines = used.reshape(-1, t.size)
    data = np.where(used, y, 0.0).reshape(-1, t.size)
    coefficients = np.zeros((lines.shape[0], terms))
    V = vandermonde(t, terms)
    patterns, which = np.unique(lines, axis=0, return_inverse=True)
    which = which.ravel()
    flat_count = count.ravel()
    # Least squares on the full lines, one pseudo-inverse per hole pattern.
    for p, mask in enumerate(patterns):
        if mask.sum() >= terms:
            rows = which == p
            coefficients[rows] = data[rows][:, mask] @ np.linalg.pinv(V[mask]).T
    shape = count.shape
    for k in range(terms - 1, -1, -1):
        if k < terms - 1:  # lines with exactly k + 1 points: solve for c_0..c_k
            for p, mask in enumerate(patterns):
                if mask.sum() != k + 1:
                    continue
                rows = which == p
                high = coefficients[rows][:, k + 1:] @ V[mask][:, k + 1:].T
                rhs = data[rows][:, mask] - high
                coefficients[rows, :k + 1] = np.linalg.solve(V[mask][:, :k + 1], rhs.T).T
        known = (flat_count >= k + 1).reshape(shape)
        coefficients[:, k] = fill(coefficients[:, k].reshape(shape), known, axes).ravel()
    return coefficients.reshape((*shape, terms))


def leave_one_out(t: np.ndarray, y: np.ndarray, terms: int, axes: tuple) -> np.ndarray:
    """Predict every used point from a fit without it (exact leave-one-out).

    The surrogate passes through each line's coefficients at the node, so the
    prediction at a left-out point is its line's polynomial refitted without
    it. If the line keeps >= K points that is a least-squares fit of the line
    alone (no other line's coefficients reach this node); if it drops below
    K, borrowed coefficients come in and the whole grid is refitted.

    Parameters
    ----------
    t, y, terms, axes
        As :func:`fit_lines`.

    Returns
    -------
    numpy.ndarray
        Same shape as ``y``: the leave-one-out prediction at every used
        point, NaN elsewhere.
    """
    used = np.isfinite(y)
    count = used.sum(axis=-1)
    prediction = np.full(y.shape, np.nan)
    V = vandermonde(t, terms)
    for index in zip(*np.nonzero(used), strict=True):
        line, j = index[:3], index[3]
        mask = used[line].copy()
        mask[j] = False
        if count[line] - 1 >= terms:
            c = np.linalg.lstsq(V[mask], y[line][mask], rcond=None)[0]
        else:
            held = y.copy()
            held[index] = np.nan
            c = fit_lines(t, held, terms, axes)[line]
        prediction[index] = V[j] @ c
    return prediction


@dataclass(frozen=True)
class FitError:
    """Leave-one-out fitting error of one variable.

    Attributes
    ----------
    points : int
        Trimmed points of the variable (each left out once).
    rms, max : float
        Root-mean-square and largest absolute error [the variable's unit].
    scale : float
        RMS of the variable over those points [its unit]; the relative errors divide by it.
    relative_rms, relative_max : float
        rms / scale and max / scale [-].
    """

    points: int
    rms: float
    max: float
    scale: float
    relative_rms: float
    relative_max: float


def fit_errors(data: dict, t: np.ndarray, terms: int, axes: tuple) -> dict:
    """Leave-one-out errors of every variable (:func:`leave_one_out`), as :class:`FitError`.

    Parameters
    ----------
    data : dict
        Variable name -> data array (nq, nf, nM, m), NaN where not used.
    t, terms, axes
        As :func:`fit_lines`.

    Returns
    -------
    dict of str to FitError
        Errors e = prediction − data over the used points: RMS, max |e|, and
        both divided by the RMS of the data (1 if the data are all zero).
    """
    return {name: fit_error(leave_one_out(t, y, terms, axes), y) for name, y in data.items()}


def fit_error(prediction: np.ndarray, y: np.ndarray) -> FitError:
    """:class:`FitError` of ``prediction`` against ``y`` over the finite entries of ``y``.

    Parameters
    ----------
    prediction, y : numpy.ndarray
        Same shape; ``y`` NaN where not used.
    """
    used = np.isfinite(y)
    error = (prediction - y)[used]
    scale = float(np.sqrt(np.mean(y[used] ** 2)))
    rms, worst = float(np.sqrt(np.mean(error**2))), float(np.max(np.abs(error)))
    divide = scale if scale > 0.0 else 1.0
    return FitError(int(used.sum()), rms, worst, scale, rms / divide, worst / divide)
