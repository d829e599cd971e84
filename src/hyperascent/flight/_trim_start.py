"""A restart of a cold trim from the tangential balance in the equivalence ratio.

The trim's default start (alpha = 2 deg, ER = 0.5, controls 0) is far from the
answer where the vehicle needs much more fuel than that: MAX-1A in scram mode at
Mach 12 and 12.5, a = 0, empty tanks, q = 100 kPa trims at ER 2.05 and 2.43
(elevon -21 deg), and Broyden's method from ER 0.5 ran out of its 60 evaluations
(Mach 12, at ER 2.06) or stalled at ER 0.96 with the speed 1.3 m/s^2 short
(Mach 12.5, alpha 1.16 deg, elevon -18 deg). At that point lift and pitch are
nearly balanced and only the fuel is short: along the body the speed residual
rises smoothly with ER (-1.31 m/s^2 at 0.96, +0.33 at 2.0), but so does the
nozzle's nose-down moment, whose elevon trim drag takes back much of the
thrust, and the line search gives up on the coupled steps.

So when a trim from the default start stalls or runs out of evaluations,
:func:`~.trim.trim` starts once more from the point it stopped at with its ER
moved to where the speed equation alone balances,

    V_dot(ER; alpha, phi, delta where the first solve stopped) = a,

the tangential balance: the engine supplies the force along the path the
acceleration asks for at that attitude and those controls. (At the default
start's alpha 2 deg and undeflected elevons the balance is ER 1.07 at Mach
12.5, short of the 2.43 the trimmed elevon's drag asks for; from there the
trim stalled again. From the stopped point it is ER 1.75 and the trim
converges in 12 evaluations.) The root is bracketed by steps of ``SCAN_STEP``
from that ER in the direction that reduces the residual and located by Brent's
method (SciPy ``brentq``) to ``TOLERANCE`` (a start needs no more). Where the
engine stops (no solution) before the balance, or the ER limit is reached
short of it, there is no such start and the first verdict stands.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

__all__ = ["SCAN_STEP", "TOLERANCE", "tangential_start"]

#: ER step of the bracketing scan [-].
SCAN_STEP = 0.5
#: Tolerance of the balanced ER [-].
TOLERANCE = 0.02


class _NoSolutionError(Exception):
    """A trial ER inside the bracket without an engine solution."""


def tangential_start(speed_residual, start, lower, upper):
    """Move the start's ER to the tangential balance; None where there is none.

    Parameters
    ----------
    speed_residual : callable
        v -> V_dot(v) - a [m/s^2]; NaN where the engine has no solution.
    start : ndarray
        The six unknowns [alpha rad, phi rad, ER -, delta_e, delta_a, delta_r rad]
        where the first solve stopped; all but ER are kept.
    lower, upper : ndarray
        Bounds of the unknowns (the ER's are the scan's limits).

    Returns
    -------
    ndarray or None
        The start with the balancing ER (within ``TOLERANCE``); None when the
        speed equation has no root in ER between the start and the first ER
        without an engine solution or the limit.
    """
    low, high = float(lower[2]), float(upper[2])

    def residual(er: float) -> float:
        v = np.array(start, dtype=float)
        v[2] = er
        return float(speed_residual(v))

    def finite_residual(er: float) -> float:
        value = residual(er)
        if not math.isfinite(value):
            raise _NoSolutionError
        return value

    er = min(max(float(start[2]), low), high)
    value = residual(er)
    if not math.isfinite(value):
        return None
    direction = 1.0 if value < 0.0 else -1.0
    while value != 0.0:
        following = min(max(er + direction * SCAN_STEP, low), high)
        if following == er:
            return None  # the ER limit, still short of the balance
        next_value = residual(following)
        if not math.isfinite(next_value):
            return None  # the engine stops before the balance
        if math.copysign(1.0, next_value) != math.copysign(1.0, value):
            bracket = sorted((er, following))
            try:
                er = brentq(finite_residual, *bracket, xtol=TOLERANCE)
            except _NoSolutionError:
                return None  # a gap without engine solutions inside the bracket
            break
        er, value = following, next_value
    v = np.array(start, dtype=float)
    v[2] = er
    return v
