"""Figures that compare ascents across dynamic pressure (like the paper's Figs. 17 and 18).

Drawing only, no physics: :func:`plot_fuel_against_dynamic_pressure` draws the
minimum fuel of the constant-q ascents against q, with free-altitude paths
and published values beside them (Fig. 17); :func:`plot_ascent_comparison`
draws two or more ascents side by side: the cumulative fuel against Mach
number, the fuel mass flow against time, and the integrand of Eq. (14),
mdot_f / a, against Mach number (Fig. 18 a-c), with the ram-to-scram
transition of each marked when its modes are given;
:func:`plot_schedules_and_mode_boundary` draws each ascent's a(M) between
its envelope and its ram-scram boundary (Fig. 16).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_ascent_comparison", "plot_fuel_against_dynamic_pressure",
           "plot_schedules_and_mode_boundary", "ram_to_scram_mach"]


def ram_to_scram_mach(mach, modes) -> float:
    """Return the Mach number of the first node in scram mode after one in ram mode [-].

    Parameters
    ----------
    mach : array_like
        Mach number of each node of a path [-].
    modes : sequence of str
        Engine mode at each node (``"ram"``, ``"scram"``, ``""`` where it
        does not trim).

    Returns
    -------
    float
        The node's Mach number; NaN if the path never goes from ram to scram.
    """
    at = _ram_to_scram_node(modes)
    return float("nan") if at is None else float(np.asarray(mach, dtype=float)[at])


def _ram_to_scram_node(modes) -> int | None:
    """Index of the first scram node after a ram one, None if there is none."""
    seen_ram = False
    for i, mode in enumerate(modes):
        if mode == "ram":
            seen_ram = True
        elif mode == "scram" and seen_ram:
            return i
    return None


def plot_fuel_against_dynamic_pressure(runs, *, free_paths: Mapping | None = None,
                                       published: Mapping | None = None,
                                       figsize=(7.5, 4.6)) -> Figure:
    """Draw the fuel of each constant-q ascent against its dynamic pressure (cf. Fig. 17).

    Parameters
    ----------
    runs : sequence of MethodRun
        One run per dynamic pressure (the least-fuel optimum there); runs
        without a trajectory are left out.
    free_paths : mapping of str to Trajectory, optional
        Free-altitude paths, drawn as horizontal lines labelled by their key.
    published : mapping, optional
        Values to draw beside ours: ``{"constant": {q [Pa]: fuel [kg]},
        "free": {label: fuel [kg]}, "source": str}``.
    figsize : tuple of float
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        Fuel used [kg] against dynamic pressure [kPa].
    """
    figure = Figure(figsize=figsize, layout="constrained")
    axes = figure.subplots()
    drawn = sorted((r for r in runs if r.trajectory is not None),
                   key=lambda r: r.dynamic_pressure)
    if drawn:
        q = np.array([r.dynamic_pressure for r in drawn]) / 1e3
        fuel = np.array([r.fuel_used for r in drawn])
        axes.plot(q, fuel, color="C0", marker="o", linewidth=2.0,
                  label="ours: optimum at constant q")
        best = int(np.argmin(fuel))
        axes.plot(q[best], fuel[best], color="C0", marker="*", markersize=14, linestyle="",
                  label=f"ours: best constant q, {q[best]:g} kPa")
    for k, (label, path) in enumerate((free_paths or {}).items()):
        axes.axhline(path.fuel_used, color=f"C{k + 1}", linestyle="--", linewidth=1.4,
                     label=f"ours: free altitude {label}, {path.fuel_used:.1f} kg")
    if published:
        source = published.get("source", "published")
        constant = published.get("constant", {})
        if constant:
            axes.plot(np.array(list(constant)) / 1e3, list(constant.values()), color="0.3",
                      marker="s", linestyle=":", label=f"{source}: constant q")
        for k, (label, value) in enumerate(published.get("free", {}).items()):
            axes.axhline(value, color=f"C{k + 1}", linestyle=":", linewidth=1.0,
                         label=f"{source}: free altitude {label}, {value:g} kg")
    axes.set_xlabel("dynamic pressure q [kPa]")
    axes.set_ylabel("fuel used [kg]")
    axes.set_title("fuel of the ascent against dynamic pressure")
    axes.grid(True, color="0.9")
    axes.legend(fontsize=8)
    return figure


def plot_ascent_comparison(runs, *, modes: Mapping[str, Sequence[str]] | None = None,
                           figsize=(13.0, 4.4)) -> Figure:
    """Draw ascents side by side: cumulative fuel, fuel flow in time, mdot_f/a (cf. Fig. 18).

    Parameters
    ----------
    runs : sequence of MethodRun
        The ascents to compare; those without a trajectory are left out.
    modes : mapping of str to sequence of str, optional
        Engine mode at each node, keyed by the run's label: the first scram
        node after a ram one (:func:`ram_to_scram_mach`) is marked on each
        panel.
    figsize : tuple of float
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        Left: fuel burnt since the start [kg] against Mach number (Fig. 18a).
        Middle: fuel mass flow [kg/s] against time [s] (Fig. 18b). Right: the
        integrand of Eq. (14), mdot_f / a [kg/(m/s)], against Mach number
        (Fig. 18c): the fuel spent per unit of speed gained.
    """
    figure = Figure(figsize=figsize, layout="constrained")
    cumulative, in_time, integrand = figure.subplots(1, 3)
    for k, run in enumerate(r for r in runs if r.trajectory is not None):
        t = run.trajectory
        colour = f"C{k}"
        per_speed = np.asarray(t.fuel_mass_flow) / np.asarray(t.acceleration)
        label = f"{run.label}: {t.fuel_used:.1f} kg"
        cumulative.plot(t.mach, t.cumulative_fuel, color=colour, linewidth=2.0, label=label)
        in_time.plot(t.time, t.fuel_mass_flow, color=colour, linewidth=2.0)
        integrand.plot(t.mach, per_speed, color=colour, linewidth=2.0)
        node_modes = None if modes is None else modes.get(run.label)
        if node_modes is None:
            continue
        at = _ram_to_scram_node(node_modes)
        if at is not None:
            for axes, x, y in ((cumulative, t.mach[at], t.cumulative_fuel[at]),
                               (in_time, t.time[at], t.fuel_mass_flow[at]),
                               (integrand, t.mach[at], per_speed[at])):
                axes.plot(x, y, color=colour, marker="v", markersize=9, linestyle="")
    cumulative.set_xlabel("Mach number [-]")
    cumulative.set_ylabel("fuel burnt since the start [kg]")
    cumulative.set_title("(a) cumulative fuel")
    in_time.set_xlabel("time [s]")
    in_time.set_ylabel("fuel mass flow [kg/s]")
    in_time.set_title("(b) fuel mass flow in time")
    integrand.set_xlabel("Mach number [-]")
    integrand.set_ylabel("mdot_f / a [kg/(m/s)]")
    integrand.set_title("(c) integrand of Eq. (14)")
    for axes in (cumulative, in_time, integrand):
        axes.grid(True, color="0.9")
    title = "ascents compared"
    if modes:
        title += " (triangles: first node in scram mode after ram)"
    figure.suptitle(title)
    figure.legend(loc="outside right upper", fontsize=8, title="fuel used")
    return figure


def plot_schedules_and_mode_boundary(runs, surrogate, figsize=None) -> Figure:
    """Draw each ascent's a(M) with the envelope and the ram-scram boundary it flies in (Fig. 16).

    Parameters
    ----------
    runs : sequence of MethodRun
        The ascents, one panel each; those without a trajectory are left out.
    surrogate : Surrogate
        The fitted map the ascents were optimised on, with engine modes.
    figsize : tuple of float, optional
        Figure size [in]; default 5.5 in wide per panel.

    Returns
    -------
    matplotlib.figure.Figure
        Per ascent: a [m/s^2] against Mach number; the largest trimmed a in
        any mode (solid grey) and in scram mode (dashed: above it the engine
        is ram, the paper's transition line), both at the path's own q and
        fuel fraction at each node, and the ram (filled) and scram (open)
        nodes of the path.
    """
    drawn = [r for r in runs if r.trajectory is not None]
    figure = Figure(figsize=figsize or (5.5 * max(len(drawn), 1), 4.4), layout="constrained")
    panels = np.atleast_1d(figure.subplots(1, max(len(drawn), 1)))
    for axes, run in zip(panels, drawn, strict=False):
        t = run.trajectory
        q = np.broadcast_to(np.asarray(t.dynamic_pressure, dtype=float), np.shape(t.mach))
        top = surrogate.max_acceleration(t.mach, t.fuel_fraction, q)
        axes.plot(t.mach, top, color="0.45", linewidth=1.2, label="largest trimmed a")
        if "scram" in surrogate.modes:
            scram = surrogate.max_acceleration(t.mach, t.fuel_fraction, q, mode="scram")
            axes.plot(t.mach, scram, color="0.45", linestyle="--", linewidth=1.2,
                      label="largest a in scram mode (ram above)")
        axes.plot(t.mach, t.acceleration, color="C0", linewidth=2.0,
                  label=f"{run.label}: {t.fuel_used:.1f} kg")
        if surrogate.modes:
            modes = np.asarray(surrogate.mode(t.mach, t.acceleration, t.fuel_fraction, q))
            for mode, face in (("ram", "C0"), ("scram", "white")):
                at = modes == mode
                if np.any(at):
                    axes.plot(np.asarray(t.mach)[at], np.asarray(t.acceleration)[at],
                              linestyle="", marker="o", markersize=5, color="C0",
                              markerfacecolor=face, label=f"{mode} nodes")
        axes.set_xlabel("Mach number [-]")
        axes.set_ylabel("acceleration a [m/s^2]")
        axes.set_title(run.label)
        axes.grid(True, color="0.9")
        axes.legend(fontsize=8)
    figure.suptitle("acceleration schedules, envelope and ram-scram boundary")
    return figure
