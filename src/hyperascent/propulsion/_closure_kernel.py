"""The engine duct's right-hand side in one compiled call (numba).

:class:`~._closure_system.ClosureSystem` evaluates with :func:`closure_derivatives`
what the Python path of the duct ODEs computes in a dozen calls per
right-hand side: the closure's observation of the state (the wall friction of
:class:`~._engine_closure.WallFriction` from the clipped state's cp and cv), the
thermo (Cantera's NASA-7 sums, :mod:`hyperascent.gas._species_kernels`), the
Eq. (1) manifold source of :meth:`~._engine_closure.DuctClosure.source`, the
duct's area, slope and hydraulic diameter (:class:`~.combustor.DuctArea`), the
injection terms and the balances of :func:`~._quasi1d._balances`. It is the same
arithmetic in the same order, calling the same compiled kernels, so it returns
the values of the Python path (``tests/unit/propulsion/test_closure_system.py``).
The equations are in the docstrings of :mod:`._quasi1d` and :mod:`._engine_closure`.

The constant inputs are packed once per integration into one float array
``data`` (every 1-D array and scalar, found by ``offsets``), one integer array
``flags`` and the closure's two-dimensional weights and four tables, so that a
call unboxes ten arguments instead of some sixty.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from hyperascent.gas._species_kernels import (
    cantera_accepts,
    normalised_state,
    unnormalised_state,
)
from hyperascent.propulsion._engine_closure import _mean_cf
from hyperascent.propulsion._field_weights_kernel import pairwise_sum
from hyperascent.propulsion._flamelet_kernel import (
    air_temperature_at,
    flamelet_source,
    manifold_source_along,
)
from hyperascent.propulsion._quasi1d import _balances
from hyperascent.propulsion.combustor import _height_and_slope

#: Order of the packed 1-D arrays in ``data`` (``offsets[i]`` to ``offsets[i + 1]``).
PARTS = ("reals", "knots", "heights", "dh_knots", "dh_heights", "streams", "stream_fractions",
         "mid_temperature", "low", "high", "inverse_molar_masses", "h_element", "body_x",
         "body_arc", "cowl_xp", "cowl_zp", "side_xp", "side_zp", "x_nodes", "h_air", "t_grid",
         "log_p", "t_air", "progress")
#: Order of the scalars in the ``reals`` part.
REALS = ("window_start", "window_end", "width", "dh_width", "hydraulic_diameter",
         "friction_coefficient", "wall_heat_flux", "s_injector", "s_ignition", "h_fuel", "seed",
         "walls_x0", "walls_width", "x_lip", "wall_temperature", "sutherland_beta",
         "sutherland_s", "gas_constant")
#: Order of the integers in ``flags``.
FLAGS = ("constant_pressure", "walls_on", "dh_from_area", "i_h2o")
_R = {name: i for i, name in enumerate(REALS)}
# positions in ``data`` parts and ``flags`` (compile-time constants of the kernels)
_BODY_ARC = PARTS.index("body_arc")
_BODY_X = PARTS.index("body_x")
_COWL_XP = PARTS.index("cowl_xp")
_COWL_ZP = PARTS.index("cowl_zp")
_DH_HEIGHTS = PARTS.index("dh_heights")
_DH_KNOTS = PARTS.index("dh_knots")
_H_AIR = PARTS.index("h_air")
_H_ELEMENT = PARTS.index("h_element")
_HEIGHTS = PARTS.index("heights")
_HIGH = PARTS.index("high")
_INVERSE_MOLAR_MASSES = PARTS.index("inverse_molar_masses")
_KNOTS = PARTS.index("knots")
_LOG_P = PARTS.index("log_p")
_LOW = PARTS.index("low")
_MID_TEMPERATURE = PARTS.index("mid_temperature")
_PROGRESS = PARTS.index("progress")
_REALS = PARTS.index("reals")
_SIDE_XP = PARTS.index("side_xp")
_SIDE_ZP = PARTS.index("side_zp")
_STREAM_FRACTIONS = PARTS.index("stream_fractions")
_STREAMS = PARTS.index("streams")
_T_AIR = PARTS.index("t_air")
_T_GRID = PARTS.index("t_grid")
_X_NODES = PARTS.index("x_nodes")
_CONSTANT_PRESSURE = FLAGS.index("constant_pressure")
_DH_FROM_AREA = FLAGS.index("dh_from_area")
_I_H2O = FLAGS.index("i_h2o")
_WALLS_ON = FLAGS.index("walls_on")
WINDOW_START, WINDOW_END, WIDTH, DH_WIDTH, HYDRAULIC_DIAMETER = (
    _R["window_start"], _R["window_end"], _R["width"], _R["dh_width"], _R["hydraulic_diameter"])
FRICTION, HEAT_FLUX, S_INJECTOR, S_IGNITION, H_FUEL, SEED = (
    _R["friction_coefficient"], _R["wall_heat_flux"], _R["s_injector"], _R["s_ignition"],
    _R["h_fuel"], _R["seed"])
WALLS_X0, WALLS_WIDTH, X_LIP, WALL_T, BETA, SUTHERLAND, GAS_CONSTANT = (
    _R["walls_x0"], _R["walls_width"], _R["x_lip"], _R["wall_temperature"],
    _R["sutherland_beta"], _R["sutherland_s"], _R["gas_constant"])


@numba.njit(cache=True)
def _part(data, offsets, i):
    """Packed array i of ``data`` (a contiguous view)."""
    return data[offsets[i]:offsets[i + 1]]


@numba.njit(cache=True)
def _clipped(data, offsets, T, p, Y):
    """(cp, cv [J/(kg K)], h [J/kg], accepted) of Cantera's ``TPY = T, p, max(Y, 0)``."""
    inv_w = _part(data, offsets, _INVERSE_MOLAR_MASSES)
    clipped = np.maximum(Y, 0.0)
    total = pairwise_sum(clipped)
    R = np.dot(clipped, inv_w) / total if total > 0.0 else math.nan
    if not cantera_accepts(T, p, R):
        return 0.0, 0.0, 0.0, False
    n = inv_w.size
    cp, cv, h = normalised_state(
        _part(data, offsets, _MID_TEMPERATURE),
        _part(data, offsets, _LOW).reshape((n, 7)),
        _part(data, offsets, _HIGH).reshape((n, 7)),
        inv_w, data[offsets[0] + GAS_CONSTANT], T, clipped)
    return cp, cv, h, True


