"""The wave tracker side by side with Clawpack on a two-ramp inlet with cowl.

Clawpack 5.14.0 (PyClaw, second-order wave propagation on a body-fitted
mapped grid) solved the steady Euler equations for this inlet on three grids;
its wall pressures are in ``data/clawpack_two_ramp_inlet.csv`` (how it was run
is in ``data/CITATION_clawpack.md``). Our tracker solves the same inlet exactly
up to the fan discretisation. A shock-capturing code smears each wave over a
few cells, so agreement is asserted where that does not matter (plateaus) and
in the limit of grid refinement, which is where the two must meet.

Measured (session 5, N = 16 fan waves):

* plateau pressures on the finest grid: ramp 1 7e-5, ramp 2 3.8e-4,
  behind the shoulder fan 1.6e-3, cowl 1.3e-3 (largest relative difference
  of any cell in the stretch);
* reflected-shock impingement on the lower wall (ours x = 3.0273): Clawpack
  3.0431, 3.0352, 3.0313 on the three grids, i.e. 0.79, 0.79, 0.80 of a cell
  away, halving with the cell size (first order, as a captured shock);
* wall-pressure integrals: Clawpack's differences from ours -2.78, -1.42,
  -0.76 % (lower wall) and -0.90, -0.30, -0.11 % (cowl); the Richardson
  extrapolation with the observed orders (1.03 and 1.63) differs from ours by
  -0.12 % and -0.016 %.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion.waves.states import FlowState
from hyperascent.propulsion.waves.tracker import track_channel

DATA = Path(__file__).parent / "data" / "clawpack_two_ramp_inlet.csv"
GRIDS = (50, 100, 200)
LIP_X = 2.0


@pytest.fixture(scope="module")
def clawpack():
    table = np.genfromtxt(DATA, delimiter=",", names=True)
    out = {}
    for cells in GRIDS:
        rows = table[table["cells_per_metre"] == cells]
        out[cells] = {
            "x": rows["x_m"],
            "lower": rows["lower_wall_p_over_p_inf"],
            "upper": rows["cowl_p_over_p_inf"],
            "dx": 1.0 / cells,
        }
    return out


@pytest.fixture(scope="module")
def ours():
    gas = ThermallyPerfectGas.calorically_perfect(1.4, 287.05)
    y1 = math.tan(math.radians(6.0))
    y2 = y1 + math.tan(math.radians(12.0))
    lower = [(0.0, 0.0), (1.0, y1), (2.0, y2), (3.5, y2)]
    upper = [(LIP_X, 0.6), (3.5, 0.6)]
    inflow = FlowState(5.0, 250.0, 1000.0, 0.0)
    solution = track_channel(gas, inflow, lower, upper, fan_waves=16)
    return {side: solution.wall_pressure(side) for side in ("lower", "upper")}


def _ours_at(wall, x):
    """Our piecewise-constant wall pressure / p_inf at the stations x."""
    index = np.clip(np.searchsorted(wall.x, x, side="right") - 1, 0, len(wall.pressures) - 1)
    return wall.pressures[index] / 1000.0


def _ours_integral(wall, start, end):
    """Exact integral of our wall pressure / p_inf over [start, end]."""
    edges = np.clip(wall.x, start, end)
    return float(np.sum(np.diff(edges) * wall.pressures) / 1000.0)


@pytest.mark.parametrize(
    "side, start, end, tolerance",
    [
        ("lower", 0.2, 0.8, 3e-4),  # ramp 1 (the 6-degree wedge)
        ("lower", 1.2, 1.8, 1e-3),  # ramp 2, behind both ramp shocks
        ("lower", 2.2, 2.95, 3e-3),  # duct floor behind the 12-degree shoulder fan
        ("upper", 2.25, 2.6, 3e-3),  # cowl behind both ramp shocks' reflections
    ],
)
def test_plateau_pressures_agree(clawpack, ours, side, start, end, tolerance):
    fine = clawpack[GRIDS[-1]]
    inside = (fine["x"] > start) & (fine["x"] < end)
    theirs = fine[side][inside]
    mine = _ours_at(ours[side], fine["x"][inside])
    assert np.max(np.abs(theirs / mine - 1.0)) < tolerance


def _reflected_shock_x(x, pressure, before, after):
    """Where a captured shock crosses the mean of the pressures on its two sides."""
    middle = 0.5 * (before + after)
    window = (x > 2.8) & (x < 3.2)
    xs, ps = x[window], pressure[window]
    k = int(np.argmax(ps > middle))
    return xs[k - 1] + (middle - ps[k - 1]) * (xs[k] - xs[k - 1]) / (ps[k] - ps[k - 1])


def test_reflected_shock_converges_to_ours_at_first_order(clawpack, ours):
    wall = ours["lower"]
    # the cowl shock's reflection: the first rise on the duct floor behind the fan
    k = int(np.argmax(wall.pressures / 1000.0 > 5.0))
    ours_x = wall.x[k]
    offsets = []
    for cells in GRIDS:
        grid = clawpack[cells]
        x = _reflected_shock_x(grid["x"], grid["lower"], wall.pressures[k - 1] / 1000.0,
                               wall.pressures[k] / 1000.0)
        offsets.append((x - ours_x) / grid["dx"])  # in cells
    offsets = np.array(offsets)
    assert np.all(np.abs(offsets) < 1.0)  # within one cell on every grid
    # the offset in length halves with the cell size: first order
    lengths = offsets / np.array(GRIDS)
    assert np.all(np.abs(lengths[:-1] / lengths[1:] - 2.0) < 0.2)


@pytest.mark.parametrize("side, start, tolerance", [("lower", 0.0, 3e-3), ("upper", LIP_X, 1e-3)])
def test_wall_pressure_integrals_converge_to_ours(clawpack, ours, side, start, tolerance):
    integrals = []
    for cells in GRIDS:
        grid = clawpack[cells]
        inside = grid["x"] > start
        integrals.append(float(np.sum(grid[side][inside]) * grid["dx"]))  # midpoint rule
    integrals = np.array(integrals)
    mine = _ours_integral(ours[side], start, 3.5)
    errors = np.abs(integrals / mine - 1.0)
    assert np.all(np.diff(errors) < 0.0)  # each refinement comes closer
    order = math.log2((integrals[1] - integrals[0]) / (integrals[2] - integrals[1]))
    assert 0.8 < order < 2.2
    extrapolated = integrals[2] + (integrals[2] - integrals[1]) / (2.0**order - 1.0)
    assert abs(extrapolated / mine - 1.0) < tolerance
