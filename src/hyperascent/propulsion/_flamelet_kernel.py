"""Compiled inner loop of the combustor's chemistry source (numba).

:meth:`hyperascent.propulsion._engine_closure.DuctClosure.source` evaluates,
thousands of times per duct integration, the cross-section mean composition
of the presumed-PDF flamelet table and its derivatives: bilinear in
(ln p, T_air) between four table corners, linear in the progress variable c,
and weighted over the mixture-fraction nodes by the jet-in-crossflow weights
w_i(x). This module is that arithmetic, compiled; the Python method keeps the
set-up (the weights, the air temperature from Cantera) and calls it. The
equations are in the docstring of :mod:`._engine_closure` ("Species").
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def bracket(grid, x):
    """Lower node index and upper weight of x on an ascending grid (clipped to its ends)."""
    n = grid.size
    if n == 1:
        return 0, 0.0
    i = np.searchsorted(grid, x, side="right") - 1
    i = min(max(i, 0), n - 2)
    t = (x - grid[i]) / (grid[i + 1] - grid[i])
    return i, min(max(t, 0.0), 1.0)


@numba.njit(cache=True)
def _cell(grid, x):
    """(index, weight, d weight/dx) on an ascending grid; constant (zero slope) outside it."""
    n = grid.size
    if n == 1:
        return 0, 0.0, 0.0
    i = np.searchsorted(grid, x, side="right") - 1
    i = min(max(i, 0), n - 2)
    width = grid[i + 1] - grid[i]
    t = (x - grid[i]) / width
    if t < 0.0:
        return i, 0.0, 0.0
    if t > 1.0:
        return i, 1.0, 0.0
    return i, t, 1.0 / width


@numba.njit(cache=True)
def _progress_cell(progress, c):
    """(interval, weight) of c on the progress nodes, extended linearly beyond c = 1.

    The last interval's linear law is continued for c > 1 (more water than the
    section's equilibrium, after a rise of the air temperature): the composition
    keeps C = Y_H2O = c <Y_eq> and the elements, and the rate of that interval
    continued is negative there (dissociation back towards c = 1).
    """
    n = progress.size
    if c >= progress[n - 1]:
        i = n - 2
    else:
        i = np.searchsorted(progress, c, side="right") - 1
        i = min(max(i, 0), n - 2)
    return i, (c - progress[i]) / (progress[i + 1] - progress[i])


@numba.njit(cache=True)
def flamelet_source(w, dw, log_p, t_air, y_h2o, seed, u, log_p_grid, t_air_grid, progress,
                    h2o_eq, rate_table, slope_table, y_nodes):
    """Source of the section-mean composition on the flamelet manifold.

    The mean composition is the manifold M_k(C, x, ln p, T_a) =
    sum_corners sum_i w_i(x) Y_k(Z_i, c, corner) with c = C/<Y_H2O,eq> and
    C = Y_H2O, so that

        dY_k/dt = rate_k + u (P_k dln p/ds + G_k dT_a/ds)

    with rate_k = u [(dM_k/dc) dc/ds|_(p, T_a) + (dM_k/dx)|_c], P_k and G_k the
    derivatives of M_k at fixed C.

    Parameters
    ----------
    w, dw : numpy.ndarray
        Mixture-fraction node weights w_i(x) [-] and their slope dw_i/dx [1/m], (n_z,).
    log_p : float
        ln of the pressure [ln Pa].
    t_air : float
        Temperature of the air stream [K].
    y_h2o : float
        Mean water mass fraction of the section C [-].
    seed : float
        Smallest progress variable used for the rate [-].
    u : float
        Velocity [m/s].
    log_p_grid, t_air_grid, progress : numpy.ndarray
        Table axes: ln p [ln Pa], T_air [K], progress c [-].
    h2o_eq : numpy.ndarray
        Equilibrium water mass fraction, (n_z, n_p, n_T) [-].
    rate_table : numpy.ndarray
        Progress source dC/dt, (n_z, n_c, n_p, n_T) [1/s].
    slope_table : numpy.ndarray
        dY_k/dc between the progress nodes, (n_z, n_c - 1, n_p, n_T, n_species) [-].
    y_nodes : numpy.ndarray
        Y_k at the progress nodes, (n_z, n_c, n_p, n_T, n_species) [-].

    Returns
    -------
    rate : numpy.ndarray
        dY_k/dt at fixed (p, T_a) [1/s], (n_species,).
    per_log_pressure : numpy.ndarray
        P_k = dM_k/dln p at fixed C, x, T_a [-], (n_species,).
    per_air_temperature : numpy.ndarray
        G_k = dM_k/dT_a at fixed C, x, p [1/K], (n_species,).
    manifold : numpy.ndarray
        M_k, the composition of the manifold at this state [-], (n_species,).
    """
    ip, a, da = _cell(log_p_grid, log_p)
    it, b, db = _cell(t_air_grid, t_air)
    jp1 = min(ip + 1, log_p_grid.size - 1)
    jt1 = min(it + 1, t_air_grid.size - 1)
    corner_p = (ip, jp1, ip, jp1)
    corner_t = (it, it, jt1, jt1)
    corner_w = ((1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b)
    corner_wa = (-(1 - b) * da, (1 - b) * da, -b * da, b * da)  # d corner_w/dln p
    corner_wb = (-(1 - a) * db, -a * db, (1 - a) * db, a * db)  # d corner_w/dT_a
    n_z = w.size
    n_species = slope_table.shape[4]
    mean_eq = 0.0
    eq_p = 0.0
    eq_t = 0.0
    # nodes of zero weight and zero slope add only zeros (a finite table): skipped, the
    # same sums to the bit
    present = np.empty(n_z, dtype=np.int64)
    n_present = 0
    for i in range(n_z):
        if w[i] != 0.0 or dw[i] != 0.0:
            present[n_present] = i
            n_present += 1
    for k in range(4):
        for m in range(n_present):
            i = present[m]
            e = w[i] * h2o_eq[i, corner_p[k], corner_t[k]]
            mean_eq += corner_w[k] * e
            eq_p += corner_wa[k] * e
            eq_t += corner_wb[k] * e
    rate_out = np.zeros(n_species)
    per_p = np.zeros(n_species)
    per_t = np.zeros(n_species)
    manifold = np.zeros(n_species)
    if mean_eq <= 0.0:
        return rate_out, per_p, per_t, manifold
    c = max(y_h2o / mean_eq, 0.0)  # the section's progress (the manifold's)
    c_rate = max(c, seed)  # the seeded progress for the rate
    ic, g = _progress_cell(progress, c)
    kr, gr = _progress_cell(progress, c_rate)
    rate = 0.0
    d_eq = 0.0
    slope = np.zeros(n_species)
    mixing = np.zeros(n_species)
    one_g = 1.0 - g
    one_gr = 1.0 - gr
    for k in range(4):
        jp, jt, wc, wa, wb = corner_p[k], corner_t[k], corner_w[k], corner_wa[k], corner_wb[k]
        for m in range(n_present):
            i = present[m]
            # the products of each term as written out: wc w_i, wc dw_i, wa w_i, wb w_i
            wcw, wcd, waw, wbw = wc * w[i], wc * dw[i], wa * w[i], wb * w[i]
            rate += wcw * (one_gr * rate_table[i, kr, jp, jt] + gr * rate_table[i, kr + 1, jp, jt])
            d_eq += wcd * h2o_eq[i, jp, jt]
            y_low = y_nodes[i, ic, jp, jt]
            y_high = y_nodes[i, ic + 1, jp, jt]
            slope_k = slope_table[i, ic, jp, jt]
            for n in range(n_species):
                y = one_g * y_low[n] + g * y_high[n]
                slope[n] += wcw * slope_k[n]
                mixing[n] += wcd * y
                manifold[n] += wcw * y
                per_p[n] += waw * y
                per_t[n] += wbw * y
    # on the manifold: d/ds = slope dc/ds + (mixing at fixed c), with dC/ds = rate/u for
    # the unnormalised C = Y_H2O = c <Y_eq>; at fixed C a change of <Y_eq> moves c
    dc_ds = (rate / u - c * d_eq) / mean_eq
    for n in range(n_species):
        rate_out[n] = u * (slope[n] * dc_ds + mixing[n])
        per_p[n] -= slope[n] * c * eq_p / mean_eq
        per_t[n] -= slope[n] * c * eq_t / mean_eq
    return rate_out, per_p, per_t, manifold


@numba.njit(cache=True)
def node_weights_at(x, x_nodes, weights):
    """Mixture-fraction node weights w_i(x) [-] and their slope dw_i/dx [1/m] at x [m].

    Linear in x between the rows of ``weights`` (one per entry of the ascending
    ``x_nodes``, at least two), the last row and zero slope from the last node
    on (:meth:`~._engine_closure.DuctClosure.node_weights` calls it).
    """
    n = x_nodes.size
    if x >= x_nodes[n - 1]:
        return weights[n - 1], np.zeros(weights.shape[1])
    j = min(max(np.searchsorted(x_nodes, x, side="right") - 1, 0), n - 2)
    width = x_nodes[j + 1] - x_nodes[j]
    t = (x - x_nodes[j]) / width
    return (1.0 - t) * weights[j] + t * weights[j + 1], (weights[j + 1] - weights[j]) / width


@numba.njit(cache=True)
def flamelet_source_along(x, x_nodes, weights, log_p, t_air, y_h2o, seed, u, log_p_grid,
                          t_air_grid, progress, h2o_eq, rate_table, slope_table, y_nodes):
    """:func:`flamelet_source` with the node weights of :func:`node_weights_at` at x [m]."""
    w, dw = node_weights_at(x, x_nodes, weights)
    return flamelet_source(w, dw, log_p, t_air, y_h2o, seed, u, log_p_grid, t_air_grid,
                           progress, h2o_eq, rate_table, slope_table, y_nodes)


@numba.njit(cache=True)
def air_temperature_at(h_air, one_minus_z, h_air_grid, t_grid):
    """(T_a [K], dT_a/dh [K kg/J]) from the air enthalpy h_air [J/kg] at fixed Z.

    Linear in h_air between the nodes of the tabulated h_air(T) (``np.interp``
    and zero slope outside it): dT_a/dh = (dT/dh_air)/(1 - Z), ``one_minus_z``
    being 1 - Z [-] (non-zero: the caller has divided by it). The arithmetic of
    :meth:`~._engine_closure.DuctClosure.air_temperature_slope`.
    """
    j = np.searchsorted(h_air_grid, h_air, side="right") - 1
    if j < 0 or j >= h_air_grid.size - 1:
        return np.interp(h_air, h_air_grid, t_grid), 0.0
    slope = (t_grid[j + 1] - t_grid[j]) / (h_air_grid[j + 1] - h_air_grid[j])
    return t_grid[j] + slope * (h_air - h_air_grid[j]), slope / one_minus_z


@numba.njit(cache=True)
def manifold_source_along(x, x_nodes, weights, h_air, one_minus_z, h_air_grid, t_grid, log_p,
                          y_h2o, seed, u, log_p_grid, t_air_grid, progress, h2o_eq, rate_table,
                          slope_table, y_nodes):
    """(rate, P, H) of the manifold source at x [m] downstream and air enthalpy h_air [J/kg].

    :func:`air_temperature_at` then :func:`flamelet_source_along`, with the
    air-temperature derivative turned into the enthalpy one,
    H_k = G_k dT_a/dh [kg/J].
    """
    t_air, dt_dh = air_temperature_at(h_air, one_minus_z, h_air_grid, t_grid)
    rate, per_p, per_t, _ = flamelet_source_along(
        x, x_nodes, weights, log_p, t_air, y_h2o, seed, u, log_p_grid, t_air_grid, progress,
        h2o_eq, rate_table, slope_table, y_nodes)
    return rate, per_p, per_t * dt_dh
