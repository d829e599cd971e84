"""Seed a map store from an earlier map's NetCDF file: extend a map without retrimming it.

A map file holds every variable of every point (:data:`~hyperascent.maps.variables.VARIABLES`),
so its finished points can go back into a store, and a larger grid built on
that store (more accelerations, another dynamic pressure) trims only the new
points. Along each line the copied points seed the warm starts and carry the
line's limit (``--stop-at-limit``) exactly as if this run had trimmed them.

Only a map of the same vehicle (``vehicle_file_hash``) and HyperAscent
version as the store is accepted: another version's physics may differ.
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING

import numpy as np

from hyperascent.maps.grid import DIMS
from hyperascent.maps.store import Store, StoreMismatchError
from hyperascent.maps.variables import VARIABLES

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["map_records", "seed_store", "seed_store_file"]

#: Statuses copied from a map: failed points are retried, as on resume.
SEEDED_STATUSES = ("trimmed", "infeasible", "interior")


def _value(kind: str, value):
    if kind == "float":
        return float(value)
    if kind == "int":
        return int(value)
    if kind == "bool":
        return bool(value)
    return str(value)


def map_records(ds: xr.Dataset) -> list[tuple[tuple, dict]]:
    """Return the finished points of a map dataset as (point, record) pairs.

    Parameters
    ----------
    ds : xarray.Dataset
        An operating map (:func:`~hyperascent.maps.build_map` or
        :func:`~hyperascent.maps.load_map`).

    Returns
    -------
    list of (tuple, dict)
        (q [Pa], fuel fraction [-], M [-], a [m/s^2]) and the point's
        variables, for every point whose status is trimmed, infeasible or interior.
    """
    axes = [np.asarray(ds[name].values, dtype=float) for name in DIMS]
    arrays = {v.name: np.asarray(ds[v.name].transpose(*DIMS).values) for v in VARIABLES}
    out = []
    for index in itertools.product(*(range(len(axis)) for axis in axes)):
        if str(arrays["status"][index]) not in SEEDED_STATUSES:
            continue
        point = tuple(float(axis[i]) for axis, i in zip(axes, index, strict=True))
        record = {v.name: _value(v.kind, arrays[v.name][index]) for v in VARIABLES}
        out.append((point, record))
    return out


def seed_store(store: Store, ds: xr.Dataset, source: str = "") -> int:
    """Copy the finished points of a map into a store; return how many were new.

    Parameters
    ----------
    store : Store
        The store of the run to come (open).
    ds : xarray.Dataset
        An earlier map of the same vehicle and HyperAscent version.
    source : str
        Where the map came from (kept as the points' ``run_id``, prefixed
        ``"seeded from "``).

    Returns
    -------
    int
        Points inserted; points the store already has are kept as they are.

    Raises
    ------
    StoreMismatchError
        If the map's ``vehicle_file_hash`` or ``hyperascent_version``
        attribute differs from the store's.
    """
    found = {key: str(ds.attrs.get(key, "")) for key in store.identity}
    if found != store.identity:
        raise StoreMismatchError(
            f"map {source or '(dataset)'} was built for vehicle file hash "
            f"{found['vehicle_file_hash'][:12] or '(none)'} with hyperascent "
            f"{found['hyperascent_version'] or '(none)'}; the store {store.path} is for "
            f"{store.identity['vehicle_file_hash'][:12]} with hyperascent "
            f"{store.identity['hyperascent_version']}: only a map of the same vehicle and "
            "version can seed it")
    return store.put_many(map_records(ds), run_id=f"seeded from {source}" if source else "seeded")


def seed_store_file(store_path, vehicle, seed_from) -> int:
    """Open (or create) the store file of ``vehicle`` and seed it from a map; return how many.

    Parameters
    ----------
    store_path : str or os.PathLike
        The SQLite store of the run to come.
    vehicle : hyperascent.Vehicle
        Its vehicle (name and ``file_hash``).
    seed_from : str, os.PathLike or xarray.Dataset
        The earlier map: a NetCDF file (:func:`~hyperascent.maps.load_map`) or a dataset.

    Returns
    -------
    int
        Points inserted (:func:`seed_store`).
    """
    from hyperascent.maps.netcdf import load_map

    is_dataset = hasattr(seed_from, "attrs")
    ds = seed_from if is_dataset else load_map(seed_from)
    with Store(store_path, vehicle.name, vehicle.file_hash) as opened:
        return seed_store(opened, ds, source="" if is_dataset else str(seed_from))
