"""Figures of operating maps: the paper's Fig. 7 (q corridor) and Fig. 8 (trim contours).

Drawing only, no physics: :func:`plot_dynamic_pressure_corridor` contours
q = gamma p(h) M^2 / 2 (US 1976) over Mach number and altitude with the
50-100 kPa corridor shaded; :func:`plot_operating_map` contours ER, alpha and
elevon of a map over Mach number and acceleration at one dynamic pressure,
full tanks solid and empty tanks dashed, with the ram-scram boundary. Angles
are drawn in degrees (an edge of the library).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from hyperascent.atmosphere import us76
from hyperascent.errors import InputError

__all__ = ["plot_dynamic_pressure_corridor", "plot_operating_map", "save_map_figures"]

#: (variable, label, factor) of the Fig. 8 panels; angles in degrees.
FIG8_PANELS = (
    ("equivalence_ratio", "equivalence ratio ER [-]", 1.0),
    ("alpha", "angle of attack alpha [deg]", float(np.degrees(1.0))),
    ("elevon", "elevon deflection [deg]", float(np.degrees(1.0))),
)


def plot_dynamic_pressure_corridor(mach=(4.0, 16.0), altitude=(15e3, 45e3),
                                   corridor=(50e3, 100e3), ds=None, figsize=None) -> Figure:
    """Contour the dynamic pressure over Mach number and altitude (paper Fig. 7).

    Parameters
    ----------
    mach : tuple of float
        Mach-number range of the plot [-].
    altitude : tuple of float
        Altitude range [m] (within US 1976, -5 to 86 km).
    corridor : tuple of float
        The shaded band of dynamic pressure [Pa]; default 50-100 kPa.
    ds : xarray.Dataset, optional
        A map whose (Mach, altitude) grid points are drawn on top.
    figsize : tuple of float, optional
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        q = gamma p(h) M^2 / 2 with gamma = 1.4 (US 1976 Eq. 50), contours in kPa,
        altitude in km.
    """
    m = np.linspace(float(mach[0]), float(mach[1]), 121)
    h = np.linspace(float(altitude[0]), float(altitude[1]), 121)
    pressure = np.asarray(us76(h).pressure, dtype=float)
    q = 0.5 * 1.4 * pressure[:, None] * m[None, :] ** 2
    figure = Figure(figsize=figsize or (7.0, 5.0))
    axes = figure.add_subplot()
    low, high = sorted(float(c) for c in corridor)
    axes.contourf(m, h / 1e3, q, levels=[low, high], colors=["0.85"])
    levels = np.array([5, 10, 20, 50, 100, 200, 500]) * 1e3
    lines = axes.contour(m, h / 1e3, q, levels=levels, colors="k", linewidths=0.8)
    axes.clabel(lines, fmt=lambda v: f"{v / 1e3:g} kPa", fontsize=8)
    if ds is not None:
        mach_values = np.asarray(ds["mach"].values, dtype=float)
        heights = np.asarray(ds["altitude"].transpose("dynamic_pressure", "mach").values)
        for i, row in enumerate(heights):
            axes.plot(mach_values, row / 1e3, "o", ms=3, color="C0",
                      label="map points" if i == 0 else None)
        axes.legend(loc="upper left")
    axes.set_xlabel("Mach number [-]")
    axes.set_ylabel("altitude [km]")
    axes.set_title(f"dynamic pressure; {low / 1e3:g}-{high / 1e3:g} kPa corridor shaded")
    return figure


def _nearest(values, target: float, name: str) -> float:
    values = np.asarray(values, dtype=float)
    i = int(np.argmin(np.abs(values - target)))
    if not np.isclose(values[i], target, rtol=1e-9, atol=0.0):
        raise InputError(name, target, f"one of the map's values {values.tolist()}")
    return float(values[i])


def _tanks(fraction: float) -> str:
    """Legend words for a fuel fraction: "full tanks", "empty tanks" or "tanks 50 % full"."""
    if fraction >= 1.0:
        return "full tanks"
    if fraction <= 0.0:
        return "empty tanks"
    return f"tanks {100.0 * fraction:.3g} % full"


def plot_operating_map(ds, dynamic_pressure: float | None = None, fuel_fractions=None,
                       figsize=None) -> Figure:
    """Contour ER, alpha and elevon over Mach number and acceleration (paper Fig. 8).

    Parameters
    ----------
    ds : xarray.Dataset
        A map from :func:`~hyperascent.maps.runner.build_map` with at least
        two Mach numbers and two accelerations.
    dynamic_pressure : float, optional
        q [Pa] of the panels, one of the map's; default its first.
    fuel_fractions : tuple of float, optional
        (full, empty) fuel fractions drawn solid and dashed; default the
        map's largest and smallest.
    figsize : tuple of float, optional
        Figure size [in].

    Returns
    -------
    matplotlib.figure.Figure
        Three panels; only converged points are contoured; the ram-scram
        boundary (where ``mode`` changes from ram to scram) is drawn thick.

    Raises
    ------
    InputError
        If the map has fewer than two Mach numbers or accelerations, or
        ``dynamic_pressure`` / ``fuel_fractions`` are not among its values.
    """
    for name in ("mach", "acceleration"):
        if ds.sizes[name] < 2:
            raise InputError(f"map {name} values", ds.sizes[name], ">= 2 for contours")
    q = float(ds["dynamic_pressure"].values[0]) if dynamic_pressure is None else _nearest(
        ds["dynamic_pressure"].values, dynamic_pressure, "dynamic_pressure")
    fuels = ds["fuel_fraction"].values
    full, empty = ((float(fuels.max()), float(fuels.min())) if fuel_fractions is None
                   else fuel_fractions)
    full = _nearest(fuels, full, "fuel_fractions")
    empty = _nearest(fuels, empty, "fuel_fractions")
    at_q = ds.sel(dynamic_pressure=q)
    mach = at_q["mach"].values
    acceleration = at_q["acceleration"].values
    figure = Figure(figsize=figsize or (15.0, 4.6), layout="constrained")
    styles = [(full, "solid", _tanks(full)), (empty, "dashed", _tanks(empty))]
    if full == empty:
        styles = styles[:1]
    for k, (name, label, factor) in enumerate(FIG8_PANELS):
        axes = figure.add_subplot(1, len(FIG8_PANELS), k + 1)
        for fuel, style, _ in styles:
            point = at_q.sel(fuel_fraction=fuel)
            # (mach, acceleration) -> rows acceleration, columns Mach
            values = np.where(point["converged"].values, point[name].values * factor, np.nan).T
            if np.sum(np.isfinite(values)) >= 4:
                lines = axes.contour(mach, acceleration, values, levels=8, colors="k",
                                     linestyles=style, linewidths=0.9)
                axes.clabel(lines, fontsize=7, fmt="%.3g")
            mode = point["mode"].values.T
            scram = np.where(mode == "scram", 1.0, np.where(mode == "ram", 0.0, np.nan))
            if np.any(scram == 1.0) and np.any(scram == 0.0):
                axes.contour(mach, acceleration, scram, levels=[0.5], colors="C3",
                             linestyles=style, linewidths=2.0)
        axes.set_xlabel("Mach number [-]")
        axes.set_ylabel("acceleration [m/s^2]")
        axes.set_title(label)
    handles = [Line2D([], [], color="k", linestyle=s, label=t) for _, s, t in styles]
    handles.append(Line2D([], [], color="C3", linewidth=2.0, label="ram-scram boundary"))
    figure.axes[0].legend(handles=handles, loc="upper left", fontsize=8)
    name = ds.attrs.get("vehicle_name", "")
    figure.suptitle(f"{name} trim at q = {q / 1e3:g} kPa".strip())
    return figure


def save_map_figures(ds, directory, formats=("png",), dpi: int = 150) -> list[Path]:
    """Write Fig. 7 and one Fig. 8 per dynamic pressure of a map.

    Parameters
    ----------
    ds : xarray.Dataset
        The map.
    directory : str or os.PathLike
        Output directory (created).
    formats : tuple of str
        File formats (``"png"``, ``"pdf"``, ``"svg"``).
    dpi : int
        Raster resolution.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    figures = {"dynamic_pressure_corridor": plot_dynamic_pressure_corridor(ds=ds)}
    if ds.sizes["mach"] >= 2 and ds.sizes["acceleration"] >= 2:
        for q in ds["dynamic_pressure"].values:
            figures[f"operating_map_q{float(q) / 1e3:g}kPa"] = plot_operating_map(
                ds, dynamic_pressure=float(q))
    written = []
    for stem, figure in figures.items():
        for fmt in formats:
            path = directory / f"{stem}.{fmt}"
            figure.savefig(path, dpi=dpi)
            written.append(path)
    return written
