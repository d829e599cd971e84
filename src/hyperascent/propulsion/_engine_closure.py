"""Eq. (1) combustion closure and wall friction of the engine duct (kernel of :mod:`.engine`).

Eq. (1) of the paper (Torrez et al. 2011's closure): the mean species source of
a cross-section is the area mean of the local source,

    dY_k/ds = (1/u) <Ydot_k>(s),   <Ydot_k> = (1/A) ∬ Ydot_k(Z(x, y, z), c, p, T_a) dy dz

with x = s - s_inj the distance downstream of the injector row, Z(x, y, z) the
mixture fraction of the jet-in-crossflow model
(:class:`~hyperascent.propulsion.mixing.JetInCrossflow`) and Ydot_k the
Cantera-built progress-variable table (:class:`~hyperascent.chemistry.tables.ChemistryTable`).

Evaluation. The table is piecewise linear in Z between its nodes Z_i, so the
area mean is exactly a weighted sum over the nodes,

    <f(Z)> = sum_i w_i(x) f(Z_i),   w_i(x) = (1/A) ∬ phi_i(Z(x, y, z)) dy dz

with phi_i the hat function of node i. The weights are computed once per
solve on a set of x nodes (midpoint rule over one jet cell, the section being
N identical cells) and interpolated linearly in x between them (weights stay
non-negative, sum to 1 and keep the mean Z). Three closures share this form:

- ``"field"`` (default): w_i from the modelled Z field itself: Eq. (1) as the
  paper writes it, no presumed shape.
- ``"beta"``: w_i of a beta PDF with the section's mean and spatial variance
  of Z (:func:`~hyperascent.chemistry.tables.beta_pdf_weights`), the
  presumed-PDF form of the same mean.
- ``"mean"``: a delta PDF at the section mean (perfectly mixed section), for
  comparison: it shows how much the unmixedness matters.

No unmixing. Downstream of the injectors Z is a conserved scalar carried by
the flow and diffused by it, so its section variance cannot grow with x
(the segregation d/dx ∫ (Z - Z_mean)^2 dA <= 0 once all the fuel is in and no
fuel crosses the walls). The trajectory law applied up to the far wall, where
the image plume concentrates the fuel again, can make the modelled variance
rise (the mass reading of the Michigan case, docs/validation.md). The weights
are therefore built along x with the variance held at its running minimum:
where the field's variance V(x) exceeds the least V of the nodes upstream, the
field's deviations from the mean are scaled by sqrt(V_min/V(x)) (the mean, and
so the fuel, unchanged); the beta closure caps its variance the same way. The
field model conserves the fuel at every x (its section mean is constant), and
the constraint applies from the end of the fuel addition (the injection length:
within a port diameter of it the modelled variance first rises as the jet's
potential core spreads). No coefficient enters.

Ignition. The table's rate is zero at c = 0 (no radicals: its induction
chemistry is not resolved by c), and seeding c would skip the induction
period altogether, which decides whether a scram combustor burns at all at
low air temperature. The closure therefore applies the seed only downstream
of the ignition point s_ign, found with the induction integral of Livengood &
Wu (Proc. Combust. Inst. 5, 1955), I(s) = int_{s_inj}^{s} ds'/(u tau_ign) = 1,
where tau_ign is the table's ignition delay (time of the largest dc/dt of
the column, interpolated as the rate 1/tau_ign, bilinear in ln p and T_a) of
the most reactive mixture fraction present in the section (any node of
non-zero weight: the "most reactive mixture fraction" of autoignition in
non-premixed flows, Mastorakos, Prog. Energy Combust. Sci. 35, 2009). The
integral is taken along the non-reacting solution with the fuel added (the
induction period releases little heat).

Species sources. The section mean composition is the table's manifold
(the flamelet/progress-variable way: the unnormalised progress variable
C = Y_H2O carries the reaction, with the Eq. (1) source dC/dt = <dY_H2O/dt>,
and the species are looked up):

    Y_k = M_k(C, x, p, T_a) = sum_i w_i(x) Y_k(Z_i, c, p, T_a),   c = C/<Y_H2O,eq>(x, p, T_a)

(multilinear in c, ln p and T_a between the table's nodes). Its derivative
along the duct is the source handed to the ODEs, a
:class:`~hyperascent.propulsion._quasi1d.ManifoldSource`:

    dY_k/ds = (dM_k/dc) dc/ds + sum_i (dw_i/dx) Y_k(Z_i, c)
              + P_k dln p/ds + (G_k/((1 - Z) c_p,air(T_a))) dh/ds
    dc/ds   = (<dY_H2O/dt>/u - c d<Y_H2O,eq>/dx) / <Y_H2O,eq>

with P_k = dM_k/dln p and G_k = dM_k/dT_a at fixed C and x (through c as
well as through the nodes), and dT_a/dh from h_air(T_a) below (dh/ds and
dln p/ds come from the momentum and energy equations, which the ODE system
solves together with these terms: ``_quasi1d``, "Manifold sources"). Each node's
composition conserves the elements at its Z, and the element content is linear
in Z, so every term conserves the elements; the water terms reduce exactly to
dY_H2O/ds = <dY_H2O/dt>/u; and since every node is realisable
(Y_k >= 0) and the interpolation weights are non-negative, so is the mean
composition for c <= 1 (to the ODE error: the ODEs integrate its derivative).
An earlier form kept only the first two terms (the manifold at frozen p and T_a):
integrated across the burning zone, where p and T_a double
within a few centimetres, the transported radicals left the manifold and went
negative (Y_H = -0.0016, Y_O = -0.0023 at station 5 at flight Mach 8), and
their formation enthalpy released about 0.1 of the fuel's heating value that
no realisable mixture holds. The first version of all, the area mean of the
table's per-species sources, drove Y_O to -0.01.

Beyond the table. Outside its p and T_a ranges the manifold is held at the
edge values (P_k, G_k = 0 there). For c > 1 (more water than the section's
equilibrium, after a rise of T_a) the last progress interval is continued
linearly, for the composition and for the rate, which is negative there
(dissociation back towards c = 1); C and the elements stay exact.

Progress variable. c is taken uniform over the section (a delta PDF in c, as
:func:`~hyperascent.chemistry.tables.beta_pdf_average` does):
c = Y_H2O / <Y_H2O,eq>, with <Y_H2O,eq> the section mean of the equilibrium
water of the same table. The table's rate is zero at c = 0 (its induction
chemistry is not resolved by c), so the closure evaluates the rate (only
the rate: the composition is the manifold at the section's own c) at
max(c, c_seed) (``progress_seed``, 0.02 by default, below the first
interior c node (0.05) of the default table; a numerical seed, not a
physical coefficient: the ignition point comes from the induction integral
below).

Air temperature. The table is parametrised by the temperature T_a of the air
stream whose adiabatic mixture with hydrogen at the table's fuel temperature
T_f has the local enthalpy, h = Z h_f(T_f) + (1 - Z) h_air(T_a), the same for
every Z of the section. The duct's mean static enthalpy h(T, Y) (formation
enthalpy included) and its mean mixture fraction Z (the hydrogen element
mass fraction, since the air holds none) give
h_air(T_a) = (h - Z h_f)/(1 - Z), inverted on a tabulated h_air(T). Through
h the kinetic-energy changes of the duct flow (acceleration, deceleration)
reach the chemistry.

Combustion efficiency. eta_c = Y_H2O / Y_H2O,complete(Z) with
Y_H2O,complete = min(Z, Y_O2,air (1 - Z) 2 W_H2 / W_O2) W_H2O / W_H2, the water of
complete combustion of the reactant that runs out first: the fraction of the
fuel burnt when ER <= 1, the fraction of the oxygen burnt when ER > 1.
Dissociation keeps it below 1 even at equilibrium.

Heat-release fraction. eta_q = sum_k h_f,k (Y_u,k - Y_k) / sum_k h_f,k (Y_u,k - Y_c,k),
with h_f,k the formation enthalpies at 298.15 K, Y_u the unburnt mixture of air and
H2 at the same Z and Y_c its complete-combustion products (water from the
limiting reactant): the heat the mixture has released, against that of
complete combustion, both at the same temperature. Radicals (H, O, OH) hold
formation enthalpy, so with radicals present eta_q < eta_c.

Wall friction. Van Driest II (:mod:`hyperascent.gas.friction`, the paper's
method for the external surfaces, §II.C), each wall a turbulent flat plate
with the duct's mean state as edge state and an adiabatic (or given
temperature) wall: the body-side wall from the nose (running length the
arc length of the body-side polyline), the cowl and the sidewalls from the
cowl lip (station 1). The duct's cf is the perimeter mean
(w cf_body + w cf_cowl + 2 h cf_side)/(2 w + 2 h).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numba
import numpy as np

from hyperascent.chemistry.tables import (
    ChemistryTable,
    beta_pdf_weights,
    stoichiometric_mixture_fraction,
)
from hyperascent.constants import (
    AIR_MOLE_FRACTIONS,
    DEFAULT_MECHANISM,
    SUTHERLAND_BETA,
    SUTHERLAND_S,
)
from hyperascent.errors import InputError, require_in_range
from hyperascent.gas._friction_kernels import van_driest_ii_cf_scalar
from hyperascent.gas._species_kernels import cantera_accepts
from hyperascent.gas.mechanism import solution
from hyperascent.gas.species_thermo import SpeciesThermo
from hyperascent.propulsion._field_weights_kernel import field_weights
from hyperascent.propulsion._flamelet_kernel import (
    air_temperature_at,
    flamelet_source,
    manifold_source_along,
    node_weights_at,
)
from hyperascent.propulsion._quasi1d import ManifoldSource

__all__ = [
    "CLOSURES",
    "DuctClosure",
    "mixing_weights",
    "mixing_weights_along",
    "stoichiometric_fuel_air_ratio",
]

#: Closures of the cross-section mean (module docstring).
CLOSURES = ("field", "beta", "mean")
#: Default seed of the progress variable [-] (module docstring).
DEFAULT_PROGRESS_SEED = 0.02
#: Standard-state temperature of the formation enthalpies [K] (thermochemical convention).
REFERENCE_TEMPERATURE = 298.15


@lru_cache(maxsize=4)
def stoichiometric_fuel_air_ratio(mechanism: str = DEFAULT_MECHANISM) -> float:
    """Stoichiometric H2/air mass ratio of the project air, f_st = Z_st/(1 - Z_st) [-].

    0.029160 for the US 1976 air (argon included) of
    :data:`hyperascent.constants.AIR_MOLE_FRACTIONS`, from
    :func:`~hyperascent.chemistry.tables.stoichiometric_mixture_fraction`
    (Z_st = 0.028334); PHYSICS.md's 0.029359 is for O2 + 3.76 N2 air.
    """
    z_st = stoichiometric_mixture_fraction(mechanism)
    return z_st / (1.0 - z_st)


#: Midpoint-rule cells of the section field: across the height, and across one jet cell.
SECTION_CELLS = (160, 64)


def mixing_weights(jic, nodes: np.ndarray, x: float, closure: str, *,
                   ny: int = SECTION_CELLS[0], nz: int = SECTION_CELLS[1],
                   variance_cap: float = math.inf) -> np.ndarray:
    """Node weights w_i(x) of the section mean over the jet-in-crossflow Z field.

    Parameters
    ----------
    jic : JetInCrossflow
        The mixing model.
    nodes : numpy.ndarray
        Mixture-fraction nodes of the table [-], 0 to 1.
    x : float
        Distance downstream of the injector row [m], >= 0.
    closure : {"field", "beta", "mean"}
        Module docstring.
    ny, nz : int, optional
        Midpoint-rule cells across the height and across one jet cell.
    variance_cap : float, optional
        Largest section variance of Z [-] (module docstring, "No unmixing"); the
        field's deviations from its mean are scaled down to it.

    Returns
    -------
    numpy.ndarray
        (n_nodes,) weights, non-negative, sum 1.
    """
    return _weights_and_variance(jic, nodes, x, closure, ny, nz, variance_cap)[0]


def mixing_weights_along(jic, nodes: np.ndarray, x: np.ndarray, closure: str,
                         start: float = 0.0) -> np.ndarray:
    """Weights w_i at ascending distances x [m] with the section variance never rising.

    Module docstring, "No unmixing": from the first node at x >= ``start`` [m]
    (where all the fuel has entered: the injection length) each node's variance
    is capped at the least variance of the nodes from there to it.

    Returns
    -------
    numpy.ndarray
        (len(x), n_nodes) weights.
    """
    least, rows = math.inf, []
    for xi in np.asarray(x, dtype=float):
        w, variance = _weights_and_variance(jic, nodes, float(xi), closure, *SECTION_CELLS,
                                            least)
        if xi >= start:
            least = min(least, variance)
        rows.append(w)
    return np.array(rows)


def _weights_and_variance(jic, nodes, x, closure, ny, nz, variance_cap):
    """(weights, the section variance of Z before the cap [-]) at x [m]."""
    if closure == "field":
        y = (np.arange(ny) + 0.5) * (jic.height / ny)
        s = jic.jet_spacing
        z = jic.jet_positions[0] - 0.5 * s + (np.arange(nz) + 0.5) * (s / nz)
        field = jic.mixture_fraction(x, y[:, None], z[None, :]).ravel()
        # mean, variance, cap and hat-function weights: compiled, NumPy's sums to the bit
        return field_weights(np.ascontiguousarray(field, dtype=float),
                             np.ascontiguousarray(nodes, dtype=float), float(variance_cap))
    stats = jic.cross_section_statistics(x)
    variance = float(stats.variance)
    capped = 0.0 if closure == "mean" else min(variance, variance_cap,
                                               stats.mean * (1.0 - stats.mean))
    return np.asarray(beta_pdf_weights(nodes, stats.mean, capped), dtype=float), variance


class DuctClosure:
    """Sources of Eq. (1) and the wall friction of the duct, for :func:`integrate_duct`.

    Use ``observe`` as the ``state_observer``, ``source`` as ``source_terms``
    and ``friction`` as ``friction_coefficient`` of
    :func:`hyperascent.propulsion.combustor.integrate_duct`.

    Parameters
    ----------
    table : ChemistryTable
        The chemistry table (its species in the order of ``mechanism``).
    friction_walls : WallFriction or None
        The friction model; None: no friction.
    mechanism : str
        Cantera mechanism of the duct gas.
    """

    def __init__(self, table: ChemistryTable, friction_walls, mechanism: str):
        self.table = table
        self.walls = friction_walls
        self.gas = solution(mechanism)
        # Cantera's NASA-7 data, evaluated compiled (no Cantera state per right-hand side)
        self.species_thermo = SpeciesThermo.from_solution(self.gas)
        species = tuple(self.gas.species_names)
        if tuple(s.upper() for s in table.species) != tuple(s.upper() for s in species):
            raise InputError("table.species", table.species, f"the species of {mechanism}")
        self.n = len(species)
        self.W = np.asarray(self.gas.molecular_weights, dtype=float)
        n_h = np.array([self.gas.n_atoms(k, "H") for k in species], dtype=float)
        self.h_element = n_h * self.gas.atomic_weight("H") / self.W  # Z = sum_k Y_k * this
        self.i_h2o = species.index("H2O")
        self.i_o2 = species.index("O2")
        self.i_h2 = species.index("H2")
        self.gas.TPX = 300.0, 1e5, AIR_MOLE_FRACTIONS
        self.y_o2_air = float(self.gas.Y[self.i_o2])
        y_air = np.asarray(self.gas.Y, dtype=float)
        t_f = float(table.provenance.get("settings", {}).get("fuel_temperature_K", 300.0)) \
            if isinstance(table.provenance, dict) else 300.0
        self.gas.TPX = t_f, 1e5, "H2:1"
        self.h_fuel = float(self.gas.enthalpy_mass)
        self.y_fuel = np.asarray(self.gas.Y, dtype=float)
        self.y_air = y_air
        # formation enthalpies h_f,k = h_k(298.15 K) [J/kg] (ideal gas, NASA-7 convention)
        self.gas.TP = REFERENCE_TEMPERATURE, 1e5
        self.h_formation = np.asarray(self.gas.partial_molar_enthalpies, dtype=float) / self.W
        self.T_grid = np.linspace(200.0, 5000.0, 961)
        h_air = []
        for T in self.T_grid:
            self.gas.TPX = T, 1e5, AIR_MOLE_FRACTIONS
            h_air.append(self.gas.enthalpy_mass)
        self.h_air = np.asarray(h_air)
        self.nodes = np.asarray(table.mixture_fraction, dtype=float)
        self.i_table_h2o = table.species_index("H2O")
        # the mixing field: set by set_mixing
        self.s_injector = math.inf
        self.x_nodes = np.zeros(1)
        self.weights = np.zeros((1, self.nodes.size))
        self.seed = DEFAULT_PROGRESS_SEED
        self.s_ignition = -math.inf
        self.injection_length = 0.0
        with np.errstate(divide="ignore"):
            rate = np.where(np.isfinite(table.ignition_delay) & (table.ignition_delay > 0.0),
                            1.0 / table.ignition_delay, 0.0)
        self._ignition_rate = np.asarray(rate, dtype=float)
        # lookup arrays (the table's own nodes: multilinear in c, ln p, T_a, exact in Z)
        self._log_p = np.log(np.asarray(table.pressure, dtype=float))
        self._t_air = np.asarray(table.air_temperature, dtype=float)
        self._progress = np.asarray(table.progress, dtype=float)
        y_nodes = np.asarray(table.mass_fractions, dtype=float)
        self._y_nodes = np.ascontiguousarray(y_nodes)
        dc = np.diff(self._progress)[None, :, None, None, None]
        self._slope = np.ascontiguousarray(np.diff(y_nodes, axis=1) / dc)  # dY_k/dc
        self._rate = np.ascontiguousarray(table.progress_source, dtype=float)  # dY_H2O/dt
        self._h2o_eq = np.ascontiguousarray(
            table.mass_fractions[:, -1, :, :, table.species_index("H2O")], dtype=float)
        # the state seen last by observe
        self.s = 0.0
        self.cf = 0.0
        self.u = 1.0
        self.walls_on = friction_walls is not None
        self.n_lookups = 0
        # (T, p, Y bytes, h [J/kg]) of the clipped state observe set last (None: not set)
        self._clipped_state = None

    # ------------------------------------------------------------------ set-up

    def set_mixing(self, jic, s_injector: float, length: float, closure: str,
                   progress_seed: float, injection_length: float = 0.0) -> None:
        """Tabulate the node weights w_i(x) from the injector to ``length`` downstream [m]."""
        self.s_injector = float(s_injector)
        self.injection_length = float(injection_length)
        self.seed = float(progress_seed)
        x = np.concatenate([[0.0], np.geomspace(1e-3 * jic.diameter, max(length, 1e-6), 48)])
        self.x_nodes = x
        self.weights = mixing_weights_along(jic, self.nodes, x, closure,
                                            start=self.injection_length)

    def clear_mixing(self) -> None:
        """No fuel: the source is zero everywhere."""
        self.s_injector = math.inf

    def ignition_point(self, s, u, p, T_a) -> float:
        """Position s_ign [m] where the induction integral int ds/(u tau_ign) reaches 1.

        Parameters
        ----------
        s, u, p, T_a : array_like
            Positions [m] (ascending, from the injector on), velocity [m/s],
            pressure [Pa] and air temperature [K] of the non-reacting flow.

        Returns
        -------
        float
            s_ign [m]; ``inf`` if the integral stays below 1.
        """
        s, u, p, T_a = (np.broadcast_to(np.asarray(v, dtype=float), np.shape(s))
                        for v in (s, u, p, T_a))
        rate = np.array([self.ignition_rate(si - self.s_injector, pi, ti)
                         for si, pi, ti in zip(s, p, T_a, strict=True)]) / u
        integral = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s))])
        k = np.nonzero(integral >= 1.0)[0]
        if len(k) == 0:
            return math.inf
        k = int(k[0])
        if k == 0:
            return float(s[0])
        t = (1.0 - integral[k - 1]) / (integral[k] - integral[k - 1])
        return float(s[k - 1] + t * (s[k] - s[k - 1]))

    def ignition_point_along(self, frozen) -> float:
        """s_ign [m] along a fuelled, non-reacting duct solution (a ``DuctSolution``).

        The air temperature of each point is that of its mean state
        (:meth:`air_temperature`; the static temperature where no fuel is mixed yet).
        """
        Z = frozen.mass_fractions @ self.h_element
        T_a = [self.air_temperature(T, p, Y, z) if z > 0.0 else T
               for T, p, Y, z in zip(frozen.temperature, frozen.pressure,
                                     frozen.mass_fractions, Z, strict=True)]
        return self.ignition_point(frozen.distance, frozen.velocity, frozen.pressure, T_a)

    def ignition_rate(self, x: float, p: float, T_a: float) -> float:
        """1/tau_ign [1/s] of the most reactive mixture fraction present at x [m] downstream."""
        w = self.node_weights(max(x, 0.0))[0]
        lp = np.log(self.table.pressure)
        tp = np.asarray(self.table.air_temperature, dtype=float)
        i = int(np.clip(np.searchsorted(lp, math.log(p)) - 1, 0, lp.size - 2))
        j = int(np.clip(np.searchsorted(tp, T_a) - 1, 0, tp.size - 2))
        a = float(np.clip((math.log(p) - lp[i]) / (lp[i + 1] - lp[i]), 0.0, 1.0))
        b = float(np.clip((T_a - tp[j]) / (tp[j + 1] - tp[j]), 0.0, 1.0))
        r = self._ignition_rate
        rate = ((1 - a) * (1 - b) * r[:, i, j] + a * (1 - b) * r[:, i + 1, j]
                + (1 - a) * b * r[:, i, j + 1] + a * b * r[:, i + 1, j + 1])
        present = w > 1e-12
        return float(rate[present].max()) if present.any() else 0.0

    def set_ignition(self, s_ignition: float) -> None:
        """Position s_ign [m] downstream of which the seeded chemistry runs.

        Never upstream of the end of the fuel addition (s_inj + injection
        length): the mixing field holds the whole fuel flow, so burning
        while the fuel is still entering would overstate the mixed fuel.
        """
        self.s_ignition = max(float(s_ignition), self.s_injector + self.injection_length)

    # ------------------------------------------------------------------ helpers

    def node_weights(self, x: float) -> tuple[np.ndarray, np.ndarray]:
        """(w_i [-], dw_i/dx [1/m]) at distance x [m] downstream of the injectors.

        Linear in x between the mixing field's nodes, the last row and zero slope
        from the last node on (:func:`~._flamelet_kernel.node_weights_at`); the
        last row and zero slope before :meth:`set_mixing` (one node).
        """
        if self.x_nodes.size < 2:
            return self.weights[-1], np.zeros(self.nodes.size)
        return node_weights_at(x, self.x_nodes, self.weights)

    def mixture_fraction(self, Y: np.ndarray) -> float:
        """Mean mixture fraction: the H element mass fraction, Z = sum_k Y_k n_H,k W_H/W_k [-]."""
        return float(np.dot(Y, self.h_element))

    def air_temperature(self, T: float, p: float, Y: np.ndarray, Z: float) -> float:
        """T_a [K] of h_air(T_a) = (h(T, Y) - Z h_f)/(1 - Z) (module docstring)."""
        self.gas.TPY = T, p, np.clip(Y, 0.0, None)
        h_air = (self.gas.enthalpy_mass - Z * self.h_fuel) / (1.0 - Z)
        return float(np.interp(h_air, self.h_air, self.T_grid))

    def complete_water(self, Z) -> np.ndarray:
        """Y_H2O of complete combustion of the limiting reactant at mixture fraction Z [-]."""
        Z = np.asarray(Z, dtype=float)
        W_h2, W_o2, W_h2o = self.W[self.i_h2], self.W[self.i_o2], self.W[self.i_h2o]
        burnt_h2 = np.minimum(Z, self.y_o2_air * (1.0 - Z) * 2.0 * W_h2 / W_o2)
        return burnt_h2 * W_h2o / W_h2

    def efficiency(self, Y: np.ndarray) -> np.ndarray:
        """Combustion efficiency eta_c = Y_H2O / Y_H2O,complete(Z) of compositions Y [-]."""
        Y = np.atleast_2d(Y)
        Z = Y @ self.h_element
        full = self.complete_water(Z)
        with np.errstate(divide="ignore", invalid="ignore"):
            eta = np.where(full > 0.0, Y[:, self.i_h2o] / np.where(full > 0.0, full, 1.0), 0.0)
        return eta

    def heat_release(self, Y: np.ndarray) -> np.ndarray:
        """Heat-release fraction eta_q of compositions Y [-] (module docstring).

        eta_q = sum_k h_f,k (Y_u,k - Y_k) / sum_k h_f,k (Y_u,k - Y_c,k): the
        formation enthalpy released, against that of complete combustion of the
        limiting reactant, both at 298.15 K. Y_u is the unburnt mixture of the
        same mixture fraction (air and H2), Y_c its complete-combustion products.
        """
        Y = np.atleast_2d(Y)
        Z = Y @ self.h_element
        unburnt = Z[:, None] * self.y_fuel + (1.0 - Z)[:, None] * self.y_air
        water = self.complete_water(Z)
        W_h2, W_h2o = self.W[self.i_h2], self.W[self.i_h2o]
        complete = unburnt.copy()
        complete[:, self.i_h2] -= water * W_h2 / W_h2o
        complete[:, self.i_o2] -= water * (1.0 - W_h2 / W_h2o)
        complete[:, self.i_h2o] += water
        released = (unburnt - Y) @ self.h_formation
        full = (unburnt - complete) @ self.h_formation
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(full > 0.0, released / np.where(full > 0.0, full, 1.0), 0.0)

    # ------------------------------------------------------------------ the callables

    def observe(self, s: float, y: np.ndarray) -> None:
        """Record the position and update cf from the state y = [u, p, T, mdot_k]."""
        self.s = float(s)
        self.u = float(y[0])
        if self.walls is not None and self.walls_on:
            u, p, T = float(y[0]), float(y[1]), float(y[2])
            mdot_k = y[3:3 + self.n]
            Y = mdot_k / mdot_k.sum()
            # One state (T, p, Y clipped at 0) serves the wall friction here and
            # the air temperature of ``source`` at the same (T, p, Y) (its enthalpy kept).
            cp, cv, h = self._clipped_properties(T, p, Y)
            self._clipped_state = (T, p, Y.tobytes(), h)
            self.cf = self.walls.mean_cf_from(self.s, u, p, T, cp, cv)

    def friction(self, s: float) -> float:
        """Perimeter-mean Fanning cf at the state last observed [-]."""
        return self.cf

    def compiled_system(self, thermo, area, hydraulic_diameter, friction_coefficient,
                        wall_heat_flux, streams, constant_pressure, functions):
        """Build the duct ODEs with ``observe``, ``source`` and ``friction`` in one compiled call.

        :func:`~hyperascent.propulsion.combustor.integrate_duct` asks for it when
        ``observe`` is its state observer; None where an input is of a kind the
        kernel does not compile (the Python path then runs). Arguments: those of
        :func:`~._closure_system.closure_system`.
        """
        from hyperascent.propulsion._closure_system import closure_system  # imports this module

        return closure_system(self, thermo, area, hydraulic_diameter, friction_coefficient,
                              wall_heat_flux, streams, constant_pressure, functions)

    def air_temperature_slope(self, T: float, p: float, Y: np.ndarray, Z: float):
        """(T_a [K], dT_a/dh [K kg/J]) of the mean state, at fixed Z (module docstring).

        dT_a/dh = 1/((1 - Z) dh_air/dT) on the tabulated h_air(T) (linear between
        its nodes, as :meth:`air_temperature` interpolates); zero outside it.
        """
        h_air = (self._clipped_enthalpy(T, p, Y) - Z * self.h_fuel) / (1.0 - Z)
        return air_temperature_at(h_air, 1.0 - Z, self.h_air, self.T_grid)

    def _clipped_enthalpy(self, T: float, p: float, Y: np.ndarray) -> float:
        """h(T, p, max(Y, 0)) [J/kg]: the one observe kept if it set this state, else Cantera's."""
        state = self._clipped_state
        if state is not None and state[0] == T and state[1] == p and state[2] == Y.tobytes():
            return state[3]  # observe set this very state (walls on)
        return self._clipped_properties(T, p, Y)[2]

    def _clipped_properties(self, T: float, p: float, Y: np.ndarray) -> tuple[float, float, float]:
        """(cp, cv [J/(kg K)], h [J/kg]) of Cantera's ``TPY = T, p, max(Y, 0)``.

        Compiled (:class:`~hyperascent.gas.species_thermo.SpeciesThermo`: the same
        NASA-7 sums as Cantera's); a state Cantera would reject (T or the
        density not positive) is handed to it, to raise its own error.
        """
        clipped = np.maximum(Y, 0.0)
        total = float(clipped.sum())
        R = float(np.dot(clipped, self.species_thermo.inverse_molar_masses)) / total \
            if total > 0.0 else math.nan
        if not cantera_accepts(T, p, R):
            gas = self.gas
            gas.TPY = T, p, clipped
            return gas.cp_mass, gas.cv_mass, gas.enthalpy_mass
        return self.species_thermo.normalised(T, clipped)

    def source(self, T: float, p: float, Y: np.ndarray) -> ManifoldSource | np.ndarray:
        """Source of the section-mean composition on the manifold at the observed position.

        Returns
        -------
        ManifoldSource or numpy.ndarray
            dY_k/dt = rate_k + u (P_k dln p/ds + H_k dh/ds) [1/s] (module
            docstring, "Species sources"); zeros upstream of the ignition point.
        """
        x = self.s - self.s_injector
        if x < 0.0 or self.s < self.s_ignition:
            return np.zeros(self.n)
        Z = self.mixture_fraction(Y)
        if Z <= 0.0:
            return np.zeros(self.n)
        h_air = (self._clipped_enthalpy(T, p, Y) - Z * self.h_fuel) / (1.0 - Z)
        self.n_lookups += 1
        if self.x_nodes.size >= 2:  # air temperature, weights and lookup in one compiled call
            return ManifoldSource(*manifold_source_along(
                x, self.x_nodes, self.weights, h_air, 1.0 - Z, self.h_air, self.T_grid,
                math.log(p), float(Y[self.i_h2o]), self.seed, self.u, self._log_p, self._t_air,
                self._progress, self._h2o_eq, self._rate, self._slope, self._y_nodes))
        T_a, dT_a_dh = air_temperature_at(h_air, 1.0 - Z, self.h_air, self.T_grid)
        rate, per_p, per_t, _ = flamelet_source(
            *self.node_weights(x), math.log(p), T_a,
            float(Y[self.i_h2o]), self.seed, self.u, self._log_p, self._t_air,
            self._progress, self._h2o_eq, self._rate, self._slope, self._y_nodes)
        return ManifoldSource(rate, per_p, per_t * dT_a_dh)

    def manifold_at(self, s: float, p: float, h: float, Y: np.ndarray) -> np.ndarray:
        """Composition [-] of the manifold at position s [m], pressure p [Pa] and enthalpy h [J/kg].

        With the progress C = Y_H2O and the mixture fraction of Y; Y itself
        where the source is off (upstream of the ignition point: frozen flow).
        """
        x = s - self.s_injector
        Z = self.mixture_fraction(Y)
        if x < 0.0 or s < self.s_ignition or Z <= 0.0:
            return np.asarray(Y, dtype=float)
        T_a = float(np.interp((h - Z * self.h_fuel) / (1.0 - Z), self.h_air, self.T_grid))
        return flamelet_source(
            *self.node_weights(x), math.log(p), T_a,
            float(Y[self.i_h2o]), self.seed, 1.0, self._log_p, self._t_air,
            self._progress, self._h2o_eq, self._rate, self._slope, self._y_nodes)[3]

    def manifold(self, s: float, T: float, p: float, Y: np.ndarray) -> np.ndarray:
        """Composition M_k(C, x, p, T_a) of the manifold at duct position s [m] and state Y [-].

        The mean composition the closure keeps the flow on (after ignition,
        to the integration error); used by the tests.
        """
        x = s - self.s_injector
        Z = self.mixture_fraction(Y)
        T_a = self.air_temperature(T, p, Y, Z)
        return flamelet_source(
            *self.node_weights(max(x, 0.0)), math.log(p),
            T_a, float(Y[self.i_h2o]), self.seed, 1.0, self._log_p, self._t_air,
            self._progress, self._h2o_eq, self._rate, self._slope, self._y_nodes)[3]


