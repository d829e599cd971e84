"""build_map: datasets, warm starts, resume after kill -9, concurrent runs, executors.

Trims come from ``map_toy_trim.toy_trim``, an analytic test double (not the
physics): these tests are about the runner's bookkeeping.
"""

from __future__ import annotations

import itertools
import math
import multiprocessing
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from concurrent.futures import Executor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from map_toy_trim import CONTROLS, solution, toy_trim

import hyperascent as ha
from hyperascent.aero.coefficients import planform_area
from hyperascent.errors import InputError
from hyperascent.maps import (
    DIMS,
    VARIABLES,
    DependencyError,
    StoreMismatchError,
    WorkerError,
    build_map,
    summarize,
)
from hyperascent.maps import runner as runner_module
from hyperascent.maps.store import Store

HERE = Path(__file__).resolve().parent
GRID = {"mach": [7.0, 8.0, 12.5], "acceleration": [0.0, 2.0, 6.0],
        "fuel_fraction": [0.0, 0.5, 1.0], "dynamic_pressure": [60e3, 100e3]}  # 54 points


def build(vehicle, **kwargs):
    options = {"executor": "serial", "progress": False, "trim_function": toy_trim, **GRID}
    options.update(kwargs)
    return build_map(vehicle, **options)


def values(ds):
    """The data variables without the wall-time ones (equal maps differ only there)."""
    return ds.drop_vars("trim_seconds").drop_attrs()


def test_dataset_layout_attributes_and_provenance(vehicle):
    ds = build(vehicle)
    assert tuple(ds.sizes) == DIMS
    assert ds.sizes == {"dynamic_pressure": 2, "fuel_fraction": 3, "mach": 3, "acceleration": 3}
    for name in GRID:
        assert ds[name].values.tolist() == GRID[name]
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    for v in VARIABLES:
        assert ds[v.name].dims == DIMS
        assert ds[v.name].attrs["long_name"]
        if v.kind in ("float", "int"):
            assert ds[v.name].attrs["units"]
    assert ds["converged"].dtype == bool
    assert ds["evaluations"].dtype == np.int32
    assert ds["mode"].dtype.kind == "U"
    assert ds["altitude"].dims == ("dynamic_pressure", "mach")
    assert ds.attrs["vehicle_name"] == "MAX-1A"
    assert ds.attrs["vehicle_file_hash"] == vehicle.file_hash
    assert ds.attrs["fuel_capacity"] == 23800.0  # Table 1, read by trajectory.Surrogate
    assert ds.attrs["empty_mass"] == 19300.0  # Table 1: 43 100 kg full less the fuel
    assert ds.attrs["hyperascent_version"] == ha.__version__
    assert ds.attrs["created"].startswith("20")
    assert ds.attrs["points_total"] == 54
    assert ds.attrs["points_trimmed"] + ds.attrs["points_infeasible"] == 54


def test_values_equal_the_per_point_results(vehicle):
    ds = build(vehicle, warm_start=False)
    area = planform_area(vehicle.mesh())
    for q in GRID["dynamic_pressure"]:
        for fuel in GRID["fuel_fraction"]:
            for mach in GRID["mach"]:
                for a in GRID["acceleration"]:
                    r = toy_trim(vehicle, mach=mach, dynamic_pressure=q, acceleration=a,
                                 fuel_fraction=fuel)
                    at = ds.sel(dynamic_pressure=q, fuel_fraction=fuel, mach=mach,
                                acceleration=a)
                    assert bool(at.converged) == r.converged
                    assert str(at.reason.values) == r.reason
                    assert str(at.mode.values) == r.engine.mode
                    assert int(at.evaluations) == r.evaluations
                    for name in (*CONTROLS, "fuel_mass_flow"):
                        assert float(at[name]) == getattr(r, name)
                    for name in ("thrust", "specific_impulse", "mach_4", "oxygen_fraction_5",
                                 "combustion_efficiency", "mass_capture_ratio"):
                        assert float(at[name]) == getattr(r.engine, name)
                    assert float(at.altitude) == pytest.approx(r.condition.altitude, rel=1e-12)
                    external = r.forces.components["external"][0]
                    drag = -(external[0] * math.cos(r.alpha) + external[2] * math.sin(r.alpha))
                    assert float(at.drag_coefficient) == pytest.approx(drag / (q * area),
                                                                        rel=1e-12)
                    total = r.forces.force_b
                    net = -(total[0] * math.cos(r.alpha) + total[2] * math.sin(r.alpha))
                    assert float(at.net_drag_coefficient) == pytest.approx(net / (q * area),
                                                                            rel=1e-12)
                    assert float(at.residual_speed_rate) == r.residual["speed_rate"]


