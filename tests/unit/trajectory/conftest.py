"""Fixtures shared by the trajectory tests: the models that several files optimise."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _force_only_map import EMPTY, force_only_map, interior_flow

DATA = Path(__file__).resolve().parents[3] / "examples" / "data"


@pytest.fixture(scope="session")
def interior():
    """The force-only vehicle of :mod:`_force_only_map` with an interior optimum (Mach 7–9,
    a 0–5 m/s², f 0–1, q 50 and 100 kPa), with its empty mass for own-turn pricing."""
    return force_only_map(interior_flow, np.linspace(7.0, 9.0, 9), np.arange(6.0),
                          np.linspace(0.0, 1.0, 5), (50e3, 100e3), empty_mass=EMPTY)


@pytest.fixture(scope="session")
def max1b():
    """The surrogate of the shipped MAX-1B refined map (q 50–100 kPa, Mach 4.5–7)."""
    from hyperascent.maps import load_map
    from hyperascent.trajectory import Surrogate

    return Surrogate.from_map(load_map(DATA / "max1b_refined_q50-100_mach4.5-7.nc"))