class WallFriction:
    """Van Driest II skin friction of the duct walls (module docstring).

    Parameters
    ----------
    flowpath : Flowpath
        The vehicle flowpath.
    s_origin_x : float
        Body x of s = 0 of the duct [m] (x = s_origin_x - s).
    wall_temperature : float or None
        Wall temperature [K]; None: adiabatic wall.
    gas : cantera.Solution
        A gas of the duct mechanism (its state is overwritten).
    """

    def __init__(self, flowpath, s_origin_x: float, wall_temperature, gas):
        self.flowpath = flowpath
        self.x0 = float(s_origin_x)
        self.wall_temperature = wall_temperature
        # Checked once here: the right-hand side calls the unchecked scalar kernel.
        self._wall_temperature = (math.nan if wall_temperature is None else float(
            require_in_range("wall_temperature", wall_temperature, 1.0, 1e5, unit="K")))
        self.gas = gas
        body = np.asarray(flowpath.body_side, dtype=float)
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(body, axis=0).T))])
        self._body_x, self._body_arc = -body[:, 0], arc  # increasing -x
        self.x_lip = float(flowpath.stations[1])
        self.width = float(flowpath.width)
        # the walls of Flowpath.duct_height, as its np.interp calls take them
        self._cowl_xp = np.ascontiguousarray(-flowpath.cowl_inner[:, 0], dtype=float)
        self._cowl_zp = np.ascontiguousarray(flowpath.cowl_inner[:, 1], dtype=float)
        self._side_xp = np.ascontiguousarray(-flowpath.body_side[:, 0], dtype=float)
        self._side_zp = np.ascontiguousarray(flowpath.body_side[:, 1], dtype=float)

    def running_lengths(self, x: float) -> np.ndarray:
        """(body side, cowl, sidewall) running lengths at body x [m]."""
        body = float(np.interp(-x, self._body_x, self._body_arc))
        lip = max(self.x_lip - x, 1e-6)
        return np.array([body, lip, lip])

    def wall_cf(self, x: float, u: float, p: float, T: float, Y: np.ndarray) -> np.ndarray:
        """Fanning cf of the (body side, cowl, sidewall) walls at body x [m] [-].

        The cowl and the sidewalls have the same running length from the lip
        (:meth:`running_lengths`), so the same cf (:func:`_wall_cfs`).
        """
        self.gas.TPY = T, p, Y
        body, lip = _compiled(_wall_cfs, x, u, p, T, self.gas.cp_mass, self.gas.cv_mass,
                              self.x_lip, self._wall_temperature, SUTHERLAND_BETA,
                              SUTHERLAND_S, self._body_x, self._body_arc)
        return np.array([body, lip, lip])

    def mean_cf(self, s: float, u: float, p: float, T: float, Y: np.ndarray) -> float:
        """Perimeter mean (w cf_b + w cf_c + 2 h cf_s)/(2 w + 2 h) at duct position s [m]."""
        self.gas.TPY = T, p, Y
        return self.mean_cf_from(s, u, p, T, self.gas.cp_mass, self.gas.cv_mass)

    def mean_cf_from(self, s: float, u: float, p: float, T: float, cp: float,
                     cv: float) -> float:
        """:meth:`mean_cf` from the edge gas's specific heats (no Cantera call).

        The same arithmetic as :meth:`wall_cf` and :meth:`mean_cf`, for the
        right-hand side: one compiled call, in which the cowl and the sidewalls
        (the same running length from the lip) share one Van Driest II evaluation.

        Parameters
        ----------
        s : float
            Duct position [m].
        u, p, T : float
            Edge velocity [m/s], pressure [Pa] and temperature [K].
        cp, cv : float
            Specific heats of the edge gas at (T, p) [J/(kg K)].

        Returns
        -------
        float
            Perimeter-mean Fanning cf [-].
        """
        return _compiled(_mean_cf, self.x0 - s, u, p, T, cp, cv, self.width, self.x_lip,
                         self._wall_temperature, SUTHERLAND_BETA, SUTHERLAND_S,
                         self._body_x, self._body_arc, self._cowl_xp, self._cowl_zp,
                         self._side_xp, self._side_zp)