def test_infeasible_points_are_counted_by_reason(vehicle):
    summary = summarize(build(vehicle))
    unstart = "engine: unstart (inlet) (nan residual)"
    assert summary.infeasible == {unstart: 6}  # M 12.5 with a = 6, 2 q x 3 fuel
    assert summary.trimmed == 48 and summary.failed == {}


def test_warm_start_passes_the_previous_points_result(vehicle, calls):
    build(vehicle)
    log = calls()
    assert len(log) == 54
    by_point = dict(log)
    for q in GRID["dynamic_pressure"]:
        for fuel in GRID["fuel_fraction"]:
            for mach in GRID["mach"]:
                line = [(q, fuel, mach, a) for a in GRID["acceleration"]]
                assert by_point[line[0]] is None
                for previous, point in itertools.pairwise(line):
                    expected = solution(previous[2], previous[0], previous[3], previous[1])
                    assert by_point[point] == pytest.approx(expected, abs=0.0)
    build(vehicle, warm_start=False)
    assert all(start is None for _, start in calls())


def test_warm_start_skips_failed_points(vehicle, calls, monkeypatch):
    monkeypatch.setenv("MAP_TOY_FAIL_MACH", "8.0")
    ds = build(vehicle, line="mach", acceleration=[1.0], fuel_fraction=[1.0],
               dynamic_pressure=[100e3])
    by_point = dict(calls())
    assert by_point[(100e3, 1.0, 12.5, 1.0)] == pytest.approx(solution(7.0, 100e3, 1.0, 1.0))
    failed = ds.sel(mach=8.0).squeeze()
    assert str(failed.status.values) == "failed"
    assert str(failed.reason.values) == "failed: RuntimeError: toy failure at Mach 8.0"
    assert not bool(failed.converged) and math.isnan(float(failed.alpha))
    assert summarize(ds).failed == {"failed: RuntimeError: toy failure at Mach 8.0": 1}


def test_failed_points_are_not_stored_and_are_retried(vehicle, calls, monkeypatch, tmp_path):
    store = tmp_path / "s.sqlite"
    monkeypatch.setenv("MAP_TOY_FAIL_MACH", "8.0")
    first = build(vehicle, store=store)
    assert first.attrs["points_failed"] == 18
    calls()
    monkeypatch.delenv("MAP_TOY_FAIL_MACH")
    second = build(vehicle, store=store)
    assert {p[2] for p, _ in calls()} == {8.0}
    assert second.attrs["points_failed"] == 0 and second.attrs["points_computed"] == 18
    xr.testing.assert_identical(values(second), values(build(vehicle)))


def test_rerun_computes_nothing(vehicle, calls, tmp_path):
    store = tmp_path / "s.sqlite"
    first = build(vehicle, store=store)
    assert len(calls()) == 54
    second = build(vehicle, store=store)
    assert calls() == []
    assert second.attrs["points_from_store"] == 54 and second.attrs["points_computed"] == 0
    xr.testing.assert_identical(values(first), values(second))
    xr.testing.assert_identical(first.trim_seconds.drop_attrs(), second.trim_seconds.drop_attrs())


