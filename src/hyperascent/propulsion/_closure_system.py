"""The engine duct's ODE system with its right-hand side compiled (kernel: :mod:`._closure_kernel`).

:func:`~.combustor.integrate_duct` uses a :class:`ClosureSystem` instead of
the Python :class:`~._quasi1d.Quasi1DSystem` when the state observer and the
source are those of one :class:`~._engine_closure.DuctClosure` (the engine's
duct: :meth:`~._engine_closure.DuctClosure.compiled_system` builds it) and the
other inputs are of the kinds the kernel knows (a :class:`~.combustor.DuctArea`
or the constant-pressure area, constant or DuctArea hydraulic diameters,
constant wall heat flux, the closure's friction or a constant, uniform mass
additions). The equations, the tolerances and the values are those of the
Python path: only the number of Python calls per right-hand side changes. A
state Cantera would reject (T or the density not positive), the budget of
right-hand sides and a division by zero are handed to the Python path, which
raises what it always raised.
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

from hyperascent.constants import SUTHERLAND_BETA, SUTHERLAND_S
from hyperascent.gas.thermo import TEMPERATURE_RANGE
from hyperascent.propulsion import _closure_kernel as kernel
from hyperascent.propulsion._quasi1d import CanteraThermo, Quasi1DSystem
from hyperascent.propulsion.combustor import DuctArea

__all__ = ["ClosureSystem", "closure_system"]

_closure_derivatives = kernel.closure_derivatives


def _constant(value) -> float | None:
    """Return a constant input as a float; None for a callable (not compiled)."""
    if isinstance(value, Real) and not isinstance(value, bool):
        return float(value)
    return None


def _duct(value) -> DuctArea | None:
    """Return the DuctArea of ``value`` (one, or its bound ``hydraulic_diameter``), else None."""
    if type(value) is DuctArea:  # not a subclass: its methods could differ
        return value
    owner = getattr(value, "__self__", None)
    if type(owner) is DuctArea and getattr(value, "__func__", None) is \
            DuctArea.hydraulic_diameter:
        return owner
    return None


def closure_system(closure, thermo, area, hydraulic_diameter, friction_coefficient,
                   wall_heat_flux, streams, constant_pressure, functions):
    """Build a :class:`ClosureSystem` for these inputs of :func:`integrate_duct`, or None.

    Parameters
    ----------
    closure : DuctClosure
        The closure whose ``observe`` and ``source`` the integration uses.
    thermo : CanteraThermo
        The duct's thermo (its source the closure's).
    area : DuctArea or float
        The area argument (used only with ``constant_pressure`` False).
    hydraulic_diameter, friction_coefficient, wall_heat_flux : float or callable
        As given to :func:`integrate_duct` (D_h [m], cf [-], q_w [W/m^2]).
    streams : sequence of tuple
        (start [m], end [m], mdot' [kg/(m s)], mdot' Y_i [kg/(m s)], mdot' h0_i [W/m],
        mdot' u_i [N/m]) of each mass addition.
    constant_pressure : bool
        The constant-pressure variant.
    functions : tuple
        (area, D_h, cf, q_w, injection) callables of the Python path.

    Returns
    -------
    ClosureSystem or None
        None where an input is of a kind the kernel does not compile.
    """
    if not isinstance(thermo, CanteraThermo) or thermo.source_terms != closure.source:
        return None
    duct = None
    if not constant_pressure:
        duct = _duct(area)
        if duct is None:
            return None
    dh_duct = _duct(hydraulic_diameter)
    dh = _constant(hydraulic_diameter)
    q_w = _constant(wall_heat_flux)
    walls_on = closure.walls is not None and closure.walls_on
    if friction_coefficient == closure.friction:
        cf = closure.cf  # the closure's (observe updates it only with its walls on)
    else:
        cf = _constant(friction_coefficient)
        walls_on = False  # observe still runs, but its cf is not used
    if (dh_duct is None and dh is None) or q_w is None or cf is None:
        return None
    if closure.walls is not None and closure.walls_on and not walls_on:
        return None  # observe would update closure.cf from a friction not used: keep Python
    return ClosureSystem(closure, thermo, duct, dh_duct, dh, cf, q_w, walls_on, streams,
                         constant_pressure, functions)


class ClosureSystem(Quasi1DSystem):
    """A :class:`Quasi1DSystem` of the engine duct whose right-hand side is one compiled call.

    Built by :func:`closure_system`; the Python path (the functions of
    ``functions`` and the closure's ``observe`` as ``observer``) stays, for the
    cases handed to it (module docstring).

    Parameters
    ----------
    closure : DuctClosure
        The closure (its position, velocity, cf and table-lookup count are kept up to date).
    thermo : CanteraThermo
        The thermo.
    duct : DuctArea or None
        The area (None with ``constant_pressure``).
    dh_duct : DuctArea or None
        The duct whose D_h = 2 w h/(w + h) applies, or None for the constant ``dh``.
    dh, cf, q_w : float or None
        Constant D_h [m], cf [-] (when the closure's walls are off) and q_w [W/m^2].
    walls_on : bool
        The closure's wall friction (cf from the state).
    streams : sequence of tuple
        Mass additions (:func:`closure_system`).
    constant_pressure : bool
        The constant-pressure variant.
    functions : tuple
        (area, D_h, cf, q_w, injection) callables of the Python path.
    """

    def __init__(self, closure, thermo, duct, dh_duct, dh, cf, q_w, walls_on, streams,
                 constant_pressure, functions):
        super().__init__(thermo, *functions, constant_pressure)
        self.closure = closure
        self.observer = closure.observe
        self.walls_on = walls_on
        n = thermo.n
        species = thermo.species_thermo
        walls = closure.walls if walls_on else None
        nothing = np.zeros(0)
        reals = dict.fromkeys(kernel.REALS, 0.0)
        reals.update(
            window_start=-math.inf, window_end=math.inf,
            width=0.0 if duct is None else duct.width,
            dh_width=0.0 if dh_duct is None else dh_duct.width,
            hydraulic_diameter=math.nan if dh is None else dh, friction_coefficient=cf,
            wall_heat_flux=q_w, s_injector=closure.s_injector, s_ignition=closure.s_ignition,
            h_fuel=closure.h_fuel, seed=closure.seed, sutherland_beta=SUTHERLAND_BETA,
            sutherland_s=SUTHERLAND_S, gas_constant=species.gas_constant)
        if walls is not None:
            reals.update(walls_x0=walls.x0, walls_width=walls.width, x_lip=walls.x_lip,
                         wall_temperature=walls._wall_temperature)
        parts = {
            "reals": np.array([reals[name] for name in kernel.REALS]),
            "knots": nothing if duct is None else duct._knots,
            "heights": nothing if duct is None else duct._heights,
            "dh_knots": nothing if dh_duct is None else dh_duct._knots,
            "dh_heights": nothing if dh_duct is None else dh_duct._heights,
            "streams": np.array([[a, b, rate, rh, ru] for a, b, rate, _, rh, ru in streams]),
            "stream_fractions": np.array([rY for *_, rY, _rh, _ru in streams]),
            "mid_temperature": species.mid_temperature, "low": species.low,
            "high": species.high, "inverse_molar_masses": species.inverse_molar_masses,
            "h_element": closure.h_element,
            "body_x": nothing if walls is None else walls._body_x,
            "body_arc": nothing if walls is None else walls._body_arc,
            "cowl_xp": nothing if walls is None else walls._cowl_xp,
            "cowl_zp": nothing if walls is None else walls._cowl_zp,
            "side_xp": nothing if walls is None else walls._side_xp,
            "side_zp": nothing if walls is None else walls._side_zp,
            "x_nodes": closure.x_nodes, "h_air": closure.h_air, "t_grid": closure.T_grid,
            "log_p": closure._log_p, "t_air": closure._t_air, "progress": closure._progress,
        }
        arrays = [np.ravel(np.asarray(parts[name], dtype=float)) for name in kernel.PARTS]
        self._data = np.ascontiguousarray(np.concatenate(arrays))
        self._offsets = np.concatenate([[0], np.cumsum([a.size for a in arrays])]).astype(
            np.int64)
        self._flags = np.array([constant_pressure, walls_on, dh_duct is not None,
                                closure.i_h2o], dtype=np.int64)
        self._tables = (np.ascontiguousarray(closure.weights, dtype=float), closure._h2o_eq,
                        closure._rate, closure._slope, closure._y_nodes)
        self._inputs = (self._data, self._offsets, self._flags, *self._tables)
        if n != closure.n:
            raise ValueError("the thermo and the closure have different species")

    def set_window(self, start: float, end: float) -> None:
        """:meth:`Quasi1DSystem.set_window`, also in the packed inputs."""
        super().set_window(start, end)
        self._data[kernel.WINDOW_START] = self.window[0]
        self._data[kernel.WINDOW_END] = self.window[1]

    def _python_derivatives(self, s: float, y: np.ndarray):
        """Run the Python path: the closure's observe, then :meth:`Quasi1DSystem.derivatives`."""
        self.observer(s, y)
        return super().derivatives(s, y)

    def derivatives(self, s: float, y: np.ndarray):
        """dy/ds and M^2 at (s, y) (M_e^2 with the manifold source), in one compiled call."""
        if self.n_rhs >= self.max_rhs:
            return self._python_derivatives(s, y)  # raises StepBudgetError
        s = float(s)
        y = np.ascontiguousarray(y, dtype=float)
        try:
            out, mach2, ok, manifold, looked_up, cf = _closure_derivatives(s, y, *self._inputs)
        except ZeroDivisionError:
            ok = False
        if not ok:
            return self._python_derivatives(s, y)
        self.n_rhs += 1
        closure = self.closure
        closure.s = s
        closure.u = float(y[0])
        if self.walls_on:
            closure.cf = cf
        if looked_up:
            closure.n_lookups += 1
        if manifold:
            self.manifold = True
        return out, mach2

    def mach(self, y: np.ndarray) -> float:
        """Frozen Mach number of state y [-] (:meth:`Quasi1DSystem.mach`, compiled)."""
        mach, ok = kernel.frozen_mach(np.ascontiguousarray(y, dtype=float), self._data,
                                      self._offsets, *TEMPERATURE_RANGE)
        return mach if ok else super().mach(y)
