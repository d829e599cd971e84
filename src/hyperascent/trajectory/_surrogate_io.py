"""The surrogate's tables and their file format (NetCDF through xarray).

Everything a :class:`~hyperascent.trajectory.surrogate.Surrogate` evaluates
from is in :class:`SurrogateTables`: the node axes, the polynomial
coefficients, the envelope, and the fitted data themselves (so that a loaded
surrogate can still be cross-validated or refitted). The file is a
self-describing NetCDF dataset, readable without HyperAscent:

* coordinates ``dynamic_pressure`` [Pa], ``fuel_fraction`` [1], ``mach`` [1],
  ``acceleration`` [m s-2] (the map's points the fit covers), ``power`` (k);
* ``coefficient_<variable>`` (dynamic_pressure, fuel_fraction, mach, power):
  c_k of y = Σ c_k t^k, t = (a − acceleration_center)/acceleration_scale
  (attributes of the file);
* ``max_acceleration_any`` and ``max_acceleration_<mode>`` (dynamic_pressure,
  fuel_fraction, mach) [m s-2], NaN where nothing trims;
* ``data_<variable>`` (..., acceleration): the trimmed values fitted, NaN at
  holes; ``point_mode`` (int8 flags, see its ``flag_meanings``);
* attributes: ``format`` = ``"hyperascent-surrogate"``, ``format_version``,
  ``fuel_capacity`` [kg], ``empty_mass`` [kg] (NaN if unknown; files before
  session 22 have none and read as NaN), ``degree``, ``scram_only``, the fitting package
  version and the source map's attributes prefixed ``map_`` (vehicle_name,
  vehicle_file_hash, hyperascent_version, created, run_id, ...).

Not pickle: a pickle runs code when read and breaks when the class changes.
"""

from __future__ import annotations

import importlib.util
import math
import os
from dataclasses import dataclass, field

import numpy as np

from hyperascent.errors import InputError

__all__ = ["AXES", "FORMAT", "FORMAT_VERSION", "MODE_CODES", "SurrogateTables", "read", "write"]

FORMAT = "hyperascent-surrogate"
#: 2: the coefficients are carried linearly across q (version 1 files, cubic across
#: q, would be read with a different interpolation than they were saved with).
FORMAT_VERSION = 2

#: point_mode flags: what the map says about each point.
MODE_CODES = {"not trimmed": 0, "scram": 1, "ram": 2, "no mode": 3, "unstart": 4}

#: The node axes of the tables, in their order (q, f, M).
AXES = ("dynamic_pressure", "fuel_fraction", "mach")
_UNITS = {"dynamic_pressure": "Pa", "fuel_fraction": "1", "mach": "1", "acceleration": "m s-2"}