def _script(store: Path, executor: str) -> str:
    return textwrap.dedent(f"""
        import os
        import sys
        os.environ["MAP_TOY_MAIN_PID"] = str(os.getpid())
        sys.path.insert(0, {str(HERE)!r})
        import hyperascent as ha
        from hyperascent.maps import build_map
        from map_toy_trim import toy_trim
        grid = {GRID!r}
        build_map(ha.Vehicle.from_preset("max1a"), **grid, store={str(store)!r},
                  executor={executor!r}, workers=2, progress=False, trim_function=toy_trim)
    """)


def _alive(pid: int) -> bool:
    """Whether a process runs (a zombie, exited but not reaped by its new parent, does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    try:
        return stat.read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


@pytest.mark.parametrize("how", ["serial", "process worker", "process main"])
def test_kill_9_then_resume_recomputes_nothing_and_matches(vehicle, calls, tmp_path,
                                                           monkeypatch, how):
    store = tmp_path / "s.sqlite"
    executor = how.split()[0]
    monkeypatch.setenv("MAP_TOY_KILL_AFTER", "20")
    if how == "process main":
        monkeypatch.setenv("MAP_TOY_KILL_PARENT", "1")
    run = subprocess.run([sys.executable, "-c", _script(store, executor)], capture_output=True,
                         text=True, env=os.environ.copy(), check=False, timeout=120)
    if how == "process worker":  # the run stops with a one-line error; the store keeps its points
        assert run.returncode != 0 and "WorkerError" in run.stderr
    else:
        assert run.returncode == -signal.SIGKILL
    monkeypatch.delenv("MAP_TOY_KILL_AFTER")
    monkeypatch.delenv("MAP_TOY_KILL_PARENT", raising=False)
    with Store(store, vehicle.name, vehicle.file_hash) as s:
        records = s.records()
    if how == "process main":  # the orphaned workers notice and exit (they do not hang)
        workers = {int(r["worker"].rsplit(":", 1)[1]) for r in records.values()}
        deadline = time.monotonic() + 60.0
        while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not any(_alive(pid) for pid in workers)
        with Store(store, vehicle.name, vehicle.file_hash) as s:
            records = s.records()
    first_calls = calls()
    finished = set(records)
    assert 0 < len(finished) < 54
    assert finished <= {p for p, _ in first_calls}
    if executor == "serial":
        assert len(finished) == 20

    resumed = build(vehicle, store=store)
    second_calls = {p for p, _ in calls()}
    assert second_calls.isdisjoint(finished)  # no finished point is recomputed
    assert second_calls | finished == set(resumed.pipe(_points))
    assert resumed.attrs["points_computed"] == 54 - len(finished)
    xr.testing.assert_identical(values(resumed), values(build(vehicle)))


def _points(ds):
    return {(q, f, m, a) for q in ds.dynamic_pressure.values.tolist()
            for f in ds.fuel_fraction.values.tolist() for m in ds.mach.values.tolist()
            for a in ds.acceleration.values.tolist()}


def _concurrent_run(store: str, go) -> None:
    go.wait()
    build(ha.Vehicle.from_preset("max1a"), store=store)


def test_two_concurrent_runs_on_one_store(vehicle, calls, tmp_path, monkeypatch):
    store = str(tmp_path / "s.sqlite")
    monkeypatch.setenv("MAP_TOY_SLEEP", "0.005")
    context = multiprocessing.get_context("fork")
    go = context.Event()
    runs = [context.Process(target=_concurrent_run, args=(store, go)) for _ in range(2)]
    for r in runs:
        r.start()
    go.set()
    for r in runs:
        r.join(120)
        assert r.exitcode == 0
    log = calls()
    assert len(log) >= 54  # a point both runs started at once is trimmed twice, stored once
    connection = sqlite3.connect(store)
    assert connection.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    rows = connection.execute("SELECT dynamic_pressure, fuel_fraction, mach, acceleration "
                              "FROM points").fetchall()
    connection.close()
    assert len(rows) == len(set(rows)) == 54
    after = build(vehicle, store=store)
    assert calls() == []
    xr.testing.assert_identical(values(after), values(build(vehicle)))


def test_serial_process_and_thread_executors_give_identical_maps(vehicle, tmp_path):
    serial = build(vehicle)
    process = build(vehicle, executor="process", workers=2)
    with ThreadPoolExecutor(2) as pool:
        thread = build(vehicle, executor=pool, store=tmp_path / "t.sqlite")
    xr.testing.assert_identical(values(serial), values(process))
    xr.testing.assert_identical(values(serial), values(thread))


class _RemoteLike(Executor):
    """An Executor that is not a local pool (like Dask's): the main process commits."""

    def __init__(self):
        self.pool = ThreadPoolExecutor(2)
        self.submitted = 0

    def submit(self, fn, /, *args, **kwargs):
        self.submitted += 1
        return self.pool.submit(fn, *args, **kwargs)

    def shutdown(self, wait=True, *, cancel_futures=False):
        self.pool.shutdown(wait=wait, cancel_futures=cancel_futures)


def test_any_executor_works_and_the_main_process_commits(vehicle, tmp_path):
    store = tmp_path / "s.sqlite"
    executor = _RemoteLike()
    ds = build(vehicle, executor=executor, store=store)
    assert executor.submitted == 18  # one task per line over acceleration
    executor.shutdown()
    with Store(store, vehicle.name, vehicle.file_hash) as s:
        assert s.count() == 54
        assert {r["run_id"] for r in s.records().values()} == {ds.attrs["run_id"]}
    xr.testing.assert_identical(values(ds), values(build(vehicle)))


def test_mismatched_store_is_refused(vehicle, tmp_path, monkeypatch):
    store = tmp_path / "s.sqlite"
    build(vehicle, store=store, mach=[8.0], acceleration=[0.0], fuel_fraction=[1.0],
          dynamic_pressure=[100e3])
    with pytest.raises(StoreMismatchError, match="MAX-1B"):
        build(ha.Vehicle.from_preset("max1b"), store=store)
    monkeypatch.setattr(runner_module, "package_version", lambda: "99.0")
    with pytest.raises(StoreMismatchError, match=r"99.0"):
        build(vehicle, store=store)
    with Store(store, vehicle.name, vehicle.file_hash) as s:
        assert s.count() == 1


def test_bad_grid_and_options_name_the_field(vehicle):
    with pytest.raises(InputError, match=r"^mach = 0.5"):
        build(vehicle, mach=[0.5, 7.0])
    with pytest.raises(InputError, match=r"^fuel_fraction = "):
        build(vehicle, fuel_fraction=[1.0, 0.0])
    with pytest.raises(InputError, match=r"^executor = "):
        build(vehicle, executor="cluster")
    with pytest.raises(InputError, match=r"^workers = 0"):
        build(vehicle, executor="process", workers=0)
    with pytest.raises(InputError, match=r"^line = "):
        build(vehicle, line="altitude")


def test_a_scheduler_without_dask_is_a_clear_error(vehicle):
    try:
        import distributed  # noqa: F401
    except ImportError:
        with pytest.raises(DependencyError, match=r"pip install 'hyperascent\[cluster\]'"):
            build(vehicle, executor="tcp://127.0.0.1:8786")
    else:
        pytest.skip("dask.distributed is installed")


def test_a_dead_worker_is_a_worker_error(vehicle, tmp_path, monkeypatch, calls):
    monkeypatch.setenv("MAP_TOY_KILL_AFTER", "0")
    with pytest.raises(WorkerError, match="run again to resume"):
        build(vehicle, executor="process", workers=2, store=tmp_path / "s.sqlite")


def test_progress_bar_and_summary_go_to_stderr(vehicle, capsys):
    build(vehicle, progress=True, mach=[7.0, 8.0], dynamic_pressure=[100e3])
    err = capsys.readouterr().err
    assert "trim/s" in err or "s/trim" in err
    assert "18 points: 18 trimmed, 0 infeasible, 0 failed" in err


def test_dask_local_cluster_gives_the_same_map(vehicle, tmp_path):
    """Needs the 'cluster' extra (dask.distributed); skipped without it."""
    distributed = pytest.importorskip("distributed")
    import cloudpickle
    import map_toy_trim

    cloudpickle.register_pickle_by_value(map_toy_trim)  # the workers cannot import tests/
    try:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=":0") as cluster:
            ds = build(vehicle, executor=cluster.scheduler_address,
                       store=tmp_path / "d.sqlite")
    finally:
        cloudpickle.unregister_pickle_by_value(map_toy_trim)
    assert ds.attrs["points_computed"] == 54
    xr.testing.assert_identical(values(ds), values(build(vehicle)))


