"""Quasi-1-D reacting flow in the combustor duct: ODEs, thermal choking, duct areas.

The steady quasi-1-D balances of mass, momentum, energy and species with area
change A(s), wall friction (Fanning cf, hydraulic diameter D_h), wall heat loss
q_w, distributed mass addition (for fuel injection) and finite-rate chemistry
(Cantera, or any ``source_terms(T, p, Y) -> dY/dt`` closure), integrated along
the distance downstream s [m] with scipy's stiff solvers. The equations and
their derivation (Shapiro 1953, Vol. 1, Ch. 8; Heiser & Pratt 1994, Ch. 5) are
in :mod:`hyperascent.propulsion._quasi1d`; in short, with the frozen
M^2 = u^2/(gamma R T), gamma = cp/(cp - R):

    d(mdot Y_k)/ds = A omega_k W_k + mdot' Y_i,k
    (1 - M^2) (1/u) du/ds = mdot'/mdot - A'/A + R'/R - F/p + X/(cp T)
    dp/ds = F - rho u du/ds,        cp dT/ds = X - u du/ds
    F = -(2 cf/D_h) rho u^2 + (mdot'/A)(u_i - u)
    X = [mdot'(h0_i - h0) - q_w 4A/D_h]/mdot - sum_k h_k dY_k/ds

Coordinate: s is the distance downstream [m] along the duct axis. For ducts
built from the vehicle flowpath (:func:`duct_area_from_flowpath`) s = start_x - x,
with x the body axis (forward positive, so x decreases downstream).

Thermal choking. The velocity equation is singular at M = 1 (at the effective
M_e = 1 for a manifold source: ``_quasi1d``, "Manifold sources"). An event stops the
integration at M = 1 + margin (supersonic inflow; the smaller of M and M_e) or
1 - margin (subsonic; M_e); the
result then has ``choked = True`` and ``choke_position``, and holds no state
beyond it: in scram mode that is the failure "no supersonic solution at this
fuel flow".

Validation: ``tests/validation/propulsion/test_combustor_cantera.py`` (Cantera's
constant-pressure reactor, conservation in a constant-area duct) and
``tests/unit/propulsion/test_combustor.py`` (Rayleigh, Fanno and isentropic
limits, choking, mass addition).
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numba
import numpy as np
from scipy.integrate import solve_ivp

from hyperascent.constants import DEFAULT_MECHANISM
from hyperascent.errors import InputError, require_in_range
from hyperascent.gas.mechanism import solution
from hyperascent.gas.thermo import TEMPERATURE_RANGE, ThermallyPerfectGas
from hyperascent.propulsion._quasi1d import CanteraThermo, FrozenThermo, Quasi1DSystem
from hyperascent.vehicle.flowpath import Flowpath

__all__ = [
    "DuctArea",
    "DuctInlet",
    "DuctSolution",
    "MassAddition",
    "duct_area_from_flowpath",
    "frozen_chemistry",
    "integrate_duct",
]

#: Solvers accepted by :func:`integrate_duct` (stiff, implicit).
METHODS = ("LSODA", "BDF", "Radau")


# ----------------------------------------------------------------------------- inputs


def _scalar(name: str, value, *args, **kwargs) -> float:
    array = require_in_range(name, value, *args, **kwargs)
    if array.ndim != 0:
        raise InputError(name, value, "a scalar")
    return float(array)


def _composition(name: str, fractions, species: tuple[str, ...]) -> np.ndarray:
    """Mass fractions as a normalised vector over ``species`` (dict or array)."""
    if isinstance(fractions, Mapping):
        vector = np.zeros(len(species))
        for key, value in fractions.items():
            if key not in species:
                raise InputError(f"{name}[{key!r}]", key, f"a species of {species}")
            vector[species.index(key)] = _scalar(f"{name}[{key!r}]", value, 0.0)
    else:
        vector = require_in_range(name, fractions, 0.0)
        if vector.shape != (len(species),):
            raise InputError(f"{name}.shape", vector.shape, f"({len(species)},) for {species}")
    total = float(vector.sum())
    _scalar(f"sum of {name}", total, 1.0 - 1e-6, 1.0 + 1e-6)
    return vector / total


def frozen_chemistry(temperature, pressure, mass_fractions) -> np.ndarray:
    """Source terms of a non-reacting flow: dY/dt = 0 [1/s].

    Parameters
    ----------
    temperature, pressure : float
        T [K], p [Pa] (unused).
    mass_fractions : numpy.ndarray
        Y [-].

    Returns
    -------
    numpy.ndarray
        Zeros of the shape of ``mass_fractions``.
    """
    return np.zeros_like(mass_fractions)


@dataclass(frozen=True)
class DuctInlet:
    """Uniform state at the start of the duct.

    Attributes
    ----------
    temperature : float
        Static temperature T [K].
    pressure : float
        Static pressure p [Pa].
    velocity : float
        Axial velocity u [m/s], > 0.
    mass_fractions : dict of str to float, array_like or None
        Y [-] over the species of the mechanism (dict by name, or a vector in
        the mechanism's order). ``None`` when the gas is a
        :class:`~hyperascent.gas.thermo.ThermallyPerfectGas` (its own
        composition).
    """

    temperature: float
    pressure: float
    velocity: float
    mass_fractions: Mapping[str, float] | Sequence[float] | np.ndarray | None = None


@dataclass(frozen=True)
class MassAddition:
    """A stream added uniformly between two positions (fuel injection).

    Attributes
    ----------
    mass_flow : float
        Total added mass flow [kg/s], >= 0, spread uniformly over [start, end]:
        mdot' = mass_flow/(end - start) [kg/(m s)].
    start, end : float
        Positions s [m] of the addition, start < end.
    total_enthalpy : float
        h0_i = h(T_i, Y_i) + |V_i|^2/2 of the stream [J/kg] (formation
        enthalpy included, NASA-7 convention).
    velocity : float
        Axial velocity component u_i of the stream [m/s] (its axial momentum,
        mdot' u_i, is added; 0 for normal injection).
    mass_fractions : dict of str to float, array_like or None
        Y_i of the stream over the mechanism's species; ``None`` for a
        :class:`~hyperascent.gas.thermo.ThermallyPerfectGas` duct gas (same
        composition as the duct flow).
    """

    mass_flow: float
    start: float
    end: float
    total_enthalpy: float
    velocity: float = 0.0
    mass_fractions: Mapping[str, float] | Sequence[float] | np.ndarray | None = None

    @classmethod
    def from_stagnation_temperature(
        cls, mass_flow, start, end, mass_fractions, stagnation_temperature,
        velocity=0.0, mechanism: str = DEFAULT_MECHANISM,
    ) -> MassAddition:
        """Build a stream of given stagnation temperature T0 [K]: h0_i = h(T0, Y_i) (ideal gas).

        Parameters
        ----------
        mass_flow : float
            [kg/s].
        start, end : float
            Positions s [m].
        mass_fractions : dict or array_like
            Y_i [-] over the species of ``mechanism``.
        stagnation_temperature : float
            T0 of the stream [K] (298 K for the fuel of the paper).
        velocity : float, optional
            Axial velocity component [m/s].
        mechanism : str, optional
            Cantera mechanism (built through :func:`hyperascent.gas.mechanism.solution`).

        Returns
        -------
        MassAddition
            With total_enthalpy = h(T0, Y_i) [J/kg].
        """
        gas = solution(mechanism)
        Y = _composition("mass_fractions", mass_fractions, tuple(gas.species_names))
        T0 = _scalar("stagnation_temperature", stagnation_temperature, *TEMPERATURE_RANGE,
                     unit="K")
        gas.TPY = T0, 101325.0, Y
        return cls(mass_flow=mass_flow, start=start, end=end,
                   total_enthalpy=float(gas.enthalpy_mass), velocity=velocity,
                   mass_fractions=Y)


@numba.njit(cache=True)
def _height(s, knots, heights):
    """h(s) [m]: ``np.interp`` (numba's is NumPy's algorithm: the same bits)."""
    return np.interp(s, knots, heights)


@numba.njit(cache=True, error_model="numpy")
def _height_and_slope(s, knots, heights):
    """(h(s) [m], dh/ds [-]) of :class:`DuctArea`; the slope of the segment downstream at a knot.

    The segment as ``np.searchsorted(knots, s, side="right") - 1`` clamped to
    the table, the slope in NumPy's float semantics (no error on a zero width).
    """
    i = min(max(np.searchsorted(knots, s, side="right") - 1, 0), knots.size - 2)
    slope = (heights[i + 1] - heights[i]) / (knots[i + 1] - knots[i])
    return np.interp(s, knots, heights), slope


@dataclass(frozen=True, eq=False)
class DuctArea:
    """A duct of rectangular section, piecewise linear in height: A(s) = w h(s).

    Built by :func:`duct_area_from_flowpath`. Calling it gives (A, dA/ds).

    Attributes
    ----------
    knots : numpy.ndarray
        Positions s [m] of the height vertices (ascending, first 0).
    heights : numpy.ndarray
        Duct heights at the knots [m].
    width : float
        Duct width [m].
    start_x : float
        Body x of s = 0 [m] (x = start_x - s).
    """

    knots: np.ndarray
    heights: np.ndarray
    width: float
    start_x: float

    def __post_init__(self):
        # float64, contiguous: the arrays the compiled lookups take
        object.__setattr__(self, "_knots", np.ascontiguousarray(self.knots, dtype=float))
        object.__setattr__(self, "_heights", np.ascontiguousarray(self.heights, dtype=float))

    def height(self, s: float) -> float:
        """Duct height h(s) [m] (linear between knots)."""
        return _height(float(s), self._knots, self._heights)

    def __call__(self, s: float) -> tuple[float, float]:
        """Return (A [m^2], dA/ds [m]) at s [m]; at a knot, the slope of the downstream segment."""
        h, slope = _height_and_slope(float(s), self._knots, self._heights)
        return self.width * h, self.width * slope

    def hydraulic_diameter(self, s: float) -> float:
        """D_h = 4A/P_w = 2 w h/(w + h) of the rectangular section [m]."""
        h = self.height(s)
        return 2.0 * self.width * h / (self.width + h)

    @property
    def breakpoints(self) -> np.ndarray:
        """Interior knots s [m], where dA/ds jumps (the integration restarts there)."""
        return self.knots[1:-1]

    def body_x(self, s):
        """Body x [m] of positions s [m]."""
        return self.start_x - np.asarray(s, dtype=float)


def duct_area_from_flowpath(flowpath: Flowpath, start_x: float, end_x: float) -> DuctArea:
    """Area law of the flowpath duct between two body stations: duct height times width.

    Parameters
    ----------
    flowpath : Flowpath
        The vehicle flowpath (body x forward, negative aft of the nose).
    start_x, end_x : float
        Body x of the duct's start and end [m], with start_x > end_x (downstream
        is towards negative x), both between the cowl lip (station 1) and the
        cowl trailing edge (station 6); e.g. ``flowpath.stations[3]`` and
        ``flowpath.stations[5]``.

    Returns
    -------
    DuctArea
        A(s) = width * duct_height(start_x - s) for s in [0, start_x - end_x],
        with its hydraulic diameter and the vertex positions as breakpoints.
    """
    if not isinstance(flowpath, Flowpath):
        raise InputError("flowpath", flowpath, "a Flowpath")
    x1, x6 = flowpath.stations[1], flowpath.stations[6]
    x0 = _scalar("start_x", start_x, x6, x1, unit="m")
    xe = _scalar("end_x", end_x, x6, x0, high_inclusive=False, unit="m",
                 allowed=f"[{x6:.6g}, start_x = {x0:.6g}) m (downstream of start_x)")
    vertices = np.concatenate([flowpath.body_side[:, 0], flowpath.cowl_inner[:, 0]])
    inside = vertices[(vertices < x0) & (vertices > xe)]
    x = np.unique(np.concatenate([[x0, xe], inside]))[::-1]  # descending body x
    # Drop vertices closer than 1 um (duplicates of the two walls).
    keep = np.concatenate([[True], np.abs(np.diff(x)) > 1e-6])
    keep[-1] = True
    x = x[keep]
    if len(x) > 2 and abs(x[-2] - x[-1]) <= 1e-6:
        x = np.delete(x, -2)
    heights = np.asarray(flowpath.duct_height(x), dtype=float)
    return DuctArea(knots=x0 - x, heights=heights, width=float(flowpath.width), start_x=x0)


# ----------------------------------------------------------------------------- result


@dataclass(frozen=True, eq=False)
class DuctSolution:
    """Solution of :func:`integrate_duct` at the solver's (or the requested) positions.

    Attributes
    ----------
    distance : numpy.ndarray
        s [m], ascending, from the start to the end of the duct or to the stop.
    area : numpy.ndarray
        A [m^2] (computed from mass conservation when ``constant_pressure``).
    density, velocity, pressure, temperature : numpy.ndarray
        rho [kg/m^3], u [m/s], p [Pa], T [K].
    mach : numpy.ndarray
        Frozen Mach number u/sqrt(gamma R T), gamma = cp/(cp - R) [-].
    mass_fractions : numpy.ndarray
        Y [-], shape (n_s, n_species).
    species : tuple of str
        Species names (``("mixture",)`` for a ThermallyPerfectGas).
    mass_flow : numpy.ndarray
        mdot = sum_k mdot_k [kg/s] (the integrated species mass flows).
    total_enthalpy : numpy.ndarray
        h0 = h + u^2/2 [J/kg].
    stagnation_temperature, stagnation_pressure : numpy.ndarray
        Frozen-composition stagnation state: h(T0) = h0, s(T0, p0) = s(T, p)
        [K], [Pa].
    choked : bool
        True if the flow reached M = 1 -/+ ``choke_margin`` (thermal,
        friction or mass-addition choking); the arrays stop there.
    choke_position : float
        s [m] of the choke (NaN if not choked).
    completed : bool
        True if the integration reached the end of ``s_span``.
    reason : str
        Why the integration ended, in words.
    n_rhs : int
        Right-hand-side evaluations (solver's count, Jacobian differences included).
    n_jacobian : int
        Jacobian evaluations by finite differences of the right-hand side (LSODA
        counts 0 while it runs in its non-stiff mode).
    wall_time : float
        Run time of the integration [s] (post-processing excluded).
    reattached : bool
        True if a constant-pressure run stopped where its area grew to the
        ``reattachment_area`` (the last point is that state).
    """

    distance: np.ndarray
    area: np.ndarray
    density: np.ndarray
    velocity: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    mach: np.ndarray
    mass_fractions: np.ndarray
    species: tuple[str, ...]
    mass_flow: np.ndarray
    total_enthalpy: np.ndarray
    stagnation_temperature: np.ndarray
    stagnation_pressure: np.ndarray
    choked: bool
    choke_position: float
    completed: bool
    reason: str
    n_rhs: int
    n_jacobian: int
    wall_time: float
    reattached: bool = False

    def species_index(self, name: str) -> int:
        """Column of species ``name`` in :attr:`mass_fractions`."""
        if name not in self.species:
            raise InputError("name", name, f"a species of {self.species}")
        return self.species.index(name)


# ----------------------------------------------------------------------------- solver


def _as_function(name: str, value, low: float | None, unit: str,
                 low_inclusive: bool = True) -> Callable[[float], float]:
    if callable(value):
        return value
    v = _scalar(name, value, low, low_inclusive=low_inclusive, unit=unit)
    return lambda s: v


def _constant_area(value: float):
    return lambda s: (value, 0.0)


def _injection_function(streams, n: int, Y_of):
    """Injection terms s -> (mdot', sum mdot'_j Y_j, sum mdot'_j h0_j, sum mdot'_j u_j)."""
    rates = []
    for j, stream in enumerate(streams):
        if not isinstance(stream, MassAddition):
            raise InputError(f"mass_addition[{j}]", stream, "a MassAddition")
        a = _scalar(f"mass_addition[{j}].start", stream.start, unit="m")
        b = _scalar(f"mass_addition[{j}].end", stream.end, a, low_inclusive=False, unit="m")
        m = _scalar(f"mass_addition[{j}].mass_flow", stream.mass_flow, 0.0, unit="kg/s")
        h0 = _scalar(f"mass_addition[{j}].total_enthalpy", stream.total_enthalpy, unit="J/kg")
        u = _scalar(f"mass_addition[{j}].velocity", stream.velocity, unit="m/s")
        Y = Y_of(f"mass_addition[{j}].mass_fractions", stream.mass_fractions)
        rate = m / (b - a)
        rates.append((a, b, rate, rate * Y, rate * h0, rate * u))
    zero = (0.0, np.zeros(n), 0.0, 0.0)

    def injection(s: float):
        total = zero
        for a, b, rate, rY, rh, ru in rates:
            if a <= s < b:
                total = (total[0] + rate, total[1] + rY, total[2] + rh, total[3] + ru)
        return total

    injection.streams = tuple(rates)  # for a compiled right-hand side (_closure_system)
    edges = [edge for a, b, *_ in rates for edge in (a, b)]
    return injection, edges


class _ObservedSystem(Quasi1DSystem):
    """A :class:`Quasi1DSystem` that reports (s, y) to an observer before each evaluation."""

    observer: Callable[[float, np.ndarray], None]

    def derivatives(self, s: float, y: np.ndarray):
        """dy/ds and M^2 at (s, y), after calling the observer."""
        self.observer(s, y)
        return super().derivatives(s, y)


def integrate_duct(
    inlet: DuctInlet,
    area,
    s_span,
    *,
    gas: str | ThermallyPerfectGas = DEFAULT_MECHANISM,
    source_terms: Callable | None = None,
    friction_coefficient=0.0,
    hydraulic_diameter=None,
    wall_heat_flux=0.0,
    mass_addition: Sequence[MassAddition] = (),
    constant_pressure: bool = False,
    choke_margin: float = 1e-3,
    method: str = "LSODA",
    rtol: float = 1e-8,
    species_atol: float = 1e-14,
    s_eval=None,
    max_step: float = math.inf,
    state_observer: Callable[[float, np.ndarray], None] | None = None,
    max_rhs: int = 200_000,
    reattachment_area: Callable | None = None,
) -> DuctSolution:
    """Integrate the steady quasi-1-D reacting-flow ODEs along a duct.

    Mass, momentum, energy and species balances of the module docstring
    (derivation in :mod:`hyperascent.propulsion._quasi1d`), state
    (u, p, T, mdot_k), with scipy ``solve_ivp`` (stiff method, finite-difference
    Jacobian: no analytic Jacobian is formed). The integration restarts at the
    area knots and at the ends of each mass addition (where the right-hand side
    jumps), and stops at thermal choking.

    Parameters
    ----------
    inlet : DuctInlet
        State at s = s_span[0] (T [K], p [Pa], u [m/s], Y [-]).
    area : callable or float
        A(s) -> (A [m^2], dA/ds [m]) (e.g. a :class:`DuctArea` from
        :func:`duct_area_from_flowpath`), or a constant area [m^2]. With
        ``constant_pressure`` only A(s_span[0]) is used.
    s_span : tuple of float
        (s_start, s_end) [m], s_end > s_start.
    gas : str or ThermallyPerfectGas, optional
        A Cantera mechanism (the gas is built by
        :func:`hyperascent.gas.mechanism.solution`: its species and reactions,
        NASA TM-4513 thermo), or a frozen-composition ThermallyPerfectGas
        (no chemistry; ``inlet.mass_fractions`` and the streams' must be None).
    source_terms : callable, optional
        ``source_terms(T, p, Y) -> dY/dt`` [1/s] (sum zero), e.g. a mixing or
        flamelet closure; default Cantera's finite-rate kinetics at the local
        mean state, dY_k/dt = omega_k W_k/rho. :func:`frozen_chemistry` for no
        reactions. It may return a
        :class:`~hyperascent.propulsion._quasi1d.ManifoldSource` (a composition
        that depends on p and h, solved together with the flow equations).
    friction_coefficient : float or callable, optional
        Fanning cf [-] (tau_w = cf rho u^2/2), or cf(s). Default 0.
    hydraulic_diameter : float or callable, optional
        D_h [m] or D_h(s); default ``area.hydraulic_diameter`` if it has one.
        Needed when there is friction or wall heat flux.
    wall_heat_flux : float or callable, optional
        q_w [W/m^2] lost to the wall (negative adds heat), or q_w(s). Default 0.
    mass_addition : sequence of MassAddition, optional
        Streams added along the duct (positions in s).
    constant_pressure : bool, optional
        Replace the momentum equation by dp/ds = 0 (the area follows from
        mass conservation; returned in ``area``).
    choke_margin : float, optional
        Stop at M = 1 + margin (supersonic inlet) or 1 - margin (subsonic) [-].
    method : {"LSODA", "BDF", "Radau"}, optional
        scipy solver.
    rtol : float, optional
        Relative tolerance of the solver.
    species_atol : float, optional
        Absolute tolerance of the species mass flows, as a mass fraction [-].
    s_eval : array_like, optional
        Output positions [m] (default: the solver's steps); a choke point is appended.
    max_step : float, optional
        Largest step [m].
    state_observer : callable, optional
        ``state_observer(s, y)`` is called before every right-hand-side
        evaluation with the position s [m] and the state
        y = [u, p, T, mdot_1 .. mdot_n]; it lets closures that depend on the
        position or on the full state (the Eq. (1) mixing closure of
        :mod:`hyperascent.propulsion.engine`, a state-dependent cf(s)) see
        where they are. It must not modify ``y``.
    max_rhs : int, optional
        Budget of right-hand-side evaluations, >= 1 (a scram duct takes 5 000-9 000):
        past it the integration ends, not completed, with the reason "integration
        failed ... the step size collapsed near s = ..." instead of crawling on.
    reattachment_area : callable, optional
        Only with ``constant_pressure``: the geometric duct, A(s) -> (A [m^2],
        dA/ds [m]). The run stops where the constant-pressure area grows to it
        (a separated core reattaching: a terminal event on A - A_duct(s)
        located on the solver's dense output), with ``reattached`` True.

    Returns
    -------
    DuctSolution
        Profiles, stagnation quantities, and ``choked``/``reason``.

    Raises
    ------
    InputError
        On an argument out of range (named): for instance an inlet Mach number
        within ``choke_margin`` of 1.
    """
    if not isinstance(inlet, DuctInlet):
        raise InputError("inlet", inlet, "a DuctInlet")
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    span = require_in_range("s_span", s_span, unit="m")
    if span.shape != (2,) or not span[1] > span[0]:
        raise InputError("s_span", s_span, "(s_start, s_end) with s_end > s_start")
    s0, s1 = float(span[0]), float(span[1])
    T_in = _scalar("inlet.temperature", inlet.temperature, *TEMPERATURE_RANGE, unit="K")
    p_in = _scalar("inlet.pressure", inlet.pressure, 0.0, low_inclusive=False, unit="Pa")
    u_in = _scalar("inlet.velocity", inlet.velocity, 0.0, low_inclusive=False, unit="m/s")
    margin = _scalar("choke_margin", choke_margin, 0.0, 0.5, low_inclusive=False)
    rtol = _scalar("rtol", rtol, 1e-13, 1e-2)
    species_atol = _scalar("species_atol", species_atol, 0.0, 1e-2, low_inclusive=False)

    # Thermo backend.
    if isinstance(gas, ThermallyPerfectGas):
        if source_terms is not None and source_terms is not frozen_chemistry:
            raise InputError("source_terms", source_terms,
                             "None for a ThermallyPerfectGas (no chemistry)")
        thermo = FrozenThermo(gas)

        def Y_of(name, value):
            if value is not None:
                raise InputError(name, value, "None for a ThermallyPerfectGas (its composition)")
            return np.ones(1)
    elif isinstance(gas, str):
        thermo = CanteraThermo(solution(gas), source_terms)
        if source_terms is not None and not callable(source_terms):
            raise InputError("source_terms", source_terms, "a callable (T, p, Y) -> dY/dt")

        def Y_of(name, value):
            if value is None:
                raise InputError(name, value, f"mass fractions over {thermo.species}")
            return _composition(name, value, thermo.species)
    else:
        raise InputError("gas", gas, "a Cantera mechanism file name or a ThermallyPerfectGas")
    Y_in = Y_of("inlet.mass_fractions", inlet.mass_fractions)
    n = thermo.n

    # Geometry, wall and injection.
    if callable(area):
        area_fn = area
    else:
        area_fn = _constant_area(_scalar("area", area, 0.0, low_inclusive=False, unit="m^2"))
    A_in = float(area_fn(s0)[0])
    _scalar("area(s_start)", A_in, 0.0, low_inclusive=False, unit="m^2")
    cf_fn = _as_function("friction_coefficient", friction_coefficient, 0.0, "")
    qw_fn = _as_function("wall_heat_flux", wall_heat_flux, None, "W/m^2")
    if hydraulic_diameter is None:
        hydraulic_diameter = getattr(area, "hydraulic_diameter", None)
    if hydraulic_diameter is None:
        if callable(friction_coefficient) or callable(wall_heat_flux) or \
                friction_coefficient != 0.0 or wall_heat_flux != 0.0:
            raise InputError("hydraulic_diameter", None,
                             "a length (or callable) when there is wall friction or heat flux")
        hydraulic_diameter = 1.0  # multiplies only zero wall terms
    dh_fn = _as_function("hydraulic_diameter", hydraulic_diameter, 0.0, "m", low_inclusive=False)
    injection, edges = _injection_function(mass_addition, n, Y_of)

    if state_observer is None:
        system = Quasi1DSystem(thermo, area_fn, dh_fn, cf_fn, qw_fn, injection,
                               constant_pressure)
    else:
        if not callable(state_observer):
            raise InputError("state_observer", state_observer, "a callable (s, y) -> None")
        # an engine closure's compiled right-hand side: the same values, fewer Python calls
        owner = getattr(state_observer, "__self__", None)
        builder = getattr(owner, "compiled_system", None)
        system = None
        if builder is not None and state_observer == owner.observe:
            system = builder(thermo, area, hydraulic_diameter, friction_coefficient,
                             wall_heat_flux, injection.streams, constant_pressure,
                             (area_fn, dh_fn, cf_fn, qw_fn, injection))
        if system is None:
            system = _ObservedSystem(thermo, area_fn, dh_fn, cf_fn, qw_fn, injection,
                                     constant_pressure)
            system.observer = state_observer
    if int(max_rhs) != max_rhs or max_rhs < 1:
        raise InputError("max_rhs", max_rhs, "an integer >= 1")
    system.max_rhs = int(max_rhs)
    R_in = thermo.gas_constant(Y_in)
    mdot_in = p_in / (R_in * T_in) * u_in * A_in
    y0 = np.concatenate([[u_in, p_in, T_in], mdot_in * Y_in, [A_in] if constant_pressure else []])
    M_in = system.mach(y0)
    supersonic = M_in > 1.0
    if not constant_pressure and abs(M_in - 1.0) <= margin:
        raise InputError("inlet.velocity", u_in,
                         f"an inlet Mach number (here {M_in:.6g}) outside 1 -/+ {margin:g}")
    atol = np.concatenate([
        [1e-12 * u_in, 1e-12 * p_in, 1e-12 * T_in],
        np.full(n, species_atol * mdot_in),
        [1e-12 * A_in] if constant_pressure else [],
    ])

    def choke(s, y):
        mach = system.mach(y)
        if system.manifold:  # the ODEs' singular point is M_e = 1 (_quasi1d docstring);
            # supersonic flow also stays frozen-supersonic (the nozzle's flow is frozen)
            m_e = system.effective_mach(s, y)
            mach = min(mach, m_e) if supersonic else m_e
        return mach - (1.0 + margin if supersonic else 1.0 - margin)

    choke.terminal = True
    choke.direction = -1.0 if supersonic else 1.0

    def too_cold(s, y):
        return y[2] - TEMPERATURE_RANGE[0]

    def too_hot(s, y):
        return TEMPERATURE_RANGE[1] - y[2]

    too_cold.terminal = too_hot.terminal = True
    events = [too_cold, too_hot] if constant_pressure else [choke, too_cold, too_hot]
    reattachment = None
    if reattachment_area is not None:
        if not constant_pressure:
            raise InputError("reattachment_area", reattachment_area,
                             "None unless constant_pressure (it stops a separated core)")
        if not callable(reattachment_area):
            raise InputError("reattachment_area", reattachment_area,
                             "a callable A(s) -> (A [m^2], dA/ds [m])")

        def reattachment(s, y):
            return y[3 + n] - float(reattachment_area(s)[0])

        reattachment.terminal = True
        reattachment.direction = 1.0
        events.append(reattachment)

    cuts = [s0]
    extra = list(getattr(area, "breakpoints", ())) if not constant_pressure else []
    cuts += sorted({float(c) for c in [*extra, *edges] if s0 < c < s1})
    cuts.append(s1)
    grid = None if s_eval is None else np.sort(require_in_range("s_eval", s_eval, s0, s1))

    pieces_s, pieces_y = [np.array([s0])], [y0[:, None]]
    reason, choked, choke_at, n_jac, reattached = "", False, math.nan, 0, False
    y = y0
    start = time.perf_counter()
    for a, b in itertools.pairwise(cuts):
        t_eval = None if grid is None else grid[(grid > a) & (grid <= b)]
        if t_eval is not None and (len(t_eval) == 0 or t_eval[-1] < b):
            t_eval = np.append(t_eval, b)  # the state at each cut, to restart from
        system.set_window(a, b)
        try:
            sol = solve_ivp(system, (a, b), y, method=method, rtol=rtol, atol=atol,
                            events=events, t_eval=t_eval, max_step=max_step)
        except Exception as error:  # Cantera or the solver gave up
            reason = f"integration failed at s in [{a:.6g}, {b:.6g}] m: {error}"
            break
        n_jac += int(getattr(sol, "njev", 0) or 0)
        ts, ys = sol.t, np.reshape(sol.y, (len(y), -1))  # (n, 0) when no t_eval was reached
        stopped = sol.status == 1
        if stopped and grid is not None:
            for k, ev in enumerate(sol.t_events):
                if len(ev):
                    ts = np.append(ts, ev[0])
                    ys = np.concatenate([ys, sol.y_events[k][0][:, None]], axis=1)
        keep = ts > pieces_s[-1][-1]
        pieces_s.append(ts[keep])
        pieces_y.append(ys[:, keep])
        y = ys[:, -1]
        if sol.status == -1:
            reason = f"integration failed at s = {ts[-1]:.6g} m: {sol.message}"
            break
        if stopped:
            fired = [k for k, ev in enumerate(sol.t_events) if len(ev)]
            event = events[fired[0]]
            s_stop = float(sol.t_events[fired[0]][0])
            if event is reattachment:
                reattached = True
                reason = f"reattached at s = {s_stop:.6g} m (the area grew to the duct's)"
            elif event is choke:
                choked, choke_at = True, s_stop
                effective = (f", M_e = {system.effective_mach(s_stop, y):.6g}"
                             if system.manifold else "")
                reason = (f"thermally choked at s = {s_stop:.6g} m (M = {system.mach(y):.6g}"
                          f"{effective}, stopped at 1 {'+' if supersonic else '-'} {margin:g})")
            else:
                reason = f"temperature left {TEMPERATURE_RANGE} K at s = {s_stop:.6g} m"
            break
    else:
        reason = f"reached the end of the duct at s = {s1:.6g} m"
    wall_time = time.perf_counter() - start
    completed = reason.startswith("reached")

    s_all = np.concatenate(pieces_s)
    Y_all = np.concatenate(pieces_y, axis=1)
    if grid is not None:  # only the requested points (and a stop point)
        keep = np.isin(s_all, grid)
        keep[0] = True
        keep[-1] |= not completed
        s_all, Y_all = s_all[keep], Y_all[:, keep]
    return _post_process(system, thermo, s_all, Y_all, constant_pressure, choked, choke_at,
                         completed, reason, n_jac, wall_time, reattached)


def _post_process(system, thermo, s, y, constant_pressure, choked, choke_at, completed,
                  reason, n_jac, wall_time, reattached=False) -> DuctSolution:
    n = thermo.n
    u, p, T = y[0], y[1], y[2]
    mdot_k = y[3:3 + n].T
    mdot = mdot_k.sum(axis=1)
    Y = mdot_k / mdot[:, None]
    m = len(s)
    rho, mach, h0, T0, p0 = (np.empty(m) for _ in range(5))
    for i in range(m):
        h, cp, R = thermo.frozen_properties(T[i], p[i], Y[i])
        rho[i] = p[i] / (R * T[i])
        mach[i] = u[i] / math.sqrt(cp / (cp - R) * R * T[i])
        h0[i] = h + 0.5 * u[i] ** 2
        T0[i], p0[i] = thermo.stagnation(T[i], p[i], Y[i], u[i])
    A = y[3 + n] if constant_pressure else np.array([system.area(si)[0] for si in s])
    return DuctSolution(
        distance=s, area=np.asarray(A, dtype=float), density=rho, velocity=u.copy(),
        pressure=p.copy(), temperature=T.copy(), mach=mach, mass_fractions=Y,
        species=thermo.species, mass_flow=mdot, total_enthalpy=h0,
        stagnation_temperature=T0, stagnation_pressure=p0, choked=choked,
        choke_position=choke_at, completed=completed, reason=reason,
        n_rhs=system.n_rhs, n_jacobian=n_jac, wall_time=wall_time, reattached=reattached,
    )
