"""The unit of parallel work: one grid line, trimmed in order with warm starts.

A :class:`LineTask` travels to a worker (a local process, a thread, a Dask
worker) by pickling; :func:`solve_line` trims the points of the line that are
not finished yet, in increasing order of the line's axis, each one started
from the last converged trim before it on the line (continuation). Finished
points of the line (from the store) are not recomputed but still seed the
next point, so a resumed run starts every point from the same place as an
uninterrupted one.

When the task carries a store path (local executors: the worker is on the
machine that holds the store), the worker commits every point to the store
as soon as it is trimmed, so a killed run loses only the points being
trimmed at that moment. Either way the worker also returns the line's new
records through its future.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field

import numpy as np

from hyperascent.flight.trim import UNKNOWNS
from hyperascent.maps.variables import RESIDUALS, empty_record

__all__ = ["LIMIT_REASONS", "LineTask", "beyond_limit_record", "interior_record", "is_limit",
           "record_from_result", "seed_from_record", "solve_line"]

#: Starts of the trim reasons that are a physical limit of the vehicle (a control or ER
#: limit, thrust, the engine's solution), not a solver failure: with the line along
#: acceleration, every larger acceleration needs more thrust and is beyond it too.
LIMIT_REASONS = ("at a limit:", "thrust-limited:", "engine limit:", "engine:",
                 "not trimmed: beyond")

@dataclass(frozen=True)
class LineTask:
    """One grid line to trim.

    Attributes
    ----------
    vehicle : hyperascent.Vehicle
        The vehicle.
    points : tuple of tuple
        The line's points (q [Pa], fuel fraction [-], M [-], a [m/s^2]) in order.
    done : dict
        Index in ``points`` -> stored record, for the points already finished.
    trim_function : callable
        ``trim(vehicle, mach=, dynamic_pressure=, acceleration=, fuel_fraction=,
        initial=, **trim_options)``.
    trim_options : dict
        Extra keyword arguments of the trim function.
    warm_start : bool
        Start each point from the last converged trim of the line.
    reference_area : float
        S [m^2] of the drag coefficients.
    store_path : str or None
        Commit each point here as it finishes (local workers only).
    store_identity : tuple of str
        (vehicle name, vehicle file hash, version) the store must have.
    run_id : str
        Identifier of the run, recorded with each point.
    stop_at_limit : bool
        The line runs along increasing acceleration: once a point is infeasible
        for a physical limit (:data:`LIMIT_REASONS`), record the rest of the
        line as beyond it (:func:`beyond_limit_record`) without trimming.
    refinement : frozenset of int
        Indices in ``points`` of the accelerations inserted to refine the
        envelope (:func:`~hyperascent.maps.grid.refine_axis`; needs
        ``stop_at_limit``): trimmed only by bisection between the line's last
        trimmed point and the first one above it that did not trim, recorded
        ``"interior"`` (not trimmed) inside the envelope and beyond it above.
    """

    vehicle: object
    points: tuple
    done: dict
    trim_function: object
    trim_options: dict = field(default_factory=dict)
    warm_start: bool = True
    reference_area: float = math.nan
    store_path: str | None = None
    store_identity: tuple = ()
    run_id: str = ""
    stop_at_limit: bool = False
    refinement: frozenset = frozenset()


def is_limit(record: dict) -> bool:
    """Whether an infeasible record was stopped by a physical limit (:data:`LIMIT_REASONS`)."""
    return record["status"] == "infeasible" and str(record["reason"]).startswith(LIMIT_REASONS)


def beyond_limit_record(limit_point: tuple, limit_record: dict) -> dict:
    """Return the record of a point past a line's limit: infeasible, not trimmed, saying where.

    Parameters
    ----------
    limit_point : tuple
        (q [Pa], fuel fraction [-], M [-], a [m/s^2]) of the point that hit the limit.
    limit_record : dict
        Its record.

    Returns
    -------
    dict
        Status ``"infeasible"``, no evaluations, the reason naming the limit's
        acceleration and its own reason.
    """
    reason = str(limit_record["reason"])
    if not reason.startswith("not trimmed: beyond"):  # a skipped point passes its reason on
        reason = f"not trimmed: beyond the limit of this line at a = {limit_point[3]:g} m/s^2 " \
                 f"({reason})"
    return {**empty_record(), "status": "infeasible", "converged": False, "reason": reason,
            "evaluations": 0}


def interior_record(low: float, high: float) -> dict:
    """Return the record of a refinement point inside the envelope: ``"interior"``, not trimmed.

    Parameters
    ----------
    low, high : float
        Accelerations [m/s^2] of the line's points around it; the one at
        ``high`` trimmed.
    """
    reason = (f"not trimmed: inside the envelope, between a = {low:g} and the trimmed "
              f"a = {high:g} m/s^2")
    return {**empty_record(), "status": "interior", "converged": False, "reason": reason,
            "evaluations": 0}


def seed_from_record(record: dict) -> tuple[float, ...]:
    """Return the trim unknowns [alpha, phi, ER, delta_e, delta_a, delta_r] of a stored record."""
    return tuple(float(record[name]) for name in UNKNOWNS)


def _float(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _drag(force_b, alpha: float, beta: float, dynamic_pressure: float, area: float) -> float:
    """Return -(F . V_hat) / (q S): V_hat = (cos a cos b, sin b, sin a cos b) in body axes."""
    force = np.asarray(force_b, dtype=float).reshape(-1)
    if force.shape != (3,):
        return math.nan
    direction = np.array([math.cos(alpha) * math.cos(beta), math.sin(beta),
                          math.sin(alpha) * math.cos(beta)])
    return float(-(force @ direction) / (dynamic_pressure * area))


def record_from_result(result, dynamic_pressure: float, reference_area: float) -> dict:
    """Turn a trim result into a map record (plain floats, ints, bools and strings).

    Parameters
    ----------
    result : TrimResult
        Or any object with its attributes (``converged``, ``reason``, the six
        unknowns, ``fuel_mass_flow``, ``residual``, ``evaluations``,
        ``engine``, ``condition``, ``forces``, ``targets``).
    dynamic_pressure : float
        q [Pa] of the grid point.
    reference_area : float
        S [m^2].

    Returns
    -------
    dict
        One value per :data:`~hyperascent.maps.variables.VARIABLES` entry. The
        drag coefficients are C_D = -(F . V_hat) / (q S), V_hat the velocity
        direction in body axes (x forward, z down): -(F_x cos(alpha) + F_z
        sin(alpha)) / (q S) at zero sideslip, with F the external
        (non-propulsive, ``forces.components["external"]``) force for
        ``drag_coefficient`` and the total ``forces.force_b`` for
        ``net_drag_coefficient``; NaN without forces.
    """
    record = empty_record()
    converged = bool(result.converged)
    record.update(
        status="trimmed" if converged else "infeasible",
        converged=converged,
        reason=str(result.reason),
        evaluations=int(result.evaluations),
        fuel_mass_flow=_float(result.fuel_mass_flow),
    )
    for name in UNKNOWNS:
        record[name] = _float(getattr(result, name))
    engine = getattr(result, "engine", None)
    if engine is not None:
        record["mode"] = str(engine.mode)
        record["engine_reason"] = str(getattr(engine, "reason", ""))
        for name in ("thrust", "specific_impulse", "mach_4", "oxygen_fraction_5",
                     "combustion_efficiency", "mass_capture_ratio", "air_mass_flow"):
            record[name] = _float(getattr(engine, name, math.nan))
    residual = getattr(result, "residual", None) or {}
    for name, _ in RESIDUALS:
        record[f"residual_{name}"] = _float(residual.get(name, math.nan))
    condition = getattr(result, "condition", None)
    targets = getattr(result, "targets", None) or {}
    gamma = targets.get("flight_path_angle", getattr(condition, "flight_path_angle", math.nan))
    record["flight_path_angle"] = _float(gamma)
    alpha = _float(getattr(condition, "alpha", result.alpha))
    beta = _float(getattr(condition, "beta", 0.0))
    forces = getattr(result, "forces", None)
    if forces is not None:
        components = getattr(forces, "components", None) or {}
        if "external" in components:
            external = components["external"][0]
        else:
            external = getattr(getattr(forces, "external", None), "force_b", None)
        if external is not None:
            record["drag_coefficient"] = _drag(external, alpha, beta, dynamic_pressure,
                                               reference_area)
        record["net_drag_coefficient"] = _drag(forces.force_b, alpha, beta, dynamic_pressure,
                                               reference_area)
    return record


def failed_record(error: BaseException) -> dict:
    """Return the record of a point whose trim raised ``error`` (status ``"failed"``)."""
    record = empty_record()
    message = " ".join(str(error).split())  # one line
    record.update(status="failed", reason=f"failed: {type(error).__name__}: {message}")
    return record


def _open_store(task: LineTask):
    if task.store_path is None:
        return None
    from hyperascent.maps.store import Store

    name, file_hash, version = task.store_identity
    return Store(task.store_path, name, file_hash, version=version, create=False)


def _is_stall(record: dict) -> bool:
    """Whether an infeasible record is a solver stall (no limit named): worth a retry."""
    return record["status"] == "infeasible" and str(record["reason"]).startswith("stalled")


def _trim(task: LineTask, point: tuple, initial):
    """Trim one point; return (result or None, record with its wall time)."""
    q, fuel, mach, acceleration = point  # DIMS order
    start = time.perf_counter()
    try:
        result = task.trim_function(
            task.vehicle, mach=mach, dynamic_pressure=q, acceleration=acceleration,
            fuel_fraction=fuel, initial=initial, **task.trim_options)
        record = record_from_result(result, q, task.reference_area)
    except Exception as error:  # one bad point must not stop the map; retried on resume
        result, record = None, failed_record(error)
    record["trim_seconds"] = time.perf_counter() - start
    return result, record


def solve_line(task: LineTask, on_point=None) -> list[tuple[tuple, dict]]:
    """Trim the unfinished points of one grid line in order, with warm starts.

    With warm starts, a point whose trim stalls (no limit named, reason
    "stalled: ...") is held back, not committed, until a later point of the
    line converges; it is then trimmed again from that point's trim
    (continuation from a nearby trimmed point, backwards along the line), the
    nearest held point first, each retry seeding the next. The better of the
    two trims is kept, with the evaluations of both. Held points still
    stalled at the end of the line are committed as they are.

    The refinement points of the task (``task.refinement``) are left out of
    that pass and decided after it (:func:`_refine`).

    Parameters
    ----------
    task : LineTask
        The line.
    on_point : callable, optional
        Called as ``on_point(point, record)`` after each new point (serial runs).

    Returns
    -------
    list of (point, record)
        The points trimmed here (failed ones included, ``status="failed"``),
        in line order. Points found in the store meanwhile (another run on the
        same store) are not recomputed and not returned.
    """
    store = _open_store(task)
    out = {}
    known = {}  # index -> record of every finished point of the line (stored or new)
    seeds = {}  # index -> warm start from that converged point (TrimResult or unknowns)
    held = []  # (index, point, record) of stalled points waiting for a converged neighbour
    seed, limit = None, None

    def commit(index, point, record, result=None):
        if store is not None and record["status"] != "failed":
            store.put(point, record, task.run_id)
        out[index] = (point, record)
        known[index] = record
        if record["converged"]:
            seeds[index] = result if result is not None else seed_from_record(record)
        if on_point is not None:
            on_point(point, record)

    def finished(index, point):
        record = task.done.get(index)
        if record is None and store is not None:
            record = store.get(point)  # finished by another run since this one started
        if record is not None:
            known[index] = record
            if record["converged"]:
                seeds[index] = seed_from_record(record)
        return record

    def retry_held(result):
        start = result
        for index, point, record in sorted(held, key=lambda h: -h[0]):
            again, retried = _trim(task, point, start)
            if retried["converged"]:
                retried["evaluations"] += record["evaluations"]
                retried["trim_seconds"] += record["trim_seconds"]
                record, start = retried, again
            commit(index, point, record, again if retried["converged"] else None)
        held.clear()

    try:
        for index, point in enumerate(task.points):
            if index in task.refinement:
                continue
            record = finished(index, point)
            if record is not None:
                if record["converged"]:
                    seed = seeds[index]
                elif task.stop_at_limit and limit is None and is_limit(record):
                    limit = (point, record)
                continue
            if limit is not None:
                record = beyond_limit_record(*limit)
                record["trim_seconds"] = 0.0
                commit(index, point, record)
                continue
            result, record = _trim(task, point, seed if task.warm_start else None)
            if record["converged"]:
                seed = result
                commit(index, point, record, result)
                if held:
                    retry_held(result)
            elif task.warm_start and _is_stall(record):
                held.append((index, point, record))
            else:
                if task.stop_at_limit and is_limit(record):
                    limit = (point, record)
                commit(index, point, record)
        for index, point, record in held:  # no converged point after them
            commit(index, point, record)
        held.clear()
        if task.refinement:
            _refine(task, known, seeds, finished, commit)
    finally:
        if store is not None:
            store.close()
    return [out[i] for i in sorted(out)]


def _past(point: tuple, record: dict) -> dict:
    """Record of a refinement point above ``point``, a point of the line that did not trim.

    Beyond the line's limit, or between points that did not trim when it stalled.
    """
    return beyond_limit_record(point, record) if is_limit(record) else _unsettled(record)


def _unsettled(record: dict) -> dict:
    """Record of a refinement point next to a point that did not trim for no named limit."""
    reason = ("not trimmed: between points of the line that did not trim "
              f"({record['reason']})")
    return {**empty_record(), "status": "infeasible", "converged": False, "reason": reason,
            "evaluations": 0, "trim_seconds": 0.0}


def _refine(task: LineTask, known: dict, seeds: dict, finished, commit) -> None:
    """Decide the refinement points of a line whose grid points are finished.

    Between two consecutive grid points of the line (``task.points`` without
    ``task.refinement``):

    - the upper one trimmed: the points inside are ``"interior"`` (inside the
      envelope; the fuel flow there is the line's fit), not trimmed;
    - the lower one trimmed, the upper one infeasible (the line's limit, or a
      stalled trim inside the envelope, a hole of the map): bisection, each trim
      warm-started from the highest trimmed acceleration below it. A point
      that trims moves the lower end up (the points skipped below it are
      interior), one that does not moves the upper end down (the points
      above it are beyond the limit); so the envelope is resolved to the
      refined axis' step with one trim per level;
    - otherwise (neither trimmed, or the upper one failed and will be retried
      on resume): the points inside are beyond the line's limit, or between
      points that did not trim, or left undecided after a failure.

    Parameters
    ----------
    task : LineTask
    known : dict
        Index -> record of the finished points (updated by ``commit``).
    seeds : dict
        Index -> warm start of each converged point (updated by ``commit``).
    finished : callable
        ``finished(index, point)`` -> the stored record or None.
    commit : callable
        ``commit(index, point, record, result=None)``.
    """
    grid = [i for i in range(len(task.points)) if i not in task.refinement]
    accel = [p[3] for p in task.points]

    def settle(indices, record_for):
        for i in indices:
            if finished(i, task.points[i]) is None:
                record = record_for(i)
                record.setdefault("trim_seconds", 0.0)
                commit(i, task.points[i], record)

    for low, high in itertools.pairwise(grid):
        inside = list(range(low + 1, high))
        lower, upper = known.get(low), known.get(high)
        if not inside or lower is None or upper is None or upper["status"] == "failed":
            continue  # a failed grid point is retried on resume; decide its interval then
        if upper["converged"]:
            settle(inside, lambda i, lo=low, hi=high: interior_record(accel[lo], accel[hi]))
        elif not lower["converged"]:
            settle(inside, lambda i, r=lower, p=task.points[low]: _past(p, r))
        else:
            _bisect(task, low, inside, seeds, finished, commit, settle, accel)


def _bisect(task, low, inside, seeds, finished, commit, settle, accel) -> None:
    """Bisect the refinement points ``inside`` above the trimmed ``low`` (see :func:`_refine`)."""
    candidates = list(inside)
    while candidates:
        middle = candidates[len(candidates) // 2]
        point = task.points[middle]
        record = finished(middle, point)
        if record is None:
            result, record = _trim(task, point, seeds[low] if task.warm_start else None)
            commit(middle, point, record, result if record["converged"] else None)
        if record["status"] == "failed":
            return  # retried on resume, with the points still undecided
        below = [i for i in candidates if i < middle]
        above = [i for i in candidates if i > middle]
        if record["converged"]:
            settle(below, lambda i, lo=low, hi=middle: interior_record(accel[lo], accel[hi]))
            low, candidates = middle, above
        else:
            settle(above, lambda i, r=record, p=point: _past(p, r))
            candidates = below
