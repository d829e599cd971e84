"""Figures of the isolator and combustor: M, p, T, Y_H2O, eta_c; heat release; mode regions."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from hyperascent.errors import InputError

__all__ = ["plot_engine_profiles", "plot_heat_release", "plot_mode_regions"]

_PANELS = (
    ("mach", "Mach number [-]", 1.0),
    ("pressure", "pressure [kPa]", 1e-3),
    ("temperature", "temperature [K]", 1.0),
    ("water_fraction", "Y_H2O [-]", 1.0),
    ("efficiency", "combustion efficiency [-]", 1.0),
)


def plot_engine_profiles(results, flowpath=None, figsize=None) -> Figure:
    """Plot the profiles of one or more engine solutions along the body x axis.

    Parameters
    ----------
    results : EngineResult or mapping of str to EngineResult
        Solutions of :func:`hyperascent.propulsion.engine.solve_engine`; a
        mapping labels each curve (e.g. ``{"scram, ER 1": r1, "ram, ER 0.7": r2}``).
    flowpath : Flowpath, optional
        Marks the stations 2-5 and the injector when given.
    figsize : tuple of float, optional
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        Five panels sharing x_b [m] (flow from left to right: x_b decreasing).
    """
    items = results.items() if isinstance(results, Mapping) else [(None, results)]
    items = list(items)
    for label, result in items:
        if getattr(result, "profiles", None) is None:
            raise InputError("results", label if label is not None else result,
                             "engine results with profiles")
    fig = Figure(figsize=figsize or (8.0, 11.0))
    axes = fig.subplots(len(_PANELS), 1, sharex=True)
    for ax, (name, ylabel, scale) in zip(axes, _PANELS, strict=True):
        for label, result in items:
            prof = result.profiles
            tag = label if label is not None else f"{result.mode}, ER {result.equivalence_ratio:g}"
            ax.plot(prof.x_b, getattr(prof, name) * scale, label=tag)
        if name == "mach":
            ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if flowpath is not None:
            for k in (2, 3, 4, 5):
                ax.axvline(flowpath.stations[k], color="0.7", lw=0.8)
            ax.axvline(flowpath.injector_x, color="tab:red", lw=0.8, ls="--")
    axes[0].invert_xaxis()  # the flow runs towards negative x_b: draw it left to right
    axes[0].legend(loc="best", fontsize="small")
    if flowpath is not None:
        for k in (2, 3, 4, 5):
            axes[0].annotate(str(k), (flowpath.stations[k], 1.0),
                             xycoords=("data", "axes fraction"), ha="center", va="bottom",
                             fontsize="small")
    axes[-1].set_xlabel("body x [m] (flow from left to right)")
    fig.suptitle("Isolator and combustor, stations 2 to 5")
    return fig


def plot_mode_regions(boundaries, figsize=(7.5, 4.8)) -> Figure:
    """Scram, ram and unstart regions over (flight Mach, ER), like the paper's Figs. 10 and 16.

    Parameters
    ----------
    boundaries : sequence of ModeBoundaries
        Results of :func:`hyperascent.propulsion.modes.mode_boundaries_at_flight`
        (or of :func:`~hyperascent.propulsion.modes.mode_boundaries`, plotted
        over the station-2 Mach number when the flight Mach number is NaN), at
        least two, in increasing Mach number.
    figsize : tuple of float
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        One panel: ER [-] against Mach number; scram below the thermal-choking
        limit, unstart above the unstart limit; each computed limit marked (a
        limit beyond the searched range is drawn at the range's top with an
        open marker). Between the limits, the solves of the unstart search
        (``sample_searches`` "auto") are marked: ram (filled) and no steady
        solution ("none", crosses), since the band is not all ram.
    """
    items = list(boundaries)
    if len(items) < 2 or not all(hasattr(b, "scram_limit") for b in items):
        raise InputError("boundaries", boundaries, "two or more ModeBoundaries")
    flight = all(not math.isnan(b.flight_mach) for b in items)
    mach = np.array([b.flight_mach if flight else b.station_2.mach for b in items])
    if np.any(np.diff(mach) <= 0.0):
        raise InputError("boundaries", list(mach), "increasing Mach numbers")
    top = max(b.equivalence_ratio_range[1] for b in items)
    scram = np.array([b.scram_limit for b in items])
    unstart = np.array([b.unstart_limit if not math.isnan(b.unstart_limit) else top
                        for b in items])
    scram_drawn = np.where(np.isnan(scram), 0.0, scram)
    fig = Figure(figsize=figsize)
    ax = fig.add_subplot(1, 1, 1)
    ax.fill_between(mach, 0.0, scram_drawn, color="tab:blue", alpha=0.25, label="scram")
    ax.fill_between(mach, scram_drawn, unstart, color="tab:orange", alpha=0.12,
                    label="between the limits")
    ram, none = [], []  # (Mach, ER) of the unstart search's solves between the limits
    for m, b, s_lim in zip(mach, items, scram_drawn, strict=True):
        for (er, mode, _), search in zip(b.samples, b.sample_searches, strict=False):
            if search == "auto" and mode == "ram":
                ram.append((m, er))
            elif search == "auto" and mode == "none" and er >= s_lim:
                none.append((m, er))
    if ram:
        ax.plot(*zip(*ram, strict=True), "o", color="tab:orange", mec="k", ms=6, zorder=3,
                label="ram")
    if none:
        ax.plot(*zip(*none, strict=True), "x", color="0.3", ms=6, zorder=3,
                label="no steady solution (none)")
    ax.fill_between(mach, unstart, top, color="tab:red", alpha=0.25, label="unstart")
    reached = scram < top
    ax.plot(mach[reached], scram[reached], "o-", color="tab:blue",
            label="thermal choking of scram mode")
    ax.plot(mach[~reached], np.full((~reached).sum(), top), "o", mfc="none",
            color="tab:blue")
    found = np.array([not math.isnan(b.unstart_limit) for b in items])
    ax.plot(mach[found], unstart[found], "s-", color="tab:red", label="incipient unstart")
    ax.set_xlabel("flight Mach number [-]" if flight else "isolator-entrance Mach number [-]")
    ax.set_ylabel("equivalence ratio ER [-]")
    ax.set_xlim(mach[0], mach[-1])
    ax.set_ylim(0.0, top)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return fig


def plot_heat_release(results, measured=None, figsize=(7.5, 4.8)) -> Figure:
    """Heat-release fraction eta_q [-] along a jet-in-crossflow combustor.

    Parameters
    ----------
    results : mapping of str to JetCombustorResult
        Solutions of :func:`hyperascent.propulsion.jet_combustor.solve_jet_combustor`,
        one curve each, labelled by the key; their ignition points are marked.
    measured : mapping of str to tuple of float, optional
        Measured points to mark, label -> (x [m], eta_q [-]) (e.g. an
        experiment's "90 % released by 300 mm"); an eta_q of NaN draws a
        vertical line at x (e.g. a flame lift-off).
    figsize : tuple of float
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        One panel: eta_q against x [mm] downstream of the injector.
    """
    if not isinstance(results, Mapping) or not results or not all(
            hasattr(r, "heat_release_fraction") for r in results.values()):
        raise InputError("results", results, "a non-empty mapping of label to JetCombustorResult")
    fig = Figure(figsize=figsize)
    ax = fig.add_subplot(1, 1, 1)
    for label, result in results.items():
        (line,) = ax.plot(result.distance * 1e3, result.heat_release_fraction, label=label)
        if math.isfinite(result.ignition_distance):
            ax.axvline(result.ignition_distance * 1e3, color=line.get_color(), lw=0.8, ls=":")
    for label, (x, eta) in (measured or {}).items():
        if math.isnan(eta):
            ax.axvline(x * 1e3, color="k", lw=1.2, ls="--", label=label)
        else:
            ax.plot([x * 1e3], [eta], "ks", ms=7, label=label)
    ax.set_xlabel("distance downstream of the injector [mm]")
    ax.set_ylabel("heat-release fraction eta_q [-]")
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    ax.set_title("Heat release along the duct (dotted: model ignition points)")
    return fig
