"""The trajectories of a study: every optimiser and baseline at each dynamic pressure.

:func:`run_study` runs :func:`hyperascent.trajectory.optimize.optimize_ascent`
with the direct, sequential and dynamic-programming optimisers and the
maximum- and constant-acceleration baselines at each dynamic pressure of a
surrogate, and returns one :class:`MethodRun` per (method, q): the trajectory,
or the library's message when the method could not run there.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from hyperascent.errors import HyperAscentError

__all__ = ["OPTIMA", "STUDY_METHODS", "MethodRun", "as_runs", "run_study",
           "surrogate_dynamic_pressures"]

#: The methods of a study, in the order they are shown.
STUDY_METHODS = ("direct", "sequential", "dynamic_programming", "max_acceleration", "constant")
#: The methods whose result is a minimum-fuel schedule (the paper's "minimum fuel" row).
OPTIMA = ("direct", "sequential", "dynamic_programming")


@dataclass(frozen=True)
class MethodRun:
    """One optimiser (or baseline) at one dynamic pressure.

    Attributes
    ----------
    label : str
        What the tables show: the method, or ``constant a = 2 m/s^2``.
    method : str
        The :func:`~hyperascent.trajectory.optimize.optimize_ascent` method.
    dynamic_pressure : float
        q of the ascent [Pa].
    mach_start, mach_end : float
        Mach numbers of the first and last node [-].
    fuel_fraction_start : float
        Fuel on board at the start over the tank capacity [-].
    acceleration : float or None
        The acceleration of a constant schedule [m/s^2]; None otherwise.
    trajectory : Trajectory or None
        The schedule; None when the method could not run (see ``error``).
    error : str
        The library's message when ``trajectory`` is None; empty otherwise.
    seconds : float
        Wall time of the optimiser [s] (NaN if not measured).
    """

    label: str
    method: str
    dynamic_pressure: float
    mach_start: float
    mach_end: float
    fuel_fraction_start: float
    acceleration: float | None = None
    trajectory: object | None = None
    error: str = ""
    seconds: float = float("nan")

    @property
    def fuel_used(self) -> float:
        """Fuel burnt over the ascent [kg], NaN without a trajectory."""
        return float("nan") if self.trajectory is None else float(self.trajectory.fuel_used)

    @property
    def total_time(self) -> float:
        """Duration of the ascent [s], NaN without a trajectory."""
        return float("nan") if self.trajectory is None else float(self.trajectory.total_time)

    @classmethod
    def from_trajectory(cls, label: str, trajectory) -> MethodRun:
        """Describe a :class:`~hyperascent.trajectory.schedule.Trajectory` by its own nodes.

        Parameters
        ----------
        label : str
            The label to show; ``constant a = A m/s^2`` gives ``acceleration`` A.
        trajectory : Trajectory
            The schedule.

        Returns
        -------
        MethodRun
        """
        acceleration = None
        if trajectory.method == "constant":
            acceleration = _constant_acceleration(label, trajectory)
        return cls(label=label, method=trajectory.method,
                   dynamic_pressure=float(np.asarray(trajectory.dynamic_pressure)[0]),
                   mach_start=float(trajectory.mach[0]), mach_end=float(trajectory.mach[-1]),
                   fuel_fraction_start=float(trajectory.fuel_fraction[0]),
                   acceleration=acceleration, trajectory=trajectory)


def _constant_acceleration(label: str, trajectory) -> float:
    words = label.replace("=", " ").split()
    for i, word in enumerate(words[:-1]):
        if word == "a":
            try:
                return float(words[i + 1])
            except ValueError:
                break
    return float(np.max(trajectory.acceleration))


def as_runs(trajectories) -> list[MethodRun]:
    """Return the runs of ``write_report(trajectories=...)``: runs, or label -> Trajectory.

    Parameters
    ----------
    trajectories : Mapping of str to Trajectory, or sequence of MethodRun, or None

    Returns
    -------
    list of MethodRun
    """
    if trajectories is None:
        return []
    if isinstance(trajectories, Mapping):
        return [MethodRun.from_trajectory(str(k), v) for k, v in trajectories.items()]
    return [run if isinstance(run, MethodRun) else MethodRun.from_trajectory(*run)
            for run in trajectories]


def _label(method: str, acceleration: float | None) -> str:
    return method if acceleration is None else f"constant a = {acceleration:g} m/s^2"


def run_study(surrogate, *, mach: tuple[float, float] | None = None,
              dynamic_pressures: Sequence[float] | None = None,
              fuel_fraction_start: float = 1.0, nodes: int = 31,
              accelerations: Sequence[float] = (1.0, 2.0, 3.0, 4.0),
              spacing: str = "speed", solver: str = "slsqp") -> list[MethodRun]:
    """Run every optimiser and baseline of the report at each dynamic pressure.

    Parameters
    ----------
    surrogate : Surrogate
        The fitted map (:meth:`hyperascent.trajectory.surrogate.Surrogate.from_map`).
    mach : tuple of float, optional
        (start, end) Mach numbers [-]; default the surrogate's range.
    dynamic_pressures : sequence of float, optional
        q of each ascent [Pa]; default the ends of the surrogate's range
        (pass the map's ``dynamic_pressure`` values to run at each).
    fuel_fraction_start : float
        Fuel on board at the start over the tank capacity [-], in (0, 1].
    nodes : int
        Nodes of each schedule [-], >= 2.
    accelerations : sequence of float
        The constant schedules' accelerations [m/s^2] (paper Table 2: 1 to 4).
    spacing : str
        Nodes evenly spaced in ``"speed"`` (default) or ``"mach"`` number.
    solver : {"slsqp", "ipopt"}
        Solver of the direct method (``solver`` of
        :func:`~hyperascent.trajectory.optimize.optimize_ascent`); the other methods
        have their own.

    Returns
    -------
    list of MethodRun
        In the order q, then :data:`STUDY_METHODS` (constants by acceleration).
        A method the library refuses at some q (an input error, a schedule the
        vehicle cannot fly) gives a run without trajectory and with the message.
    """
    from hyperascent.trajectory.optimize import optimize_ascent

    mach_start, mach_end = mach or tuple(surrogate.mach_range)
    if dynamic_pressures is None:
        dynamic_pressures = surrogate_dynamic_pressures(surrogate)
    runs = []
    for q in dynamic_pressures:
        for method in STUDY_METHODS:
            for acceleration in (accelerations if method == "constant" else [None]):
                extra = {} if acceleration is None else {"acceleration": float(acceleration)}
                if method == "direct":
                    extra["solver"] = solver
                common = {"label": _label(method, acceleration), "method": method,
                          "dynamic_pressure": float(q), "mach_start": float(mach_start),
                          "mach_end": float(mach_end),
                          "fuel_fraction_start": float(fuel_fraction_start),
                          "acceleration": None if acceleration is None else float(acceleration)}
                started = time.perf_counter()
                try:
                    trajectory = optimize_ascent(surrogate, mach_start, mach_end, float(q),
                                                 fuel_fraction_start=fuel_fraction_start,
                                                 method=method, nodes=nodes, spacing=spacing,
                                                 **extra)
                except HyperAscentError as error:
                    runs.append(MethodRun(**common, error=str(error),
                                          seconds=time.perf_counter() - started))
                    continue
                runs.append(MethodRun(**common, trajectory=trajectory,
                                      seconds=time.perf_counter() - started))
    return runs


def surrogate_dynamic_pressures(surrogate) -> list[float]:
    """Return the ends of a surrogate's dynamic-pressure range [Pa] (one value if equal).

    Parameters
    ----------
    surrogate : Surrogate
        The fitted map.

    Returns
    -------
    list of float
        The lowest and highest q [Pa]; pass a map's grid values to
        :func:`run_study` to run at each of them.
    """
    low, high = surrogate.dynamic_pressure_range
    return [float(low)] if math.isclose(low, high) else [float(low), float(high)]