@dataclass(frozen=True)
class SurrogateTables:
    """The arrays and options of one fitted surrogate (see the module notes for each field)."""

    dynamic_pressure: np.ndarray
    fuel_fraction: np.ndarray
    mach: np.ndarray
    acceleration: np.ndarray
    point_mode: np.ndarray
    data: dict
    coefficients: dict
    envelope: dict
    units: dict
    fuel_capacity: float
    degree: int
    scram_only: bool
    acceleration_center: float
    acceleration_scale: float
    provenance: dict = field(default_factory=dict)
    empty_mass: float = math.nan

    @property
    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q [Pa], f [-], M [-]) node axes."""
        return self.dynamic_pressure, self.fuel_fraction, self.mach


def _netcdf_value(value):
    """Attributes NetCDF can hold: str, int, float; anything else as text."""
    if isinstance(value, bool | np.bool_):
        return int(value)
    if isinstance(value, str | int | float | np.integer | np.floating):
        return value
    return str(value)


def write(tables: SurrogateTables, path, version: str, engine: str | None = None) -> None:
    """Write the tables to a NetCDF file (see the module notes).

    ``engine``: ``"netcdf4"`` or ``"scipy"`` (NetCDF-3, no extra package);
    default netCDF4 when it is installed, else scipy.
    """
    import xarray as xr

    lines = AXES
    points = (*AXES, "acceleration")
    data_vars = {}
    for name, c in tables.coefficients.items():
        data_vars[f"coefficient_{name}"] = ((*lines, "power"), c, {
            "long_name": f"c_k of {name} = sum c_k t^k", "units": tables.units.get(name, "")})
        data_vars[f"data_{name}"] = (points, tables.data[name], {
            "long_name": f"trimmed {name} fitted (NaN: not used)",
            "units": tables.units.get(name, "")})
    for key, envelope in tables.envelope.items():
        data_vars[f"max_acceleration_{key}"] = (lines, envelope, {
            "long_name": f"largest trimmed acceleration ({key} mode)"
            if key != "any" else "largest trimmed acceleration", "units": "m s-2"})
    data_vars["point_mode"] = (points, tables.point_mode.astype(np.int8), {
        "flag_values": np.array(list(MODE_CODES.values()), dtype=np.int8),
        "flag_meanings": " ".join(k.replace(" ", "_") for k in MODE_CODES)})
    coords = {name: (name, getattr(tables, name), {"units": _UNITS[name]})
              for name in points}
    coords["power"] = ("power", np.arange(tables.degree + 1))
    attrs = {
        "title": "HyperAscent surrogate of an operating map",
        "format": FORMAT, "format_version": FORMAT_VERSION,
        "fitted_with_hyperascent_version": version,
        "fuel_capacity": float(tables.fuel_capacity), "degree": int(tables.degree),
        "empty_mass": float(tables.empty_mass),
        "scram_only": int(tables.scram_only),
        "acceleration_center": float(tables.acceleration_center),
        "acceleration_scale": float(tables.acceleration_scale),
        # not "variables": scipy's NetCDF-3 writer keeps global attributes as attributes of
        # its file object, and one named "variables" replaces its table of variables
        "fitted_variables": " ".join(tables.coefficients),
        "modes": " ".join(k for k in tables.envelope if k != "any"),
        **{f"map_{k}": _netcdf_value(v) for k, v in tables.provenance.items()},
    }
    ds = xr.Dataset(data_vars, coords=coords, attrs=attrs)
    encoding = {name: {"_FillValue": None} for name in (*ds.data_vars, *ds.coords)}
    if engine is None:
        engine = "netcdf4" if importlib.util.find_spec("netCDF4") else "scipy"
    if engine not in ("netcdf4", "scipy"):
        raise InputError("engine", engine, '"netcdf4" or "scipy"')
    fmt = "NETCDF4" if engine == "netcdf4" else "NETCDF3_64BIT"
    ds.to_netcdf(os.fspath(path), engine=engine, format=fmt, encoding=encoding)


def read(path) -> SurrogateTables:
    """Read tables written by :func:`write`.

    Raises
    ------
    InputError
        If the file is missing or is not a HyperAscent surrogate file of this format version.
    """
    import xarray as xr

    path = os.fspath(path)
    if not os.path.isfile(path):
        raise InputError("path", path, "an existing surrogate file")
    try:
        with xr.open_dataset(path, mask_and_scale=False) as opened:
            ds = opened.load()
    except (OSError, ValueError) as error:
        raise InputError("path", path, f"a NetCDF surrogate file ({error})") from None
    version = int(ds.attrs.get("format_version", -1))
    if ds.attrs.get("format") != FORMAT or version != FORMAT_VERSION:
        raise InputError("path", path, f"a {FORMAT} file of format version {FORMAT_VERSION}"
                         + (f" (this one is version {version}: refit it from its map)"
                            if ds.attrs.get("format") == FORMAT else ""))
    names = str(ds.attrs.get("fitted_variables", ds.attrs.get("variables", ""))).split()
    modes = str(ds.attrs.get("modes", "")).split()

    def values(name):
        return np.asarray(ds[name].values, dtype=float)

    return SurrogateTables(
        dynamic_pressure=values("dynamic_pressure"), fuel_fraction=values("fuel_fraction"),
        mach=values("mach"), acceleration=values("acceleration"),
        point_mode=np.asarray(ds["point_mode"].values, dtype=np.int8),
        data={n: values(f"data_{n}") for n in names},
        coefficients={n: values(f"coefficient_{n}") for n in names},
        envelope={k: values(f"max_acceleration_{k}") for k in ("any", *modes)},
        units={n: str(ds[f"coefficient_{n}"].attrs.get("units", "")) for n in names},
        fuel_capacity=float(ds.attrs["fuel_capacity"]), degree=int(ds.attrs["degree"]),
        empty_mass=float(ds.attrs.get("empty_mass", math.nan)),
        scram_only=bool(int(ds.attrs["scram_only"])),
        acceleration_center=float(ds.attrs["acceleration_center"]),
        acceleration_scale=float(ds.attrs["acceleration_scale"]),
        provenance={k[len("map_"):]: (v.item() if isinstance(v, np.generic) else v)
                    for k, v in ds.attrs.items() if k.startswith("map_")},
    )