def _compiled(kernel, *args):
    """kernel(*args), a division by zero raised with the message of Python's float arithmetic."""
    try:
        return kernel(*args)
    except ZeroDivisionError:  # integrate_duct reports the message as the reason
        raise ZeroDivisionError("float division by zero") from None


@numba.njit(cache=True)
def _wall_cfs(x, u, p, T, cp, cv, x_lip, wall_temperature, sutherland_beta, sutherland_s,
              body_x, body_arc):
    """Van Driest II Fanning cf of the body side and of the walls from the lip at body x [m] [-].

    The running lengths of :meth:`WallFriction.running_lengths` (the body-side
    arc, x negated as it takes it; the distance from the cowl lip, at least
    1 micrometre), the edge gas from (u [m/s], p [Pa], T [K], cp, cv [J/(kg K)]),
    Sutherland's viscosity (US 1976 Eq. 51) and recovery factor 0.89.
    """
    R = cp - cv
    gamma = cp / (cp - R)
    rho = p / (R * T)
    mu = sutherland_beta * T**1.5 / (T + sutherland_s)  # US 1976 Eq. (51)
    mach = u / math.sqrt(gamma * R * T)
    body = np.interp(-x, body_x, body_arc)
    lip = max(x_lip - x, 1e-6)
    # Van Driest II (gas.friction.van_driest_ii_cf, recovery factor 0.89), unchecked kernel
    cf_body = van_driest_ii_cf_scalar(rho * u * body / mu, mach, T, wall_temperature, 0.89, gamma)
    cf_lip = van_driest_ii_cf_scalar(rho * u * lip / mu, mach, T, wall_temperature, 0.89, gamma)
    return cf_body, cf_lip


@numba.njit(cache=True)
def _mean_cf(x, u, p, T, cp, cv, width, x_lip, wall_temperature, sutherland_beta, sutherland_s,
             body_x, body_arc, cowl_xp, cowl_zp, side_xp, side_zp):
    """Perimeter mean (w cf_b + w cf_c + 2 h cf_s)/(2 w + 2 h) at body x [m] [-].

    cf from :func:`_wall_cfs`; the duct height h of ``Flowpath.duct_height`` from
    the wall polylines (x negated, as it takes them).
    """
    cf_body, cf_lip = _wall_cfs(x, u, p, T, cp, cv, x_lip, wall_temperature, sutherland_beta,
                                sutherland_s, body_x, body_arc)
    h = np.interp(-x, cowl_xp, cowl_zp) - np.interp(-x, side_xp, side_zp)
    return (width * cf_body + width * cf_lip + 2.0 * h * cf_lip) / (2.0 * width + 2.0 * h)
