"""Benchmarks of the trajectory layer: surrogate fit, optimisers, dynamic programming, simulate.

They run on an operating map of the paper's size (13 Mach numbers x 7
accelerations x 11 fuel fractions at one dynamic pressure) whose fuel flow is
known in closed form, written by the package's own map writer, so that the
timings measure the trajectory code and not the trims behind a real map:

    mdot = (c0 + c1 a + c2 a^2)(1 + k f) [kg/s], trimmed up to A_MAX [m/s^2].

Eq. (19) puts its optimum near a* = sqrt(c0/c2) (exactly for k = 0). The
tests of the trajectory layer use the same map.
"""

from __future__ import annotations

import importlib.util
from types import SimpleNamespace

import numpy as np

from hyperascent.bench.timing import time_call

__all__ = ["A_MAX", "CAPACITY", "TankOnly", "closed_form_map", "closed_form_trim", "fuel_flow",
           "run_trajectory_benchmarks"]

#: Coefficients of the closed-form fuel flow [kg/s], [kg/m], [kg s/m^2], [-].
C0, C1, C2, K = 2.0, 0.6, 0.25, 0.3
#: Largest trimmed acceleration of the map [m/s^2].
A_MAX = 4.0
#: Tank capacity written into the map [kg].
CAPACITY = 2.0e4
#: Empty mass of the normal-balance benchmark: MAX-1A's (Table 1) [kg].
EMPTY_MASS = 19300.0


def fuel_flow(acceleration, fuel_fraction):
    """Return the map's fuel flow (c0 + c1 a + c2 a^2)(1 + k f) [kg/s].

    Parameters
    ----------
    acceleration : array_like
        a [m/s^2].
    fuel_fraction : array_like
        f [-].

    Returns
    -------
    numpy.ndarray
        mdot [kg/s].
    """
    a = np.asarray(acceleration, dtype=float)
    return (C0 + C1 * a + C2 * a * a) * (1.0 + K * np.asarray(fuel_fraction, dtype=float))


def closed_form_map(mach=(7.0, 7.5, 8.0, 8.5, 9.0), acceleration=(0.0, 1.0, 2.0, 3.0, 4.0, 5.0),
                    fuel_fraction=(0.0, 0.5, 1.0), dynamic_pressure=100e3, alpha=None):
    """Build an operating map of the closed-form fuel flow, as ``maps.runner.map_dataset`` does.

    Parameters
    ----------
    mach, acceleration, fuel_fraction, dynamic_pressure : array_like
        Grid axes [-], [m/s^2], [-], [Pa]. Points above :data:`A_MAX` are
        infeasible (reason: an equivalence-ratio limit).
    alpha : callable, optional
        ``alpha(a [m/s^2], f [-]) -> rad`` recorded as the trims' angle of attack (for
        :class:`~hyperascent.trajectory.LiftPolar`); default none recorded.

    Returns
    -------
    xarray.Dataset
        The map, with ``fuel_capacity`` = :data:`CAPACITY`.
    """
    from hyperascent.maps.grid import MapGrid
    from hyperascent.maps.runner import map_dataset
    from hyperascent.maps.variables import empty_record

    grid = MapGrid.from_axes(mach=mach, acceleration=acceleration, fuel_fraction=fuel_fraction,
                             dynamic_pressure=dynamic_pressure)
    records = {}
    for point in grid.points():
        _, f, _, a = point
        record = empty_record()
        if a <= A_MAX:
            record.update(status="trimmed", converged=True, reason="converged", mode="scram",
                          fuel_mass_flow=float(fuel_flow(a, f)), evaluations=10)
            if alpha is not None:
                record.update(alpha=float(alpha(a, f)))
        else:
            record.update(status="infeasible", reason="at a limit: equivalence ratio")
        records[point] = record
    return map_dataset(grid, records, {"vehicle_name": "closed-form", "fuel_capacity": CAPACITY,
                                       "vehicle_file_hash": "0" * 16})


class TankOnly:
    """What :func:`hyperascent.trajectory.simulate` needs of a vehicle: the tank."""

    def mass_properties(self, fuel_fraction):
        """Fuel on board [kg] at a fuel fraction [-] (the only mass property used)."""
        return SimpleNamespace(fuel_mass=fuel_fraction * CAPACITY)


def closed_form_trim(vehicle, *, mach, dynamic_pressure, acceleration, fuel_fraction,
                     initial=None, **options):
    """Return the map's own fuel flow as a converged trim (what re-trimming its vehicle gives)."""
    return SimpleNamespace(converged=True, reason="converged",
                           fuel_mass_flow=float(fuel_flow(acceleration, fuel_fraction)))


