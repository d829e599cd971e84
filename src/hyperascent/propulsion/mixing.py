"""Jet-in-crossflow mixing of wall-injected hydrogen: mixture fraction over each cross-section.

The reduced-order model of PHYSICS.md §"Isolator and combustor" (Mixing):
each sonic H2 jet of a row on one wall is a jet in crossflow whose centreline
rises and whose centreline concentration decays by published scaling laws; the
cross-section of each plume is a Gaussian whose width conserves the injected
fuel; image jets make the two walls impermeable and the N jets across the
width are superposed. The result is the mean mixture fraction field Z(y, z)
at a station x and the cross-section statistics a presumed-PDF flamelet
closure needs (mean, spatial variance, mixing efficiency).

Coordinates
-----------
x [m] downstream of the injector row, y [m] from the injector wall (y = 0)
to the opposite wall (y = H), z [m] spanwise, -W/2 <= z <= W/2, the side
walls at z = +-W/2. The N = round(ports_per_metre W) ports sit at
z_k = -W/2 + (k + 1/2) W/N, k = 0 .. N-1.

Jet and crossflow
-----------------
Momentum-flux ratio and effective velocity ratio (Hasselbrink & Mungal 2001,
J. Fluid Mech. 443, Part 1, "Scaling laws for strong transverse jets")::

    J = rho_j u_j^2 / (rho_inf u_inf^2),    r = sqrt(J)                   (1)

The jet state is the **exit** state of the port (Mach ``exit_mach``, sonic by
default; static temperature from the fuel stagnation temperature by the
energy equation of thermally perfect H2, u_j = M a(T_j), rho_j from the jet
mass flow: rho_j = mdot_j / (u_j pi d^2 / 4)), not the fully expanded state
of the underexpanded jet. That is the convention of the scaling as used by
Torrez et al. (2011) in the public code of Ihme's group at Stanford
(StanScram, ``physics/jicf.py``: J from the injector exit density and
velocity); an underexpanded jet's extra expansion is then part of the fit.

Trajectory and centreline decay (far-field laws, used for all x)
----------------------------------------------------------------
::

    y_c(x) = 1.6 d r^(2/3) (x/d)^(1/3)  [= 1.6 r d (x/(r d))^(1/3)]        (2)
    xi_c(x) = 0.85 [(rho_j/rho_inf)(u_inf/u_j)(d/x)^2]^(1/3),  xi_c <= 1   (3)

(2) is the far-field trajectory of Hasselbrink & Mungal (2001) (the two forms
are the same function), the form Torrez et al. (2011) use; (3) is the
centreline jet-fluid mole fraction of Torrez et al. (2011), which is
algebraically the far-field centreline law of Hasselbrink & Mungal (2001),
0.85 r^-1 (rho_j/rho_inf)^(1/2) (x/(r d))^(-2/3), once r is substituted.
Both were checked as written in the StanScram source; the papers themselves
were not available to this project. The laws were fitted to strong jets
(r >> 1); this module applies them wherever it is asked. y_c is limited to
the duct height H (the plume cannot leave the duct).

The mole fraction becomes a mass fraction with the fuel/air molar-mass ratio
(the H2-air two-stream mixture fraction Z is the local mass fraction of
material from the fuel stream)::

    Z_c = xi_c W_f / (xi_c W_f + (1 - xi_c) W_a)                           (4)

Cross-section profile and fuel conservation
-------------------------------------------
In the plane x = const each plume is a Gaussian about (y_c, z_k) with widths
sigma_y, sigma_z = kappa sigma_y (``aspect_ratio`` kappa, 1 by default: a round
plume). Walls at y = 0 and y = H are mirrors (images at +-y_c + 2 m H), and
the spanwise array is periodic with period s = W/N, so that every side wall
and every plane midway between two ports is a symmetry plane::

    Z(y, z) = A F_y(y) F_z(z)
    F_y(y) = sum_m [g(y - y_c - 2mH; sigma_y) + g(y + y_c - 2mH; sigma_y)]
    F_z(z) = sum_n g(z - z_0 - n s; sigma_z),   g(u; sigma) = exp(-u^2/(2 sigma^2))

With the mass flux taken uniform over the section, rho u ~ G, the injected
fuel fixes the product amplitude x area (the images make the integral over
the duct equal to that over the plane)::

    int int G Z dy dz = N mdot_j   <=>   A sigma_y sigma_z = mdot_j / (2 pi G)   (5)

G is the core-flow mass flux *including the fuel*, G = rho_inf u_inf +
N mdot_j / (W H) (a choice of this module: then the fully mixed section has
Z = mdot_f / (mdot_a + mdot_f), the overall mixture fraction, which sits
exactly at Z_st for phi = 1; with G = rho_inf u_inf alone it would be the
fuel/air ratio f, 3 % above Z_st at phi = 1). Normally A = Z_c and (5) gives
the width. Where the superposed images would push the peak above 1 (near the
injector, the plume still on the wall), A is lowered to make the peak exactly
1 and the width grown to keep (5): Z stays in [0, 1] and the fuel is
conserved at every x.

Statistics (:meth:`JetInCrossflow.cross_section_statistics`)
------------------------------------------------------------
With G uniform, mass- and area-weighted averages coincide::

    Z_mean = int int G Z dA / int int G dA,
    Z_var  = int int G (Z - Z_mean)^2 dA / int int G dA

Mixing efficiency, the definition of Mao, Riggins & McClinton (1990), as
restated by Drozda et al. ("CFD analysis of mixing characteristics of
several fuel injectors at hypervelocity flow conditions", NASA Langley):
the fraction of the least-available reactant that would react if the
mixture reacted completely where it is::

    Z_R = Z if Z <= Z_st else Z_st (1 - Z)/(1 - Z_st)
    eta_m = int G Z_R dA / int G Z dA                          (phi <= 1)
    eta_m = int G Z_R (1 - Z_st)/Z_st dA / int G (1 - Z) dA    (phi > 1)

with Z_st = 0.028522 (PHYSICS.md). eta_m -> 1 when the section is uniform.
At the injector it does not reach 0 in this model: a unit-amplitude Gaussian
already holds lean fluid in its tails, and its efficiency is
Z_st + Z_st/(1 - Z_st) (ln(1/Z_st) - 1 + Z_st) = 0.1044
(:data:`INJECTOR_MIXING_EFFICIENCY`). Inside the near field x < x_1
(:attr:`JetInCrossflow.near_field_length`, where Eq. (3) is capped) the
plume leaving its wall image can dip below that (0.087 for the Micka &
Driscoll case); beyond x_1 eta_m rises monotonically in the cases tested,
with one exception: for that case with ``centreline_basis="mass"`` it falls
from 0.684 at x = 50 mm to 0.659 at 90 mm, where Eq. (2) carries the plume
centreline into the far wall (18 to 23 of 25.4 mm) and its image concentrates
it there. A conserved scalar cannot unmix downstream, so this is a limit of
the unconfined trajectory law applied up to the wall.

The integrals use the midpoint rule on one jet cell (the section is N
identical cells); the profiles extend to smooth periodic functions in y
(period 2H, even) and z (period s), for which the rule converges
spectrally, so the fuel is recovered to rounding once the grid resolves
sigma.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from hyperascent.constants import AIR_MOLAR_MASS_US76
from hyperascent.errors import InputError, require_in_range
from hyperascent.propulsion._mixing_kernel import image_sums, peak_height_profile

__all__ = [
    "HYDROGEN_MOLAR_MASS",
    "INJECTOR_MIXING_EFFICIENCY",
    "STOICHIOMETRIC_MIXTURE_FRACTION",
    "JetExitState",
    "JetInCrossflow",
    "MixingStatistics",
    "jet_exit_state",
]

#: Stoichiometric H2-air mixture fraction Z_st [-] (PHYSICS.md, fuel/air 0.029359).
STOICHIOMETRIC_MIXTURE_FRACTION = 0.028522
#: Molar mass of H2 [kg/mol] (2 x 1.008 g/mol, the value of Cantera's ``h2o2.yaml``).
HYDROGEN_MOLAR_MASS = 2.016e-3
#: Mixing efficiency of a unit-amplitude Gaussian plume, the model's value at x -> 0 [-].
INJECTOR_MIXING_EFFICIENCY = STOICHIOMETRIC_MIXTURE_FRACTION + (
    STOICHIOMETRIC_MIXTURE_FRACTION / (1.0 - STOICHIOMETRIC_MIXTURE_FRACTION)
) * (math.log(1.0 / STOICHIOMETRIC_MIXTURE_FRACTION) - 1.0 + STOICHIOMETRIC_MIXTURE_FRACTION)

_TRAJECTORY_COEFFICIENT = 1.6  # Eq. (2)
_DECAY_COEFFICIENT = 0.85  # Eq. (3)


# ----------------------------------------------------------------------------- jet exit state


@dataclass(frozen=True)
class JetExitState:
    """Static state of the fuel at the port exit.

    Attributes
    ----------
    temperature : float
        Static temperature T_j [K].
    velocity : float
        Velocity u_j = M a(T_j) [m/s].
    gas_constant : float
        Gas constant of H2 [J/(kg K)] (p_j = rho_j R T_j).
    """

    temperature: float
    velocity: float
    gas_constant: float


@lru_cache(maxsize=1)
def _hydrogen():
    from hyperascent.gas.thermo import ThermallyPerfectGas

    return ThermallyPerfectGas.from_mole_fractions({"H2": 1.0})


def jet_exit_state(stagnation_temperature: float, exit_mach: float = 1.0) -> JetExitState:
    """Exit temperature and velocity of an H2 jet from its stagnation temperature.

    Solves h(T0) = h(T_j) + u_j^2/2 with u_j = M a(T_j) for thermally perfect
    H2 (NASA-7 data of :mod:`hyperascent.gas.thermo`).

    Parameters
    ----------
    stagnation_temperature : float
        Fuel stagnation temperature T0 [K], (20, 2000).
    exit_mach : float, optional
        Exit Mach number M [-], [1, 5).

    Returns
    -------
    JetExitState

    Raises
    ------
    InputError
        If an argument is out of range, or the exit temperature falls below the
        fitted range of the H2 data (200 K): too cold a fuel or too high a Mach.
    """
    t0 = float(
        require_in_range(
            "stagnation_temperature",
            stagnation_temperature,
            20.0,
            2000.0,
            low_inclusive=False,
            high_inclusive=False,
            unit="K",
        )
    )
    mach = float(require_in_range("exit_mach", exit_mach, 1.0, 5.0, high_inclusive=False))
    gas = _hydrogen()
    h0 = float(gas.h(t0))

    def residual(t: float) -> float:
        return h0 - float(gas.h(t)) - 0.5 * mach**2 * float(gas.gamma(t)) * gas.gas_constant * t

    t_low = gas.fitted_range[0]
    if residual(t_low) < 0.0:
        raise InputError(
            "exit_mach",
            mach,
            f"an exit temperature inside the fitted range of the H2 data (>= {t_low:g} K) "
            f"for a stagnation temperature of {t0:g} K",
        )
    temperature = brentq(residual, t_low, t0, xtol=1e-10, rtol=1e-14)
    velocity = mach * float(gas.speed_of_sound(temperature))
    return JetExitState(float(temperature), velocity, float(gas.gas_constant))


# ----------------------------------------------------------------------------- image sums


def _periodic_gaussian(u: np.ndarray, sigma: float, period: float) -> np.ndarray:
    """sum_n exp(-(u - n period)^2 / (2 sigma^2)), by direct sum or its Fourier series.

    Compiled (:func:`._mixing_kernel.image_sum`): the direct sum while
    sigma / period < 0.5, else Poisson's summation.
    """
    u = np.asarray(u, dtype=float)
    flat = np.ascontiguousarray(u).reshape(-1)
    return image_sums(flat, float(sigma), float(period)).reshape(u.shape)


# ----------------------------------------------------------------------------- results


@dataclass(frozen=True)
class MixingStatistics:
    """Cross-section statistics of the mixture fraction at one station.

    Attributes
    ----------
    x : float
        Distance downstream of the injectors [m].
    mean : float
        Mass-weighted (= area-weighted, G uniform) mean of Z [-].
    variance : float
        Spatial variance of Z about ``mean`` over the section [-].
    mixing_efficiency : float
        eta_m of Mao, Riggins & McClinton (1990) [-].
    fuel_mass_flux_recovered : float
        int int G Z dA over the whole section [kg/s].
    fuel_mass_flux : float
        Injected fuel mass flow, all jets [kg/s].
    """

    x: float
    mean: float
    variance: float
    mixing_efficiency: float
    fuel_mass_flux_recovered: float
    fuel_mass_flux: float

    @property
    def conservation_error(self) -> float:
        """Relative error of the recovered fuel mass flux [-]."""
        return abs(self.fuel_mass_flux_recovered - self.fuel_mass_flux) / self.fuel_mass_flux

    @property
    def unmixedness(self) -> float:
        """Variance over its largest value for that mean, Z_var / (Z_mean (1 - Z_mean)) [-]."""
        return self.variance / (self.mean * (1.0 - self.mean))


# ----------------------------------------------------------------------------- model


@dataclass(frozen=True)
class JetInCrossflow:
    """A row of transverse fuel jets in a rectangular duct (module docstring, Eqs. 1-5).

    Parameters
    ----------
    diameter : float
        Port diameter d [m].
    n_jets : int
        Number of ports N across the width (>= 1).
    width : float
        Duct width W [m] (side wall to side wall).
    height : float
        Duct height H [m] (injector wall to the opposite wall).
    jet_density : float
        Jet exit density rho_j [kg/m^3].
    jet_velocity : float
        Jet exit velocity u_j [m/s].
    crossflow_density : float
        Core-flow density rho_inf [kg/m^3].
    crossflow_velocity : float
        Core-flow velocity u_inf [m/s].
    aspect_ratio : float, optional
        Plume width ratio kappa = sigma_z / sigma_y [-] (1: round plume).
    fuel_molar_mass : float, optional
        W_f [kg/mol] (H2).
    air_molar_mass : float, optional
        W_a [kg/mol] (US 1976 air).
    centreline_basis : {"mole", "mass"}, optional
        ``"mole"`` (default, PHYSICS.md and Torrez et al. 2011): Eq. (3) is a
        mole fraction, converted by Eq. (4). ``"mass"``: Eq. (3) is taken as
        the mass fraction directly (the alternative kept in StanScram's
        ``jicf.py``), for comparison; for H2 (W_f/W_a = 0.07) it gives a much
        slower-mixing plume.

    Raises
    ------
    InputError
        If a value is not positive and finite, ``n_jets`` is not a positive
        integer, or the ports do not fit the width (N d >= W).
    """

    diameter: float
    n_jets: int
    width: float
    height: float
    jet_density: float
    jet_velocity: float
    crossflow_density: float
    crossflow_velocity: float
    aspect_ratio: float = 1.0
    fuel_molar_mass: float = HYDROGEN_MOLAR_MASS
    air_molar_mass: float = AIR_MOLAR_MASS_US76
    centreline_basis: str = "mole"

    def __post_init__(self):
        if self.centreline_basis not in ("mole", "mass"):
            raise InputError("centreline_basis", self.centreline_basis, '"mole" or "mass"')
        units = {
            "diameter": "m",
            "width": "m",
            "height": "m",
            "jet_density": "kg/m^3",
            "jet_velocity": "m/s",
            "crossflow_density": "kg/m^3",
            "crossflow_velocity": "m/s",
            "aspect_ratio": "",
            "fuel_molar_mass": "kg/mol",
            "air_molar_mass": "kg/mol",
        }
        for name, unit in units.items():
            value = require_in_range(name, getattr(self, name), 0.0, low_inclusive=False, unit=unit)
            if value.ndim:
                raise InputError(name, getattr(self, name), "a scalar")
            object.__setattr__(self, name, float(value))
        n = self.n_jets
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise InputError("n_jets", n, "an integer >= 1")
        object.__setattr__(self, "n_jets", int(n))
        if self.n_jets * self.diameter >= self.width:
            raise InputError(
                "n_jets",
                self.n_jets,
                f"ports that fit the width: n_jets * diameter < width = {self.width:g} m "
                f"(diameter {self.diameter:g} m)",
            )

    # ------------------------------------------------------------------ constructors

    @classmethod
    def from_injector(
        cls,
        injector,
        *,
        width: float,
        height: float,
        crossflow_density: float,
        crossflow_velocity: float,
        fuel_mass_flow: float,
        aspect_ratio: float = 1.0,
    ) -> JetInCrossflow:
        """Build the model from a vehicle file's injector row and the crossflow state.

        N = round(ports_per_metre W); the jet exit state from
        :func:`jet_exit_state` (fuel stagnation temperature, exit Mach); the
        exit density from the fuel flow, rho_j = (mdot_f / N) / (u_j pi d^2/4).

        Parameters
        ----------
        injector : hyperascent.vehicle.config.InjectorConfig
            The injector row (diameter, ports_per_metre, exit_mach,
            fuel_stagnation_temperature).
        width, height : float
            Duct width and height at the injectors [m].
        crossflow_density, crossflow_velocity : float
            Core-flow state at the injectors [kg/m^3], [m/s].
        fuel_mass_flow : float
            Fuel mass flow of the whole row [kg/s].
        aspect_ratio : float, optional
            sigma_z / sigma_y [-].

        Returns
        -------
        JetInCrossflow

        Raises
        ------
        InputError
            If the width holds no port (round(ports_per_metre W) < 1) or a value
            is out of range.
        """
        width = float(require_in_range("width", width, 0.0, low_inclusive=False, unit="m"))
        n_jets = round(injector.ports_per_metre * width)
        if n_jets < 1:
            raise InputError(
                "injector.ports_per_metre",
                injector.ports_per_metre,
                f"at least one port across the width {width:g} m (round(ports_per_metre W) >= 1)",
            )
        fuel = float(
            require_in_range(
                "fuel_mass_flow", fuel_mass_flow, 0.0, low_inclusive=False, unit="kg/s"
            )
        )
        exit_state = jet_exit_state(injector.fuel_stagnation_temperature, injector.exit_mach)
        port_area = 0.25 * math.pi * injector.diameter**2
        jet_density = fuel / n_jets / (exit_state.velocity * port_area)
        return cls(
            diameter=injector.diameter,
            n_jets=n_jets,
            width=width,
            height=height,
            jet_density=jet_density,
            jet_velocity=exit_state.velocity,
            crossflow_density=crossflow_density,
            crossflow_velocity=crossflow_velocity,
            aspect_ratio=aspect_ratio,
        )

    @classmethod
    def from_flowpath(
        cls,
        flowpath,
        injector,
        *,
        crossflow_density: float,
        crossflow_velocity: float,
        fuel_mass_flow: float,
        aspect_ratio: float = 1.0,
    ) -> JetInCrossflow:
        """Build the model for a vehicle: W = flowpath width, H = duct height at the injectors.

        H is held downstream: where the row sits in (or upstream of) a diverging
        duct, the wall images stay at the injector height and the plume's spread
        over the added area is not modelled.

        Parameters
        ----------
        flowpath : hyperascent.vehicle.flowpath.Flowpath
            The engine flowpath (``width``, ``duct_height``, ``injector_x``).
        injector : hyperascent.vehicle.config.InjectorConfig
            The injector row.
        crossflow_density, crossflow_velocity, fuel_mass_flow, aspect_ratio
            As in :meth:`from_injector`.

        Returns
        -------
        JetInCrossflow
        """
        return cls.from_injector(
            injector,
            width=flowpath.width,
            height=float(flowpath.duct_height(flowpath.injector_x)),
            crossflow_density=crossflow_density,
            crossflow_velocity=crossflow_velocity,
            fuel_mass_flow=fuel_mass_flow,
            aspect_ratio=aspect_ratio,
        )

    # ------------------------------------------------------------------ derived quantities

    @property
    def momentum_flux_ratio(self) -> float:
        """J = rho_j u_j^2 / (rho_inf u_inf^2) [-], Eq. (1)."""
        return (self.jet_density * self.jet_velocity**2) / (
            self.crossflow_density * self.crossflow_velocity**2
        )

    @property
    def velocity_ratio(self) -> float:
        """Effective velocity ratio r = sqrt(J) [-], Eq. (1)."""
        return math.sqrt(self.momentum_flux_ratio)

    @property
    def jet_mass_flow(self) -> float:
        """Fuel mass flow of one jet, rho_j u_j pi d^2/4 [kg/s]."""
        return self.jet_density * self.jet_velocity * 0.25 * math.pi * self.diameter**2

    @property
    def fuel_mass_flow(self) -> float:
        """Fuel mass flow of all N jets [kg/s]."""
        return self.n_jets * self.jet_mass_flow

    @property
    def air_mass_flow(self) -> float:
        """Core-flow mass flow rho_inf u_inf W H [kg/s]."""
        return self.crossflow_density * self.crossflow_velocity * self.width * self.height

    @property
    def mass_flux(self) -> float:
        """Uniform mass flux G of the conservation integral, air plus fuel [kg/(m^2 s)]."""
        return (self.air_mass_flow + self.fuel_mass_flow) / (self.width * self.height)

    @property
    def overall_mixture_fraction(self) -> float:
        """Fully mixed Z = mdot_f / (mdot_a + mdot_f) [-]."""
        return self.fuel_mass_flow / (self.air_mass_flow + self.fuel_mass_flow)

    @property
    def equivalence_ratio(self) -> float:
        """Overall phi = (mdot_f/mdot_a) / (Z_st/(1 - Z_st)) [-]."""
        z_st = STOICHIOMETRIC_MIXTURE_FRACTION
        return (self.fuel_mass_flow / self.air_mass_flow) * (1.0 - z_st) / z_st

    @property
    def jet_spacing(self) -> float:
        """Port spacing s = W/N [m]."""
        return self.width / self.n_jets

    @property
    def jet_positions(self) -> np.ndarray:
        """Spanwise port positions z_k = -W/2 + (k + 1/2) s [m]."""
        return -0.5 * self.width + (np.arange(self.n_jets) + 0.5) * self.jet_spacing

    # ------------------------------------------------------------------ centreline

    def _check_x(self, x) -> np.ndarray:
        return require_in_range("x", x, 0.0, unit="m")

    def centreline_height(self, x) -> np.ndarray:
        """Plume centreline height y_c(x), Eq. (2), limited to the duct height [m].

        Parameters
        ----------
        x : array_like
            Distance downstream of the injectors [m], >= 0.

        Returns
        -------
        numpy.ndarray
            min(1.6 d r^(2/3) (x/d)^(1/3), H) [m], the shape of ``x``.
        """
        x = self._check_x(x)
        d = self.diameter
        y_c = _TRAJECTORY_COEFFICIENT * d * self.velocity_ratio ** (2.0 / 3.0) * np.cbrt(x / d)
        return np.minimum(y_c, self.height)

    def centreline_mole_fraction(self, x) -> np.ndarray:
        """Centreline jet-fluid mole fraction xi_c(x), Eq. (3), capped at 1 [-].

        Parameters
        ----------
        x : array_like
            Distance downstream of the injectors [m], >= 0.

        Returns
        -------
        numpy.ndarray
            xi_c, the shape of ``x`` (1 at x = 0).
        """
        x = self._check_x(x)
        group = (self.jet_density / self.crossflow_density) * (
            self.crossflow_velocity / self.jet_velocity
        )
        with np.errstate(divide="ignore"):
            xi = _DECAY_COEFFICIENT * np.cbrt(group) * (self.diameter / x) ** (2.0 / 3.0)
        return np.minimum(xi, 1.0)

    def centreline_mass_fraction(self, x) -> np.ndarray:
        """Centreline mixture fraction Z_c(x) of the correlation, Eqs. (3)-(4) [-].

        Parameters
        ----------
        x : array_like
            Distance downstream of the injectors [m], >= 0.

        Returns
        -------
        numpy.ndarray
            Z_c = xi_c W_f / (xi_c W_f + (1 - xi_c) W_a), the shape of ``x``.
            (The profile's amplitude may be lower where the wall images would
            push the peak above 1; see :meth:`plume`.)
        """
        xi = self.centreline_mole_fraction(x)
        if self.centreline_basis == "mass":
            return xi
        w_f, w_a = self.fuel_molar_mass, self.air_molar_mass
        return xi * w_f / (xi * w_f + (1.0 - xi) * w_a)

    @property
    def near_field_length(self) -> float:
        """Distance x_1 below which Eq. (3) exceeds 1 and is capped [m].

        x_1 = d 0.85^(3/2) [(rho_j/rho_inf)(u_inf/u_j)]^(1/2); the far-field
        laws do not describe the jet there (the model keeps a unit-amplitude
        plume).
        """
        group = (self.jet_density / self.crossflow_density) * (
            self.crossflow_velocity / self.jet_velocity
        )
        return self.diameter * _DECAY_COEFFICIENT**1.5 * math.sqrt(group)

    # ------------------------------------------------------------------ cross-section

    def _profile_y(self, y: np.ndarray, y_c: float, sigma_y: float) -> np.ndarray:
        period = 2.0 * self.height
        return _periodic_gaussian(y - y_c, sigma_y, period) + _periodic_gaussian(
            y + y_c, sigma_y, period
        )

    def _profile_z(self, z: np.ndarray, sigma_z: float) -> np.ndarray:
        z0 = self.jet_positions[0]
        return _periodic_gaussian(z - z0, sigma_z, self.jet_spacing)

    def _peak_y(self, y_c: float, sigma_y: float) -> float:
        """Largest F_y over [0, H] (golden-section search; the profile is unimodal).

        F_y is the heat kernel of [0, H] with insulated walls, which has one
        maximum (compiled, with the argument: :func:`._mixing_kernel.peak_height_profile`).
        """
        return float(peak_height_profile(float(y_c), float(sigma_y), float(self.height)))

    def plume(self, x: float) -> tuple[float, float, float, float]:
        """Profile parameters at one station: amplitude, y_c, sigma_y, sigma_z.

        Parameters
        ----------
        x : float
            Distance downstream of the injectors [m], >= 0.

        Returns
        -------
        tuple of float
            (A [-], y_c [m], sigma_y [m], sigma_z [m]) with
            A sigma_y sigma_z = mdot_j / (2 pi G) (Eq. 5) and the peak of the
            superposed field <= 1.
        """
        x = self._check_x(x)
        if x.ndim:
            raise InputError("x", x, "a scalar")
        y_c = float(self.centreline_height(x))
        z_c = float(self.centreline_mass_fraction(x))
        kappa = self.aspect_ratio
        q = self.jet_mass_flow / (2.0 * math.pi * self.mass_flux)  # A sigma_y sigma_z [m^2]

        peaks = {}  # sigma_y -> peak: the bracket's ends are evaluated again by brentq

        def peak(sigma_y: float) -> float:
            if sigma_y not in peaks:
                amplitude = q / (kappa * sigma_y**2)
                f_z = float(self._profile_z(np.asarray(self.jet_positions[0]), kappa * sigma_y))
                peaks[sigma_y] = amplitude * self._peak_y(y_c, sigma_y) * f_z
            return peaks[sigma_y]

        sigma_y = math.sqrt(q / (kappa * z_c))
        if peak(sigma_y) > 1.0:
            # Widen until the peak is 1; far out the section is uniform at Z_overall < 1.
            hi = sigma_y
            while peak(hi) > 1.0:
                hi *= 2.0
            sigma_y = brentq(lambda s: peak(s) - 1.0, sigma_y, hi, rtol=1e-13, xtol=1e-15)
        amplitude = q / (kappa * sigma_y**2)
        return amplitude, y_c, sigma_y, kappa * sigma_y

    def mixture_fraction(self, x: float, y, z) -> np.ndarray:
        """Mean mixture fraction Z(x, y, z) of all jets and their wall images [-].

        Parameters
        ----------
        x : float
            Distance downstream of the injectors [m], >= 0 (one station).
        y : array_like
            Distance from the injector wall [m], in [0, H].
        z : array_like
            Spanwise position [m], in [-W/2, W/2]; broadcast against ``y``.

        Returns
        -------
        numpy.ndarray
            Z in [0, 1], the broadcast shape of ``y`` and ``z``.

        Raises
        ------
        InputError
            If x < 0, or y or z lie outside the duct.
        """
        y = require_in_range("y", y, 0.0, self.height, unit="m")
        half = 0.5 * self.width
        z = require_in_range("z", z, -half, half, unit="m")
        amplitude, y_c, sigma_y, sigma_z = self.plume(x)
        field = amplitude * self._profile_y(y, y_c, sigma_y) * self._profile_z(z, sigma_z)
        return np.clip(field, 0.0, 1.0)

    def cross_section(self, x: float, ny: int = 101, nz: int = 151):
        """Z on a regular grid (walls included) over the whole section at x.

        Parameters
        ----------
        x : float
            Distance downstream of the injectors [m].
        ny, nz : int, optional
            Grid points from wall to wall in y and z (>= 2).

        Returns
        -------
        y : numpy.ndarray
            (ny,) wall-normal positions [m].
        z : numpy.ndarray
            (nz,) spanwise positions [m].
        Z : numpy.ndarray
            (ny, nz) mixture fraction [-].
        """
        ny, nz = _grid_count("ny", ny, 2), _grid_count("nz", nz, 2)
        y = np.linspace(0.0, self.height, ny)
        z = np.linspace(-0.5 * self.width, 0.5 * self.width, nz)
        return y, z, self.mixture_fraction(x, y[:, None], z[None, :])

    def cross_section_statistics(
        self, x: float, ny: int | None = None, nz: int | None = None
    ) -> MixingStatistics:
        """Mean, spatial variance and mixing efficiency of Z over the section at x.

        Midpoint rule over one jet cell (y in [0, H], z within s/2 of a port);
        the section is N such cells.

        Parameters
        ----------
        x : float
            Distance downstream of the injectors [m], >= 0.
        ny, nz : int, optional
            Cells across the height and across one jet cell (>= 4). By default
            chosen so that the cell size is at most sigma/6, between 64 and
            2048.

        Returns
        -------
        MixingStatistics
        """
        amplitude, y_c, sigma_y, sigma_z = self.plume(x)
        ny = _auto_count(self.height, sigma_y) if ny is None else _grid_count("ny", ny, 4)
        s = self.jet_spacing
        nz = _auto_count(s, sigma_z) if nz is None else _grid_count("nz", nz, 4)
        y = (np.arange(ny) + 0.5) * (self.height / ny)
        z = self.jet_positions[0] - 0.5 * s + (np.arange(nz) + 0.5) * (s / nz)
        field = amplitude * np.outer(self._profile_y(y, y_c, sigma_y), self._profile_z(z, sigma_z))
        field = np.clip(field, 0.0, 1.0)
        cell_area = (self.height / ny) * (s / nz)
        g = self.mass_flux
        flux = float(field.sum()) * cell_area * g * self.n_jets
        mean = float(field.mean())
        variance = float(np.mean((field - mean) ** 2))
        z_st = STOICHIOMETRIC_MIXTURE_FRACTION
        reacting = np.minimum(field, z_st * (1.0 - field) / (1.0 - z_st))
        if self.equivalence_ratio <= 1.0:
            efficiency = float(reacting.sum() / field.sum())
        else:
            efficiency = float(reacting.sum() * (1.0 - z_st) / z_st / (1.0 - field).sum())
        return MixingStatistics(
            x=float(x),
            mean=mean,
            variance=variance,
            mixing_efficiency=efficiency,
            fuel_mass_flux_recovered=flux,
            fuel_mass_flux=self.fuel_mass_flow,
        )

    def mixing_length(self, efficiency: float = 0.9, x_max: float | None = None) -> float:
        """Distance at which eta_m first reaches ``efficiency`` [m].

        Parameters
        ----------
        efficiency : float, optional
            Target mixing efficiency, in (INJECTOR_MIXING_EFFICIENCY, 1).
        x_max : float, optional
            Longest distance searched [m] (default 10^4 d).

        Returns
        -------
        float
            The distance [m], found by Brent's method on a bracket from a
            logarithmic scan, or ``inf`` if eta_m stays below the target up
            to ``x_max``.
        """
        target = float(
            require_in_range(
                "efficiency",
                efficiency,
                INJECTOR_MIXING_EFFICIENCY,
                1.0,
                low_inclusive=False,
                high_inclusive=False,
            )
        )
        x_max = (
            1e4 * self.diameter
            if x_max is None
            else float(require_in_range("x_max", x_max, 0.0, low_inclusive=False, unit="m"))
        )

        def excess(x: float) -> float:
            return self.cross_section_statistics(x).mixing_efficiency - target

        xs = np.geomspace(1e-3 * self.diameter, x_max, 25)
        previous = xs[0]
        if excess(previous) >= 0.0:
            return float(previous)
        for x in xs[1:]:
            if excess(x) >= 0.0:
                return float(brentq(excess, previous, x, rtol=1e-6))
            previous = x
        return math.inf


def _grid_count(name: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise InputError(name, value, f"an integer >= {minimum}")
    return int(value)


def _auto_count(length: float, sigma: float) -> int:
    return int(min(2048, max(64, math.ceil(6.0 * length / sigma))))
