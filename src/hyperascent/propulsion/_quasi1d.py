"""Right-hand side of the steady quasi-1-D reacting-flow ODEs (kernel of :mod:`.combustor`).

Derivation (steady, quasi-1-D; the control-volume balances of Shapiro, *The
Dynamics and Thermodynamics of Compressible Fluid Flow*, Vol. 1, Ronald 1953,
Ch. 8 "generalized one-dimensional flow", and Heiser & Pratt, *Hypersonic
Airbreathing Propulsion*, AIAA 1994, Ch. 5, written here with a thermally
perfect reacting mixture instead of a constant-gamma gas; derived here, not
copied)
-----------------------------------------------------------------------------

Along the distance downstream s [m] a duct of area A(s) [m^2] and hydraulic
diameter D_h(s) [m] (wetted perimeter P_w = 4 A/D_h) carries the mass flow
mdot = rho u A. It receives mass at the rate mdot' = dmdot/ds [kg/(m s)] of
composition Y_i, total enthalpy h0_i [J/kg] and axial velocity u_i [m/s],
loses the heat flux q_w [W/m^2] to the wall (q_w < 0 adds heat) and feels the
wall shear tau_w = cf rho u^2/2 (cf the Fanning skin-friction coefficient).
The balances over a slice ds are

    d(mdot_k)/ds = mdot S_k/u + mdot' Y_i,k                   (species, k = 1..n)
    mdot = sum_k mdot_k                                       (mass)
    rho u du/ds + dp/ds = F,
        F = -(2 cf/D_h) rho u^2 + (mdot'/A)(u_i - u)          (momentum)
    dh0/ds = Q,  h0 = h + u^2/2,
        Q = [mdot'(h0_i - h0) - q_w P_w]/mdot                 (energy)
    p = rho R T,  R = R_u sum_k Y_k/W_k,  h = sum_k Y_k h_k(T)

with mdot_k = mdot Y_k the species mass flows and S_k = dY_k/dt [1/s] the
chemical source term at the local (T, p, Y) (Cantera: S_k = omega_k W_k/rho,
so that mdot S_k/u = A omega_k W_k). The species mass flows, not the mass
fractions, are the state: the element and total mass flows are then linear
invariants of the ODE system (sum_k a_ek mdot_k' = sum_k a_ek mdot' Y_i,k,
independent of the state), which the linear multistep integrators (BDF,
LSODA) conserve to round-off.

With dY_k/ds = (mdot_k' - Y_k mdot')/mdot, the energy equation reads
cp dT/ds = X - u du/ds with X = Q - sum_k h_k dY_k/ds, and the logarithmic
derivative of the equation of state dp/p = drho/rho + dT/T + dR/R with
dR/R = sum_k (dY_k/W_k)/sum_k (Y_k/W_k). Eliminating drho (mass:
drho/rho + du/u + dA/A = dmdot/mdot), dp (momentum) and dT (energy) leaves

    (1 - M^2) du/ds / u = mdot'/mdot - A'/A + R'/R - F/p + X/(cp T)

since u^2/(R T) - u^2/(cp T) = u^2/(gamma R T) = M^2 with the frozen
gamma = cp/(cp - R). This is Shapiro's influence-coefficient form of the
velocity equation (his Table 8.2, with the heat term generalised to
reacting mixtures); then

    dp/ds = F - rho u du/ds,     dT/ds = (X - u du/ds)/cp.

The factor 1/(1 - M^2) makes the system singular at M = 1: thermal (or
friction, or mass-addition) choking; the integration is stopped by an event
before it.

Manifold sources. A closure whose composition is a function of the state,
Y_k = M_k(C, s, p, h) (a flamelet manifold: :mod:`._engine_closure`), returns
a :class:`ManifoldSource`, dY_k/dt = S_k + u (P_k dln p/ds + H_k dh/ds). With
dln p/ds = (F - rho u du/ds)/p and dh/ds = Q - u du/ds the species
derivatives become dY_k/ds = a_k + b_k du/ds,

    a_k = dY_k/ds|_S + P_k F/p + H_k Q,   b_k = -P_k rho u/p - H_k u,

and the terms R'/R and X of the velocity equation take their du/ds parts to
the left:

    [(1 - M^2)/u - R'_b/R + sum_k h_k b_k/(cp T)] du/ds
        = mdot'/mdot - A'/A + R'_a/R - F/p + X_a/(cp T)

with R'_a/R, X_a from a_k and R'_b/R = sum_k (b_k/W_k)/sum_k (Y_k/W_k). The
bracket times u is 1 - M_e^2 with the effective Mach number
M_e^2 = M^2 + u R'_b/R - u sum_k h_k b_k/(cp T): at the equilibrium end of a
manifold, the Mach number of the equilibrium sound speed. The flow chokes
where M_e = 1 (Quasi1DSystem.mach returns M_e when the source is of this
kind). Energy and the elements are unchanged: dT/ds still uses the same
dY_k/ds (X = Q - sum_k h_k dY_k/ds), and P_k, H_k conserve the elements when
M_k does.

Constant-pressure variant (``constant_pressure=True``): the momentum equation
is replaced by dp/ds = 0 and the area becomes an unknown. Momentum then gives
du/ds = F/(rho u), energy dT/ds as above, and mass the area,
A'/A = mdot'/mdot - rho'/rho - u'/u with rho'/rho = -T'/T - R'/R. Without
friction and mass addition u and h are constant and the flow is Cantera's
``IdealGasConstPressureReactor`` in the Lagrangian time t = s/u.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numba
import numpy as np

from hyperascent.gas._species_kernels import cantera_accepts
from hyperascent.gas.species_thermo import SpeciesThermo
from hyperascent.gas.thermo import TEMPERATURE_RANGE, ThermallyPerfectGas

__all__ = ["CanteraThermo", "FrozenThermo", "ManifoldSource", "Quasi1DSystem"]


class ManifoldSource(NamedTuple):
    """Source of a composition that depends on the pressure and the enthalpy of the flow.

    dY_k/dt = rate_k + u (per_log_pressure_k dln p/ds + per_enthalpy_k dh/ds),
    h the mixture's static enthalpy (module docstring, "Manifold sources").

    Attributes
    ----------
    rate : numpy.ndarray
        dY_k/dt at fixed p and h [1/s].
    per_log_pressure : numpy.ndarray
        dY_k/dln p [-].
    per_enthalpy : numpy.ndarray
        dY_k/dh [kg/J].
    """

    rate: np.ndarray
    per_log_pressure: np.ndarray
    per_enthalpy: np.ndarray



class CanteraThermo:
    """Thermo and kinetics of a Cantera ``Solution`` built by :func:`gas.mechanism.solution`.

    Parameters
    ----------
    gas : cantera.Solution
        The project gas (owned by this object: its state is overwritten).
    source_terms : callable or None
        ``source_terms(T, p, Y) -> dY/dt`` [1/s]; ``None`` uses Cantera's net
        production rates, dY_k/dt = omega_k W_k / rho.
    """

    def __init__(self, gas, source_terms: Callable | None = None):
        import cantera

        self.gas = gas
        self.species = tuple(gas.species_names)
        self.molar_masses = np.asarray(gas.molecular_weights, dtype=float)  # kg/kmol
        self.inverse_molar_masses = 1.0 / self.molar_masses
        self.universal_gas_constant = float(cantera.gas_constant)  # J/(kmol K)
        self.source_terms = source_terms
        self.n = len(self.species)
        # Cantera's NASA-7 data, evaluated compiled (no Cantera state per right-hand side)
        self.species_thermo = SpeciesThermo.from_solution(gas)

    def _set(self, T: float, p: float, Y: np.ndarray) -> None:
        self.gas.set_unnormalized_mass_fractions(Y)
        self.gas.TP = T, p

    def evaluate(self, T: float, p: float, Y: np.ndarray):
        """(cp [J/(kg K)], h_k [J/kg], R [J/(kg K)], dY/dt [1/s]) at (T, p, Y).

        dY/dt is an array, or the :class:`ManifoldSource` a closure returned.
        """
        R = self.universal_gas_constant * float(np.dot(Y, self.inverse_molar_masses))
        if self.source_terms is None or not cantera_accepts(T, p, R):
            # Cantera's kinetics need its state; a state it rejects raises its own error
            self._set(T, p, Y)
            gas = self.gas
            cp = gas.cp_mass
            h_k = gas.partial_molar_enthalpies * self.inverse_molar_masses
        else:  # the same polynomials and sums as Cantera's (gas.species_thermo)
            cp, h_k = self.species_thermo.unnormalised(T, Y)
        if self.source_terms is None:
            source = gas.net_production_rates * self.molar_masses / gas.density
        else:
            source = self.source_terms(T, p, Y)
            if not isinstance(source, ManifoldSource):
                source = np.asarray(source, dtype=float)
        return cp, h_k, R, source

    def gas_constant(self, Y: np.ndarray) -> float:
        """R = R_u sum_k Y_k/W_k [J/(kg K)]."""
        return self.universal_gas_constant * float(np.dot(Y, self.inverse_molar_masses))

    def frozen_properties(self, T: float, p: float, Y: np.ndarray):
        """(h [J/kg], cp [J/(kg K)], R [J/(kg K)]) at (T, p, Y)."""
        self._set(T, p, Y)
        return self.gas.enthalpy_mass, self.gas.cp_mass, self.gas_constant(Y)

    def stagnation(self, T: float, p: float, Y: np.ndarray, u: float) -> tuple[float, float]:
        """Frozen-composition stagnation state (T0 [K], p0 [Pa]).

        h(T0) = h(T) + u^2/2 and s(T0, p0) = s(T, p), i.e.
        p0 = p exp[(s(T0, p) - s(T, p))/R] at fixed composition.
        """
        Yc = np.clip(Y, 0.0, None)
        gas = self.gas
        gas.TPY = T, p, Yc
        h, s0 = gas.enthalpy_mass, gas.entropy_mass
        R = self.gas_constant(Yc / Yc.sum())
        gas.HP = h + 0.5 * u * u, p
        T0, s1 = gas.T, gas.entropy_mass
        return float(T0), float(p * np.exp((s1 - s0) / R))


class FrozenThermo:
    """Thermo of a frozen-composition :class:`ThermallyPerfectGas` (one pseudo-species).

    Used for the Rayleigh, Fanno and isentropic limits (with a calorically
    perfect gas) and for non-reacting flows; there is no chemistry.

    Parameters
    ----------
    gas : ThermallyPerfectGas
        The mixture.
    """

    def __init__(self, gas: ThermallyPerfectGas):
        self.gas = gas
        self.species = ("mixture",)
        self.n = 1
        self._zero = np.zeros(1)

    def evaluate(self, T: float, p: float, Y: np.ndarray):
        """(cp, h_k, R, dY/dt) at (T, p, Y): h_k = [h(T)], no source."""
        gas = self.gas
        return float(gas.cp(T)), np.array([float(gas.h(T))]), gas.gas_constant, self._zero

    def gas_constant(self, Y: np.ndarray) -> float:
        """R of the mixture [J/(kg K)]."""
        return self.gas.gas_constant

    def frozen_properties(self, T: float, p: float, Y: np.ndarray):
        """(h [J/kg], cp [J/(kg K)], R [J/(kg K)]) at T."""
        return float(self.gas.h(T)), float(self.gas.cp(T)), self.gas.gas_constant

    def stagnation(self, T: float, p: float, Y: np.ndarray, u: float) -> tuple[float, float]:
        """(T0 [K], p0 [Pa]): h(T0) = h(T) + u^2/2, p0 = p exp[(s°(T0) - s°(T))/R]."""
        gas = self.gas
        T0 = float(gas.temperature_from_enthalpy(float(gas.h(T)) + 0.5 * u * u))
        return T0, float(p * np.exp((float(gas.s0(T0)) - float(gas.s0(T))) / gas.gas_constant))



#: Stand-in for the manifold arrays of a plain source (never read).
_NO_ARRAY = np.zeros(0)


@numba.njit(cache=True)
def _balances(y, u, p, T, mdot, Y, cp, h_k, R, rate, manifold, P, H, A, dA, D_h, cf, q_w,
              m_add, m_add_Y, m_add_h0, m_add_u, inv_W, constant_pressure):
    """dy/ds and the (frozen or effective) Mach number squared of the module docstring.

    The arithmetic of :meth:`Quasi1DSystem.derivatives` once the thermo, the
    source and the geometry are known, compiled: the same operations in the
    same order (the dot products are BLAS ``ddot`` calls, as NumPy's), so the
    same bits as the NumPy code it replaces.

    Parameters
    ----------
    y : numpy.ndarray
        State [u, p, T, mdot_1 .. mdot_n (, A)] [SI].
    u, p, T, mdot : float
        Velocity [m/s], pressure [Pa], temperature [K], mass flow [kg/s].
    Y : numpy.ndarray
        Mass fractions mdot_k/mdot [-].
    cp, R : float
        Frozen cp and gas constant [J/(kg K)].
    h_k : numpy.ndarray
        Species enthalpies [J/kg].
    rate : numpy.ndarray
        dY_k/dt [1/s] (of the manifold source at fixed p and h if ``manifold``).
    manifold : bool
        Whether P and H (a :class:`ManifoldSource`) apply.
    P, H : numpy.ndarray
        dY_k/dln p [-] and dY_k/dh [kg/J] of a manifold source.
    A, dA, D_h : float
        Area [m^2], dA/ds [m], hydraulic diameter [m].
    cf, q_w : float
        Fanning friction coefficient [-], wall heat flux [W/m^2].
    m_add, m_add_h0, m_add_u : float
        Added mass [kg/(m s)], its total enthalpy [W/m] and axial momentum [N/m].
    m_add_Y : numpy.ndarray
        sum_j mdot'_j Y_j [kg/(m s)].
    inv_W : numpy.ndarray
        1/W_k [kmol/kg].
    constant_pressure : bool
        dp/ds = 0, the area an unknown.

    Returns
    -------
    out : numpy.ndarray
        dy/ds [SI per metre].
    mach2 : float
        M^2 (M_e^2 with a manifold source and the momentum equation) [-].
    """
    n = Y.size
    rho = p / (R * T)
    h = np.dot(h_k, Y)
    dmdot_k = (mdot / u) * rate + m_add_Y
    dY = (dmdot_k - Y * m_add) / mdot
    F = -2.0 * cf / D_h * rho * u * u + (m_add_u - m_add * u) / A
    Q = (m_add_h0 - m_add * (h + 0.5 * u * u) - q_w * 4.0 * A / D_h) / mdot
    sum_inv = np.dot(Y, inv_W)
    mach2 = u * u * (cp - R) / (cp * R * T)
    # dY/ds = dY + b du/ds (b = 0 without a manifold source; module docstring)
    has_b = False
    extra = dY
    b = dY
    if manifold:
        if constant_pressure:
            extra = H * (Q - u * F / (rho * u))
        else:
            extra = P * (F / p) + H * Q
            b = -P * (rho * u / p) - H * u
            has_b = True
        dY = dY + extra
    dlnR = np.dot(dY, inv_W) / sum_inv if n > 1 else 0.0
    X = Q - np.dot(h_k, dY)
    out = np.empty_like(y)
    if constant_pressure:
        du = F / (rho * u)
        dT = (X - u * du) / cp
        dlnrho = -dT / T - dlnR
        out[3 + n] = A * (m_add / mdot - dlnrho - du / u)
        dp = 0.0
    else:
        rhs = m_add / mdot - dA / A + dlnR - F / p + X / (cp * T)
        if not has_b:
            du = u / (1.0 - mach2) * rhs
        else:
            dlnR_b = np.dot(b, inv_W) / sum_inv
            X_b = np.dot(h_k, b)
            mach2 = mach2 + u * dlnR_b - u * X_b / (cp * T)  # effective M^2
            du = u / (1.0 - mach2) * rhs
            extra = extra + b * du
            X -= X_b * du
        dp = F - rho * u * du
        dT = (X - u * du) / cp
    out[0], out[1], out[2] = du, dp, dT
    if manifold:
        out[3:3 + n] = dmdot_k + mdot * extra
    else:
        out[3:3 + n] = dmdot_k
    return out, mach2


class StepBudgetError(RuntimeError):
    """The integration spent its budget of right-hand sides (a collapsed step size)."""


class Quasi1DSystem:
    """The ODE system dy/ds = f(s, y) of the module docstring.

    State y = [u, p, T, mdot_1 .. mdot_n] (and A last when ``constant_pressure``).

    Parameters
    ----------
    thermo : CanteraThermo or FrozenThermo
        Properties and source terms.
    area : callable
        A(s) -> (A [m^2], dA/ds [m]); with ``constant_pressure`` only unused.
    hydraulic_diameter, friction_coefficient, wall_heat_flux : callable
        D_h(s) [m], cf(s) [-], q_w(s) [W/m^2] (positive: heat lost to the wall).
    injection : callable
        s -> (mdot' [kg/(m s)], sum_j mdot'_j Y_j [kg/(m s)], sum_j mdot'_j h0_j [W/m],
        sum_j mdot'_j u_j [N/m]).
    constant_pressure : bool
        Replace the momentum equation by dp/ds = 0 (area from mass).

    Attributes
    ----------
    max_rhs : float
        Budget of right-hand-side evaluations; one more raises
        :class:`StepBudgetError` (a step size that has collapsed must end the
        integration instead of hanging the caller).
    """

    max_rhs: float = float("inf")

    def __init__(self, thermo, area, hydraulic_diameter, friction_coefficient, wall_heat_flux,
                 injection, constant_pressure: bool):
        self.thermo = thermo
        self.area = area
        self.hydraulic_diameter = hydraulic_diameter
        self.friction_coefficient = friction_coefficient
        self.wall_heat_flux = wall_heat_flux
        self.injection = injection
        self.constant_pressure = constant_pressure
        self.n = thermo.n
        self.n_rhs = 0
        self.window = (-np.inf, np.inf)
        self.manifold = False  # set once a ManifoldSource has been seen
        self._inv_W = self._inverse_molar_masses()

    def set_window(self, start: float, end: float) -> None:
        """Integrate over [start, end] next: the geometry, wall and injection functions.

        They are evaluated at s clipped into [start, end) (``end`` minus one ulp),
        so that piecewise data that jump at ``end`` (a kink of the area, the end
        of an injector) take their value inside the segment there.
        """
        self.window = (start, float(np.nextafter(end, -np.inf)))

    def _inverse_molar_masses(self) -> np.ndarray:
        inv = getattr(self.thermo, "inverse_molar_masses", None)
        return np.ones(1) if inv is None else inv

    def derivatives(self, s: float, y: np.ndarray):
        """dy/ds and the frozen Mach number squared at (s, y)."""
        self.n_rhs += 1
        if self.n_rhs > self.max_rhs:
            raise StepBudgetError(
                f"{self.n_rhs - 1} right-hand sides without reaching the end: the step size "
                f"collapsed near s = {s:.9g} m")
        n = self.n
        u, p, T = float(y[0]), float(y[1]), float(y[2])
        mdot_k = y[3:3 + n]
        mdot = float(mdot_k.sum())
        Y = mdot_k / mdot
        cp, h_k, R, source = self.thermo.evaluate(T, p, Y)
        sw = min(max(s, self.window[0]), self.window[1])
        if self.constant_pressure:
            A, dA = float(y[3 + n]), 0.0
        else:
            A, dA = self.area(sw)
            if sw != s:
                A += dA * (s - sw)
        D_h = self.hydraulic_diameter(sw)
        cf = self.friction_coefficient(sw)
        q_w = self.wall_heat_flux(sw)
        m_add, m_add_Y, m_add_h0, m_add_u = self.injection(sw)
        manifold = isinstance(source, ManifoldSource)
        if manifold:
            self.manifold = True
            rate, P, H = source.rate, source.per_log_pressure, source.per_enthalpy
        else:
            rate, P, H = source, _NO_ARRAY, _NO_ARRAY
        try:
            return _balances(
                y, u, p, T, mdot, Y, float(cp), h_k, float(R), rate, manifold, P, H,
                float(A), float(dA), float(D_h), float(cf), float(q_w), float(m_add),
                np.asarray(m_add_Y, dtype=float), float(m_add_h0), float(m_add_u),
                self._inv_W, self.constant_pressure)
        except ZeroDivisionError:  # the message of the float arithmetic it replaces
            raise ZeroDivisionError("float division by zero") from None

    def __call__(self, s: float, y: np.ndarray) -> np.ndarray:
        """dy/ds [SI per metre]."""
        return self.derivatives(s, y)[0]

    def mach(self, y: np.ndarray) -> float:
        """Frozen Mach number u/sqrt(gamma R T), gamma = cp/(cp - R), of state y [-]."""
        n = self.n
        u, p, T = float(y[0]), float(y[1]), float(y[2])
        mdot_k = y[3:3 + n]
        Y = mdot_k / mdot_k.sum()
        T = min(max(T, TEMPERATURE_RANGE[0]), TEMPERATURE_RANGE[1])
        _, cp, R = self.thermo.frozen_properties(T, p, Y)
        return u / np.sqrt(cp / (cp - R) * R * T)

    def effective_mach(self, s: float, y: np.ndarray) -> float:
        """Effective Mach number M_e of the module docstring at (s, y) [-].

        M_e = 1 is the singular point of the ODEs; it is the frozen Mach
        number unless the source is a :class:`ManifoldSource`. One
        right-hand-side evaluation.
        """
        return float(np.sqrt(max(self.derivatives(s, y)[1], 0.0)))
