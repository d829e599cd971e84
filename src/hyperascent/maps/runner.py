"""Build an operating map: trim every grid point in parallel, resumably, into an xarray.Dataset.

:func:`build_map` splits the grid (:class:`~hyperascent.maps.grid.MapGrid`)
into lines along one axis (acceleration by default) and submits one task per
line to a :class:`concurrent.futures.Executor`: local processes by default, a
Dask cluster through ``distributed.Client(address).get_executor()`` (same code
path), or in-process (``"serial"``). Within a line the points are trimmed in
order, each warm-started from the last converged trim before it.

Every finished point is committed to the SQLite store
(:class:`~hyperascent.maps.store.Store`) at once: by the worker itself on
local executors (serial, threads, :class:`~concurrent.futures.ProcessPoolExecutor`:
a killed run loses only the points being trimmed), by this process when the
line's future returns on other executors (Dask: a killed run loses the lines
in flight). Points already in the store are read back, not recomputed.
"""

from __future__ import annotations

import datetime
import os
import sys
import threading
import time
import uuid
from concurrent.futures import (
    FIRST_COMPLETED,
    Executor,
    ProcessPoolExecutor,
    ThreadPoolExecutor,
    wait,
)
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING

import numpy as np

from hyperascent.errors import HyperAscentError, InputError
from hyperascent.maps._line import LineTask, solve_line
from hyperascent.maps.grid import DIMS, MapGrid, refine_axis
from hyperascent.maps.store import Store, package_version
from hyperascent.maps.summary import format_summary, summarize
from hyperascent.maps.variables import VARIABLES, empty_record

if TYPE_CHECKING:  # xarray is imported when a map is built or read, not with the package
    import xarray as xr

__all__ = ["DependencyError", "WorkerError", "build_map", "dask_executor", "map_dataset"]

#: Seconds between progress updates while local workers commit points.
POLL_INTERVAL = 0.5

_AXIS_ATTRS = {
    "dynamic_pressure": ("Pa", "flight dynamic pressure q"),
    "fuel_fraction": ("1", "fuel on board over the maximum fuel load"),
    "mach": ("1", "flight Mach number"),
    "acceleration": ("m s-2", "target acceleration dV/dt"),
}


class DependencyError(HyperAscentError):
    """An optional dependency needed for the request is not installed."""


class WorkerError(HyperAscentError):
    """A worker process died (killed, out of memory); the finished points are in the store."""


def dask_executor(address: str):
    """Connect to a Dask scheduler and return its client and a concurrent.futures Executor.

    Parameters
    ----------
    address : str
        Scheduler address, e.g. ``"tcp://10.0.0.5:8786"``.

    Returns
    -------
    tuple
        (``distributed.Client``, its ``get_executor()``). Close the client when done.

    Raises
    ------
    DependencyError
        If ``dask.distributed`` is not installed (``pip install "hyperascent[cluster]"``).
    HyperAscentError
        If the scheduler cannot be reached.
    """
    try:
        from distributed import Client
    except ImportError:
        raise DependencyError(
            f"scheduler {address}: running on a Dask cluster needs dask.distributed, "
            "which is not installed: pip install 'hyperascent[cluster]'") from None
    try:
        client = Client(address)
    except (OSError, TimeoutError, ValueError) as error:
        raise HyperAscentError(f"cannot reach the Dask scheduler at {address}: {error}") from None
    return client, client.get_executor()


def _watch_parent(parent: int, interval: float = 1.0) -> None:
    """Start a thread that ends this worker process when its parent (the run) has died.

    A pool worker whose parent was killed (``kill -9``) would otherwise wait
    for work forever. The point being trimmed is lost; every committed one stays.
    """

    def watch() -> None:
        while True:
            time.sleep(interval)
            if os.getppid() != parent:
                os._exit(70)

    threading.Thread(target=watch, name="hyperascent-parent-watch", daemon=True).start()


def _default_trim_function():
    from hyperascent.flight.trim import trim

    return trim


def _slim(vehicle):
    """Return a fresh copy of the vehicle (without cached meshes) to send to workers."""
    config, source = getattr(vehicle, "config", None), getattr(vehicle, "source", None)
    if config is None or source is None:
        return vehicle
    return type(vehicle)(config, source=source)


def _reference_area(vehicle) -> float:
    from hyperascent.aero.coefficients import planform_area

    return float(planform_area(vehicle.mesh()))


