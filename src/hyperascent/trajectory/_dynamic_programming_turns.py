r"""Dynamic programming on the schedule's own turns: a global check of the own-turn direct method.

On its own turns node i is priced at the map point (κ a_i / ν_i,
ν_i f_i + (ν_i − 1) m_e / C) with ν_i a function of a_i−1, a_i and a_i+1
(:class:`~hyperascent.trajectory._turns.PathTurns`), so the acceleration alone
is no longer a state: a node's fuel flow is known only once the next node's
acceleration is chosen. The state at stage i is the pair (a_i, a_i+1), each from
K levels of its node. Every (stage, pair) keeps, of the paths reaching it, the
one with the least fuel committed by node i, u_i + ½ ΔV_i r_i: the fuel burnt and
node i's share of the next segment, because paths into one pair differ in ν_i
and so in node i's rate r_i = mdot_i / a_i, not only in u_i. A transition
(a_i−1, a_i) -> (a_i, a_i+1) fixes ν_i and solves the implicit trapezoid of
Eq. (15),

    u_i = u_i−1 + ½ ΔV_i−1 (r_i−1 + mdot_f(M_i, κ_i a_i / ν_i, f'_i(u_i), q) / a_i),

vectorised over all K³ triples of a stage. It is feasible where the direct
method's constraints hold at node i (:meth:`TurningProblem.inequalities`): the
equivalent point within its envelope, f' in [f_low, f_high + reach],
κ a / ν within the acceleration axis's reach, and the lift positive. The last
node's ν needs a_n−1 and a_n only, which the last state holds.

The label is exact for the reason of
:mod:`~hyperascent.trajectory.dynamic_programming`: the rest of the ascent depends
on the path so far only through the state and the fuel committed, and one more kg
committed now never saves more than a kg later. (Keeping the least u_i alone left
the synthetic vehicle's optimum 0.014 kg, 8e-6, away however fine the levels.)

The ends are held as the own-turn direct method holds them (one level each), and
the own-turn envelope schedule is one more level at every node, as the map-turn
programme has its "on the envelope" state. A global pass decides the basin;
refined windows around its schedule resolve the optimum
(:func:`turning_dynamic_programming_schedule`). The error is that of the last
levels: second order in their spacing at an interior optimum, first order on the
own-turn envelope away from the envelope schedule's own level.
"""

from __future__ import annotations

import numpy as np

from hyperascent.errors import ConvergenceError
from hyperascent.trajectory._optimize_turns import TurningProblem

__all__ = ["turning_dynamic_programming_schedule", "turning_levels"]

#: Relative margin by which an equivalent point may lie past the envelope and stay
#: feasible [-]: the residual to which :meth:`TurningProblem.project` puts the own-turn
#: envelope schedule, one of the levels, on the envelope (1e-12 relative). Its round-off
#: put κ a / ν at 3.0000000000000004 against an envelope of 3 on a map whose every line
#: trims to its top, and no path could leave the ends held there.
ENVELOPE_TOLERANCE = 1e-12


def turning_levels(turning: TurningProblem, count: int, headroom: float = 0.1
                   ) -> list[np.ndarray]:
    """K acceleration levels per node from a_min to above the map's envelope [m/s^2].

    Node i's levels span [a_min, (1 + ``headroom``) max_f a_max(M_i, f, q)] (the
    envelope over the problem's fuel-fraction samples): the own-turn envelope is
    ν a_max(f') / κ, above the map's where the path pulls up (ν up to 1.06 on MAX-1B),
    and a level above it is only an infeasible state. A held end has one level.
    """
    problem = turning.problem
    nodes = np.arange(problem.path.size)
    tops = np.nanmax([np.nan_to_num(problem.envelope(nodes, f), nan=-np.inf)
                      for f in problem.fraction_samples], axis=0)
    low = problem.min_acceleration
    tops = np.maximum((1.0 + headroom) * tops / turning.kappa, low)
    levels = [np.linspace(low, top, count) for top in tops]
    if turning.end_accelerations is not None:
        levels[0] = np.array([turning.end_accelerations[0]])
        levels[-1] = np.array([turning.end_accelerations[1]])
    return levels