@numba.njit(cache=True)
def closure_derivatives(s, y, data, offsets, flags, weights, h2o_eq, rate_table, slope_table,
                        y_nodes):
    """dy/ds and M^2 of the engine duct at (s, y): the Python path's values in one call.

    Parameters
    ----------
    s : float
        Position [m].
    y : numpy.ndarray
        State [u, p, T, mdot_1 .. mdot_n (, A)] [SI].
    data, offsets, flags : numpy.ndarray
        Packed inputs (module docstring; built by :class:`~._closure_system.ClosureSystem`).
    weights : numpy.ndarray
        Mixture-fraction node weights w_i at the ``x_nodes`` (n_x, n_z) [-].
    h2o_eq, rate_table, slope_table, y_nodes : numpy.ndarray
        The closure's table arrays (:func:`~._flamelet_kernel.flamelet_source`).

    Returns
    -------
    out : numpy.ndarray
        dy/ds [SI per metre].
    mach2 : float
        M^2 (M_e^2 with the manifold source) [-].
    ok : bool
        False if Cantera would have rejected a state (the caller then takes
        the Python path, which raises Cantera's error).
    manifold : bool
        Whether the source was a manifold source.
    looked_up : bool
        Whether the table was looked up (counted by the closure).
    cf : float
        The Fanning friction coefficient used [-].
    """
    reals = _part(data, offsets, _REALS)
    inv_w = _part(data, offsets, _INVERSE_MOLAR_MASSES)
    n = inv_w.size
    constant_pressure = flags[_CONSTANT_PRESSURE] != 0
    u, p, T = y[0], y[1], y[2]
    mdot_k = y[3:3 + n]
    nothing = np.zeros(0)
    # the closure's observe: the wall friction from the clipped state's cp and cv
    cf = reals[FRICTION]
    h_clipped = 0.0
    have_clipped = False
    if flags[_WALLS_ON] != 0:
        cp_c, cv_c, h_clipped, ok = _clipped(data, offsets, T, p, mdot_k / pairwise_sum(mdot_k))
        if not ok:
            return nothing, 0.0, False, False, False, cf
        have_clipped = True
        cf = _mean_cf(reals[WALLS_X0] - s, u, p, T, cp_c, cv_c, reals[WALLS_WIDTH],
                      reals[X_LIP], reals[WALL_T], reals[BETA], reals[SUTHERLAND],
                      _part(data, offsets, _BODY_X), _part(data, offsets, _BODY_ARC),
                      _part(data, offsets, _COWL_XP), _part(data, offsets, _COWL_ZP),
                      _part(data, offsets, _SIDE_XP), _part(data, offsets, _SIDE_ZP))
    mdot = pairwise_sum(mdot_k)
    Y = mdot_k / mdot
    # the thermo (CanteraThermo.evaluate)
    gas_constant = reals[GAS_CONSTANT]
    R = gas_constant * np.dot(Y, inv_w)
    if not cantera_accepts(T, p, R):
        return nothing, 0.0, False, False, False, cf
    cp, h_k, _ = unnormalised_state(
        _part(data, offsets, _MID_TEMPERATURE),
        _part(data, offsets, _LOW).reshape((n, 7)),
        _part(data, offsets, _HIGH).reshape((n, 7)), inv_w, gas_constant, T, Y)
    # the source (DuctClosure.source)
    manifold = False
    looked_up = False
    rate = np.zeros(n)
    P = nothing
    H = nothing
    x = s - reals[S_INJECTOR]
    if not (x < 0.0 or s < reals[S_IGNITION]):
        Z = np.dot(Y, _part(data, offsets, _H_ELEMENT))
        if Z > 0.0:
            if not have_clipped:
                _, _, h_clipped, ok = _clipped(data, offsets, T, p, Y)
                if not ok:
                    return nothing, 0.0, False, False, False, cf
            h_air = (h_clipped - Z * reals[H_FUEL]) / (1.0 - Z)
            looked_up = True
            manifold = True
            x_nodes = _part(data, offsets, _X_NODES)
            h_air_grid = _part(data, offsets, _H_AIR)
            t_grid = _part(data, offsets, _T_GRID)
            log_p_grid = _part(data, offsets, _LOG_P)
            t_air_grid = _part(data, offsets, _T_AIR)
            progress = _part(data, offsets, _PROGRESS)
            y_h2o = Y[flags[_I_H2O]]
            if x_nodes.size >= 2:
                rate, P, H = manifold_source_along(
                    x, x_nodes, weights, h_air, 1.0 - Z, h_air_grid, t_grid, math.log(p),
                    y_h2o, reals[SEED], u, log_p_grid, t_air_grid, progress, h2o_eq,
                    rate_table, slope_table, y_nodes)
            else:
                t_a, dt_dh = air_temperature_at(h_air, 1.0 - Z, h_air_grid, t_grid)
                rate, P, per_t, _ = flamelet_source(
                    weights[weights.shape[0] - 1], np.zeros(weights.shape[1]), math.log(p), t_a,
                    y_h2o, reals[SEED], u, log_p_grid, t_air_grid, progress, h2o_eq,
                    rate_table, slope_table, y_nodes)
                H = per_t * dt_dh
    # the geometry at s clipped into the window (Quasi1DSystem.set_window)
    lo, hi = reals[WINDOW_START], reals[WINDOW_END]
    sw = lo if lo > s else s
    sw = hi if hi < sw else sw
    if constant_pressure:
        A, dA = y[3 + n], 0.0
    else:
        h, slope = _height_and_slope(sw, _part(data, offsets, _KNOTS),
                                     _part(data, offsets, _HEIGHTS))
        A, dA = reals[WIDTH] * h, reals[WIDTH] * slope
        if sw != s:
            A += dA * (s - sw)
    if flags[_DH_FROM_AREA] != 0:
        h = np.interp(sw, _part(data, offsets, _DH_KNOTS),
                      _part(data, offsets, _DH_HEIGHTS))
        D_h = 2.0 * reals[DH_WIDTH] * h / (reals[DH_WIDTH] + h)
    else:
        D_h = reals[HYDRAULIC_DIAMETER]
    # the injection (combustor._injection_function): the streams holding sw
    streams = _part(data, offsets, _STREAMS)
    fractions = _part(data, offsets, _STREAM_FRACTIONS)
    m_add, m_add_h0, m_add_u = 0.0, 0.0, 0.0
    m_add_Y = np.zeros(n)
    for j in range(streams.size // 5):
        if streams[5 * j] <= sw < streams[5 * j + 1]:
            m_add = m_add + streams[5 * j + 2]
            m_add_Y = m_add_Y + fractions[n * j:n * (j + 1)]
            m_add_h0 = m_add_h0 + streams[5 * j + 3]
            m_add_u = m_add_u + streams[5 * j + 4]
    out, mach2 = _balances(y, u, p, T, mdot, Y, cp, h_k, R, rate, manifold, P, H, A, dA, D_h,
                           cf, reals[HEAT_FLUX], m_add, m_add_Y, m_add_h0, m_add_u, inv_w,
                           constant_pressure)
    return out, mach2, True, manifold, looked_up, cf


@numba.njit(cache=True)
def frozen_mach(y, data, offsets, t_low, t_high):
    """(M = u/sqrt(gamma R T) [-], accepted) of state y: :meth:`Quasi1DSystem.mach`'s arithmetic.

    T clipped to [t_low, t_high] [K], gamma = cp/(cp - R) of the mass fractions
    mdot_k/sum mdot_k as they are (Cantera's ``set_unnormalized_mass_fractions``).
    """
    reals = _part(data, offsets, _REALS)
    inv_w = _part(data, offsets, _INVERSE_MOLAR_MASSES)
    n = inv_w.size
    u, p = y[0], y[1]
    T = y[2]
    T = t_low if t_low > T else T
    T = t_high if t_high < T else T
    mdot_k = y[3:3 + n]
    Y = mdot_k / pairwise_sum(mdot_k)
    gas_constant = reals[GAS_CONSTANT]
    R = gas_constant * np.dot(Y, inv_w)
    if not cantera_accepts(T, p, R):
        return 0.0, False
    cp, _, _ = unnormalised_state(
        _part(data, offsets, _MID_TEMPERATURE),
        _part(data, offsets, _LOW).reshape((n, 7)),
        _part(data, offsets, _HIGH).reshape((n, 7)), inv_w, gas_constant, T, Y)
    return u / np.sqrt(cp / (cp - R) * R * T), True
