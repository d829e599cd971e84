"""How the fuel of an optimised ascent converges with the number of nodes (paper §III.D).

Eq. (15) integrates the fuel per unit speed by the trapezoid rule, whose error
falls as h² with the node spacing h = (V_end − V_start) / (n − 1) (or the Mach
spacing). :func:`node_convergence` optimises one ascent at a rising sequence
of node counts and reports, for each, the fuel, the change from the previous
count, the observed order of convergence

    p_k = ln((F_k−1 − F_k−2) / (F_k − F_k−1)) / ln(r),   r = h_k−1 / h_k,

(defined when successive counts refine by the same ratio r), and the Richardson
extrapolation of the two finest counts with the trapezoid's order 2,

    F_∞ ≈ F_k + (F_k − F_k−1) / (r² − 1),

(Richardson, Phil. Trans. R. Soc. A 210, 1911), so that the discretisation error of
each count, F_k − F_∞, is an estimate, not a guess.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hyperascent.errors import InputError
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.schedule import Trajectory

__all__ = ["NodeConvergence", "node_convergence"]

#: Order of the trapezoid rule of Eq. (15), used for the extrapolation [-].
TRAPEZOID_ORDER = 2.0


@dataclass(frozen=True)
class NodeConvergence:
    """The same ascent optimised at a rising sequence of node counts.

    Attributes
    ----------
    nodes : numpy.ndarray
        Node counts n_k [-], increasing.
    fuel_used : numpy.ndarray
        Fuel of the optimum at each count [kg].
    total_time : numpy.ndarray
        Duration of the optimum at each count [s].
    change : numpy.ndarray
        F_k − F_k−1 [kg] (NaN for the first count).
    observed_order : numpy.ndarray
        p_k of the module docstring [-] (NaN for the first two counts, where the
        refinement ratio changes, or where a change is zero).
    extrapolated : float
        Richardson's F_∞ from the two finest counts with order 2 [kg].
    trajectories : tuple of Trajectory
        The optimum at each count.
    """

    nodes: np.ndarray
    fuel_used: np.ndarray
    total_time: np.ndarray
    change: np.ndarray
    observed_order: np.ndarray
    extrapolated: float
    trajectories: tuple[Trajectory, ...]

    @property
    def error_estimate(self) -> np.ndarray:
        """F_k − F_∞ at each count [kg]: the discretisation error Richardson's F_∞ implies."""
        return self.fuel_used - self.extrapolated

    def table(self) -> str:
        """Return the counts, fuel, change, observed order and estimated error as aligned text."""
        lines = [f"{'nodes':>6s} {'fuel [kg]':>12s} {'change [kg]':>12s} {'order':>6s} "
                 f"{'error [kg]':>11s} {'error [%]':>9s}"]
        for k, n in enumerate(self.nodes):
            order = self.observed_order[k]
            lines.append(f"{n:6d} {self.fuel_used[k]:12.4f} {self.change[k]:12.4f} "
                         f"{'' if np.isnan(order) else f'{order:.2f}':>6s} "
                         f"{self.error_estimate[k]:11.4f} "
                         f"{100.0 * self.error_estimate[k] / self.extrapolated:9.4f}")
        lines.append(f"Richardson (order 2) from {self.nodes[-2]} and {self.nodes[-1]} nodes: "
                     f"{self.extrapolated:.4f} kg")
        return "\n".join(lines)


def node_convergence(model, mach_start: float, mach_end: float, dynamic_pressure: float,
                     fuel_fraction_start: float = 1.0, method: str = "direct", *,
                     nodes=(26, 51, 101, 201), **options) -> NodeConvergence:
    """Optimise one ascent at each node count and estimate its discretisation error.

    Parameters
    ----------
    model : FuelFlowModel
        Fuel flow and envelope (as for :func:`optimize_ascent`).
    mach_start, mach_end : float
        First and last Mach number [-].
    dynamic_pressure : float
        Dynamic pressure of the ascent [Pa] (a constant-q path).
    fuel_fraction_start : float
        Fuel on board at ``mach_start`` over the tank capacity [-].
    method : str
        Any method of :func:`optimize_ascent`.
    nodes : sequence of int
        At least two strictly increasing node counts, each >= 2 [-]. Doubling the
        intervals (26, 51, 101, ...) gives the observed order at every count from
        the third.
    **options
        Passed to :func:`optimize_ascent` (``spacing``, ``solver``, ``starts``, ...).

    Returns
    -------
    NodeConvergence

    Raises
    ------
    InputError
        If ``nodes`` is not such a sequence, or as :func:`optimize_ascent`.
    """
    counts = _checked_nodes(nodes)
    runs = tuple(optimize_ascent(model, mach_start, mach_end, dynamic_pressure,
                                 fuel_fraction_start, method, nodes=int(n), **options)
                 for n in counts)
    fuel = np.array([t.fuel_used for t in runs])
    intervals = counts - 1.0
    change = np.concatenate([[np.nan], np.diff(fuel)])
    order = np.full(counts.size, np.nan)
    for k in range(2, counts.size):
        ratio, previous = intervals[k] / intervals[k - 1], intervals[k - 1] / intervals[k - 2]
        if np.isclose(ratio, previous, rtol=1e-9) and change[k] != 0.0 and change[k - 1] != 0.0:
            quotient = change[k - 1] / change[k]
            order[k] = np.log(quotient) / np.log(ratio) if quotient > 0.0 else np.nan
    ratio = intervals[-1] / intervals[-2]
    extrapolated = fuel[-1] + change[-1] / (ratio**TRAPEZOID_ORDER - 1.0)
    return NodeConvergence(counts, fuel, np.array([t.total_time for t in runs]), change, order,
                           float(extrapolated), runs)


def _checked_nodes(nodes) -> np.ndarray:
    """Node counts as an int array: at least two, strictly increasing, each >= 2."""
    try:
        counts = np.asarray(nodes)
        valid = (counts.ndim == 1 and counts.size >= 2 and np.issubdtype(counts.dtype, np.integer)
                 and np.all(counts >= 2) and np.all(np.diff(counts) > 0))
    except (TypeError, ValueError):
        valid = False
    if not valid:
        raise InputError("nodes", nodes, "at least two strictly increasing integers >= 2, "
                         "e.g. (26, 51, 101, 201)")
    return counts.astype(int)
