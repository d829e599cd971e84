"""A fuel-flow model whose feasible envelope keeps a margin below another's.

An operating map resolves each line's envelope to its refined step (the largest trimmed
acceleration lies within half a step of the vehicle's limit, `docs/maps.md`), and the
surrogate interpolates the line tops across Mach number, fuel fraction and q
(:meth:`~hyperascent.trajectory.surrogate.Surrogate.max_acceleration`). Between the
lines the vehicle's own limit can lie below that interpolation (MAX-1B, 100 kPa: 0.4
m/s² at Mach 4.72, where the engine has no steady solution; docs/models/trajectory.md),
so a schedule that rides the interpolated envelope, as minimum-fuel schedules do, can
ask for an acceleration the vehicle cannot trim.

:class:`EnvelopeMargin` is the same model with a_max lowered by a constant acceleration
margin Δa [m/s²]: an engineer's reserve of specific excess power, chosen by the user
(default none anywhere in the package), not fitted to anything. Every optimiser reads the
envelope through ``max_acceleration``, so every method, constant q or free, map turn or
own turn, keeps the margin.
"""

from __future__ import annotations

import math

import numpy as np

from hyperascent.errors import InputError
from hyperascent.trajectory._delegate import Delegating
from hyperascent.trajectory.protocol import FuelFlowModel

__all__ = ["EnvelopeMargin"]


class EnvelopeMargin(Delegating):
    """``model`` with its envelope a_max(M, f, q) lowered by ``margin`` [m/s²].

    Parameters
    ----------
    model : FuelFlowModel
        The fuel-flow model (e.g. a :class:`~hyperascent.trajectory.surrogate.Surrogate`).
        Its fuel flow and every other attribute are used unchanged (delegated).
    margin : float
        Acceleration margin Δa kept below the model's envelope [m/s²], >= 0 and finite.

    Notes
    -----
    ``max_acceleration`` returns a_max − Δa (by mode too, with ``mode=``), NaN where the
    model's is NaN; where a_max − Δa falls below the model's lowest acceleration the point
    is infeasible. The fuel flow is the model's: the margin constrains the schedule, it
    does not change what a trimmed point burns. Past the model's top fuel fraction the
    own-turn pricing extends the envelope by the lower of its first-order continuation and
    the thrust-limited a_max(f_n) m_n / m' (:class:`~._turn_pricing.Pricing`); on the
    lowered envelope that scales the reserve by m_n / m' too, as a constant reserve of
    excess thrust would (MAX-1B, f' = 0.552 at half tanks: 0.481 m/s² of 0.5).
    """

    def __init__(self, model: FuelFlowModel, margin: float):
        if not isinstance(model, FuelFlowModel):
            raise InputError("model", type(model).__name__,
                             "an object with the FuelFlowModel attributes and methods")
        try:
            value = float(margin)
        except (TypeError, ValueError):
            value = math.nan
        if not (math.isfinite(value) and value >= 0.0):
            raise InputError("margin", margin, ">= 0 m/s^2 (finite)")
        self.model = model
        self.margin = value

    def max_acceleration(self, mach, fuel_fraction, dynamic_pressure, **options
                         ) -> np.ndarray:
        """Return the model's largest trimmed acceleration less the margin, a_max − Δa [m/s²].

        ``options`` (e.g. a surrogate's ``mode=``) go to the model's ``max_acceleration``.
        """
        top = self.model.max_acceleration(mach, fuel_fraction, dynamic_pressure, **options)
        return np.asarray(top, dtype=float) - self.margin

    def feasible(self, mach, acceleration, fuel_fraction, dynamic_pressure) -> np.ndarray:
        """Whether a <= a_max − Δa (False where nothing trims), bool array."""
        top = self.max_acceleration(mach, fuel_fraction, dynamic_pressure)
        with np.errstate(invalid="ignore"):
            return np.asarray(acceleration, dtype=float) <= top

    def __repr__(self) -> str:
        return f"EnvelopeMargin({self.model!r}, margin={self.margin:g} m/s^2)"
