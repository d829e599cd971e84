"""Minimum-fuel acceleration schedules at constant dynamic pressure (paper §III.C–D, §IV.B–D).

The ascent from ``mach_start`` to ``mach_end`` at dynamic pressure q is
discretised at n nodes evenly spaced in speed (or Mach number); the schedule
is the acceleration a_i at each node and the fuel it burns is Eq. (15) with
the fuel flow following the fuel on board. Methods:

``"direct"``
    minimise Eq. (15) over a_1..a_n subject to a_min <= a_i <= a_max(M_i, f_i, q)
    from many starts with exact gradients (§III.D): SLSQP on a_1..a_n (``solver="slsqp"``)
    or Ipopt through CasADi on a_1..a_n and the fuel burnt at each node
    (``solver="ipopt"``, sparse; :mod:`hyperascent.trajectory._optimize_ipopt`).
``"sequential"``
    at each node the a that minimises mdot_f / a (Eq. 20) within the envelope,
    marched in speed with the fuel on board (§III.D).
``"max_acceleration"``
    a_i on the envelope.
``"constant"``
    a_i = ``acceleration``, lowered to the envelope where it is not achievable
    (paper Table 2, note b).
``"dynamic_programming"``
    the global optimum over a grid of acceleration levels
    (:mod:`hyperascent.trajectory.dynamic_programming`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from threadpoolctl import threadpool_limits

from hyperascent.constants import STANDARD_GRAVITY
from hyperascent.errors import ConvergenceError, InputError, require_in_range
from hyperascent.trajectory._dynamic_programming_turns import (
    turning_dynamic_programming_schedule,
)
from hyperascent.trajectory._free_dynamic_programming import (
    free_dynamic_programming_schedule,
    free_seed,
)
from hyperascent.trajectory._free_gravity import turn_excess
from hyperascent.trajectory._optimize_direct import direct_schedule, start_schedules
from hyperascent.trajectory._optimize_free import finish_free_start, free_problem, free_schedule
from hyperascent.trajectory._optimize_free_ipopt import free_ipopt_schedule
from hyperascent.trajectory._optimize_free_turns import end_slopes, free_turning_schedule
from hyperascent.trajectory._optimize_free_turns_ipopt import free_turning_ipopt_schedule
from hyperascent.trajectory._optimize_inputs import checked_count, checked_free, checked_problem
from hyperascent.trajectory._optimize_ipopt import ipopt_schedule
from hyperascent.trajectory._optimize_problem import Problem
from hyperascent.trajectory._optimize_rules import (
    constant_schedule,
    max_acceleration_schedule,
    sequential_schedule,
)
from hyperascent.trajectory._optimize_turns import TurningProblem, turning_trajectory
from hyperascent.trajectory._optimize_turns_ipopt import turning_ipopt_schedule
from hyperascent.trajectory._turns import PathTurns
from hyperascent.trajectory.dynamic_programming import dynamic_programming_schedule
from hyperascent.trajectory.schedule import Trajectory, build_trajectory

__all__ = ["METHODS", "SOLVERS", "optimize_ascent"]

#: The method names :func:`optimize_ascent` accepts.
METHODS = ("direct", "sequential", "max_acceleration", "constant", "dynamic_programming")
#: The solvers of ``method="direct"``.
SOLVERS = ("slsqp", "ipopt")


def optimize_ascent(model, mach_start: float, mach_end: float, dynamic_pressure: float | str,
                    fuel_fraction_start: float = 1.0, method: str = "direct", *,
                    nodes: int = 31, acceleration: float | None = None, starts: int = 8,
                    min_acceleration: float | None = None, spacing: str = "speed", seed: int = 0,
                    levels: int | None = None,
                    dynamic_pressure_bounds: tuple[float, float] = (50e3, 100e3),
                    dynamic_pressure_start: float | None = None,
                    dynamic_pressure_end: float | None = None,
                    max_flight_path_angle: float = np.radians(4.0),
                    solver: str = "slsqp", dynamic_pressure_levels: int = 11,
                    climb_gravity: bool = True, own_turn: bool = False,
                    map_turn_optimum: Trajectory | None = None) -> Trajectory:
    """Acceleration schedule from ``mach_start`` to ``mach_end`` at constant dynamic pressure.

    Parameters
    ----------
    model : FuelFlowModel
        Fuel flow mdot_f(M, a, f, q) [kg/s] and envelope a_max(M, f, q) [m/s^2] of
        the trimmed vehicle (:class:`hyperascent.trajectory.protocol.FuelFlowModel`).
    mach_start, mach_end : float
        Mach numbers of the first and last node [-], within ``model.mach_range``.
    dynamic_pressure : float or "free"
        Dynamic pressure of the whole ascent [Pa], within
        ``model.dynamic_pressure_range``; the altitude follows h(q, M). ``"free"``:
        a and q both chosen at every node (``method="direct"`` or
        ``"dynamic_programming"``, nodes evenly spaced in Mach number), within
        ``dynamic_pressure_bounds`` and |γ| <= ``max_flight_path_angle`` (Eq. 10).
        The direct method's first start is the grid optimum of
        :func:`~hyperascent.trajectory._free_dynamic_programming.free_seed`, and
        it returns that start if every polish burns more.
    fuel_fraction_start : float
        Fuel on board at ``mach_start`` over the tank capacity [-], in (0, 1].
    method : str
        ``"direct"``, ``"sequential"``, ``"max_acceleration"``, ``"constant"`` or
        ``"dynamic_programming"`` (see the module docstring).
    nodes : int
        Number of nodes n [-], >= 2.
    acceleration : float, optional
        The constant acceleration of ``method="constant"`` [m/s^2], > 0;
        required by that method and refused by the others.
    starts : int
        Number of starts of ``method="direct"`` [-], >= 1: the sequential
        optimum, the envelope, three scaled envelopes, then random schedules (with
        free altitude: the grid optimum, the sequential optima at the highest,
        lowest and middle q, then random q profiles).
    min_acceleration : float, optional
        Lowest acceleration a schedule may use [m/s^2], > 0 (Eq. 15 needs a > 0);
        default 0.1 m/s^2, or the lowest acceleration the model covers
        (``model.acceleration_range``, if it has one) when that is higher.
    spacing : {"speed", "mach"}
        Nodes evenly spaced in speed V (the variable of Eq. 14) or in Mach number.
    seed : int
        Seed of the random starts.
    levels : int, optional
        Acceleration levels of ``method="dynamic_programming"`` [-], >= 2; default
        81 at constant q, 21 with free altitude (whose states are these times
        ``dynamic_pressure_levels``) and 21 (>= 5) on the own turns (per node, whose
        states are pairs of levels, then three refined windows,
        :mod:`~hyperascent.trajectory._dynamic_programming_turns`).
    dynamic_pressure_levels : int
        Dynamic pressures per node of ``method="dynamic_programming"`` with free
        altitude [-], >= 2, evenly spaced in ``dynamic_pressure_bounds``.
    dynamic_pressure_bounds : tuple of float
        (lowest, highest) q of a free-altitude path [Pa] (paper: 50–100 kPa).
    dynamic_pressure_start, dynamic_pressure_end : float, optional
        q fixed at the first / last node of a free-altitude path [Pa]; None: free.
    max_flight_path_angle : float
        Largest |γ| of a free-altitude path [rad] (paper: 4°).
    solver : {"slsqp", "ipopt"}
        Solver of ``method="direct"``: SciPy's SLSQP on a_1..a_n (and q_1..q_n
        with free altitude; dense, seconds up to a few hundred nodes at constant
        q, a few dozen with free altitude) or Ipopt through CasADi on a, u (and
        q) at every node (sparse; for large n, docs/models/trajectory.md).
        ``"ipopt"`` is refused for the other methods.
    climb_gravity : bool
        Free altitude: take the model's fuel flow and envelope at the
        constant-q acceleration κ a that needs the same thrust minus drag as a
        on the path's own flight-path angle, a + g (sin γ − sin γ_q) (the map
        was trimmed on constant-q climbs;
        :mod:`~hyperascent.trajectory._free_gravity`). False: at a itself, as
        if the path climbed as the constant-q one does. No effect at constant q
        (κ = 1 there).
    own_turn : bool
        Price every node on the schedule's own turn, γ̇ = a dγ/dV (at constant q
        γ̇ = γ̇_q + (ȧ / a) tan γ), instead of the map's constant-a turn: the
        model at the map point with the node's forces along and normal to the path,
        (a / ν, ν f + (ν − 1) m_e / C) (the normal balance,
        :func:`~hyperascent.trajectory.normal_balance.normal_balance`; ν depends on
        a_i−1, a_i, a_i+1, with exact gradients), and the envelope there. For
        ``"direct"`` (SLSQP, or Ipopt on a, u and ν with the normal balance as
        constraints, :mod:`~hyperascent.trajectory._optimize_turns_ipopt`),
        ``"max_acceleration"``, ``"constant"`` and ``"dynamic_programming"`` (over
        pairs of neighbours' levels) at constant q, and ``"direct"`` (with
        ``climb_gravity``) with free altitude (SLSQP,
        :mod:`~hyperascent.trajectory._optimize_free_turns`: ν also depends on
        q_i−2..q_i+2; or Ipopt on a, q, u and ν,
        :mod:`~hyperascent.trajectory._optimize_free_turns_ipopt`; the ends' flight-path
        angles are bounded by the own-turn optimum's at the corridor's top q); the model
        needs its ``empty_mass``
        (:attr:`Surrogate.empty_mass`).
    map_turn_optimum : Trajectory, optional
        With ``own_turn`` and free altitude: the map-turn free optimum of the same
        arguments (``optimize_ascent`` with ``own_turn=False``, ``method="direct"``),
        used instead of computing it again (the own-turn problem starts from it and
        bounds nothing by it). Checked: a free-altitude, map-turn, direct trajectory
        on the same Mach nodes and fuel at the start, its q within the bounds (and on
        the fixed ends). A study that runs both saves the map-turn solve.

    Returns
    -------
    Trajectory
        The schedule with its fuel (Eq. 15), times (Eq. 18) and flight-path
        angles (Eq. 11); ``fuel_used`` [kg] and ``total_time`` [s] for the whole
        ascent.

    Raises
    ------
    InputError
        Naming the bad argument, its value and the allowed range; also when the
        vehicle cannot trim at ``min_acceleration`` somewhere on the path.
    ConvergenceError
        If the fuel along a schedule does not converge.

    Examples
    --------
    ``optimize_ascent(s, mach_start=7.0, mach_end=13.0, dynamic_pressure=100e3)``

    Notes
    -----
    The BLAS behind SciPy runs single-threaded inside (threadpoolctl): SLSQP's
    matrices are small (n <= a few hundred), and on a loaded 2-core machine a
    multi-threaded BLAS made the direct method 3-5 times slower (2.5 vs 0.7 s
    at 21 nodes).
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _optimize_ascent(model, mach_start, mach_end, dynamic_pressure,
                                fuel_fraction_start, method, nodes, acceleration, starts,
                                min_acceleration, spacing, seed, levels,
                                dynamic_pressure_bounds, dynamic_pressure_start,
                                dynamic_pressure_end, max_flight_path_angle, solver,
                                dynamic_pressure_levels, climb_gravity, own_turn,
                                map_turn_optimum)


