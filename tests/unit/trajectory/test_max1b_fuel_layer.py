"""The MAX-1B f = 0.7 layer at 100 kPa (``max1b_refined_q100_f0.3-0.7_mach4.5-7.nc``).

The map adds trims at f = 0.7 to the refined map's 100 kPa line. Its trims check
the first-order extension past the map's top fraction that own-turn pricing uses
(:class:`~hyperascent.trajectory._turn_pricing.Pricing`): a pull-up from the top
of a map whose fractions end at 0.5 is priced there.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hyperascent.maps import load_map
from hyperascent.trajectory import Surrogate, normal_balance, optimize_ascent
from hyperascent.trajectory._turn_pricing import Pricing

DATA = Path(__file__).resolve().parents[3] / "examples" / "data"
EMPTY = 19300.0  # MAX-1B's empty mass [kg] (Table 1)


@pytest.fixture(scope="module")
def maps():
    eleven = load_map(DATA / "max1b_refined_q50-100_mach4.5-7.nc").sel(dynamic_pressure=[100e3])
    layered = load_map(DATA / "max1b_refined_q100_f0.3-0.7_mach4.5-7.nc")
    return eleven, layered


@pytest.fixture(scope="module")
def surrogates(maps):
    eleven, layered = maps
    return Surrogate.from_map(eleven), Surrogate.from_map(layered)


def test_the_layer_adds_f_07_to_the_refined_100_kpa_line(maps):
    """Its f = 0.3 and 0.5 points are the refined map's (seeded, never trimmed again), every
    variable to the last bit; f = 0.7 has trims at every Mach number."""
    eleven, layered = maps
    assert list(layered.fuel_fraction.values) == [0.3, 0.5, 0.7]
    seeded = layered.sel(fuel_fraction=[0.3, 0.5])
    for name in layered.data_vars:
        assert seeded[name].equals(eleven[name]), name
    trimmed = (layered.status.sel(fuel_fraction=0.7) == "trimmed").sum("acceleration")
    assert (trimmed >= 4).all()


def _layer_trims(layered):
    status = layered.status.sel(dynamic_pressure=100e3, fuel_fraction=0.7)
    flow = layered.fuel_mass_flow.sel(dynamic_pressure=100e3, fuel_fraction=0.7)
    for mach in layered.mach.values:
        for a in layered.acceleration.values:
            if str(status.sel(mach=mach, acceleration=a).values) == "trimmed":
                yield float(mach), float(a), float(flow.sel(mach=mach, acceleration=a))


def test_extension_past_the_top_fraction_against_the_layers_trims(maps, surrogates):
    """The 0.3–0.5 surrogate extended to first order to f = 0.7 (twice the pricing's reach)
    meets the 39 trims there to 2.23 % RMS (mean −0.29 %, worst 6.2 %: Mach 7, a = 2 m/s²,
    a kink of the trimmed line); at the reach, f = 0.6, it meets the 0.3–0.7 surrogate to
    0.36 % RMS (worst 0.83 %)."""
    _eleven, layered = maps
    two, three = surrogates
    extended = Pricing(two, 1.0, EMPTY)
    far, reach = [], []
    for mach, a, trim in _layer_trims(layered):
        far.append(float(extended.flow(mach, a, 0.7, 100e3)) / trim - 1.0)
        reach.append(float(extended.flow(mach, a, 0.6, 100e3))
                     / float(three.fuel_mass_flow(mach, a, 0.6, 100e3)) - 1.0)
    far, reach = np.array(far), np.array(reach)
    assert far.size == 39
    assert np.sqrt(np.mean(far**2)) < 0.025 and abs(far.mean()) < 0.005
    assert np.abs(far).max() < 0.065
    assert np.sqrt(np.mean(reach**2)) < 0.004 and np.abs(reach).max() < 0.009


def test_own_turn_optimum_priced_on_trims_instead_of_the_extension(surrogates):
    """26 nodes, 100 kPa, half tanks: on the 0.3–0.7 map every equivalent point lies inside
    the trimmed fractions (f' up to 0.567), and the own-turn optimum moves by +0.014 %
    (1898.30 against 1898.04 kg), inside the fits' error. (From 2 starts Ipopt stops at
    1898.93 kg on the 0.3–0.7 map: its own-turn problem has more local optima.)"""
    two, three = surrogates
    with_layer = optimize_ascent(three, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True,
                                 solver="ipopt", starts=4)
    extended = optimize_ascent(two, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True,
                               solver="ipopt", starts=4)
    assert with_layer.converged
    balance = normal_balance(with_layer, three)
    assert balance.fuel_fraction.max() < 0.7
    assert abs(with_layer.fuel_used / extended.fuel_used - 1.0) < 3e-4
