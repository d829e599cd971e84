"""Interpolation kernels of the surrogate: cardinal splines and a monotone Hermite cubic.

Two kinds of interpolation over the map's node axes (Mach number, fuel
fraction, dynamic pressure), each chosen for what it carries:

* :class:`CardinalSpline` — the polynomial coefficients of the response
  surfaces. An interpolating spline is linear in its data, so it is written
  as weights on the node values, w_j(x) (the cardinal splines: the
  interpolant of the j-th unit vector). A tensor-product surface is then
  c(M, f, q) = Σ w_i(q) w_j(f) w_k(M) c_ijk, and its partial derivatives use
  w_j'(x) in place of w_j(x): exact, analytic derivatives. Degree 3 is the
  not-a-knot cubic (de Boor, *A Practical Guide to Splines*, ch. IV), C2,
  which reproduces cubics in x exactly; with n < 4 nodes it is the single
  interpolating polynomial of degree n − 1 (smooth everywhere), with one
  node a constant. Degree 1 is the broken line through the nodes (C0, its
  derivative constant on each interval and the right interval's at a node):
  it cannot overshoot, and each weight is nonzero on the two intervals
  touching its node only.
* :func:`monotone_hermite` — the feasible envelope (largest trimmed
  acceleration). It must not overshoot the data (a limit interpolated above
  every neighbouring trimmed value would promise accelerations nobody
  trimmed), so it is the shape-preserving piecewise cubic Hermite of
  Fritsch & Carlson (SIAM J. Numer. Anal. 17(2), 1980) with the weighted
  harmonic-mean node slopes of Fritsch & Butland (SIAM J. Sci. Stat.
  Comput. 5(2), 1984): C1, and between two nodes it stays between their
  values. A NaN node (nothing trims there) makes the intervals touching it
  NaN and no others.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import make_interp_spline

__all__ = ["CardinalSpline", "envelope_at", "monotone_hermite"]


class CardinalSpline:
    """Weights w_j(x) of the interpolating spline on one node axis.

    Parameters
    ----------
    nodes : array_like
        Strictly increasing node coordinates x_1 < ... < x_n (n >= 1), in the
        axis' unit.
    degree : int
        3 (default): the not-a-knot cubic; 1: piecewise linear.
    """

    def __init__(self, nodes, degree: int = 3):
        if degree not in (1, 3):
            raise ValueError(f"degree = {degree!r}: 1 or 3")
        self.nodes = np.asarray(nodes, dtype=float)
        n = self.nodes.size
        if n > 1:
            # k = n - 1 below four nodes: one interpolating polynomial (not-a-knot cubic
            # needs four); make_interp_spline of the identity gives every cardinal spline.
            self._spline = make_interp_spline(self.nodes, np.eye(n), k=min(degree, n - 1))
            self._derivative = self._spline.derivative()

    def weights(self, x: np.ndarray) -> np.ndarray:
        """Return w_j(x), shape (x.size, n): the interpolant at x is weights @ node values.

        Parameters
        ----------
        x : numpy.ndarray
            Query coordinates (1-D), inside [x_1, x_n].
        """
        if self.nodes.size == 1:
            return np.ones((x.size, 1))
        return self._spline(x)

    def derivative_weights(self, x: np.ndarray) -> np.ndarray:
        """Return w_j'(x) [1/axis unit], shape (x.size, n); zeros on a one-node axis."""
        if self.nodes.size == 1:
            return np.zeros((x.size, 1))
        return self._derivative(x)


