"""From an operating map (xarray.Dataset) to the surrogate's tables.

Which points are used: a point is *feasible* when its trim converged
(``status == "trimmed"``), its engine did not unstart, its mode is allowed
(``scram_only`` refuses ram) and its fuel flow is finite. Each variable is
fitted to the feasible points where it is finite. The axes are cut to the
nodes the feasible points cover (leading and trailing Mach numbers, fuel
fractions, dynamic pressures and accelerations where nothing is feasible are
dropped), so that the surrogate never extrapolates past the data.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from hyperascent.errors import InputError, require_in_range
from hyperascent.maps.grid import DIMS
from hyperascent.trajectory._surrogate_fit import fit_lines
from hyperascent.trajectory._surrogate_io import MODE_CODES, SurrogateTables

__all__ = ["DEFAULT_VARIABLES", "FUEL_CAPACITY_ATTR", "tables_from_map"]

#: Trim variables fitted by default (those of them the map holds).
DEFAULT_VARIABLES = ("fuel_mass_flow", "alpha", "equivalence_ratio", "elevon", "thrust",
                     "specific_impulse")

#: Dataset attribute holding the fuel mass of full tanks [kg].
FUEL_CAPACITY_ATTR = "fuel_capacity"
#: Dataset attribute holding the vehicle's mass with empty tanks [kg] (maps since session 22).
EMPTY_MASS_ATTR = "empty_mass"

_MAP = "an operating map (hyperascent.maps.runner.map_dataset)"


def _array(ds, name: str) -> np.ndarray:
    return np.asarray(ds[name].transpose(*DIMS).values)


def _fuel_capacity(ds, fuel_capacity) -> float:
    stored = ds.attrs.get(FUEL_CAPACITY_ATTR)
    if fuel_capacity is None and stored is None:
        raise InputError("fuel_capacity", None, f"a fuel mass of full tanks > 0 kg (the map has "
                         f"no '{FUEL_CAPACITY_ATTR}' attribute)")
    value = stored if fuel_capacity is None else fuel_capacity
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError("fuel_capacity", value, "a number > 0 kg") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError("fuel_capacity", value, "> 0 kg")
    if stored is not None and fuel_capacity is not None and not math.isclose(
            float(stored), value, rel_tol=1e-9):
        raise InputError("fuel_capacity", value, f"the map's own {FUEL_CAPACITY_ATTR} = "
                         f"{float(stored):.10g} kg (or leave it out)")
    return value


def _empty_mass(ds, empty_mass) -> float:
    """m_e [kg]: given, the map's attribute, or its preset's by file hash; NaN if none.

    Maps built before session 22 carry no ``empty_mass``; a map whose
    ``vehicle_file_hash`` is that of a preset (the shipped maps) has the preset's.
    """
    stored = ds.attrs.get(EMPTY_MASS_ATTR)
    if empty_mass is not None:
        value = float(require_in_range("empty_mass", empty_mass, 0.0, low_inclusive=False,
                                       unit="kg"))
        if stored is not None and not math.isclose(float(stored), value, rel_tol=1e-9):
            raise InputError("empty_mass", value, f"the map's own {EMPTY_MASS_ATTR} = "
                             f"{float(stored):.10g} kg (or leave it out)")
        return value
    if stored is not None:
        return float(stored)
    return _preset_empty_masses().get(ds.attrs.get("vehicle_file_hash"), math.nan)


@functools.lru_cache(maxsize=1)
def _preset_empty_masses() -> dict:
    """Vehicle-file hash -> empty mass [kg] of each preset (read once)."""
    from hyperascent.vehicle.vehicle import PRESETS, Vehicle

    vehicles = [Vehicle.from_preset(name) for name in PRESETS]
    return {v.file_hash: float(v.mass_properties(0.0).mass) for v in vehicles}


def _point_modes(ds, status: np.ndarray) -> np.ndarray:
    """Return the MODE_CODES flag of every point."""
    codes = np.zeros(status.shape, dtype=np.int8)
    trimmed = status == "trimmed"
    mode = _array(ds, "mode").astype(str) if "mode" in ds else np.full(status.shape, "")
    codes[trimmed] = MODE_CODES["no mode"]
    for name in ("scram", "ram", "unstart"):
        codes[trimmed & (mode == name)] = MODE_CODES[name]
    return codes


def _covered(feasible: np.ndarray, axis: int) -> slice:
    """Slice from the first to the last index along ``axis`` with a feasible point."""
    other = tuple(i for i in range(feasible.ndim) if i != axis)
    hit = np.nonzero(feasible.any(axis=other))[0]
    return slice(int(hit[0]), int(hit[-1]) + 1)


def tables_from_map(ds, *, fuel_capacity=None, degree: int = 2, scram_only: bool = False,
                    variables=None, empty_mass=None) -> SurrogateTables:
    """Classify the map's points, fit every variable and build the envelope.

    Parameters are those of :meth:`hyperascent.trajectory.surrogate.Surrogate.from_map`.
    """
    if not all(hasattr(ds, a) for a in ("dims", "attrs", "data_vars")):
        raise InputError("ds", type(ds).__name__, _MAP)
    missing = [d for d in DIMS if d not in ds.dims] + [
        v for v in ("status", "fuel_mass_flow") if v not in ds.data_vars]
    if missing:
        raise InputError("ds", f"a dataset without {', '.join(missing)}", _MAP)
    if isinstance(degree, bool) or not isinstance(degree, int | np.integer) or not 1 <= degree <= 3:
        raise InputError("degree", degree, "an integer in [1, 3]")
    for name in DIMS:
        axis = np.asarray(ds[name].values, dtype=float)
        if axis.ndim != 1 or not np.all(np.isfinite(axis)) or np.any(np.diff(axis) <= 0.0):
            raise InputError("ds", f"its {name} axis", f"{_MAP}: finite, strictly increasing axes")
    capacity = _fuel_capacity(ds, fuel_capacity)
    empty = _empty_mass(ds, empty_mass)
    codes = _point_modes(ds, _array(ds, "status").astype(str))
    if scram_only and not np.any(codes == MODE_CODES["scram"]):
        raise InputError("scram_only", True, "a map with scram-mode points (this one has none)")
    allowed = [MODE_CODES["scram"]] if scram_only else [
        MODE_CODES["scram"], MODE_CODES["ram"], MODE_CODES["no mode"]]
    feasible = np.isin(codes, allowed) & np.isfinite(_array(ds, "fuel_mass_flow").astype(float))
    if not feasible.any():
        raise InputError("ds", "a map with no feasible point", f"{_MAP} with at least one "
                         "trimmed point" + (" in scram mode" if scram_only else ""))
    cut = tuple(_covered(feasible, axis) for axis in range(4))
    feasible, codes = feasible[cut], codes[cut]
    axes = {name: np.asarray(ds[name].values, dtype=float)[c] for name, c in zip(DIMS, cut,
                                                                                  strict=True)}
    if variables is None:
        names = [v for v in DEFAULT_VARIABLES if v in ds.data_vars and np.any(
            feasible & np.isfinite(_array(ds, v).astype(float)[cut]))]
    else:
        names = list(dict.fromkeys(["fuel_mass_flow", *variables]))
        for v in names:
            if v not in ds.data_vars or ds[v].dtype.kind != "f":
                raise InputError("variables", v, "names of float variables of the map")
    a = axes["acceleration"]
    center = 0.5 * (a[0] + a[-1])
    scale = 0.5 * (a[-1] - a[0]) if a[-1] > a[0] else 1.0
    t = (a - center) / scale
    node_axes = (axes["dynamic_pressure"], axes["fuel_fraction"], axes["mach"])
    data, coefficients, units = {}, {}, {}
    for v in names:
        values = _array(ds, v).astype(float)[cut]
        values = np.where(feasible & np.isfinite(values), values, np.nan)
        if not np.isfinite(values).any():
            raise InputError("variables", v, "variables with a finite value at a feasible point")
        data[v] = values
        coefficients[v] = fit_lines(t, values, degree + 1, node_axes)
        units[v] = str(ds[v].attrs.get("units", ""))
    envelope = {"any": _largest(a, feasible)}
    for mode in ("scram", "ram"):
        in_mode = feasible & (codes == MODE_CODES[mode])
        if in_mode.any():
            envelope[mode] = _largest(a, in_mode)
    provenance = {k: v for k, v in ds.attrs.items() if isinstance(
        v, str | int | float | np.integer | np.floating) and not isinstance(v, bool)}
    return SurrogateTables(
        dynamic_pressure=node_axes[0], fuel_fraction=node_axes[1], mach=node_axes[2],
        acceleration=a, point_mode=codes, data=data, coefficients=coefficients,
        envelope=envelope, units=units, fuel_capacity=capacity, degree=int(degree),
        scram_only=bool(scram_only), acceleration_center=float(center),
        acceleration_scale=float(scale), provenance=provenance, empty_mass=empty)


def _largest(a: np.ndarray, where: np.ndarray) -> np.ndarray:
    """Largest a on each (q, f, M) line where ``where`` holds; NaN on lines without any."""
    return np.where(where.any(axis=-1), np.max(np.where(where, a, -np.inf), axis=-1), np.nan)
