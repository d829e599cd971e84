"""Free altitude by forward dynamic programming over (q, a) at each Mach node (paper §IV.D).

The free-altitude problem of :mod:`~hyperascent.trajectory._optimize_free` has
many local optima on a map's surrogate (its shape-preserving envelope is C1
along each axis but only C0 across them), so the direct method's answer
depends on its starts. This module finds the optimum over a grid without any
starting point, as :mod:`~hyperascent.trajectory.dynamic_programming` does at
constant q. At the fixed Mach node M_i a state is a dynamic pressure q_j from
``pressure_levels`` values evenly spaced in the node's bounds and an
acceleration: one of ``levels`` values evenly spaced in [a_min, a_top], or
"on the envelope" (a_i = a_max(M_i, f_i, q_j)). The fuel on board is a label
(the least fuel burnt per state, exact for the reason the constant-q module
gives). A transition (i−1, s') -> (i, s) joins the nodes (V, h) of the two
states' q and solves Eq. (15)'s implicit trapezoid.

The flight-path angle of Eq. (10), sin γ = a (dh/dV) / V, is bounded on each
segment's slope (h_i − h_i−1)/(V_i − V_i−1) at both of its ends, as the direct
method bounds it (since session 20; before, on :func:`numpy.gradient`'s node
slope, which these bounds imply), so every schedule found here meets the
direct method's |γ| rows: the grid's optimum is an upper bound on the direct
method's (without the climb's gravity, below, exactly), and a start from which
a local solver cannot fall into a worse basin than this grid's.

With ``climb_gravity`` the model is taken at κ a
(:mod:`~hyperascent.trajectory._free_gravity`), κ from the slopes of the
segment that reaches the state: (V + g s)/(V + g s_q) with s the segment's and
s_q that of the constant-q path at the state's q from the previous node's Mach
number (the first node, reached by no segment, as on a constant-q climb). The
direct method's κ uses both of a node's segments, so its envelope can differ
from the grid's by the difference of the two slopes; a grid schedule is
projected onto the direct method's envelope when it is returned
(``method="dynamic_programming"``) or kept as the direct method's answer.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError
from hyperascent.trajectory._free_gravity import gravity
from hyperascent.trajectory._optimize_free import free_path
from hyperascent.trajectory._optimize_problem import Problem

__all__ = ["SEED_GRID", "free_dynamic_programming_schedule", "free_seed"]

#: Sweeps of the implicit trapezoid per transition (it converges in a few: the fuel
#: flow changes little with the fuel burnt over one segment).
_SWEEPS = 200


class _Layer:
    """The states of one node: q, a (NaN: on the envelope), V, h; labels once reached.

    ``level_slope``: dh/dV of the constant-q path at each state's q from the previous
    node's Mach number ``mach_before`` [s] (None for the first node).
    """

    def __init__(self, mach: float, pressures: np.ndarray, grid: np.ndarray,
                 mach_before: float | None = None):
        self.q = np.repeat(pressures, grid.size + 1)
        self.level = np.tile(np.append(grid, np.nan), pressures.size)
        nodes = free_path(np.full(self.q.size, mach), self.q)
        self.speed, self.altitude = nodes.speed, nodes.altitude
        self.mach = mach
        self.level_slope = None
        if mach_before is not None:
            before = free_path(np.full(self.q.size, mach_before), self.q)
            self.level_slope = ((self.altitude - before.altitude)
                                / (self.speed - before.speed))


def _fuel(problem: Problem, mach, q, a, burnt, rate, step, envelope: bool, factor):
    """Solve u = u' + ½ (r' + mdot(M, κ a, f(u), q) / a) ΔV for each pair.

    a is on the envelope (a_max / κ) when ``envelope``; ``factor``: κ [-]. Returns
    (u, a, f, whether the model covers the fuel on board).
    """
    floor = problem.fraction_samples[0]
    u = burnt + rate * step
    for _ in range(_SWEEPS):
        fraction = np.clip(problem.fraction(u), floor, 1.0)
        if envelope:
            top = np.asarray(problem.model.max_acceleration(mach, fraction, q),
                             dtype=float) / factor
            a = np.where(top >= problem.min_acceleration, top, problem.min_acceleration)
        flow = np.asarray(problem.model.fuel_mass_flow(
            mach, np.clip(factor * a, *problem.equivalent_range), fraction, q), dtype=float)
        new = burnt + 0.5 * (rate + flow / a) * step
        done = np.max(np.abs(new - u), initial=0.0) <= problem.tolerance
        u = new
        if done:
            break
    fraction = problem.fraction(u)
    return u, a, np.clip(fraction, floor, 1.0), fraction >= floor


def free_dynamic_programming_schedule(base: Problem, q_low: np.ndarray, q_high: np.ndarray,
                                      max_angle: float, levels: int = 41,
                                      pressure_levels: int = 11
                                      ) -> tuple[np.ndarray, np.ndarray, str]:
    """Least-fuel (a, q) schedule over the grid of the module docstring.

    Parameters
    ----------
    base, q_low, q_high, max_angle
        As :func:`~hyperascent.trajectory._optimize_free.free_schedule` (model and
        Mach nodes; q bounds per node [Pa]; largest |γ| [rad]).
    levels : int
        Acceleration levels K [-], >= 2, from a_min to the highest envelope on the
        path, plus the envelope itself.
    pressure_levels : int
        Dynamic pressures J per node [-], >= 2, evenly spaced in its bounds (one where
        an end is fixed).

    Returns
    -------
    acceleration, dynamic_pressure : numpy.ndarray
        The schedule [m/s^2], [Pa].
    message : str
        The grid and its spacings.

    Raises
    ------
    ConvergenceError
        If no state of some node can be reached.
    """
    n, mach = base.path.size, base.path.mach
    sine = float(np.sin(max_angle))
    pressures = [np.unique(np.linspace(q_low[i], q_high[i], pressure_levels)) for i in range(n)]
    # the highest envelope any state can meet: every node's q levels, the fuel samples
    q_all = np.concatenate(pressures)
    m_all = np.concatenate([np.full(p.size, mach[i]) for i, p in enumerate(pressures)])
    tops = [np.asarray(base.model.max_acceleration(m_all, np.full(q_all.size, f), q_all),
                       dtype=float) for f in base.fraction_samples]
    top = float(np.nanmax(tops)) if np.any(np.isfinite(tops)) else base.min_acceleration
    grid = np.linspace(base.min_acceleration, max(top, base.min_acceleration), levels)
    layers = [_Layer(float(mach[i]), pressures[i], grid, float(mach[i - 1]) if i else None)
              for i in range(n)]

    first = layers[0]
    f0 = np.full(first.q.size, base.fuel_fraction_start)
    envelope = np.asarray(base.model.max_acceleration(first.mach, f0, first.q), dtype=float)
    a = np.where(np.isnan(first.level), envelope, first.level)
    ok = (a >= base.min_acceleration) & (a <= envelope)  # False where envelope is NaN
    a = np.where(ok, a, base.min_acceleration)
    burnt = np.where(ok, 0.0, np.inf)
    rate = np.asarray(base.model.fuel_mass_flow(first.mach, a, f0, first.q), dtype=float) / a
    accelerations, parents = [a], []
    for i in range(1, n):
        source, target = layers[i - 1], layers[i]
        src = np.flatnonzero(np.isfinite(burnt))
        if src.size == 0:
            raise ConvergenceError(f"no state of the free-altitude grid reaches node {i - 1}")
        pair_src, pair_tgt = (x.ravel() for x in np.meshgrid(src, np.arange(target.q.size),
                                                                indexing="ij"))
        step = target.speed[pair_tgt] - source.speed[pair_src]
        slope = (target.altitude[pair_tgt] - source.altitude[pair_src]) / np.where(
            step > 0.0, step, 1.0)
        keep = (step > 0.0) & (np.abs(a[pair_src] * slope) <= source.speed[pair_src] * sine)
        pair_src, pair_tgt, step, slope = (x[keep] for x in (pair_src, pair_tgt, step, slope))
        factor = np.ones(pair_src.size)
        if base.climb_gravity:  # κ of the segment reaching the target (module docstring)
            v, g = target.speed[pair_tgt], gravity(target.altitude[pair_tgt])
            factor = (v + g * slope) / (v + g * target.level_slope[pair_tgt])
        u = np.full(pair_src.size, np.inf)
        a_pair = np.full(pair_src.size, np.nan)
        on_envelope = np.isnan(target.level[pair_tgt])
        for kind in (False, True):
            m = on_envelope == kind
            q = target.q[pair_tgt[m]]
            level = target.level[pair_tgt[m]]
            u_m, a_m, fraction, covered = _fuel(
                base, target.mach, q, level, burnt[pair_src[m]], rate[pair_src[m]], step[m],
                envelope=kind, factor=factor[m])
            top_m = np.asarray(base.model.max_acceleration(target.mach, fraction, q),
                               dtype=float) / factor[m]
            # on the envelope a_m is its value at the fuel of the last sweep, within the
            # trapezoid's tolerance of top_m: compare top_m with a_min, not with a_m
            below_top = (top_m >= base.min_acceleration) if kind else (a_m <= top_m)
            feasible = covered & (a_m >= base.min_acceleration) & below_top & (
                np.abs(a_m * slope[m]) <= target.speed[pair_tgt[m]] * sine) & (
                factor[m] * a_m >= base.equivalent_range[0])
            u[m] = np.where(feasible, u_m, np.inf)
            a_pair[m] = a_m
        # least fuel into each target state
        order = np.lexsort((u, pair_tgt))
        first_of = np.flatnonzero(np.r_[True, np.diff(pair_tgt[order]) > 0])
        best = order[first_of]
        burnt = np.full(target.q.size, np.inf)
        burnt[pair_tgt[best]] = u[best]
        a = np.full(target.q.size, base.min_acceleration)
        a[pair_tgt[best]] = np.where(np.isfinite(u[best]), a_pair[best], base.min_acceleration)
        parent = np.full(target.q.size, -1)
        parent[pair_tgt[best]] = pair_src[best]
        kappa = np.ones(target.q.size)
        kappa[pair_tgt[best]] = factor[best]
        fraction = np.clip(base.fraction(np.where(np.isfinite(burnt), burnt, 0.0)),
                           base.fraction_samples[0], 1.0)
        rate = np.asarray(base.model.fuel_mass_flow(
            target.mach, np.clip(kappa * a, *base.equivalent_range), fraction, target.q),
            dtype=float) / a
        accelerations.append(a)
        parents.append(parent)
    if not np.any(np.isfinite(burnt)):
        raise ConvergenceError("no state of the free-altitude grid reaches the last node")
    k = int(np.argmin(burnt))
    schedule, pressure = np.empty(n), np.empty(n)
    for i in range(n - 1, -1, -1):
        schedule[i], pressure[i] = accelerations[i][k], layers[i].q[k]
        if i:
            k = int(parents[i - 1][k])
    step_q = max(float(np.max((q_high - q_low) / max(pressure_levels - 1, 1))), 0.0)
    message = (f"forward dynamic programming over {n} nodes x ({pressure_levels} dynamic "
               f"pressures, step {step_q / 1e3:.4g} kPa) x ({levels} levels + the envelope, "
               f"spacing {grid[1] - grid[0]:.4g} m/s^2); |γ| bounded on every segment")
    return schedule, pressure, message


#: Nodes (evenly spaced in Mach), acceleration levels and dynamic pressures of the grid
#: that seeds the direct method. On finer nodes a q step of the grid needs a steeper
#: segment than |γ| allows (5 kPa near 100 kPa is ~350 m of altitude; at 4° and a few
#: m/s^2 a segment of 1/25 of Mach 4.5 -> 7 may climb ~600 m); the optimum rides the
#: envelope, so a coarse a grid finds its basin (11 and 41 levels gave the same
#: schedule on both MAX-1B maps).
SEED_GRID = (26, 11, 11)


def free_seed(base: Problem, q_low: np.ndarray, q_high: np.ndarray, max_angle: float
              ) -> tuple[tuple[np.ndarray, np.ndarray], str]:
    """Grid optimum of :data:`SEED_GRID` interpolated onto ``base``'s nodes: a start.

    Returns
    -------
    start : tuple of numpy.ndarray
        (a [m/s^2], q [Pa]) at each of ``base``'s nodes, linear in Mach between the
        grid's nodes.
    message : str
        The grid.
    """
    nodes, levels, pressures = SEED_GRID
    mach = base.path.mach
    if mach.size > nodes:
        coarse = np.linspace(mach[0], mach[-1], nodes)
        low, high = (np.interp(coarse, mach, bound) for bound in (q_low, q_high))
        low[0], high[0], low[-1], high[-1] = q_low[0], q_high[0], q_low[-1], q_high[-1]
        grid_problem = Problem(base.model, free_path(coarse, high), base.fuel_fraction_start,
                               base.min_acceleration, base.tolerance, base.climb_gravity)
    else:
        coarse, low, high, grid_problem = mach, q_low, q_high, base
    a, q, message = free_dynamic_programming_schedule(grid_problem, low, high, max_angle,
                                                      levels, pressures)
    return (np.interp(mach, coarse, a), np.interp(mach, coarse, q)), message