def test_stop_at_limit_skips_the_rest_of_a_line_past_a_physical_limit(vehicle, calls, tmp_path):
    """The toy refuses ER > 1.5 ("at a limit: ..."); with stop_at_limit the larger
    accelerations of that line are recorded beyond the limit, untrimmed, and everything
    else equals the full map."""
    grid = {"mach": [7.0, 8.0, 12.5], "acceleration": [0.0, 6.0, 8.0, 9.0, 10.0],
            "fuel_fraction": [0.5, 1.0], "dynamic_pressure": [100e3]}
    full = build(vehicle, **grid)
    all_calls = len(calls())
    store = tmp_path / "s.sqlite"
    short = build(vehicle, stop_at_limit=True, store=store, **grid)
    skipping_calls = len(calls())
    beyond = short["reason"].str.startswith("not trimmed: beyond").values
    limited = (full["status"] == "infeasible").values & (
        full["reason"].str.startswith("at a limit").values
        | full["reason"].str.startswith("engine:").values)
    assert beyond.sum() > 0 and skipping_calls == all_calls - beyond.sum()
    # a point is skipped only if a smaller acceleration on its line hit the limit
    earlier = np.cumsum(limited, axis=-1) - limited > 0
    assert np.array_equal(beyond, earlier)
    assert np.all(short["evaluations"].values[beyond] == 0)
    assert not short["converged"].values[beyond].any()
    assert not full["converged"].values[beyond].any()  # they were infeasible anyway
    kept = ~beyond
    assert np.array_equal(short["converged"].values[kept], full["converged"].values[kept])
    np.testing.assert_array_equal(short["fuel_mass_flow"].values[kept],
                                  full["fuel_mass_flow"].values[kept])
    # resume: nothing is trimmed again, the skipped points come from the store
    again = build(vehicle, stop_at_limit=True, store=store, **grid)
    assert len(calls()) == 0
    assert np.array_equal(again["reason"].values, short["reason"].values)


