"""Thermally perfect gas mixtures of frozen composition (NASA-7 polynomials).

Each species of the project's gas (the species of a Cantera mechanism with the
NASA TM-4513 thermo data, see :mod:`hyperascent.gas.mechanism`) carries two
NASA-7 polynomials (McBride, Zehe & Gordon, NASA TP-2002-211556, Eqs. 1-3):

    cp/R_k   = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4
    h/(R_k T) = a1 + a2 T/2 + a3 T^2/3 + a4 T^3/4 + a5 T^4/5 + a6/T
    s°/R_k   = a1 ln T + a2 T + a3 T^2/2 + a4 T^3/3 + a5 T^4/4 + a7

with R_k = R_u/W_k. The polynomials are linear in their coefficients, so a
mixture of mass fractions Y_k has its own per-unit-mass polynomial with
coefficients c = R_u sum_k Y_k a_k/W_k (in J/(kg K); c6 in J/kg), one set per
temperature interval. The entropy constant also absorbs the ideal entropy of
mixing, -R_u sum_k (Y_k/W_k) ln X_k, so that ``s0`` is the entropy of the
mixture at the reference pressure of the data (101325 Pa for NASA TM-4513).

Properties broadcast over temperature arrays and return float64 arrays (0-d for
a scalar). Temperatures are accepted in [50, 6000] K. The fits cover a narrower range
(``fitted_range``, 200-6000 K for every species of NASA TM-4513); outside it
the polynomials are extrapolated, as Cantera does.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from hyperascent.constants import (
    AIR_MOLE_FRACTIONS,
    DEFAULT_MECHANISM,
    DEFAULT_THERMO_DATA,
    GAS_CONSTANT_MOLAR,
)
from hyperascent.errors import InputError, require_in_range
from hyperascent.gas import _tp_kernels as kernels
from hyperascent.gas.mechanism import solution as mechanism_solution
from hyperascent.gas.species_thermo import nasa7_species

__all__ = ["TEMPERATURE_RANGE", "ThermallyPerfectGas", "air"]

#: Temperatures [K] accepted by every thermally perfect routine.
TEMPERATURE_RANGE = (50.0, 6000.0)


@functools.cache
def _mechanism_data(mechanism: str, thermo_data: str | None = DEFAULT_THERMO_DATA):
    """Species names, molar masses [kg/mol] and NASA-7 data of the project's gas.

    The species are those of the Cantera ``mechanism``, with the thermodynamic
    data of ``thermo_data`` (see :mod:`hyperascent.gas.mechanism`; ``None``
    keeps the mechanism's own).

    Returns
    -------
    tuple
        (names, molar_masses, breakpoints, coefficients, fitted ranges,
        reference pressure), where coefficients[k, i] are the seven NASA-7
        coefficients of species k in mixture interval i (intervals split at the
        union of all species' mid temperatures).
    """
    gas = mechanism_solution(mechanism, thermo_data)
    molar_masses = np.asarray(gas.molecular_weights, dtype=float) * 1e-3
    data = nasa7_species(gas, "mechanism", mechanism)
    mids, lows, highs = ([d.mid_temperature for d in data], [d.low for d in data],
                         [d.high for d in data])
    ranges = [d.fitted_range for d in data]
    pressures = {d.reference_pressure for d in data}
    if len(pressures) != 1:
        raise InputError("mechanism", mechanism, "one reference pressure for all species")
    breakpoints = np.unique(np.asarray(mids))
    edges = np.concatenate(([0.0], breakpoints, [np.inf]))
    # Representative temperature of each mixture interval (any interior point).
    probes = [0.5 * (lo + hi) if np.isfinite(hi) else lo + 1.0 for lo, hi in pairwise(edges)]
    coefficients = np.empty((len(data), len(probes), 7))
    for k in range(len(data)):
        for i, t in enumerate(probes):
            coefficients[k, i] = lows[k] if t <= mids[k] else highs[k]
    names = tuple(gas.species_names)
    return names, molar_masses, breakpoints, coefficients, np.asarray(ranges), pressures.pop()


def _frozen(array) -> np.ndarray:
    out = np.ascontiguousarray(array, dtype=float).copy()
    out.setflags(write=False)
    return out


def _composition_vector(name: str, fractions, names: tuple[str, ...]) -> np.ndarray:
    """Mass or mole fractions as a vector over ``names`` (dict or array), normalised."""
    if isinstance(fractions, Mapping):
        vector = np.zeros(len(names))
        for species, value in fractions.items():
            if species not in names:
                raise InputError(f"{name}[{species!r}]", species, f"a species of {names}")
            vector[names.index(species)] = require_in_range(f"{name}[{species!r}]", value, 0.0)
    else:
        vector = require_in_range(name, fractions, 0.0)
        if vector.shape != (len(names),):
            raise InputError(f"{name}.shape", vector.shape, f"({len(names)},) for species {names}")
    total = float(vector.sum())
    require_in_range(f"sum of {name}", total, 1.0 - 1e-6, 1.0 + 1e-6)
    return vector / total


@dataclass(frozen=True, eq=False)
class ThermallyPerfectGas:
    """A frozen-composition mixture of thermally perfect gases.

    Build it with :meth:`from_mass_fractions`, :meth:`from_mole_fractions`,
    :func:`air` or :meth:`calorically_perfect`.

    Attributes
    ----------
    species : tuple of str
        Species names, in the mechanism's order.
    mass_fractions : numpy.ndarray
        Y_k [-], summing to 1.
    gas_constant : float
        R = R_u sum_k Y_k/W_k [J/(kg K)].
    coefficients : numpy.ndarray
        Mixture NASA-7 coefficients per unit mass, shape (n_intervals, 7): c0..c4
        [J/(kg K^(j+1))], c5 [J/kg], c6 [J/(kg K)] (entropy of mixing included).
        For the usual common mid temperature, n_intervals = 2 (low, high).
    breakpoints : numpy.ndarray
        Interval boundaries [K], shape (n_intervals - 1,) (the mid temperature,
        1000 K for ``h2o2.yaml``); T <= breakpoints[i] uses interval i.
    reference_pressure : float
        Pressure p° of ``s0`` [Pa].
    fitted_range : tuple of float
        Temperatures [K] inside the fitted range of every species present.
    mechanism : str or None
        The Cantera mechanism the species came from (None for a calorically perfect gas).
    thermo_data : str or None
        The Cantera species file the thermodynamic data came from (None: the mechanism's own).
    """

    species: tuple[str, ...]
    mass_fractions: np.ndarray
    gas_constant: float
    coefficients: np.ndarray
    breakpoints: np.ndarray
    reference_pressure: float
    fitted_range: tuple[float, float]
    mechanism: str | None = None
    thermo_data: str | None = DEFAULT_THERMO_DATA

    # ------------------------------------------------------------------ constructors

    @classmethod
    def from_mass_fractions(
        cls,
        mass_fractions,
        mechanism: str = DEFAULT_MECHANISM,
        thermo_data: str | None = DEFAULT_THERMO_DATA,
    ):
        """Mixture of the given mass fractions.

        Parameters
        ----------
        mass_fractions : dict of str to float, or array_like
            Y_k [-] by species name, or a vector in the mechanism's species order;
            must sum to 1 within 1e-6 (then normalised).
        mechanism : str, optional
            Cantera mechanism supplying the species.
        thermo_data : str or None, optional
            Cantera species file supplying the NASA-7 data (NASA TM-4513 by
            default; ``None``: the mechanism's own).

        Returns
        -------
        ThermallyPerfectGas
            The mixture, with coefficients c = R_u sum_k Y_k a_k / W_k.
        """
        names, W, breakpoints, a, ranges, p_ref = _mechanism_data(mechanism, thermo_data)
        Y = _composition_vector("mass_fractions", mass_fractions, names)
        n_moles = Y / W  # [mol/kg]
        coefficients = GAS_CONSTANT_MOLAR * np.einsum("k,kij->ij", n_moles, a)
        present = Y > 0.0
        X = n_moles[present] / n_moles.sum()
        coefficients[:, 6] -= GAS_CONSTANT_MOLAR * float(np.sum(n_moles[present] * np.log(X)))
        fitted = (float(ranges[present, 0].max()), float(ranges[present, 1].min()))
        return cls(
            species=names,
            mass_fractions=_frozen(Y),
            gas_constant=float(GAS_CONSTANT_MOLAR * n_moles.sum()),
            coefficients=_frozen(coefficients),
            breakpoints=_frozen(breakpoints),
            reference_pressure=float(p_ref),
            fitted_range=fitted,
            mechanism=mechanism,
            thermo_data=thermo_data,
        )

    @classmethod
    def from_mole_fractions(
        cls,
        mole_fractions,
        mechanism: str = DEFAULT_MECHANISM,
        thermo_data: str | None = DEFAULT_THERMO_DATA,
    ):
        """Mixture of the given mole fractions, Y_k = X_k W_k / sum_j X_j W_j.

        Parameters
        ----------
        mole_fractions : dict of str to float, or array_like
            X_k [-] by species name, or a vector in the mechanism's species order;
            must sum to 1 within 1e-6.
        mechanism : str, optional
            Cantera mechanism supplying the species.
        thermo_data : str or None, optional
            Cantera species file supplying the NASA-7 data (``None``: the mechanism's own).

        Returns
        -------
        ThermallyPerfectGas
            The mixture.
        """
        names, W, *_ = _mechanism_data(mechanism, thermo_data)
        X = _composition_vector("mole_fractions", mole_fractions, names)
        return cls.from_mass_fractions(X * W / np.dot(X, W), mechanism, thermo_data)

    @classmethod
    def air(cls, mechanism: str = DEFAULT_MECHANISM):
        """Dry air of ``constants.AIR_MOLE_FRACTIONS`` (N2, O2, Ar).

        Parameters
        ----------
        mechanism : str, optional
            Cantera mechanism supplying the NASA-7 data.

        Returns
        -------
        ThermallyPerfectGas
            The mixture (R = 287.06 J/(kg K) with ``h2o2.yaml``).
        """
        return cls.from_mole_fractions(AIR_MOLE_FRACTIONS, mechanism)

    @classmethod
    def calorically_perfect(
        cls, gamma: float = 1.4, gas_constant: float = 287.05, reference_pressure: float = 1e5
    ):
        """Gas of constant cp = gamma R/(gamma - 1) written as a NASA-7 polynomial.

        Only c0 = cp is nonzero (same in both intervals), so h = cp T and
        s° = cp ln T: every thermally perfect routine then reduces to the
        calorically perfect relations, which is how they are checked.

        Parameters
        ----------
        gamma : float, optional
            Ratio of specific heats [-], in (1, 5/3].
        gas_constant : float, optional
            R [J/(kg K)], in (0, 1e5].
        reference_pressure : float, optional
            p° of ``s0`` [Pa].

        Returns
        -------
        ThermallyPerfectGas
            A one-"species" gas named ``"calorically_perfect"``.
        """
        g = float(require_in_range("gamma", gamma, 1.0, 5.0 / 3.0, low_inclusive=False))
        R = float(require_in_range("gas_constant", gas_constant, 0.0, 1e5, low_inclusive=False,
                                   unit="J/(kg K)"))
        p_ref = float(require_in_range("reference_pressure", reference_pressure, 0.0,
                                       low_inclusive=False, unit="Pa"))
        coefficients = np.zeros((2, 7))
        coefficients[:, 0] = g * R / (g - 1.0)
        return cls(
            species=("calorically_perfect",),
            mass_fractions=_frozen([1.0]),
            gas_constant=R,
            coefficients=_frozen(coefficients),
            breakpoints=_frozen([1000.0]),
            reference_pressure=p_ref,
            fitted_range=TEMPERATURE_RANGE,
            mechanism=None,
            thermo_data=None,
        )

    # ------------------------------------------------------------------ properties

    @property
    def mole_fractions(self) -> np.ndarray:
        """Mole fractions X_k [-] (species order of :attr:`species`)."""
        if self.mechanism is None:
            return self.mass_fractions.copy()
        W = _mechanism_data(self.mechanism, self.thermo_data)[1]
        n = self.mass_fractions / W
        return n / n.sum()

    @property
    def molar_mass(self) -> float:
        """Mean molar mass R_u/R [kg/mol]."""
        return GAS_CONSTANT_MOLAR / self.gas_constant

    def _evaluate(self, temperature, which: int):
        T = require_in_range("temperature", temperature, *TEMPERATURE_RANGE, unit="K")
        out = kernels.properties(self.coefficients, self.breakpoints, self.gas_constant,
                                 np.array(T, dtype=float).ravel(), which)
        return out.reshape(T.shape)

    def cp(self, temperature):
        """Specific heat at constant pressure cp(T) [J/(kg K)] (NASA TP-2002-211556 Eq. 1)."""
        return self._evaluate(temperature, 0)

    def cv(self, temperature):
        """Specific heat at constant volume cv = cp - R [J/(kg K)]."""
        return self._evaluate(temperature, 1)

    def h(self, temperature):
        """Enthalpy h(T), formation included (NASA-7 convention) [J/kg] (Eq. 2)."""
        return self._evaluate(temperature, 2)

    def s0(self, temperature):
        """Entropy at the reference pressure, mixing included, s°(T) [J/(kg K)] (Eq. 3)."""
        return self._evaluate(temperature, 3)

    def s(self, temperature, pressure):
        """Entropy s(T, p) = s°(T) - R ln(p/p°) [J/(kg K)] (temperature [K], pressure [Pa])."""
        p = require_in_range("pressure", pressure, 0.0, low_inclusive=False, unit="Pa")
        return self.s0(temperature) - self.gas_constant * np.log(p / self.reference_pressure)

    def gamma(self, temperature):
        """Ratio of specific heats cp/cv at temperature [K] [-]."""
        return self._evaluate(temperature, 4)

    def speed_of_sound(self, temperature):
        """Frozen speed of sound sqrt(gamma R T) at temperature [K] [m/s]."""
        return self._evaluate(temperature, 5)

    def temperature_from_enthalpy(self, enthalpy):
        """Temperature [K] of enthalpy [J/kg] (bracketed Newton on h(T), cp = dh/dT > 0).

        Raises
        ------
        InputError
            If the temperature would lie outside [50, 6000] K.
        """
        h_low, h_high = (float(v) for v in self.h(np.asarray(TEMPERATURE_RANGE)))
        h = require_in_range("enthalpy", enthalpy, h_low, h_high, unit="J/kg")
        out = kernels.temperature_from_enthalpy(
            self.coefficients, self.breakpoints, np.array(h, dtype=float).ravel(),
            *TEMPERATURE_RANGE,
        )
        return out.reshape(h.shape)


def air(mechanism: str = DEFAULT_MECHANISM) -> ThermallyPerfectGas:
    """Dry air (``constants.AIR_MOLE_FRACTIONS``); same as :meth:`ThermallyPerfectGas.air`.

    Parameters
    ----------
    mechanism : str, optional
        Cantera mechanism supplying the NASA-7 data.

    Returns
    -------
    ThermallyPerfectGas
        The mixture.
    """
    return ThermallyPerfectGas.air(mechanism)
