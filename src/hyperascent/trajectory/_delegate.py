"""A fuel-flow model wrapper that hands every attribute it does not define to its model."""

from __future__ import annotations

__all__ = ["Delegating"]


class Delegating:
    """Base of the model wrappers: EnvelopeMargin and LiftPolar.

    A subclass sets ``self.model`` and defines what it changes; everything else (the
    FuelFlowModel contract's capacity, ranges and flows it does not override, the empty
    mass, modes, cross-validation...) is the model's.
    """

    model: object

    def __getattr__(self, name):
        if name == "model":  # not yet set (copy, unpickling): no recursion
            raise AttributeError(name)
        return getattr(self.model, name)