def run_trajectory_benchmarks(repeats: int = 3, nodes: int = 50) -> list[dict]:
    """Time the surrogate fit, each optimiser and simulate on a paper-sized closed-form map.

    Parameters
    ----------
    repeats : int
        Timed repeats per entry.
    nodes : int
        Nodes of the Mach 7 -> 13 schedules [-].

    Returns
    -------
    list of dict
        :func:`~hyperascent.bench.timing.time_call` entries with ``name`` and
        ``per_second``; the optimisers' entries also carry ``fuel_used`` [kg].
    """
    from hyperascent.trajectory import Surrogate, optimize_ascent, simulate

    ds = closed_form_map(mach=np.linspace(7.0, 13.0, 13), acceleration=np.arange(0.0, 7.0),
                         fuel_fraction=np.linspace(0.0, 1.0, 11))
    results = []
    fit = time_call(lambda: Surrogate.from_map(ds), repeats=repeats)
    results.append({"name": "surrogate fit: 13 x 7 x 11 map", **fit,
                    "per_second": 1.0 / fit["median"]})
    surrogate = Surrogate.from_map(ds)
    trajectories = {}
    for method in ("direct", "sequential", "dynamic_programming"):
        def solve(method=method):
            trajectories[method] = optimize_ascent(surrogate, 7.0, 13.0, 100e3,
                                                   method=method, nodes=nodes)
        timing = time_call(solve, repeats=repeats, warmup=0)
        results.append({"name": f"optimize_ascent {method}: Mach 7 -> 13, n = {nodes}",
                         **timing, "per_second": 1.0 / timing["median"],
                         "fuel_used": float(trajectories[method].fuel_used)})
    # the two solvers of the direct method as n grows: SLSQP's dense subproblems (O(n^3))
    # against Ipopt's sparse full-space form (CasADi, when installed)
    solvers = ("slsqp", "ipopt") if importlib.util.find_spec("casadi") else ("slsqp",)
    for count, solver in [(n, s) for n in (nodes, 200, 1000) for s in solvers]:
        if (count, solver) in ((nodes, "slsqp"), (1000, "slsqp")):  # above; 1000: ~1.5 min
            continue
        def solve(count=count, solver=solver):
            trajectories[count, solver] = optimize_ascent(
                surrogate, 7.0, 13.0, 100e3, method="direct", nodes=count, solver=solver)
        timing = time_call(solve, repeats=repeats, warmup=0)
        results.append({"name": f"optimize_ascent direct ({solver}): Mach 7 -> 13, n = {count}",
                         **timing, "per_second": 1.0 / timing["median"],
                         "fuel_used": float(trajectories[count, solver].fuel_used)})
    # free altitude (paper §IV.D) on a three-q map: the grid over (q, a) alone, then each
    # solver started from it (one repeat: seconds each)
    multi_q = Surrogate.from_map(closed_form_map(
        mach=np.linspace(7.0, 13.0, 13), acceleration=np.arange(0.0, 7.0),
        fuel_fraction=np.linspace(0.0, 1.0, 11), dynamic_pressure=(50e3, 75e3, 100e3)))
    for method, solver in (("dynamic_programming", "slsqp"), ("direct", "slsqp"),
                           ("direct", "ipopt")):
        if solver not in solvers:
            continue
        def solve(method=method, solver=solver):
            trajectories["free", method, solver] = optimize_ascent(
                multi_q, 7.0, 13.0, "free", method=method, nodes=26, solver=solver)
        timing = time_call(solve, repeats=1, warmup=0)
        label = "grid over (q, a)" if method == "dynamic_programming" else f"direct ({solver})"
        results.append({"name": f"optimize_ascent free altitude, {label}: Mach 7 -> 13, n = 26",
                         **timing, "per_second": 1.0 / timing["median"],
                         "fuel_used": float(trajectories["free", method, solver].fuel_used)})
    best = trajectories["direct"]
    from hyperascent.trajectory.normal_balance import normal_balance

    balance = time_call(lambda: normal_balance(best, surrogate, empty_mass=EMPTY_MASS),
                        repeats=repeats)
    results.append({"name": f"normal_balance of the direct optimum, n = {nodes}", **balance,
                    "per_second": 1.0 / balance["median"]})
    turning = Surrogate.from_map(ds, empty_mass=EMPTY_MASS)

    def solve_own_turn():
        trajectories["own_turn"] = optimize_ascent(turning, 7.0, 13.0, 100e3, method="direct",
                                                   nodes=nodes, own_turn=True)
    timing = time_call(solve_own_turn, repeats=repeats, warmup=0)
    results.append({"name": f"optimize_ascent direct on its own turns (the map-turn optimum "
                            f"first): Mach 7 -> 13, n = {nodes}", **timing,
                    "per_second": 1.0 / timing["median"],
                    "fuel_used": float(trajectories["own_turn"].fuel_used)})
    if "ipopt" in solvers:
        def solve_own_turn_ipopt():
            trajectories["own_turn", "ipopt"] = optimize_ascent(
                turning, 7.0, 13.0, 100e3, method="direct", nodes=200, own_turn=True,
                solver="ipopt")
        timing = time_call(solve_own_turn_ipopt, repeats=1, warmup=0)
        results.append({"name": "optimize_ascent direct on its own turns, Ipopt (full space, "
                                "the map-turn Ipopt optimum first): Mach 7 -> 13, n = 200",
                        **timing, "per_second": 1.0 / timing["median"],
                        "fuel_used": float(trajectories["own_turn", "ipopt"].fuel_used)})

    def solve_own_turn_grid():
        trajectories["own_turn", "dp"] = optimize_ascent(
            turning, 7.0, 13.0, 100e3, method="dynamic_programming", nodes=26, own_turn=True)
    timing = time_call(solve_own_turn_grid, repeats=1, warmup=0)
    results.append({"name": "optimize_ascent dynamic programming on its own turns (21 levels, "
                            "3 refined windows): Mach 7 -> 13, n = 26",
                    **timing, "per_second": 1.0 / timing["median"],
                    "fuel_used": float(trajectories["own_turn", "dp"].fuel_used)})
    own_multi_q = Surrogate.from_map(closed_form_map(
        mach=np.linspace(7.0, 13.0, 13), acceleration=np.arange(0.0, 7.0),
        fuel_fraction=np.linspace(0.0, 1.0, 11), dynamic_pressure=(50e3, 75e3, 100e3)),
        empty_mass=EMPTY_MASS)

    def solve_free_own_turn():
        trajectories["free", "own_turn"] = optimize_ascent(
            own_multi_q, 7.0, 13.0, "free", method="direct", nodes=11, own_turn=True)
    timing = time_call(solve_free_own_turn, repeats=1, warmup=0)
    results.append({"name": "optimize_ascent free altitude on its own turns (the map-turn free "
                            "optimum and the 100 kPa own-turn one first): Mach 7 -> 13, n = 11",
                    **timing, "per_second": 1.0 / timing["median"],
                    "fuel_used": float(trajectories["free", "own_turn"].fuel_used),
                    "note": "a timing case: this map's fuel flow barely depends on the mass, "
                            "which the normal balance prices (docs/models/trajectory.md)"})
    if "ipopt" in solvers:
        def solve_free_own_turn_ipopt():
            trajectories["free", "own_turn", "ipopt"] = optimize_ascent(
                own_multi_q, 7.0, 13.0, "free", method="direct", nodes=11, own_turn=True,
                solver="ipopt")
        timing = time_call(solve_free_own_turn_ipopt, repeats=1, warmup=0)
        results.append({"name": "optimize_ascent free altitude on its own turns, Ipopt (a, q, "
                                "the fuel and ν; its map-turn and 100 kPa own-turn optima on "
                                "Ipopt first): Mach 7 -> 13, n = 11",
                        **timing, "per_second": 1.0 / timing["median"],
                        "fuel_used": float(trajectories["free", "own_turn", "ipopt"].fuel_used)})
    # the own-turn optimum on the drag polar in the lift (LiftPolar: 3 map fractions per
    # evaluation, its curvature from the fitted α; α rising with the mass, as lift must)
    from hyperascent.trajectory import LiftPolar

    polar = LiftPolar(Surrogate.from_map(
        closed_form_map(mach=np.linspace(7.0, 13.0, 13), acceleration=np.arange(0.0, 7.0),
                        fuel_fraction=(0.0, 0.5, 1.0),
                        alpha=lambda a, f: 0.02 + 0.02 * f + 0.002 * a),
        empty_mass=EMPTY_MASS))
    point = (np.linspace(7.2, 12.8, 26), np.full(26, 2.0), np.full(26, 0.5), np.full(26, 100e3))
    gradient = time_call(lambda: polar.fuel_mass_flow_gradient(*point), repeats=repeats)
    results.append({"name": "LiftPolar fuel_mass_flow_gradient at 26 points", **gradient,
                    "per_second": 1.0 / gradient["median"]})

    def solve_polar():
        trajectories["polar"] = optimize_ascent(polar, 7.0, 13.0, 100e3, method="direct",
                                                nodes=26, own_turn=True)
    timing = time_call(solve_polar, repeats=1, warmup=0)
    results.append({"name": "optimize_ascent direct on its own turns on LiftPolar: Mach 7 -> 13, "
                            "n = 26", **timing, "per_second": 1.0 / timing["median"],
                    "fuel_used": float(trajectories["polar"].fuel_used)})
    sim = time_call(lambda: simulate(TankOnly(), best, trim_function=closed_form_trim),
                    repeats=repeats)
    results.append({"name": f"simulate (closed-form trims, {2 * nodes - 1} samples)", **sim,
                    "per_second": 1.0 / sim["median"],
                    "note": "with the real trim add 2n - 1 trims (10-60 s each here)"})
    return results