def _optimize_ascent(model, mach_start, mach_end, dynamic_pressure, fuel_fraction_start, method,
                     nodes, acceleration, starts, min_acceleration, spacing, seed, levels,
                     dynamic_pressure_bounds, dynamic_pressure_start, dynamic_pressure_end,
                     max_flight_path_angle, solver, dynamic_pressure_levels,
                     climb_gravity=True, own_turn=False, map_turn_optimum=None) -> Trajectory:
    """:func:`optimize_ascent` without the BLAS thread limit (same arguments, in order)."""
    if map_turn_optimum is not None and not (own_turn and isinstance(dynamic_pressure, str)):
        raise InputError("map_turn_optimum", "a Trajectory", "None unless own_turn = True and "
                         "dynamic_pressure = 'free'")
    if not isinstance(own_turn, bool | np.bool_):
        raise InputError("own_turn", own_turn, "True or False")
    if method not in METHODS:
        raise InputError("method", method, "one of " + ", ".join(repr(m) for m in METHODS))
    if solver not in SOLVERS:
        raise InputError("solver", solver, "one of " + ", ".join(repr(m) for m in SOLVERS))
    free = isinstance(dynamic_pressure, str) and dynamic_pressure == "free"
    if solver != "slsqp" and method != "direct":
        raise InputError("solver", solver, "'slsqp' unless method = 'direct'")
    if method == "constant":
        if acceleration is None:
            raise InputError("acceleration", None, "a number > 0 m/s^2 for method = 'constant'")
        acceleration = float(require_in_range("acceleration", acceleration, 0.0,
                                              low_inclusive=False, unit="m/s^2"))
    elif acceleration is not None:
        raise InputError("acceleration", acceleration, "None unless method = 'constant'")
    count = checked_count("starts", starts, 1)
    own_grid = bool(own_turn) and method == "dynamic_programming"
    levels = checked_count("levels", (21 if free or own_grid else 81) if levels is None
                           else levels, 5 if own_grid else 2)
    if own_turn:
        _check_own_turn(model, method, free)
    if free:
        if method not in ("direct", "dynamic_programming"):
            raise InputError("method", method, "'direct' or 'dynamic_programming' when "
                             "dynamic_pressure = 'free'")
        problem, q_low, q_high, angle = checked_free(
            model, mach_start, mach_end, fuel_fraction_start, nodes, min_acceleration,
            dynamic_pressure_bounds, dynamic_pressure_start, dynamic_pressure_end,
            max_flight_path_angle)
        if not isinstance(climb_gravity, bool | np.bool_):
            raise InputError("climb_gravity", climb_gravity, "True or False")
        problem = replace(problem, climb_gravity=bool(climb_gravity))
        if own_turn:
            if map_turn_optimum is not None:
                _check_map_turn_optimum(map_turn_optimum, problem, q_low, q_high)
            return _free_own_turn_ascent(problem, float(model.empty_mass), q_low, q_high,
                                         angle, count, seed, map_turn_optimum, solver)
        if method == "dynamic_programming":
            pressures = checked_count("dynamic_pressure_levels", dynamic_pressure_levels, 2)
            a, q, message = free_dynamic_programming_schedule(problem, q_low, q_high, angle,
                                                              levels, pressures)
            if problem.climb_gravity:
                # the grid's κ is each node's incoming segment's; the schedule is put on the
                # envelope of the nodes' own κ (both segments) that the fuel is reported with
                finished = finish_free_start(problem, a, q, q_low, q_high, float(np.sin(angle)))
                if finished is not None:
                    a, q = finished[2], finished[3]
            return _free_trajectory(problem, q, a, method, True, message)
        return _free_ascent(problem, q_low, q_high, angle, count, seed, solver)
    problem = checked_problem(model, mach_start, mach_end, dynamic_pressure, fuel_fraction_start,
                              nodes, min_acceleration, spacing)
    if own_turn:
        return _own_turn_ascent(problem, float(model.empty_mass), method, acceleration, count,
                                seed, solver, levels)
    if method == "dynamic_programming":
        a, message = dynamic_programming_schedule(problem, levels)
        return build_trajectory(problem, a, method=method, converged=True, message=message)
    if method == "constant":
        a = constant_schedule(problem, acceleration)
        lowered = int(np.sum(a < acceleration))
        return build_trajectory(problem, a, method=method, converged=True,
                                message=f"a = {acceleration:g} m/s^2, lowered to the envelope "
                                        f"at {lowered} of {a.size} nodes")
    if method == "max_acceleration":
        a = max_acceleration_schedule(problem)
        return build_trajectory(problem, a, method=method, converged=True,
                                message="a on the envelope at every node")
    sequential = sequential_schedule(problem)
    if method == "sequential":
        return build_trajectory(problem, sequential, method=method, converged=True,
                                message="a minimises mdot_f / a at every node (Eq. 20)")
    envelope = max_acceleration_schedule(problem)
    first = problem.envelope(np.arange(problem.path.size), problem.fuel_fraction_start)
    # where the vehicle cannot trim with the starting fuel (it can with the fuel left by then),
    # start from the envelope of the fuel actually on board
    first = np.where(np.isfinite(first), first, envelope)
    guesses = start_schedules(problem, np.maximum(first, problem.min_acceleration), count, seed,
                              [sequential, envelope])
    optimiser = ipopt_schedule if solver == "ipopt" else direct_schedule
    a, converged, message = optimiser(problem, guesses)
    return build_trajectory(problem, a, method=method, converged=converged, message=message)