def _node_rates(turning: TurningProblem, i: int, a, nu, burnt_before, rate_before):
    """(u_i, r_i, feasible) of node i for ν and the predecessors' (u, r), broadcast.

    Only the triples whose ν can be priced are evaluated: ν finite, κ a / ν within the
    acceleration axis's reach, and f' = ν f + (ν − 1) m_e / C able to lie in
    [f_low, f_high + reach] for some f in [0, f_1] (the fuel on board only falls).
    """
    problem, pricing = turning.problem, turning.pricing
    mach, q = turning.path.mach[i], turning.path.dynamic_pressure[i]
    shape = np.broadcast(a, nu, burnt_before, rate_before).shape
    a, nu, burnt_before, rate_before = (np.broadcast_to(v, shape)
                                        for v in (a, nu, burnt_before, rate_before))
    x = turning.kappa[i] * a / nu
    candidate = (np.isfinite(nu) & (x <= pricing.a_high + pricing.a_reach)
                 & (turning.equivalent_fraction(nu, problem.fuel_fraction_start)
                    >= pricing.low)
                 & (turning.equivalent_fraction(nu, 0.0) <= pricing.high + pricing.reach))
    burnt_all, rate_all = np.full(shape, np.inf), np.full(shape, np.nan)
    feasible = np.zeros(shape, dtype=bool)
    if not np.any(candidate):
        return burnt_all, rate_all, feasible
    a, nu, x = a[candidate], nu[candidate], x[candidate]
    before, rate_in = burnt_before[candidate], rate_before[candidate]
    step = 0.0 if i == 0 else problem.steps[i - 1]

    def rate_at(u):
        f_eq = turning.equivalent_fraction(nu, problem.fraction(u))
        return np.asarray(pricing.flow(mach, x, f_eq, q), dtype=float) / a

    burnt = before + rate_in * step
    for _ in range(100):
        new = before + 0.5 * step * (rate_in + rate_at(burnt))
        done = np.max(np.abs(new - burnt), initial=0.0) <= problem.tolerance
        burnt = new
        if done:
            break
    else:
        raise ConvergenceError(f"the fuel at node {i} did not settle in 100 sweeps")
    rate = rate_at(burnt)
    f_eq = turning.equivalent_fraction(nu, problem.fraction(burnt))
    top = np.asarray(pricing.envelope(mach, f_eq, q), dtype=float)
    ok = ((top - x >= -ENVELOPE_TOLERANCE * np.abs(top)) & (f_eq >= pricing.low)
          & (f_eq <= pricing.high + pricing.reach) & np.isfinite(rate))
    burnt_all[candidate], rate_all[candidate], feasible[candidate] = burnt, rate, ok
    return burnt_all, rate_all, feasible


def _least_fuel_on(turning: TurningProblem, grid: list[np.ndarray]) -> np.ndarray:
    """Return the least-fuel schedule over per-node levels ``grid`` [m/s^2].

    Raises
    ------
    ConvergenceError
        If no schedule on the levels is feasible.
    """
    n, turns = len(grid), turning.turns
    a0, a1 = grid[0][:, None], grid[1][None, :]
    burnt, rate, feasible = _node_rates(turning, 0, a0, turns.node_ratio(0, None, a0, a1),
                                        0.0, 0.0)
    burnt = np.where(feasible, burnt, np.inf)
    parents = []
    for i in range(1, n - 1):
        before, here, after = grid[i - 1][:, None, None], grid[i][None, :, None], \
            grid[i + 1][None, None, :]
        nu = turns.node_ratio(i, before, here, after)
        reached = np.isfinite(burnt)[:, :, None]
        u, r, ok = _node_rates(turning, i, here, nu, np.where(reached, burnt[:, :, None], 0.0),
                               np.where(reached, rate[:, :, None], 0.0))
        # the label: the fuel committed by node i, u_i + ½ ΔV_i r_i (its rate's share of
        # the next segment too: paths into one pair differ in ν_i, so in r_i)
        committed = np.where(ok & reached, u + 0.5 * turning.problem.steps[i] * r, np.inf)
        parent = np.argmin(committed, axis=0)
        pick = (parent, *np.indices(parent.shape))
        burnt = np.where(np.isfinite(committed[pick]), u[pick], np.inf)
        rate = r[pick]
        parents.append(parent)
        if not np.any(np.isfinite(burnt)):
            raise ConvergenceError(f"no feasible pair of acceleration levels at node {i} on "
                                   f"its own turn ({grid[i].size} levels there)")
    before, here = grid[n - 2][:, None], grid[n - 1][None, :]
    nu = turns.node_ratio(n - 1, before, here, None)
    reached = np.isfinite(burnt)
    u, _r, ok = _node_rates(turning, n - 1, here, nu, np.where(reached, burnt, 0.0),
                            np.where(reached, rate, 0.0))
    total = np.where(ok & reached, u, np.inf)
    if not np.any(np.isfinite(total)):
        raise ConvergenceError("no feasible schedule on the levels on its own turns")
    h, j = np.unravel_index(int(np.argmin(total)), total.shape)
    index = np.empty(n, dtype=int)
    index[n - 1], index[n - 2] = j, h
    for i in range(n - 2, 0, -1):
        index[i - 1] = parents[i - 1][index[i], index[i + 1]]
    return np.array([grid[i][index[i]] for i in range(n)])