def test_stop_at_limit_needs_lines_along_acceleration(vehicle):
    with pytest.raises(InputError, match="stop_at_limit"):
        build(vehicle, stop_at_limit=True, line="mach")


def test_a_stalled_point_is_retried_from_the_next_converged_one(vehicle, calls, monkeypatch):
    """Continuation backwards along the line: at Mach 8 and a = 0 the toy stalls from a cold
    start; that first point of the line stalls, a = 2 converges (cold: no seed yet), and
    a = 0 is trimmed again from the a = 2 trim and converges."""
    monkeypatch.setenv("MAP_TOY_STALL_MACH", "8.0")
    grid = {"mach": [7.0, 8.0], "acceleration": [0.0, 2.0], "fuel_fraction": [1.0],
            "dynamic_pressure": [100e3]}
    ds = build(vehicle, **grid).sel(mach=8.0).squeeze()
    log = calls()
    at8 = [start for point, start in log if point[2] == 8.0]
    assert at8[0] is None and at8[1] is None  # a = 0 cold (stalls), a = 2 cold (no seed yet)
    assert at8[2] == pytest.approx(solution(8.0, 100e3, 2.0, 1.0))  # a = 0 again, from a = 2
    assert ds["converged"].values.tolist() == [True, True]
    assert ds["evaluations"].values[0] > 12  # both trims of the retried point counted
    # without warm starts nothing is retried
    cold = build(vehicle, warm_start=False, **grid).sel(mach=8.0).squeeze()
    assert cold["converged"].values.tolist() == [False, True]
    assert str(cold["reason"].values[0]).startswith("stalled")