#: The methods that price the nodes on the schedule's own turn (``own_turn=True``).
OWN_TURN_METHODS = ("direct", "max_acceleration", "constant", "dynamic_programming")


def _check_own_turn(model, method: str, free: bool) -> None:
    """Refuse ``own_turn=True`` where it is not built, naming the reason."""
    if method not in OWN_TURN_METHODS:
        raise InputError("own_turn", True, "False unless method is one of "
                         + ", ".join(repr(m) for m in OWN_TURN_METHODS))
    if free and method != "direct":
        raise InputError("own_turn", True, "False with dynamic_pressure = 'free' unless "
                         "method = 'direct'")
    empty = getattr(model, "empty_mass", None)
    if empty is None or not np.isfinite(empty) or empty <= 0.0:
        raise InputError("own_turn", True, "False for a model without an empty mass "
                         f"(its empty_mass is {empty}; Surrogate.from_map(empty_mass=...))")


def _held_ends(problem: Problem, empty_mass: float, envelope, reference
               ) -> tuple[TurningProblem, np.ndarray | None]:
    """Return the own-turn problem with a_1 and a_n held, and the own-turn envelope schedule.

    The ends are ``reference``'s (a map-turn optimum), or the own-turn envelope's where
    lower. On fine grids (MAX-1B at 1001 nodes) the Newton iteration onto the own-turn
    envelope from the map's ``envelope`` can diverge (ν's fixed point); then the
    reference's ends are held and the envelope schedule is None.
    """
    try:
        top = TurningProblem(problem, empty_mass).project(envelope, np.inf)
    except ConvergenceError:
        top = None
    ends = reference[[0, -1]] if top is None else np.minimum(reference[[0, -1]], top[[0, -1]])
    return TurningProblem(problem, empty_mass,
                          end_accelerations=(float(ends[0]), float(ends[1]))), top


