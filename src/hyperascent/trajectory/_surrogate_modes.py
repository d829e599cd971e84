"""Engine modes from the per-mode envelopes, and where constant-acceleration flight turns scram.

On a trimmed line the engine is in scram mode at low fuel flow and turns ram
at high fuel flow, when the heat release chokes the combustor (paper §II.E).
So a point (M, a, f, q) is scram if a <= a_max,scram(M, f, q), else ram if
a <= a_max,ram(M, f, q), else infeasible; the ram–scram boundary in the
(M, a) plane is the curve a = a_max,scram(M, f, q).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np

__all__ = ["classify", "first_true"]


def classify(acceleration: np.ndarray, limits: dict,
             feasible_limit: np.ndarray | None = None) -> np.ndarray:
    """Mode of each point from its per-mode envelopes.

    Parameters
    ----------
    acceleration : numpy.ndarray
        a [m/s^2] at each point.
    limits : dict
        Mode name -> largest trimmed acceleration in that mode at each point
        [m/s^2] (NaN: none), in order of increasing fuel flow (scram, ram).
    feasible_limit : numpy.ndarray, optional
        Largest trimmed acceleration in any mode at each point [m/s^2]: a
        point within it but above every per-mode limit is in the last mode
        (it is above the earlier modes' limits, so in a later one).

    Returns
    -------
    numpy.ndarray
        The first mode whose limit a does not exceed, else the last mode if a
        is within ``feasible_limit``, else ``""``.
    """
    out = np.full(acceleration.shape, "", dtype="<U5")
    names = list(limits)
    with np.errstate(invalid="ignore"):
        if feasible_limit is not None and names:
            out[acceleration <= feasible_limit] = names[-1]
        for name in reversed(names):  # later modes first; earlier ones override below
            out[acceleration <= limits[name]] = name
    return out


def first_true(predicate: Callable[[np.ndarray], np.ndarray], nodes: np.ndarray,
               per_interval: int = 32, tolerance: float = 1e-10) -> float:
    """Lowest x in [nodes[0], nodes[-1]] where ``predicate`` turns true, NaN if never or at once.

    A scan of ``per_interval`` steps between successive nodes, then bisection
    to ``tolerance`` between the last false and the first true sample.

    Parameters
    ----------
    predicate : callable
        x (1-D array) -> bool array.
    nodes : numpy.ndarray
        Increasing node coordinates (the map's Mach numbers).
    per_interval : int
        Scan steps per node interval.
    tolerance : float
        Width of the final bracket, in the unit of x.
    """
    scan = np.unique(np.concatenate([nodes, *(np.linspace(lo, hi, per_interval + 1)
                                              for lo, hi in itertools.pairwise(nodes))]))
    hit = predicate(scan)
    if hit[0] or not hit.any():
        return float("nan")
    j = int(np.argmax(hit))
    low, high = scan[j - 1], scan[j]
    while high - low > tolerance:
        middle = 0.5 * (low + high)
        low, high = (low, middle) if predicate(np.array([middle]))[0] else (middle, high)
    return float(high)
