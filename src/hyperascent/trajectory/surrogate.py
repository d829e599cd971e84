"""Response surfaces of an operating map, with its feasible envelope (paper §III.C–D, §IV.A).

:class:`Surrogate` turns the trimmed points of an operating map
(:func:`hyperascent.maps.runner.build_map`) into smooth functions of Mach
number M, acceleration a, fuel fraction f and dynamic pressure q, and
implements :class:`~hyperascent.trajectory.protocol.FuelFlowModel`. Details
and the reasons for each choice: docs/models/surrogate.md.

Fit. On each map line (fixed q, f, M) every trim variable y is a
least-squares polynomial in a, degree 2 by default (mdot_f is smooth and
convex in a, which the optimality condition ∂mdot_f/∂a = mdot_f/a of
Eq. (19) relies on; least squares because trims carry convergence noise):

    y(M, a, f, q) = Σ_k c_k(M, f, q) t^k,   t = (a − a_c) / a_h,

a_c, a_h the centre and half-width of the covered accelerations. Lines with
too few points borrow coefficients from their neighbours
(:mod:`~hyperascent.trajectory._surrogate_fit`). The c_k are interpolated over
(f, M) by tensor-product not-a-knot cubic splines (exact at the nodes, C2 in M,
exact for polynomials of degree <= 3) and linearly over q (:data:`AXIS_DEGREES`:
C0 in q, no overshoot between q lines). Gradients are the fit's analytic
derivatives.

Envelope. :meth:`Surrogate.max_acceleration`: the largest trimmed a of each
line, by a monotone C1 cubic (Fritsch–Carlson), NaN next to lines where
nothing trims; by engine mode. Above it the surfaces are the polynomials'
continuation: an optimiser must keep a <= max_acceleration. Unstart is never
feasible; ``scram_only=True`` makes ram infeasible too.

Fitting error. :meth:`Surrogate.cross_validation`: exact leave-one-out over
the trimmed points, per variable. Data polynomial in a (of the fitted
degree), cubic in M and f and linear in q are fitted to round-off (< 1e-12 relative); with
exp and sin terms in M and 13 Mach numbers 0.5 apart the error between nodes
is below 3e-5 relative (falling as ΔM^4: 3e-4 with 7, 1.5e-6 with 25).

No extrapolation: a query outside the covered ranges raises
:class:`~hyperascent.errors.InputError` naming the argument, its value and the range.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import InputError, require_in_range
from hyperascent.trajectory._surrogate_fit import FitError, fit_errors, vandermonde
from hyperascent.trajectory._surrogate_holdout import hold_out_errors
from hyperascent.trajectory._surrogate_interp import CardinalSpline, envelope_at
from hyperascent.trajectory._surrogate_io import AXES, SurrogateTables, read, write
from hyperascent.trajectory._surrogate_map import FUEL_CAPACITY_ATTR, tables_from_map
from hyperascent.trajectory._surrogate_modes import classify, first_true

__all__ = ["AXIS_DEGREES", "FUEL_CAPACITY_ATTR", "FitError", "Surrogate"]

#: Degree of the spline carrying the coefficients along (q, f, M). Linear in q:
#: maps hold a few dynamic pressures, unevenly spaced, and with the fuel flow of
#: the lower-q line continued above its envelope the cubic across q overshoots
#: (predicting MAX-1B's 75 kPa line from 50, 55, 60 and 100 kPa: 17.1 % RMS,
#: 69 % worst; linear: 3.7 %, 15 %; free-path re-trims between 75 and 100 kPa
#: 12-19 % below the cubic, within 1.1 % of the linear: docs/models/surrogate.md).
#: Cubic in f and M, whose nodes are evenly spaced (Mach hold-outs: cubic 1.6-3.8 %
#: RMS, linear 3.9-6.9 %).
AXIS_DEGREES = (1, 3, 3)


def _check(name: str, value, low: float, high: float, unit: str) -> np.ndarray:
    """Value as an array inside [low, high] (1e-12 relative slack, then clipped)."""
    slack = 1e-12 * max(1.0, abs(low), abs(high))
    try:  # the common case, cheaply; anything else gets require_in_range's message
        array = np.asarray(value, dtype=float)
        if np.all((array >= low - slack) & (array <= high + slack)):  # False for NaN
            return np.clip(array, low, high)
    except (TypeError, ValueError):
        pass
    words = f" {unit}" if unit else ""
    allowed = (f"{low:.10g}{words} (the surrogate's only value)" if low == high
               else f"[{low:.10g}, {high:.10g}]{words} (the range the surrogate covers)")
    array = require_in_range(name, value, low - slack, high + slack, allowed=allowed)
    return np.clip(array, low, high)


#: The spline axis of each variable a partial is taken along (None: the polynomial in a).
_DERIVATIVE_AXES = {"dynamic_pressure": 0, "fuel_fraction": 1, "mach": 2, "acceleration": None}


class Surrogate:
    """Response surfaces and feasible envelope fitted to an operating map.

    Build one with :meth:`from_map` or :meth:`load`. Every method takes
    array_like arguments that broadcast and returns arrays of the broadcast
    shape; SI units (M [-], a [m/s^2], f [-], q [Pa]).

    Attributes
    ----------
    fuel_capacity : float
        Fuel mass of full tanks [kg].
    empty_mass : float
        The vehicle's mass with empty tanks [kg] (for
        :func:`~hyperascent.trajectory.normal_balance.normal_balance`); NaN if
        unknown.
    mach_range, acceleration_range, fuel_fraction_range, dynamic_pressure_range : tuple
        (lowest, highest) values covered [-], [m/s^2], [-], [Pa]; equal ends
        for an axis the map holds at one value.
    dynamic_pressures : numpy.ndarray
        The map's dynamic-pressure nodes [Pa], ascending.
    fuel_fractions : numpy.ndarray
        The map's fuel-fraction nodes [-], ascending.
    variables : tuple of str
        The fitted variables (``fuel_mass_flow`` first).
    modes : tuple of str
        Engine modes with feasible points (``"scram"``, ``"ram"``), empty if
        the map records none.
    degree : int
        Degree of the polynomials in acceleration.
    scram_only : bool
        Whether ram points were treated as infeasible.
    provenance : dict
        The source map's attributes (vehicle_name, vehicle_file_hash,
        hyperascent_version, ...).
    """

    def __init__(self, tables: SurrogateTables):
        self._tables = tables
        self._splines = tuple(CardinalSpline(axis, degree) for axis, degree
                              in zip(tables.axes, AXIS_DEGREES, strict=True))
        self._cross_validation: dict | None = None

    @classmethod
    def from_map(cls, ds, *, fuel_capacity: float | None = None, degree: int = 2,
                 scram_only: bool = False, variables=None,
                 empty_mass: float | None = None) -> Surrogate:
        """Fit the response surfaces and envelope of an operating map.

        Parameters
        ----------
        ds : xarray.Dataset
            An operating map (:func:`hyperascent.maps.runner.map_dataset`):
            dims (dynamic_pressure, fuel_fraction, mach, acceleration),
            ``status``, ``fuel_mass_flow`` [kg/s], optionally ``mode`` and the
            other trim variables.
        fuel_capacity : float, optional
            Fuel mass of full tanks [kg], > 0. Required unless the map has the
            attribute ``fuel_capacity`` [kg]; if both are given they must agree.
        degree : int
            Degree of the least-squares polynomial in acceleration on each
            line, 1 to 3 (default 2: convex in a when c_2 > 0).
        scram_only : bool
            Treat ram-mode points as infeasible (the paper's scram map, §IV.B).
        variables : sequence of str, optional
            Float variables of the map to fit (``fuel_mass_flow`` always is).
            Default: those of fuel_mass_flow, alpha, equivalence_ratio,
            elevon, thrust, specific_impulse the map holds.
        empty_mass : float, optional
            The vehicle's mass with empty tanks [kg], > 0. Default: the map's
            attribute ``empty_mass`` (maps since session 22), else that of the
            preset whose vehicle-file hash the map has, else NaN; if given and
            the map has one, they must agree.

        Returns
        -------
        Surrogate

        Raises
        ------
        InputError
            If ``ds`` is not an operating map or has no feasible point, or
            ``fuel_capacity``, ``degree``, ``scram_only``, ``variables`` or
            ``empty_mass`` is invalid.
        """
        return cls(tables_from_map(ds, fuel_capacity=fuel_capacity, degree=degree,
                                   scram_only=scram_only, variables=variables,
                                   empty_mass=empty_mass))

    @classmethod
    def load(cls, path) -> Surrogate:
        """Read a surrogate written by :meth:`save` (NetCDF; see docs/models/surrogate.md).

        Parameters
        ----------
        path : str or os.PathLike
            The file.

        Raises
        ------
        InputError
            If the file is missing or is not a surrogate file of this format version.
        """
        return cls(read(path))

    def save(self, path, engine: str | None = None) -> None:
        """Write the surrogate (coefficients, envelope, fitted data, provenance) to NetCDF.

        Parameters
        ----------
        path : str or os.PathLike
            File to write (overwritten). :meth:`load` gives back a surrogate
            with identical results.
        engine : str, optional
            ``"netcdf4"`` or ``"scipy"`` (NetCDF-3); default netCDF4 when installed.
        """
        from hyperascent.maps.store import package_version

        write(self._tables, path, package_version(), engine=engine)

    # --- ranges and descriptions -------------------------------------------------------
    @property
    def fuel_capacity(self) -> float:  # noqa: D102 (documented on the class)
        return self._tables.fuel_capacity

    @property
    def empty_mass(self) -> float:  # noqa: D102
        return self._tables.empty_mass

    @property
    def mach_range(self) -> tuple[float, float]:  # noqa: D102
        return self._range(self._tables.mach)

    @property
    def acceleration_range(self) -> tuple[float, float]:  # noqa: D102
        return self._range(self._tables.acceleration)

    @property
    def fuel_fraction_range(self) -> tuple[float, float]:  # noqa: D102
        return self._range(self._tables.fuel_fraction)

    @property
    def dynamic_pressure_range(self) -> tuple[float, float]:  # noqa: D102
        return self._range(self._tables.dynamic_pressure)

    @property
    def dynamic_pressures(self) -> np.ndarray:  # noqa: D102
        return np.unique(np.asarray(self._tables.dynamic_pressure, dtype=float))

    @property
    def fuel_fractions(self) -> np.ndarray:  # noqa: D102
        return np.asarray(self._tables.fuel_fraction, dtype=float).copy()

    @property
    def variables(self) -> tuple[str, ...]:  # noqa: D102
        return tuple(self._tables.coefficients)

    @property
    def modes(self) -> tuple[str, ...]:  # noqa: D102
        return tuple(k for k in self._tables.envelope if k != "any")

    @property
    def degree(self) -> int:  # noqa: D102
        return self._tables.degree

    @property
    def scram_only(self) -> bool:  # noqa: D102
        return self._tables.scram_only

    @property
    def provenance(self) -> dict:  # noqa: D102
        return dict(self._tables.provenance)

    @staticmethod
    def _range(axis: np.ndarray) -> tuple[float, float]:
        return float(axis[0]), float(axis[-1])

    def __repr__(self) -> str:
        name = self._tables.provenance.get("vehicle_name", "?")
        return (f"Surrogate(vehicle={name!r}, mach={self.mach_range}, "
                f"dynamic_pressure={self.dynamic_pressure_range}, degree={self.degree}, "
                f"modes={self.modes}, scram_only={self.scram_only})")

    # --- evaluation ----------------------------------------------------------------------
    def _query(self, **values) -> tuple[tuple, dict]:
        """Check each argument against its range; return (broadcast shape, flat arrays)."""
        ranges = {"mach": (self.mach_range, ""), "acceleration": (self.acceleration_range,
                                                                   "m/s^2"),
                  "fuel_fraction": (self.fuel_fraction_range, ""),
                  "dynamic_pressure": (self.dynamic_pressure_range, "Pa")}
        checked = {k: _check(k, v, *ranges[k][0], ranges[k][1]) for k, v in values.items()}
        try:
            arrays = np.broadcast_arrays(*checked.values())
        except ValueError:
            shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in checked.items())
            raise InputError(next(iter(checked)), shapes, "arrays that broadcast together")\
                from None
        shape = arrays[0].shape
        return shape, {k: np.ravel(a) for k, a in zip(checked, arrays, strict=True)}

    def _variable(self, name: str) -> np.ndarray:
        if name not in self._tables.coefficients:
            raise InputError("name", name, f"one of {', '.join(self.variables)}")
        return self._tables.coefficients[name]

    def _coefficients(self, c: np.ndarray, q, f, M, derivative: int | None = None):
        """c_k at the queries, or its derivative along axis 0 (q), 1 (f) or 2 (M)."""
        weights = [s.derivative_weights(x) if i == derivative else s.weights(x)
                   for i, (s, x) in enumerate(zip(self._splines, (q, f, M), strict=True))]
        along_mach = np.tensordot(weights[2], c, axes=([1], [2]))  # (N, q, f, k)
        # stacked (1 x f) @ (f x k) and (1 x q) @ (q x k) products: 4-5x faster than einsum
        along_fuel = np.matmul(weights[1][:, None, None, :], along_mach)[:, :, 0, :]  # (N, q, k)
        return np.matmul(weights[0][:, None, :], along_fuel)[:, 0, :]

    def _t(self, a: np.ndarray) -> np.ndarray:
        return (a - self._tables.acceleration_center) / self._tables.acceleration_scale

    def evaluate(self, name: str, mach, acceleration, fuel_fraction, dynamic_pressure
                 ) -> np.ndarray:
        """Value of a fitted trim variable, y = Σ_k c_k(M, f, q) t^k.

        Parameters
        ----------
        name : str
            One of :attr:`variables` (``"fuel_mass_flow"`` [kg/s], ``"alpha"``
            [rad], ``"equivalence_ratio"`` [-], ``"elevon"`` [rad], ``"thrust"``
            [N], ``"specific_impulse"`` [s]).
        mach : array_like
            Flight Mach number [-], in :attr:`mach_range`.
        acceleration : array_like
            Acceleration along the flight path [m/s^2], in :attr:`acceleration_range`.
        fuel_fraction : array_like
            Fuel on board over the capacity [-], in :attr:`fuel_fraction_range`.
        dynamic_pressure : array_like
            q [Pa], in :attr:`dynamic_pressure_range`.

        Returns
        -------
        numpy.ndarray
            The variable in its map unit, broadcast shape. Above
            :meth:`max_acceleration` it is the fit's continuation, not data.

        Raises
        ------
        InputError
            If ``name`` is not fitted or an argument is outside its range.
        """
        c = self._variable(name)
        shape, x = self._query(mach=mach, acceleration=acceleration,
                               fuel_fraction=fuel_fraction, dynamic_pressure=dynamic_pressure)
        ck = self._coefficients(c, x["dynamic_pressure"], x["fuel_fraction"], x["mach"])
        powers = vandermonde(self._t(x["acceleration"]), c.shape[-1])
        return np.sum(ck * powers, axis=-1).reshape(shape)

    def gradient(self, name: str, mach, acceleration, fuel_fraction, dynamic_pressure
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Analytic partial derivatives (d/dM, d/da, d/df, d/dq) of :meth:`evaluate`.

        Σ_k c_k'(M, f, q) t^k along M, f, q (derivatives of the cardinal
        splines) and Σ_k k c_k t^(k-1) / a_h along a. Zero along an axis the
        map holds at one value.

        Parameters
        ----------
        name : str
            One of :attr:`variables`.
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).

        Returns
        -------
        tuple of numpy.ndarray
            (∂y/∂M [y], ∂y/∂a [y s^2/m], ∂y/∂f [y], ∂y/∂q [y/Pa]), y in its map unit.
        """
        c, shape, (q, f, M), powers = self._prepared(name, mach, acceleration, fuel_fraction,
                                                     dynamic_pressure)
        d_mach = np.sum(self._coefficients(c, q, f, M, 2) * powers, axis=-1)
        d_acc = self._slope(self._coefficients(c, q, f, M), powers)
        d_fuel = np.sum(self._coefficients(c, q, f, M, 1) * powers, axis=-1)
        d_q = np.sum(self._coefficients(c, q, f, M, 0) * powers, axis=-1)
        return tuple(g.reshape(shape) for g in (d_mach, d_acc, d_fuel, d_q))

    def _prepared(self, name: str, mach, acceleration, fuel_fraction, dynamic_pressure):
        """(coefficients, shape, (q, f, M) flat, powers of t) of a checked query."""
        c = self._variable(name)
        shape, x = self._query(mach=mach, acceleration=acceleration,
                               fuel_fraction=fuel_fraction, dynamic_pressure=dynamic_pressure)
        axes = (x["dynamic_pressure"], x["fuel_fraction"], x["mach"])
        return c, shape, axes, vandermonde(self._t(x["acceleration"]), c.shape[-1])

    def _slope(self, ck: np.ndarray, powers: np.ndarray) -> np.ndarray:
        """Σ_k k c_k t^(k-1) / a_h: the polynomial's slope in a."""
        k = np.arange(powers.shape[-1])
        slopes = np.concatenate([np.zeros((powers.shape[0], 1)), k[1:] * powers[:, :-1]],
                                axis=1)
        return np.sum(ck * slopes, axis=-1) / self._tables.acceleration_scale

    def derivative(self, name: str, along: str, mach, acceleration, fuel_fraction,
                   dynamic_pressure) -> np.ndarray:
        """One analytic partial derivative of :meth:`evaluate`, that of :meth:`gradient`.

        Parameters
        ----------
        name : str
            One of :attr:`variables`.
        along : str
            ``"mach"``, ``"acceleration"``, ``"fuel_fraction"`` or ``"dynamic_pressure"``.
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).

        Returns
        -------
        numpy.ndarray
            ∂y/∂(along) in the unit of :meth:`gradient`'s entry; only that one entry is
            computed (a quarter of its spline weights, or less).
        """
        return self.derivatives(((name, along),), mach, acceleration, fuel_fraction,
                                dynamic_pressure)[0]

    def derivatives(self, requests, mach, acceleration, fuel_fraction, dynamic_pressure
                    ) -> tuple[np.ndarray, ...]:
        """Several analytic partials of :meth:`evaluate` at the same points, in one query.

        Parameters
        ----------
        requests : sequence of (str, str)
            (name, along) pairs, as :meth:`derivative` takes them.
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).

        Returns
        -------
        tuple of numpy.ndarray
            Each request's :meth:`derivative`, in order. The points are checked once and
            the variables wanted along the same axis share one spline evaluation (their
            coefficients side by side).
        """
        axes = _DERIVATIVE_AXES
        for _name, along in requests:
            if along not in axes:
                raise InputError("along", along, "mach, acceleration, fuel_fraction or "
                                 "dynamic_pressure")
        tables = [self._variable(name) for name, _along in requests]
        shape, x = self._query(mach=mach, acceleration=acceleration,
                               fuel_fraction=fuel_fraction, dynamic_pressure=dynamic_pressure)
        q, f, M, t = (x["dynamic_pressure"], x["fuel_fraction"], x["mach"],
                      self._t(x["acceleration"]))
        out: list = [None] * len(requests)
        for along in dict.fromkeys(along for _name, along in requests):
            members = [i for i, (_name, a) in enumerate(requests) if a == along]
            sizes = [tables[i].shape[-1] for i in members]
            ck = self._coefficients(np.concatenate([tables[i] for i in members], axis=-1),
                                    q, f, M, axes[along])
            for i, part in zip(members, np.split(ck, np.cumsum(sizes)[:-1], axis=-1),
                               strict=True):
                powers = vandermonde(t, part.shape[-1])
                value = (self._slope(part, powers) if axes[along] is None
                         else np.sum(part * powers, axis=-1))
                out[i] = value.reshape(shape)
        return tuple(out)

    def fuel_mass_flow(self, mach, acceleration, fuel_fraction, dynamic_pressure) -> np.ndarray:
        """Fuel mass flow of the trimmed vehicle, mdot_f(M, a, f, q) [kg/s] (:meth:`evaluate`).

        Parameters
        ----------
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).
        """
        return self.evaluate("fuel_mass_flow", mach, acceleration, fuel_fraction,
                             dynamic_pressure)

    def fuel_mass_flow_gradient(self, mach, acceleration, fuel_fraction, dynamic_pressure
                                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(∂mdot_f/∂M [kg/s], ∂/∂a [kg/m], ∂/∂f [kg/s], ∂/∂q [kg/(s Pa)]), analytic.

        Parameters
        ----------
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).
        """
        return self.gradient("fuel_mass_flow", mach, acceleration, fuel_fraction,
                             dynamic_pressure)

    def max_acceleration(self, mach, fuel_fraction, dynamic_pressure, *,
                         mode: str | None = None) -> np.ndarray:
        """Largest acceleration at which the vehicle trims [m/s^2], NaN where it never trims.

        The largest trimmed a of each map line, interpolated along q, then f,
        then M by the monotone C1 cubic of Fritsch & Carlson (1980), so it
        equals the trimmed value at the nodes, stays between neighbouring
        node values and is NaN on any cell touching a line where nothing trims.

        Parameters
        ----------
        mach, fuel_fraction, dynamic_pressure : array_like
            M [-], f [-], q [Pa], in their ranges.
        mode : str, optional
            ``"scram"`` or ``"ram"`` (one of :attr:`modes`): the largest
            acceleration trimmed in that mode. Default: in any feasible mode.
        """
        key = "any" if mode is None else mode
        if key not in self._tables.envelope:
            raise InputError("mode", mode, f"None or one of {', '.join(self.modes) or '(none)'}")
        shape, x = self._query(mach=mach, fuel_fraction=fuel_fraction,
                               dynamic_pressure=dynamic_pressure)
        return envelope_at(self._tables.envelope[key], self._tables.axes,
                           x["dynamic_pressure"], x["fuel_fraction"], x["mach"]).reshape(shape)

    def feasible(self, mach, acceleration, fuel_fraction, dynamic_pressure) -> np.ndarray:
        """Whether a <= :meth:`max_acceleration` (False where nothing trims), bool array.

        Parameters
        ----------
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).
        """
        shape, x = self._query(mach=mach, acceleration=acceleration,
                               fuel_fraction=fuel_fraction, dynamic_pressure=dynamic_pressure)
        limit = self.max_acceleration(x["mach"], x["fuel_fraction"], x["dynamic_pressure"])
        with np.errstate(invalid="ignore"):
            return (x["acceleration"] <= limit).reshape(shape)

    def mode(self, mach, acceleration, fuel_fraction, dynamic_pressure) -> np.ndarray:
        """Engine mode of the trimmed vehicle: ``"scram"``, ``"ram"`` or ``""`` (infeasible).

        Scram where a <= max_acceleration(mode="scram"), else ram where
        a <= max_acceleration(mode="ram"): on a line the engine goes from
        scram at low fuel flow to ram at high (thermal choking, paper §II.E).
        A feasible point (a <= :meth:`max_acceleration`) above every per-mode
        envelope is in the last mode, ram: the envelopes are interpolated
        apart, and between a line whose top is ram and one with no ram point
        (its ram envelope NaN) the feasible one can exceed the scram one.
        The ram–scram boundary at a given a is the Mach number where this
        changes (:meth:`transition_mach`).

        Parameters
        ----------
        mach, acceleration, fuel_fraction, dynamic_pressure : array_like
            M [-], a [m/s^2], f [-], q [Pa], each in its range (they broadcast).

        Raises
        ------
        InputError
            If the map records no engine modes.
        """
        if not self.modes:
            raise InputError("mode", "unknown", "a surrogate of a map with engine modes")
        shape, x = self._query(mach=mach, acceleration=acceleration,
                               fuel_fraction=fuel_fraction, dynamic_pressure=dynamic_pressure)
        limits = {name: self.max_acceleration(x["mach"], x["fuel_fraction"],
                                              x["dynamic_pressure"], mode=name)
                  for name in self.modes}
        feasible = self.max_acceleration(x["mach"], x["fuel_fraction"], x["dynamic_pressure"])
        return classify(x["acceleration"], limits, feasible).reshape(shape)

    def transition_mach(self, acceleration, fuel_fraction, dynamic_pressure) -> np.ndarray:
        """Mach number where the engine, flown at constant a, f, q, first turns scram [-].

        The lowest M in :attr:`mach_range` with :meth:`mode` ``"scram"``, NaN
        if the mode is scram already at the lowest Mach number or never: a
        scan of 32 points per Mach interval of the map, then bisection (to
        1e-10) on a <= max_acceleration(mode="scram"), which is continuous
        inside a cell and starts at a node next to a cell with no scram points.

        Parameters
        ----------
        acceleration, fuel_fraction, dynamic_pressure : array_like
            a [m/s^2], f [-], q [Pa], in their ranges.

        Raises
        ------
        InputError
            If the map has no ram and scram points both.
        """
        if set(self.modes) != {"scram", "ram"}:
            raise InputError("mode", " ".join(self.modes) or "unknown",
                             "a surrogate of a map with both ram and scram points")
        shape, x = self._query(acceleration=acceleration, fuel_fraction=fuel_fraction,
                               dynamic_pressure=dynamic_pressure)
        out = np.full(x["acceleration"].size, np.nan)
        for i, (a, f, q) in enumerate(zip(x["acceleration"], x["fuel_fraction"],
                                          x["dynamic_pressure"], strict=True)):
            def scram(M, a=a, f=f, q=q):
                limit = self.max_acceleration(M, f, q, mode="scram")
                with np.errstate(invalid="ignore"):
                    return a <= limit

            out[i] = first_true(scram, self._tables.mach)
        return out.reshape(shape)

    # --- fitting error ----------------------------------------------------------------------
    def cross_validation(self) -> dict[str, FitError]:
        """Leave-one-out error of every fitted variable over its trimmed points.

        Each trimmed point is left out in turn, its line refitted (the whole
        grid when the line falls below degree + 1 points and borrows
        coefficients) and the point predicted; exact leave-one-out of this
        surrogate, computed once and cached.

        Returns
        -------
        dict of str to FitError
            Per variable: absolute and relative (to the variable's RMS) RMS and max errors.
        """
        if self._cross_validation is None:
            tables = self._tables
            self._cross_validation = fit_errors(tables.data, self._t(tables.acceleration),
                                                tables.degree + 1, tables.axes)
        return dict(self._cross_validation)

    def hold_out(self, axis: str = "dynamic_pressure", name: str = "fuel_mass_flow"
                 ) -> dict[float, FitError]:
        """Error between the map's lines: each interior line of one axis predicted without it.

        The line (all its fuel fractions and Mach numbers, say, for a dynamic
        pressure) is removed, the map refitted and the line's trimmed points
        predicted: the interpolation error at twice the node spacing there,
        which :meth:`cross_validation` (whose left-out points are predicted by
        their own line) does not see. Not cached.

        Parameters
        ----------
        axis : str
            ``"dynamic_pressure"``, ``"fuel_fraction"`` or ``"mach"``.
        name : str
            One of :attr:`variables`.

        Returns
        -------
        dict of float to FitError
            Node value [Pa or -] -> the error over that line's points; empty if
            the axis has fewer than three nodes.
        """
        if axis not in AXES:
            raise InputError("axis", axis, f"one of {', '.join(AXES)}")
        self._variable(name)  # an unknown name raises InputError
        tables = self._tables
        return hold_out_errors(tables.data[name], self._t(tables.acceleration),
                               tables.degree + 1, tables.axes, AXIS_DEGREES, AXES.index(axis))