def _own_turn_dynamic_programming(problem: Problem, empty_mass: float, envelope, levels: int
                                  ) -> Trajectory:
    """Run the own-turn dynamic programme with the direct method's end rule.

    a_1 and a_n are held at the map-turn dynamic programme's optimum's (the map-turn
    global optimum, no start needed), or at the own-turn envelope's where lower; the
    own-turn envelope schedule, its ends the held ones, is one more level at every node.
    """
    mapped = dynamic_programming_schedule(problem, 81)[0]  # the constant-q default levels
    turning, top = _held_ends(problem, empty_mass, envelope, mapped)
    ends = turning.end_accelerations
    if top is not None:
        top = np.array(top, dtype=float)
        top[[0, -1]] = ends
    a, message = turning_dynamic_programming_schedule(turning, levels, envelope=top)
    return turning_trajectory(turning, a, method="dynamic_programming", converged=True,
                              message=f"{message}; ends held at a = {ends[0]:.4g}, "
                                      f"{ends[1]:.4g} m/s^2 (the map-turn dynamic programme's, "
                                      f"or the own-turn envelope's where lower)")


def _own_turn_ascent(problem: Problem, empty_mass: float, method: str, acceleration,
                     count: int, seed: int, solver: str = "slsqp", levels: int = 21
                     ) -> Trajectory:
    """Return the schedule of ``method`` with every node priced on its own turn.

    The direct method holds a_1 and a_n, and so the flight-path angles at both ends
    (sin γ = a (dh/dV)_q / V), at the map-turn optimum's, or at the own-turn envelope's
    (the ``"max_acceleration"`` schedule's) where that is lower: with free ends the
    optimum pushes over into its last node, a first-order saving of lift whose lower
    end γ a continuing flight pays back (the lift's first-order terms of a push-over and
    of the pull-up that undoes it cancel). Its starts are the map-turn optimum, the
    own-turn envelope and the constant-q problem's (the sequential optimum, the envelope,
    scaled envelopes, random schedules), each put on the own-turn envelope
    (:meth:`TurningProblem.project`) before the solver: SLSQP with ν eliminated, or
    Ipopt on the full space of a, the fuel and ν (``solver="ipopt"``,
    :mod:`~hyperascent.trajectory._optimize_turns_ipopt`; then the map-turn optimum
    whose ends are held is Ipopt's too).
    """
    envelope = max_acceleration_schedule(problem)
    if method == "dynamic_programming":
        return _own_turn_dynamic_programming(problem, empty_mass, envelope, levels)
    turning = TurningProblem(problem, empty_mass)
    if method == "max_acceleration":
        a = turning.project(envelope, np.inf)
        return turning_trajectory(turning, a, method=method, converged=True,
                                  message="a on the own-turn envelope at every node")
    if method == "constant":
        a = turning.project(np.minimum(acceleration, envelope), acceleration)
        lowered = int(np.sum(a < acceleration * (1.0 - 1e-12)))
        return turning_trajectory(turning, a, method=method, converged=True,
                                  message=f"a = {acceleration:g} m/s^2, lowered to the own-turn "
                                          f"envelope at {lowered} of {a.size} nodes")
    first = problem.envelope(np.arange(problem.path.size), problem.fuel_fraction_start)
    first = np.where(np.isfinite(first), first, envelope)
    starts = start_schedules(problem, np.maximum(first, problem.min_acceleration), count, seed,
                             [sequential_schedule(problem), envelope])
    tangential = (ipopt_schedule if solver == "ipopt" else direct_schedule)(problem, starts)[0]
    turning, top = _held_ends(problem, empty_mass, envelope, tangential)
    ends = turning.end_accelerations
    guesses = []
    for start in [tangential, *([] if top is None else [top]), *starts]:
        try:
            guesses.append(turning.project(start))
        except (InputError, ConvergenceError):  # a start the own turns cannot fly
            continue
    if not guesses:
        raise ConvergenceError("no start of the own-turn direct method lies on its envelope "
                               "(every projection failed)")
    optimiser = turning_ipopt_schedule if solver == "ipopt" else direct_schedule
    a, converged, message = optimiser(turning, guesses[:count])
    return turning_trajectory(turning, a, method="direct", converged=converged,
                              message=f"{message}; ends held at a = {ends[0]:.4g}, "
                                      f"{ends[1]:.4g} m/s^2 (the map-turn optimum's, or the "
                                      f"own-turn envelope's where lower)")


