"""Operating maps: trimmed grids in parallel, resumable through an SQLite store, NetCDF output.

:func:`build_map` trims the vehicle over a (dynamic pressure, fuel fraction,
Mach, acceleration) grid on any :class:`concurrent.futures.Executor` (local
processes by default, a Dask cluster, or in-process) and returns an
:class:`xarray.Dataset`; :class:`Store` keeps every finished trim;
:func:`save_map` and :func:`load_map` write and read the map as NetCDF;
:func:`seed_store` puts an earlier map's points back into a store, so that a
larger grid trims only its new points.
See ``docs/maps.md``.
"""

from __future__ import annotations

from hyperascent.maps.grid import DIMS, MapGrid, parse_axis
from hyperascent.maps.netcdf import MapFileError, load_map, save_map
from hyperascent.maps.runner import (
    DependencyError,
    WorkerError,
    build_map,
    dask_executor,
    map_dataset,
)
from hyperascent.maps.seeding import seed_store
from hyperascent.maps.store import Store, StoreError, StoreMismatchError
from hyperascent.maps.summary import MapSummary, format_summary, summarize
from hyperascent.maps.variables import VARIABLES

__all__ = [
    "DIMS",
    "VARIABLES",
    "DependencyError",
    "MapFileError",
    "MapGrid",
    "MapSummary",
    "Store",
    "StoreError",
    "StoreMismatchError",
    "WorkerError",
    "build_map",
    "dask_executor",
    "format_summary",
    "load_map",
    "map_dataset",
    "parse_axis",
    "save_map",
    "seed_store",
    "summarize",
]
