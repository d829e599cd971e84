"""The attached isolator flow ahead of a ram-mode shock train, and where the train starts.

In ram mode the shock train (the Heiser & Pratt control volume of
:func:`~.isolator.isolator_exit_state`) stands at the downstream end of the
isolator, with the Waltrup & Billig (1973) length for its pressure rise
(:func:`~.isolator.shock_train_length`). Ahead of it the isolator flow is the
attached supersonic flow of the duct with its walls' Van Driest II friction:
the same fuel-free integration as the scram-mode isolator. The control volume
therefore starts at the train's leading edge s_t, from the attached state
there, where s_t solves

    s_t = max(s3 - L_WB(M(s_t), p3/p(s_t), theta(s_t), Re_theta(s_t), D(s_t)), 0)

(Brent's method on [0, s3]; g(s) = s - max(s3 - L_WB(s), 0) is <= 0 at s = 0
and >= 0 at s3). Inside the train the wall friction is neglected, as the
control volume neglects it (the boundary layer is separated). As the train
weakens (M3 -> M(s3)) its length goes to zero and s_t -> s3: the ram-mode
isolator becomes the scram-mode one, friction included, so the thrust is
continuous where scram mode hands over to ram (docs/engine.md, Limitations:
before this, the control volume started at station 2 without friction, and the
engine thrust stepped up by 2.7 kN, 6 %, at MAX-1B's scram limit at Mach 4.5).
A train longer than the isolator starts at station 2 (s_t = 0), as before.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from hyperascent.errors import InputError
from hyperascent.gas.friction import momentum_thickness
from hyperascent.propulsion.combustor import DuctSolution
from hyperascent.propulsion.isolator import (
    IsolatorExit,
    UnstartError,
    isolator_exit_state,
    shock_train_length,
)

__all__ = ["IsolatorLeadIn", "TrainStart", "waltrup_billig_length"]

#: Tolerance of the train's leading edge s_t [m].
TRAIN_START_TOLERANCE = 1e-6

_STATE = ("mach", "temperature", "pressure", "velocity", "density")


def waltrup_billig_length(flowpath, walls, x2: float) -> Callable[[float, dict, float], float]:
    """Return (s, state, p3/p) -> the Waltrup-Billig train length [m] of a train starting at s.

    theta is the momentum thickness of the Van Driest II flat plate
    (:func:`~hyperascent.gas.friction.momentum_thickness`) at the body-side
    wall's running length at s (from the nose when ``walls`` is None), with the
    local unit Reynolds number rho u / mu (Sutherland's law for air: mu =
    1.458e-6 T^1.5 / (T + 110.4) Pa s, White, *Viscous Fluid Flow*, Eq. 1-36),
    D the duct height there (:func:`~hyperascent.propulsion.isolator.shock_train_length`).

    Parameters
    ----------
    flowpath : Flowpath
        The vehicle's flowpath (duct height).
    walls : WallFriction or None
        The duct's friction model (running lengths).
    x2 : float
        Body x of station 2 [m]; s is measured downstream from it.
    """
    def length(s: float, state: dict, ratio: float) -> float:
        x = x2 - s
        T = state["temperature"]
        mu = 1.458e-6 * T**1.5 / (T + 110.4)
        unit = state["density"] * state["velocity"] / mu
        running = float(walls.running_lengths(x)[0]) if walls is not None else -x
        theta = float(momentum_thickness(running, unit, state["mach"], T))
        return shock_train_length(state["mach"], max(ratio, 1.0), theta, theta * unit,
                                  float(flowpath.duct_height(x)))

    return length


@dataclass(frozen=True)
class TrainStart:
    """Where a ram-mode shock train starts and the control volume from there.

    Attributes
    ----------
    distance : float
        s_t, the train's leading edge downstream of station 2 [m].
    length : float
        Waltrup-Billig length of the train from its leading-edge state [m]
        (longer than s3 when the train would stand in the inlet; s_t is then 0).
    isolator : IsolatorExit
        The control volume from the attached state at s_t to station 3.
    """

    distance: float
    length: float
    isolator: IsolatorExit


class IsolatorLeadIn:
    """The attached, fuel-free isolator flow from station 2 (s = 0) to station 3 (s3).

    Parameters
    ----------
    solution : DuctSolution
        The attached integration from s = 0 (to s3 or beyond; it may stop
        short if the attached flow chokes).
    s3 : float
        Station 3, downstream of station 2 [m].
    air : ThermallyPerfectGas
        The frozen air of the control volume.
    train_length : callable
        (s [m], state dict of ``mach``, ``temperature`` [K], ``pressure`` [Pa],
        ``velocity`` [m/s], ``density`` [kg/m^3], pressure ratio [-]) -> the
        Waltrup-Billig length [m] of a train starting at s in that state.
    """

    def __init__(self, solution: DuctSolution, s3: float, air,
                 train_length: Callable[[float, dict, float], float]):
        self.solution = solution
        self.s3 = float(s3)
        self.air = air
        self.train_length = train_length
        self.end = min(self.s3, float(solution.distance[-1]))

    def state_at(self, s: float) -> dict:
        """Return the attached state at s [m] (linear between the solution's points)."""
        d = self.solution.distance
        return {k: float(np.interp(s, d, getattr(self.solution, k))) for k in _STATE}

    @property
    def exit_mach(self) -> float:
        """Mach number of the attached flow at station 3 (or where it stopped) [-]."""
        return self.state_at(self.end)["mach"]

    def cut(self, s: float) -> DuctSolution | None:
        """Return the solution from 0 to s [m] (last point interpolated at s); None if s <= 0."""
        if s <= 0.0:
            return None
        sol = self.solution
        keep = sol.distance < s - 1e-12
        arrays = {}
        for name in ("distance", "area", "density", "velocity", "pressure", "temperature",
                     "mach", "mass_flow", "total_enthalpy", "stagnation_temperature",
                     "stagnation_pressure"):
            values = getattr(sol, name)
            arrays[name] = np.append(values[keep], np.interp(s, sol.distance, values))
        last = np.array([np.interp(s, sol.distance, sol.mass_fractions[:, k])
                         for k in range(sol.mass_fractions.shape[1])])
        arrays["mass_fractions"] = np.vstack([sol.mass_fractions[keep], last])
        return replace(sol, **arrays, choked=False, choke_position=math.nan, completed=True,
                       reason=f"attached ahead of the shock train (to s = {s:.4g} m)")

    def train(self, mach_3: float) -> TrainStart:
        """Where the train to core Mach number M3 starts, and its control volume (module doc).

        Raises
        ------
        UnstartError
            If even a train from station 2 would need more than a normal shock.
        InputError
            If M3 is not below the attached flow's Mach number at station 3 (a
            train decelerates the flow; friction already slows it to that).
        """
        if not mach_3 < self.exit_mach:
            raise InputError("mach_3", mach_3, f"below the attached isolator flow's Mach "
                             f"number at station 3, {self.exit_mach:.6g} (a shock train "
                             "decelerates the flow)")
        def exit_at(s):
            st = self.state_at(s)
            return isolator_exit_state(self.air, st["mach"], st["temperature"], st["pressure"],
                                       mach_3), st

        def excess(s):
            try:
                iso, st = exit_at(s)
            except UnstartError:  # more than a normal shock from here: it starts upstream
                return s

            return s - max(self.s3 - self.train_length(s, st, iso.pressure_ratio), 0.0)

        if excess(0.0) >= 0.0:
            s_t = 0.0
        elif excess(self.end) <= 0.0:
            s_t = self.end
        else:
            s_t = brentq(excess, 0.0, self.end, xtol=TRAIN_START_TOLERANCE)
        iso, st = exit_at(s_t)
        return TrainStart(distance=float(s_t),
                          length=float(self.train_length(s_t, st, iso.pressure_ratio)),
                          isolator=iso)
