"""NASA-7 data of a Cantera gas, for compiled evaluation of its species properties.

:class:`SpeciesThermo` reads the two NASA-7 polynomials of every species of a
Cantera ``Solution`` (the project gas of :mod:`hyperascent.gas.mechanism`:
NASA TM-4513 data) and evaluates, with the kernels of
:mod:`hyperascent.gas._species_kernels`, the properties the duct ODEs ask of
Cantera: cp, cv, h and the species enthalpies h_k, to round-off of Cantera's
own values, without setting a Cantera state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from hyperascent.errors import InputError
from hyperascent.gas import _species_kernels as kernels

__all__ = ["Nasa7", "SpeciesThermo", "nasa7_species"]


class Nasa7(NamedTuple):
    """One species' NASA-7 data as Cantera holds it (``NasaPoly2.coeffs`` and its range)."""

    mid_temperature: float  #: T_mid [K]: the low polynomial applies for T <= T_mid
    high: np.ndarray  #: a1..a7 above T_mid
    low: np.ndarray  #: a1..a7 below T_mid
    fitted_range: tuple  #: (T_min, T_max) of the fits [K]
    reference_pressure: float  #: [Pa]


def nasa7_species(gas, field: str, value) -> list[Nasa7]:
    """Return each species' NASA-7 data of a ``cantera.Solution``, in its species order.

    Raises
    ------
    InputError
        Naming ``field`` and ``value`` if a species' thermo is not NASA-7 (NasaPoly2).
    """
    data = []
    for species in gas.species():
        thermo = species.thermo
        if type(thermo).__name__ != "NasaPoly2":
            raise InputError(field, value, f"species with NASA-7 thermo data (species "
                             f"{species.name} uses {type(thermo).__name__})")
        coeffs = np.asarray(thermo.coeffs, dtype=float)  # T_mid, high a1..7, low a1..7
        data.append(Nasa7(float(coeffs[0]), coeffs[1:8], coeffs[8:15],
                          (thermo.min_temp, thermo.max_temp),
                          float(thermo.reference_pressure)))
    return data


@dataclass(frozen=True, eq=False)
class SpeciesThermo:
    """NASA-7 coefficients, molar masses and gas constant of a Cantera gas.

    Attributes
    ----------
    mid_temperature : numpy.ndarray
        T_mid,k [K]: the low polynomial applies for T <= T_mid,k, (n,).
    low, high : numpy.ndarray
        Coefficients a1..a7 of the low and high polynomials, (n, 7).
    inverse_molar_masses : numpy.ndarray
        1/W_k [kmol/kg], (n,).
    gas_constant : float
        R_u [J/(kmol K)] (Cantera's).
    """

    mid_temperature: np.ndarray
    low: np.ndarray
    high: np.ndarray
    inverse_molar_masses: np.ndarray
    gas_constant: float

    @classmethod
    def from_solution(cls, gas) -> SpeciesThermo:
        """Read the data of a ``cantera.Solution`` whose species carry NASA-7 (NasaPoly2) thermo."""
        import cantera

        data = nasa7_species(gas, "gas", gas.name)
        return cls(
            mid_temperature=np.ascontiguousarray([d.mid_temperature for d in data], dtype=float),
            low=np.ascontiguousarray([d.low for d in data], dtype=float),
            high=np.ascontiguousarray([d.high for d in data], dtype=float),
            inverse_molar_masses=1.0 / np.asarray(gas.molecular_weights, dtype=float),
            gas_constant=float(cantera.gas_constant),
        )

    def unnormalised(self, T: float, Y: np.ndarray) -> tuple[float, np.ndarray]:
        """(cp [J/(kg K)], h_k [J/kg]) at T [K] of the mass fractions Y as given [-].

        cp = R_u sum_k (Y_k/W_k)(cp_k/R_u), h_k = R_u T (h_k/(R_u T))/W_k:
        Cantera's ``cp_mass`` and ``partial_molar_enthalpies``/W_k after
        ``set_unnormalized_mass_fractions(Y)`` and ``TP``.
        """
        cp, h_k, _ = kernels.unnormalised_state(
            self.mid_temperature, self.low, self.high, self.inverse_molar_masses,
            self.gas_constant, float(T), np.ascontiguousarray(Y, dtype=float))
        return cp, h_k

    def normalised(self, T: float, Y: np.ndarray) -> tuple[float, float, float]:
        """(cp, cv [J/(kg K)], h [J/kg]) at T [K] of max(Y, 0) normalised to sum 1.

        cv = cp - R_u/W, h = sum_k Y_k h_k: Cantera's ``cp_mass``, ``cv_mass`` and
        ``enthalpy_mass`` after ``TPY = T, p, Y``.
        """
        return kernels.normalised_state(
            self.mid_temperature, self.low, self.high, self.inverse_molar_masses,
            self.gas_constant, float(T), np.ascontiguousarray(Y, dtype=float))