def _node_slopes(h: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Fritsch–Butland node slopes from interval widths h (n-1,) and secants delta (..., n-1).

    Interior node: the weighted harmonic mean of its two secants when they
    have the same sign, 0 otherwise (a local extremum stays flat); the secant
    of the one finite side next to a NaN neighbour; end nodes: their own
    secant. The result is at most 3 times the smaller secant, inside the
    Fritsch–Carlson monotonicity region.
    """
    n = delta.shape[-1] + 1
    d = np.zeros((*delta.shape[:-1], n))
    d[..., 0] = delta[..., 0]
    d[..., -1] = delta[..., -1]
    if n > 2:
        left, right = delta[..., :-1], delta[..., 1:]
        w1 = 2.0 * h[1:] + h[:-1]
        w2 = h[1:] + 2.0 * h[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            mean = (w1 + w2) / (w1 / left + w2 / right)
        same_sign = (left * right) > 0.0
        interior = np.where(same_sign, mean, 0.0)
        interior = np.where(np.isnan(left), right, interior)
        interior = np.where(np.isnan(right), left, interior)
        d[..., 1:-1] = interior
    return d


def monotone_hermite(x: np.ndarray, y: np.ndarray, xq: np.ndarray,
                     rows: np.ndarray | None = None) -> np.ndarray:
    """Shape-preserving C1 piecewise cubic through (x_j, y_j), at xq.

    Parameters
    ----------
    x : numpy.ndarray
        Nodes, shape (n,), strictly increasing.
    y : numpy.ndarray
        Node values, shape (R, ..., n), NaN where undefined: one set per query
        (R = N), one shared by all queries (R = 1), or the sets ``rows`` picks
        from. Node slopes are computed once per set.
    xq : numpy.ndarray
        Queries, shape (N,), inside [x_1, x_n].
    rows : numpy.ndarray, optional
        Shape (N,): the set of ``y`` each query uses (default: its own, or the
        one shared set).

    Returns
    -------
    numpy.ndarray
        Shape (N, ...): the Hermite cubic
        y0 H00(t) + h d0 H10(t) + y1 H01(t) + h d1 H11(t), t = (xq − x_i)/h,
        on the interval [x_i, x_i+1] holding xq, with the Fritsch–Butland node
        slopes d; exactly y_j at a node (even next to a NaN node); NaN on an
        interval with a NaN end.
    """
    n = x.size
    middle = y.shape[1:-1]
    if rows is None:
        rows = np.zeros(xq.size, dtype=int) if y.shape[0] == 1 else np.arange(xq.size)
    if n == 1:
        return np.array(y[rows, ..., 0], dtype=float)
    h = np.diff(x)
    delta = np.diff(y, axis=-1) / h
    d = _node_slopes(h, delta)
    i = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, n - 2)
    flat_y, flat_d = y.reshape(y.shape[0], -1, n), d.reshape(y.shape[0], -1, n)
    row, column = rows[:, None], np.arange(flat_y.shape[1])[None, :]

    def at(a, j):
        return a[row, column, j[:, None]].reshape((xq.size, *middle))

    y0, y1 = at(flat_y, i), at(flat_y, i + 1)
    d0, d1 = at(flat_d, i), at(flat_d, i + 1)
    width = h[i].reshape((-1,) + (1,) * len(middle))
    t = ((xq - x[i]) / h[i]).reshape(width.shape)
    value = (y0 * (1.0 + 2.0 * t) * (1.0 - t) ** 2 + width * d0 * t * (1.0 - t) ** 2
             + y1 * t * t * (3.0 - 2.0 * t) + width * d1 * t * t * (t - 1.0))
    value = np.where(t == 0.0, y0, value)
    return np.where(t == 1.0, y1, value)


def envelope_at(table: np.ndarray, axes: tuple, q: np.ndarray, f: np.ndarray,
                M: np.ndarray) -> np.ndarray:
    """Interpolate a (q, f, M) table of largest trimmed accelerations to the queries.

    :func:`monotone_hermite` along q, then f, then M (last, so the result is
    C1 in M for fixed f and q).

    Parameters
    ----------
    table : numpy.ndarray
        Shape (nq, nf, nM) [m/s^2], NaN on lines where nothing trims.
    axes : tuple of numpy.ndarray
        (q [Pa], f [-], M [-]) nodes.
    q, f, M : numpy.ndarray
        Queries, 1-D, same size, inside the axes.

    Returns
    -------
    numpy.ndarray
        The interpolated envelope [m/s^2], one value per query.
    """
    # along q once per distinct q (queries often share one: a constant-q path, a grid level)
    levels, rows = np.unique(q, return_inverse=True)
    along_q = monotone_hermite(axes[0], np.moveaxis(table, 0, -1)[None], levels)  # (U, nf, nM)
    along_f = monotone_hermite(axes[1], np.moveaxis(along_q, 1, -1), f, rows.ravel())  # (N, nM)
    return monotone_hermite(axes[2], along_f, M)