def _spacings(grid: list[np.ndarray]) -> list[float]:
    """Each node's level spacing [m/s^2] (0 for a held end)."""
    return [float(g[1] - g[0]) if g.size > 1 else 0.0 for g in grid]


def _with_envelope(grid: list[np.ndarray], envelope) -> list[np.ndarray]:
    """Each node's levels with the own-turn envelope schedule's a_i among them (if given)."""
    if envelope is None:
        return grid
    return [g if g.size == 1 else np.unique(np.append(g, np.clip(e, g[0], g[-1])))
            for g, e in zip(grid, envelope, strict=True)]


def turning_dynamic_programming_schedule(turning: TurningProblem, levels: int,
                                         refinements: int = 3, envelope=None
                                         ) -> tuple[np.ndarray, str]:
    """Find the least-fuel schedule on its own turns: a global grid, then refined windows.

    The first pass is global: K levels per node over [a_min, the map's envelope + 10 %]
    (:func:`turning_levels`). Each refinement (iterative dynamic programming, Luus,
    Hung. J. Ind. Chem. 17, 1989; Luus, *Iterative Dynamic Programming*, 2000) lays K
    levels over ± 2 spacings of the last pass around its schedule, clipped to the first
    pass's range: the spacing shrinks by (K − 1) / 4 a pass. The first pass decides the
    basin; the refinements resolve the optimum within it.

    Parameters
    ----------
    turning : TurningProblem
        The nodes, the model and the end rule (``end_accelerations``: one level each).
    levels : int
        Levels K per node [-], >= 5; a stage costs K³ model evaluations per sweep of
        its fuel.
    refinements : int
        Refined passes after the global one [-], >= 0.
    envelope : array_like, optional
        The own-turn maximum-acceleration schedule [m/s^2] (``TurningProblem.project``
        of the map's envelope): each pass has its a_i as one more level at node i, as
        the map-turn programme has its "on the envelope" state. Without it a schedule
        whose held ends lie on the own-turn envelope (MAX-1B's) may have no feasible
        neighbours on the levels: node 1 must then turn node 0 to within a fraction of
        a level spacing.

    Returns
    -------
    acceleration : numpy.ndarray
        a_i at each node [m/s^2].
    message : str
        Grid size, the passes and the final level spacing [m/s^2], and how many nodes
        chose the top of the global range (then it does not reach the own-turn envelope).

    Raises
    ------
    ConvergenceError
        If no schedule on the levels is feasible.
    """
    grid = turning_levels(turning, levels)
    if envelope is not None:
        envelope = np.asarray(envelope, dtype=float)
    low = [g[0] for g in grid]
    high = [g[-1] for g in grid]
    spacing = _spacings(grid)
    schedule = _least_fuel_on(turning, _with_envelope(grid, envelope))
    global_spacing = max(spacing)
    for _ in range(refinements):
        grid = [g if g.size == 1 else np.linspace(max(lo, a - 2.0 * d), min(hi, a + 2.0 * d),
                                                  levels)
                for g, lo, hi, a, d in zip(grid, low, high, schedule, spacing, strict=True)]
        spacing = _spacings(grid)
        schedule = _least_fuel_on(turning, _with_envelope(grid, envelope))
    at_top = sum(int(g.size > 1 and a >= hi * (1.0 - 1e-12))
                 for g, a, hi in zip(grid, schedule, high, strict=True))
    message = (f"forward dynamic programming on the own turns over {len(grid)} nodes x "
               f"{levels} levels (states: pairs of neighbours' levels), global spacing up to "
               f"{global_spacing:.4g} m/s^2, then {refinements} refined windows to "
               f"{max(spacing):.3g} m/s^2; the least fuel committed kept per (node, pair)")
    if at_top:
        message += f"; {at_top} nodes at the top of the global range"
    return schedule, message
