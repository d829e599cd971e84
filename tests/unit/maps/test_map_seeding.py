"""seed_store: a map file back into a store, so that a larger grid trims only its new points.

Trims come from ``map_toy_trim.toy_trim``, an analytic test double (not the
physics): these tests are about the bookkeeping of seeding.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from map_toy_trim import toy_trim

from hyperascent.maps import DIMS, VARIABLES, StoreMismatchError, build_map, load_map, save_map
from hyperascent.maps.seeding import map_records, seed_store
from hyperascent.maps.store import Store

SMALL = {"mach": [7.0, 8.0, 12.5], "acceleration": [0.0, 6.0, 8.0],
         "fuel_fraction": [0.5, 1.0], "dynamic_pressure": [100e3]}
#: SMALL extended along two axes: more accelerations and another dynamic pressure.
LARGE = {**SMALL, "acceleration": [0.0, 6.0, 8.0, 9.0, 10.0],
         "dynamic_pressure": [60e3, 100e3]}


def build(vehicle, grid, **kwargs):
    return build_map(vehicle, executor="serial", progress=False, trim_function=toy_trim,
                     stop_at_limit=True, **grid, **kwargs)


def values(ds):
    """The data variables without the wall-time ones (equal maps differ only there)."""
    return ds.drop_vars("trim_seconds").drop_attrs()


def open_store(path, vehicle):
    return Store(path, vehicle.name, vehicle.file_hash)


def test_map_records_equal_the_store_that_built_the_map(vehicle, tmp_path):
    store = tmp_path / "s.sqlite"
    ds = load_map(save_map(build(vehicle, SMALL, store=store), tmp_path / "m.nc"))
    with open_store(store, vehicle) as opened:
        stored = opened.records()
    records = dict(map_records(ds))
    assert records.keys() == stored.keys() and len(records) == 18
    for point, record in records.items():
        for variable in VARIABLES:
            a, b = record[variable.name], stored[point][variable.name]
            if variable.kind == "float":
                np.testing.assert_equal(a, b)  # NaN equals NaN
            else:
                assert a == b and type(a) is type(b), (point, variable.name)


def test_an_extended_grid_trims_only_its_new_points_and_equals_a_fresh_build(
        vehicle, calls, tmp_path):
    """Seeded points carry the warm starts and the line limits as if trimmed in this run."""
    small = build(vehicle, SMALL)
    calls()
    store = tmp_path / "s.sqlite"
    with open_store(store, vehicle) as opened:
        assert seed_store(opened, small, source="small.nc") == 18
        assert seed_store(opened, small) == 0  # already there: kept as they are
    extended = build(vehicle, LARGE, store=store)
    new_points = {point for point, _ in calls()}
    old_points = set(map(tuple, np.array(np.meshgrid(*(SMALL[d] for d in DIMS),
                                                     indexing="ij")).reshape(4, -1).T))
    assert new_points and not new_points & old_points
    assert extended.attrs["points_from_store"] == 18
    fresh = build(vehicle, LARGE)
    xr.testing.assert_identical(values(extended), values(fresh))
    beyond = extended["reason"].str.startswith("not trimmed: beyond").values
    assert beyond.any()  # the limit found in the small map stops the new accelerations
    with open_store(store, vehicle) as opened:
        runs = {r["run_id"] for p, r in opened.records().items() if p in old_points}
    assert runs == {"seeded from small.nc"}


def test_failed_points_are_not_seeded_and_are_trimmed_again(vehicle, calls, tmp_path,
                                                            monkeypatch):
    monkeypatch.setenv("MAP_TOY_FAIL_MACH", "8.0")
    small = build(vehicle, SMALL)
    assert small.attrs["points_failed"] == 6
    monkeypatch.delenv("MAP_TOY_FAIL_MACH")
    calls()
    store = tmp_path / "s.sqlite"
    with open_store(store, vehicle) as opened:
        assert seed_store(opened, small) == 12
    build(vehicle, SMALL, store=store)
    assert {point[2] for point, _ in calls()} == {8.0}


@pytest.mark.parametrize("key", ["vehicle_file_hash", "hyperascent_version"])
def test_a_map_of_another_vehicle_or_version_is_refused(vehicle, tmp_path, key):
    small = build(vehicle, SMALL)
    small.attrs[key] = "0.0.0-other"
    with open_store(tmp_path / "s.sqlite", vehicle) as opened:
        with pytest.raises(StoreMismatchError, match=r"map old\.nc .*only a map of the same"):
            seed_store(opened, small, source="old.nc")
        assert opened.count() == 0