def _check_map_turn_optimum(mapped, problem: Problem, q_low, q_high) -> None:
    """Refuse a ``map_turn_optimum`` that is not the map-turn free optimum of ``problem``."""
    if not isinstance(mapped, Trajectory):
        raise InputError("map_turn_optimum", type(mapped).__name__, "a Trajectory")
    if mapped.own_turn or mapped.method != "direct":
        raise InputError("map_turn_optimum", f"a {mapped.method} trajectory"
                         + (" on its own turns" if mapped.own_turn else ""),
                         "the map-turn direct optimum (own_turn=False, method='direct')")
    mach = np.asarray(mapped.mach, dtype=float)
    if mach.shape != problem.path.mach.shape or not np.allclose(mach, problem.path.mach,
                                                                rtol=1e-12, atol=0.0):
        raise InputError("map_turn_optimum.mach", f"{mach.size} nodes from {mach[0]:g} to "
                         f"{mach[-1]:g}", f"the problem's {problem.path.mach.size} nodes "
                         f"from {problem.path.mach[0]:g} to {problem.path.mach[-1]:g}")
    start = float(mapped.fuel_fraction[0])
    if abs(start - problem.fuel_fraction_start) > 1e-12:
        raise InputError("map_turn_optimum.fuel_fraction[0]", start,
                         f"{problem.fuel_fraction_start:g} (fuel_fraction_start)")
    q = np.asarray(mapped.dynamic_pressure, dtype=float)
    slack = 1e-9 * np.abs(q_high)
    if np.any(q < q_low - slack) or np.any(q > q_high + slack):
        raise InputError("map_turn_optimum.dynamic_pressure", f"{q.min():.6g}-{q.max():.6g} Pa",
                         "within the dynamic-pressure bounds and on the fixed ends")