def _check_executor(executor, workers: int | None) -> None:
    """Raise InputError for an executor or worker count build_map cannot use."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise InputError("workers", workers, "an integer >= 1")
    if executor is None or isinstance(executor, Executor) or executor in ("serial", "process"):
        return
    if isinstance(executor, str) and "://" in executor:
        return
    raise InputError("executor", executor, '"serial", "process", a Dask scheduler address '
                     '("tcp://HOST:PORT") or a concurrent.futures.Executor')


def _executor(executor, workers: int | None, lines: int):
    """Return (executor or None for serial, owned client or executor to close, local flag)."""
    _check_executor(executor, workers)
    if executor is None:
        count = workers or os.cpu_count() or 1
        executor = "serial" if count == 1 or lines <= 1 else "process"
    if isinstance(executor, Executor):
        local = isinstance(executor, ProcessPoolExecutor | ThreadPoolExecutor)
        return executor, None, local
    if executor == "serial":
        return None, None, True
    if executor == "process":
        pool = ProcessPoolExecutor(max_workers=min(workers or os.cpu_count() or 1, lines),
                                   initializer=_watch_parent, initargs=(os.getpid(),))
        return pool, pool, True
    client, pool = dask_executor(executor)  # a scheduler address
    return pool, client, False


class _Progress:
    """A tqdm bar over the grid's points (rate and ETA), or nothing."""

    def __init__(self, enabled: bool, total: int, initial: int, name: str):
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, desc=f"map {name}", unit="trim",
                            file=sys.stderr, dynamic_ncols=True, smoothing=0.05)

    def to(self, n: int) -> None:
        if self.bar is not None and n > self.bar.n:
            self.bar.update(min(n, self.bar.total) - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def build_map(vehicle, *, mach, acceleration, fuel_fraction, dynamic_pressure, store=None,
              executor=None, workers: int | None = None, progress: bool = True,
              trim_function=None, warm_start: bool = True, line: str = "acceleration",
              trim_options: dict | None = None, stop_at_limit: bool = False,
              refine_envelope: int = 0) -> xr.Dataset:
    """Trim the vehicle over a grid and return the operating map.

    Parameters
    ----------
    vehicle : hyperascent.Vehicle
        The vehicle.
    mach : float or sequence of float
        Mach numbers [-], > 1, strictly increasing.
    acceleration : float or sequence of float
        Target accelerations dV/dt [m/s^2], strictly increasing.
    fuel_fraction : float or sequence of float
        Fuel on board [-], in [0, 1], strictly increasing.
    dynamic_pressure : float or sequence of float
        Dynamic pressures q [Pa], > 0, strictly increasing.
    store : str or os.PathLike, optional
        SQLite store file (created if missing): every finished trim is
        committed there at once, and points already there are not
        recomputed. A store of another vehicle or version raises
        :class:`~hyperascent.maps.store.StoreMismatchError`. Without a store
        nothing is kept if the run is interrupted.
    executor : None, "serial", "process", str or concurrent.futures.Executor
        Where the lines run: ``"serial"`` in this process; ``"process"`` a
        :class:`~concurrent.futures.ProcessPoolExecutor` of ``workers``
        processes; ``"tcp://HOST:PORT"`` a Dask scheduler (needs the
        ``cluster`` extra); or any Executor (not shut down here). Default:
        ``"process"``, or ``"serial"`` with one worker or one line.
    workers : int, optional
        Processes of the default pool; default ``os.cpu_count()``.
    progress : bool
        Show a progress bar (rate, ETA) on stderr and print a summary at the end.
    trim_function : callable, optional
        Replaces :func:`hyperascent.flight.trim.trim` (same signature and
        result attributes); must be picklable for process and Dask executors.
    warm_start : bool
        Start each trim from the last converged trim before it on its line.
    line : str
        The axis of the lines (one task per line): one of
        :data:`~hyperascent.maps.grid.DIMS`.
    trim_options : dict, optional
        Extra keyword arguments of the trim function (``settings=``,
        ``force_settings=``). They are not part of the store's identity.
    stop_at_limit : bool
        With ``line="acceleration"``: once a point of a line is infeasible for
        a physical limit (a control or ER limit, thrust-limited, an engine
        limit), record the larger accelerations of that line as infeasible
        ("not trimmed: beyond the limit ...") without trimming them: each
        needs more thrust than the limit allowed. For maps whose upper
        accelerations are mostly out of reach (the paper's a = 0-6 m/s^2).
    refine_envelope : int
        Bisection levels L (0 to :data:`~hyperascent.maps.grid.MAX_ENVELOPE_LEVELS`;
        needs ``stop_at_limit``): 2^L - 1 accelerations are inserted into each
        interval of ``acceleration`` (:func:`~hyperascent.maps.grid.refine_axis`),
        and on each line only those between its last trimmed acceleration and
        the first one that does not trim are trimmed, by bisection (L trims
        per line, warm-started from the line's highest trim below): the
        envelope to a step of Δa / 2^L for L trims, where a grid that fine
        would trim every point below it. The others are recorded
        ``"interior"`` (inside the envelope, not trimmed) or beyond the limit.
        A store of the coarse map (``--seed-from``) keeps its trims.

    Returns
    -------
    xarray.Dataset
        Dimensions (dynamic_pressure, fuel_fraction, mach, acceleration), in
        that order; one data variable per
        :data:`~hyperascent.maps.variables.VARIABLES` entry, with ``units`` and
        ``long_name``; coordinate ``altitude`` [m] over (dynamic_pressure,
        mach); provenance and counts in ``attrs``. See :func:`map_dataset`.

    Raises
    ------
    InputError
        If an axis, ``line``, ``executor``, ``workers`` or ``stop_at_limit`` is invalid.
    StoreMismatchError, StoreError
        If the store belongs to another vehicle or version, or is not a map store.
    DependencyError
        If a Dask scheduler is asked for and ``dask.distributed`` is missing.
    """
    coarse = MapGrid.from_axes(mach=mach, acceleration=acceleration,
                               fuel_fraction=fuel_fraction, dynamic_pressure=dynamic_pressure)
    refined, inserted = refine_axis(coarse.acceleration, refine_envelope)
    if refine_envelope and not stop_at_limit:
        raise InputError("refine_envelope", refine_envelope,
                         "0 unless stop_at_limit=True (the refinement bisects between a line's "
                         "last trimmed acceleration and its limit)")
    grid = MapGrid.from_axes(mach=mach, acceleration=refined, fuel_fraction=fuel_fraction,
                             dynamic_pressure=dynamic_pressure)
    lines = grid.lines(line)
    if stop_at_limit and line != "acceleration":
        raise InputError("stop_at_limit", stop_at_limit,
                         "False unless line='acceleration' (a limit bounds larger accelerations "
                         f"only, not larger {line} values)")
    _check_executor(executor, workers)
    trim_function = trim_function or _default_trim_function()
    version = package_version()
    run_id = uuid.uuid4().hex
    started = datetime.datetime.now(datetime.UTC)
    opened = Store(store, vehicle.name, vehicle.file_hash, version=version) if store else None
    try:
        stored = opened.records(grid) if opened else {}
        tasks = []
        slim = _slim(vehicle)
        area = _reference_area(vehicle)
        for points in lines:
            done = {i: stored[p] for i, p in enumerate(points) if p in stored}
            if len(done) < len(points):
                tasks.append(LineTask(vehicle=slim, points=tuple(points), done=done,
                                      trim_function=trim_function,
                                      trim_options=dict(trim_options or {}),
                                      warm_start=bool(warm_start), reference_area=area,
                                      store_identity=(vehicle.name, vehicle.file_hash, version),
                                      run_id=run_id, stop_at_limit=bool(stop_at_limit),
                                      refinement=frozenset(
                                          i for i, p in enumerate(points) if p[3] in inserted)))
        computed = _run(tasks, grid, opened, executor, workers, progress, len(stored),
                        vehicle.name)
        records = opened.records(grid) if opened else {}
        for point, record in computed.items():
            records.setdefault(point, record)
        for point, record in stored.items():
            records.setdefault(point, record)
    finally:
        if opened:
            opened.close()
    attrs = {
        "vehicle_name": vehicle.name, "vehicle_file_hash": vehicle.file_hash,
        "fuel_capacity": float(vehicle.mass_properties(1.0).fuel_mass),
        "empty_mass": float(vehicle.mass_properties(0.0).mass),
        "hyperascent_version": version, "created": started.isoformat(timespec="seconds"),
        "line": line, "warm_start": "true" if warm_start else "false",
        "refine_envelope": int(refine_envelope),
        "store": str(store) if store else "", "run_id": run_id,
        "points_computed": len(computed), "points_from_store": len(stored),
        "wall_seconds": (datetime.datetime.now(datetime.UTC) - started).total_seconds(),
    }
    ds = map_dataset(grid, records, attrs)
    if progress:
        print(format_summary(summarize(ds)), file=sys.stderr)
    return ds


def _run(tasks, grid, store, executor, workers, progress, initial, name) -> dict:
    """Run the line tasks; return the records computed by this run (point -> record)."""
    computed: dict = {}
    if not tasks:
        return computed
    pool, owned, local = _executor(executor, workers, len(tasks))
    store_path = str(store.path) if store is not None and local else None
    tasks = [_with_store(t, store_path) for t in tasks]
    failed = 0

    def seen() -> int:
        if store is not None and local:
            return store.count(grid) + failed
        return initial + len(computed)

    bar = None
    futures = []
    clean = False
    try:
        if pool is None:
            bar = _Progress(progress, grid.size, initial, name)

            def on_point(point, record):
                nonlocal failed
                computed[point] = record
                failed += record["status"] == "failed"
                bar.to(seen())

            for task in tasks:
                solve_line(task, on_point)
            clean = True
            return computed
        futures = [pool.submit(solve_line, task) for task in tasks]
        bar = _Progress(progress, grid.size, initial, name)
        pending = set(futures)
        while pending:
            finished, pending = wait(pending, timeout=POLL_INTERVAL, return_when=FIRST_COMPLETED)
            for future in finished:
                try:
                    rows = future.result()
                except BrokenProcessPool as error:
                    where = f"; the finished points are in {store.path}" if store else ""
                    raise WorkerError(f"a worker process died ({error}){where}: run again to "
                                      "resume") from None
                computed.update(rows)
                failed += sum(r["status"] == "failed" for _, r in rows)
                if store is not None and not local:
                    store.put_many([(p, r) for p, r in rows if r["status"] != "failed"],
                                   tasks[0].run_id)
            bar.to(seen())
        clean = True
        return computed
    except BaseException:
        for future in futures:
            future.cancel()
        raise
    finally:
        if bar is not None:
            bar.close()
        if isinstance(owned, Executor):
            # On an error or Ctrl-C do not wait for the lines still running (their
            # workers got the SIGINT too; committed points stay in the store).
            owned.shutdown(wait=clean, cancel_futures=True)
        elif owned is not None:
            owned.close()


def _with_store(task: LineTask, store_path: str | None) -> LineTask:
    from dataclasses import replace

    return replace(task, store_path=store_path)


def map_dataset(grid: MapGrid, records: dict, attrs: dict | None = None) -> xr.Dataset:
    """Assemble per-point records into the map dataset.

    Parameters
    ----------
    grid : MapGrid
        The grid.
    records : dict
        (q, fuel fraction, M, a) -> record; grid points without a record are
        marked ``status="failed"``, reason ``"failed: not computed"``.
    attrs : dict, optional
        Dataset attributes (provenance).

    Returns
    -------
    xarray.Dataset
        Dimensions :data:`~hyperascent.maps.grid.DIMS`; float variables
        float64 (NaN where undefined), ``evaluations`` int32, ``converged``
        bool, text variables (``status``, ``reason``, ``mode``,
        ``engine_reason``) numpy unicode arrays; each variable with ``units``
        and ``long_name``; coordinate ``altitude`` [m] over
        (dynamic_pressure, mach) from US 1976; ``attrs`` with the counts
        ``points_total``, ``points_trimmed``, ``points_infeasible``,
        ``points_failed``, ``points_interior``.
    """
    import xarray as xr

    shape = grid.shape
    lookup = [{value: i for i, value in enumerate(getattr(grid, name))} for name in DIMS]
    columns = {v.name: np.empty(shape, dtype=object) for v in VARIABLES}
    missing = empty_record()
    missing.update(status="failed", reason="failed: not computed")
    for point in grid.points():
        record = records.get(point, missing)
        index = tuple(table[value] for table, value in zip(lookup, point, strict=True))
        for v in VARIABLES:
            columns[v.name][index] = record[v.name]
    dtypes = {"float": np.float64, "int": np.int32, "bool": bool, "str": str}
    data_vars = {}
    for v in VARIABLES:
        values = np.array(columns[v.name].tolist(), dtype=dtypes[v.kind]).reshape(shape)
        var_attrs = {"long_name": v.long_name}
        if v.units:
            var_attrs["units"] = v.units
        data_vars[v.name] = (DIMS, values, var_attrs)
    coords = {name: (name, np.asarray(getattr(grid, name), dtype=float),
                     {"units": _AXIS_ATTRS[name][0], "long_name": _AXIS_ATTRS[name][1]})
              for name in DIMS}
    coords["altitude"] = (("dynamic_pressure", "mach"), grid.altitude(),
                          {"units": "m", "long_name": "geometric altitude of (q, M), US 1976"})
    status = data_vars["status"][1]
    counts = {"points_total": grid.size,
              "points_trimmed": int(np.sum(status == "trimmed")),
              "points_infeasible": int(np.sum(status == "infeasible")),
              "points_failed": int(np.sum(status == "failed")),
              "points_interior": int(np.sum(status == "interior"))}
    full_attrs = {"title": "HyperAscent operating map", "Conventions": "CF-1.8",
                  "dimension_order": " ".join(DIMS), **(attrs or {}), **counts}
    return xr.Dataset(data_vars, coords=coords, attrs=full_attrs)
