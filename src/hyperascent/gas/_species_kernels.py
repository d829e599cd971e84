"""Compiled NASA-7 species and mixture properties of the Cantera gas (numba).

Cantera's ideal-gas phase evaluates, for each species k, the two NASA-7
polynomials of its ``NasaPoly2`` data (McBride, Zehe & Gordon, NASA
TP-2002-211556, Eqs. 1-2), the low one for T <= T_mid,k and the high one above:

    cp_k/R_u = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4
    h_k/(R_u T) = a1 + a2 T/2 + a3 T^2/3 + a4 T^3/4 + a5 T^4/5 + a6/T

and forms the mixture properties per unit mass from the mass fractions Y_k and
molar masses W_k [kg/kmol] through the mean molar mass W = 1/sum_k (Y_k/W_k):

    cp = R_u W sum_k (Y_k/W_k)(cp_k/R_u) / W,   cv = (cp W - R_u)/W,
    h = R_u T W sum_k (Y_k/W_k)(h_k/(R_u T)) / W,   h_k [J/kg] = R_u T (h_k/(R_u T))/W_k

These kernels are that arithmetic, in Cantera's order of operations (its
``NasaPoly1::updateProperties`` and ``Phase::mean_X``), so that the right-hand
side of the duct ODEs gets Cantera's values without setting a Cantera state:
they agree with Cantera to round-off (``tests/unit/gas/test_species_thermo.py``).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def cantera_accepts(T, p, R):
    """Whether Cantera accepts the state: T > 0 and the density p/(R T) > 0 (NaN fails both).

    R is the gas constant of the mass fractions as given, in any positive multiple of
    J/(kg K) (only its sign and zero matter); Cantera raises on a state that fails, so the
    compiled thermo hands those to it.
    """
    if R == 0.0:
        return False
    return T > 0.0 and p / (R * T) > 0.0


@numba.njit(cache=True)
def species_properties(t_mid, low, high, T):
    """(cp_k/R_u [-], h_k/(R_u T) [-]) of every species at T [K].

    Parameters
    ----------
    t_mid : numpy.ndarray
        Mid temperature of each species' two polynomials [K], (n,).
    low, high : numpy.ndarray
        NASA-7 coefficients a1..a7 below (T <= t_mid) and above t_mid, (n, 7).
    T : float
        Temperature [K], > 0.

    Returns
    -------
    cp_r, h_rt : numpy.ndarray
        cp_k/R_u and h_k/(R_u T), (n,).
    """
    n = t_mid.size
    t2 = T * T
    t3 = t2 * T
    t4 = t3 * T
    inv_t = 1.0 / T
    cp_r = np.empty(n)
    h_rt = np.empty(n)
    for k in range(n):
        a = low[k] if T <= t_mid[k] else high[k]
        ct0 = a[0]
        ct1 = a[1] * T
        ct2 = a[2] * t2
        ct3 = a[3] * t3
        ct4 = a[4] * t4
        cp_r[k] = ct0 + ct1 + ct2 + ct3 + ct4
        h_rt[k] = ct0 + 0.5 * ct1 + 1.0 / 3.0 * ct2 + 0.25 * ct3 + 0.2 * ct4 + a[5] * inv_t
    return cp_r, h_rt


@numba.njit(cache=True)
def _molar_mixture(Y, inv_w):
    """(Y_k/W_k [kmol/kg], W = 1/sum_k Y_k/W_k [kg/kmol]) of mass fractions Y as given."""
    ym = Y * inv_w
    total = 0.0
    for k in range(ym.size):
        total += ym[k]
    return ym, 1.0 / total


@numba.njit(cache=True)
def _mean(mmw, ym, q):
    """W sum_k (Y_k/W_k) q_k: the mole-fraction mean of q (Cantera's ``mean_X``)."""
    total = 0.0
    for k in range(ym.size):
        total += ym[k] * q[k]
    return mmw * total


@numba.njit(cache=True)
def unnormalised_state(t_mid, low, high, inv_w, gas_constant, T, Y):
    """(cp [J/(kg K)], h_k [J/kg], W [kg/kmol]) at T [K] and mass fractions Y as given.

    Cantera's ``set_unnormalized_mass_fractions(Y)``, ``TP = T, p`` then
    ``cp_mass`` and ``partial_molar_enthalpies / W_k`` (module docstring); the
    mean molar mass W = 1/sum_k Y_k/W_k is returned for the caller's check that
    the state is one Cantera accepts (W > 0).

    Parameters
    ----------
    t_mid, low, high : numpy.ndarray
        Species data of :func:`species_properties`.
    inv_w : numpy.ndarray
        1/W_k [kmol/kg].
    gas_constant : float
        R_u [J/(kmol K)].
    T : float
        Temperature [K].
    Y : numpy.ndarray
        Mass fractions [-] (not normalised, not clipped).
    """
    cp_r, h_rt = species_properties(t_mid, low, high, T)
    ym, mmw = _molar_mixture(Y, inv_w)
    cp = gas_constant * _mean(mmw, ym, cp_r) / mmw
    rt = T * gas_constant
    h_k = h_rt * rt * inv_w
    return cp, h_k, mmw


@numba.njit(cache=True)
def normalised_state(t_mid, low, high, inv_w, gas_constant, T, Y):
    """(cp [J/(kg K)], cv [J/(kg K)], h [J/kg]) at T [K] of Y clipped at 0 and normalised.

    Cantera's ``TPY = T, p, Y`` (negative fractions set to zero, then scaled by
    1/sum) followed by ``cp_mass``, ``cv_mass`` and ``enthalpy_mass``.
    """
    clipped = np.maximum(Y, 0.0)
    norm = 0.0
    for k in range(clipped.size):
        norm += clipped[k]
    clipped = clipped * (1.0 / norm)
    cp_r, h_rt = species_properties(t_mid, low, high, T)
    ym, mmw = _molar_mixture(clipped, inv_w)
    cp_mole = gas_constant * _mean(mmw, ym, cp_r)
    h_mole = T * gas_constant * _mean(mmw, ym, h_rt)
    return cp_mole / mmw, (cp_mole - gas_constant) / mmw, h_mole / mmw