def _free_own_turn_ascent(base: Problem, empty_mass: float, q_low, q_high, angle: float,
                          count: int, seed: int, mapped: Trajectory | None = None,
                          solver: str = "slsqp") -> Trajectory:
    """Return the free-altitude direct optimum with every node priced on its own turn.

    The ends' flight-path angles are bounded by a reference ascent's (sin γ_1 no
    larger, sin γ_n no smaller, :mod:`~hyperascent.trajectory._optimize_free_turns`):
    the own-turn direct optimum on the free path's nodes at the corridor's top q (each
    end clipped to its bounds), whose ends are held at the map-turn optimum's or the
    own-turn envelope's where lower (:func:`_own_turn_ascent`). So the free problem
    holds that constant-q ascent, which is its first start. Where it cannot be flown,
    the map-turn free optimum's (:func:`_free_ascent`) on its own-turn envelope. Not
    the map-turn optimum's first (``mapped``, computed here unless given): its end angles
    are free in its own pricing (MAX-1B's
    with the ends at 100 kPa starts at 2.5°, twice the climb's 1.24°, and from there the
    own-turn optimum pushed over into a path SLSQP could not make feasible). The other
    starts: the map-turn optimum on its own-turn envelope, and the own-turn envelopes
    at q_low and at the corridor's middle. ``solver`` solves all three problems (the
    map-turn free one, the constant-q one at the top q and the own-turn free one: SLSQP,
    or Ipopt on a, q, the fuel and ν,
    :mod:`~hyperascent.trajectory._optimize_free_turns_ipopt`).
    """
    if not base.climb_gravity:
        raise InputError("climb_gravity", False, "True with own_turn and free altitude (the "
                         "normal balance prices the path's own γ, and its gravity with it)")
    if mapped is None:
        mapped = _free_ascent(base, q_low, q_high, angle, count, seed, solver)
    q_map = np.asarray(mapped.dynamic_pressure, dtype=float)
    top = np.clip(np.full(q_map.size, q_high[1]), q_low, q_high)
    starts, reference = [], None
    top_problem = free_problem(base, top)
    try:
        constant = _own_turn_ascent(top_problem, empty_mass, "direct", None, count, seed,
                                    solver)
    except (InputError, ConvergenceError):  # the top q cannot be flown on its own turns
        constant = None
    else:
        a = np.asarray(constant.acceleration, dtype=float)
        starts.append((a, top))
        reference = (f"the own-turn optimum at q = {q_high[1] / 1e3:g} kPa",
                     a[[0, -1]] * end_slopes(PathTurns.on_path(top_problem.path)))
    levels = (None, q_low[1], 0.5 * (q_low[1] + q_high[1]))
    for level in levels[:max(count - 1, 1)]:
        q = q_map if level is None else np.clip(np.full(q_map.size, level), q_low, q_high)
        problem = free_problem(base, q)
        turning = TurningProblem(problem, empty_mass)
        try:
            a = (turning.project(np.asarray(mapped.acceleration, dtype=float)) if level is None
                 else turning.project(max_acceleration_schedule(problem), np.inf))
        except (InputError, ConvergenceError):
            # a profile whose fixed ends dive too steeply to trim, or turns past any
            # equivalent point (path A's pull-up, ν = 1.95): not a start
            continue
        starts.append((a, q))
        if reference is None and level is None:
            reference = ("the map-turn optimum's on its own-turn envelope",
                         a[[0, -1]] * end_slopes(turning.turns))
    if reference is None:
        raise ConvergenceError("no reference for the own-turn free-altitude problem's end "
                               "angles: neither the top q nor the map-turn optimum can be "
                               "flown on its own turns")
    end_sines = tuple(float(v) for v in reference[1])
    optimiser = free_turning_ipopt_schedule if solver == "ipopt" else free_turning_schedule
    a, q, converged, message = optimiser(base, empty_mass, q_low, q_high, angle, end_sines,
                                         starts)
    turning = TurningProblem(free_problem(base, q), empty_mass,
                             end_accelerations=(float(a[0]), float(a[-1])))
    kept = (f"; {constant.fuel_used:.10g} kg at the top q" if constant is not None else "")
    return turning_trajectory(
        turning, a, method="direct", converged=converged,
        message=f"{message}; end angles bounded by {reference[0]} (γ_1 <= "
                f"{np.degrees(np.arcsin(end_sines[0])):.3f}°, γ_n >= "
                f"{np.degrees(np.arcsin(end_sines[1])):.3f}°{kept}); the map-turn optimum "
                f"burns {mapped.fuel_used:.6g} kg on the map's turn")


