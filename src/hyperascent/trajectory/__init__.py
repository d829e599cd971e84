"""Trajectories: response surfaces, minimum-fuel schedules and their time-domain check.

- :mod:`~hyperascent.trajectory.fuel`: the time-free fuel integral, Eqs. (13)–(18);
- :mod:`~hyperascent.trajectory.surrogate`: :class:`Surrogate`, response surfaces
  of an operating map with its feasible envelope (the :class:`FuelFlowModel`
  contract of :mod:`~hyperascent.trajectory.protocol`);
- :mod:`~hyperascent.trajectory.optimize`: :func:`optimize_ascent`, the direct,
  sequential, dynamic-programming, maximum- and constant-acceleration schedules
  and free altitude, giving a :class:`Trajectory`;
- :mod:`~hyperascent.trajectory.convergence`: :func:`node_convergence`, one ascent at
  rising node counts with the observed order and Richardson's estimate of the error;
- :mod:`~hyperascent.trajectory.simulate`: :func:`simulate`, a schedule flown in
  time with the full vehicle model, trimming along the way;
- :mod:`~hyperascent.trajectory.margin`: :class:`EnvelopeMargin`, a model whose
  envelope keeps an acceleration margin below another's;
- :mod:`~hyperascent.trajectory.lift_polar`: :class:`LiftPolar`, a model whose fuel flow
  across fuel fractions is a drag polar in the lift, its curvature from the physics of
  drag due to lift, so that own turns are priced convex in the lift;
- :mod:`~hyperascent.trajectory.normal_balance`: :func:`normal_balance`, a schedule's
  nodes priced at the map points that hold their own turns (the lift a path's
  γ̇ needs beyond the map's constant-q climb).
"""

from __future__ import annotations

from hyperascent.trajectory.convergence import NodeConvergence, node_convergence
from hyperascent.trajectory.fuel import FuelHistory, fuel_history, fuel_used, segment_times
from hyperascent.trajectory.lift_polar import LiftPolar
from hyperascent.trajectory.margin import EnvelopeMargin
from hyperascent.trajectory.normal_balance import NormalBalance, normal_balance
from hyperascent.trajectory.optimize import METHODS, optimize_ascent
from hyperascent.trajectory.protocol import FuelFlowModel
from hyperascent.trajectory.schedule import Trajectory
from hyperascent.trajectory.simulate import Simulation, simulate
from hyperascent.trajectory.surrogate import FitError, Surrogate

__all__ = [
    "METHODS",
    "EnvelopeMargin",
    "FitError",
    "FuelFlowModel",
    "FuelHistory",
    "LiftPolar",
    "NodeConvergence",
    "NormalBalance",
    "Simulation",
    "Surrogate",
    "Trajectory",
    "fuel_history",
    "fuel_used",
    "node_convergence",
    "normal_balance",
    "optimize_ascent",
    "segment_times",
    "simulate",
]