def _free_ascent(base: Problem, q_low, q_high, angle: float, count: int, seed: int,
                 solver: str = "slsqp") -> Trajectory:
    """Run the free-altitude direct optimisation from ``count`` starts.

    The starts: the grid optimum, the sequential optima at constant q, then random
    q profiles.
    """
    rng = np.random.default_rng(seed)
    n = base.path.size
    levels = [q_high[1], q_low[1], 0.5 * (q_low[1] + q_high[1])]
    profiles = [np.clip(np.full(n, q), q_low, q_high) for q in levels]
    while len(profiles) < count:
        walk = np.cumsum(rng.normal(0.0, 1.0, n)) / np.sqrt(n)
        share = np.clip(rng.uniform(0.0, 1.0) + 0.3 * walk, 0.0, 1.0)
        profiles.append(np.clip(q_low[1] + share * (q_high[1] - q_low[1]), q_low, q_high))
    grid_start, grid_message = free_seed(base, q_low, q_high, angle)
    starts = [grid_start]
    for q in profiles[:count - 1]:
        try:
            starts.append((sequential_schedule(free_problem(base, q)), q))
        except (InputError, ConvergenceError):
            # a q profile with a fixed end far from its middle dives so steeply into that
            # end that the map cannot trim it (climb_gravity): not a start
            continue
    optimiser = free_ipopt_schedule if solver == "ipopt" else free_schedule
    a, q, converged, message = optimiser(base, q_low, q_high, angle, starts)
    sine = float(np.sin(angle))
    polished = finish_free_start(base, a, q, q_low, q_high, sine)
    grid = finish_free_start(base, *grid_start, q_low, q_high, sine)
    message = f"{message}; first start: {grid_message}"
    if grid is not None and not grid[0] and (polished is None or polished[0]
                                             or grid[1] < polished[1] * (1 - 1e-9)):
        # a local solver may leave a grid optimum that sits on a kink of the surrogate for a
        # worse stationary point (Ipopt on the coarse MAX-1B map, docs/models/trajectory.md)
        a, q, converged = grid[2], grid[3], False
        message += f"; kept that start, which burns less ({grid[1]:.10g} kg) than its polish"
    return _free_trajectory(base, q, a, "direct", converged, message)


def _free_trajectory(base: Problem, q, a, method: str, converged: bool, message: str
                     ) -> Trajectory:
    """Return the free-altitude schedule (a, q) on its path; its message says how it turns.

    The map holds the constant-q climb's rate of γ (Eq. 12); a free path turns at its
    own, and the lift it needs beyond the map's, m V (dγ/dt − dγ_q/dt)
    (:func:`~hyperascent.trajectory._free_gravity.turn_excess`), is not in its fuel flow.
    """
    problem = free_problem(base, q)
    trajectory = build_trajectory(problem, a, method=method, converged=converged,
                                  message=message, free_altitude=True)
    excess = turn_excess(trajectory.speed, trajectory.acceleration, trajectory.dynamic_pressure,
                         trajectory.flight_path_angle, problem.factor(np.arange(q.size)))
    i = int(np.argmax(np.abs(excess)))
    return replace(trajectory, message=(
        f"{message}; turn beyond the map's constant-q climb, V (dγ/dt − dγ_q/dt): up to "
        f"{excess[i]:+.3g} m/s^2 ({excess[i] / STANDARD_GRAVITY:+.2g} g) at Mach "
        f"{trajectory.mach[i]:.4g}, lift not in the fuel flow"))
