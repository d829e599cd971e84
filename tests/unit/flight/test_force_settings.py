"""Force-model settings: validation and the scram-only engine mode reaching the engine."""

from __future__ import annotations

import numpy as np
import pytest

import hyperascent as ha
from hyperascent.errors import InputError
from hyperascent.flight import forces as forces_module
from hyperascent.flight.condition import Controls, FlightCondition
from hyperascent.flight.forces import ENGINE_MODES, ForceSettings


def test_engine_mode_values():
    assert ENGINE_MODES == ("auto", "scram")
    assert ForceSettings().engine_mode == "auto"
    with pytest.raises(InputError, match="engine_mode"):
        ForceSettings(engine_mode="ramjet")


@pytest.mark.parametrize("mode", ENGINE_MODES)
def test_engine_mode_is_what_the_engine_solver_is_asked_for(monkeypatch, mode):
    """The setting reaches solve_engine (the scram-only map of paper §IV.B skips ram mode)."""
    seen = {}

    def fake_engine(*args, **kwargs):
        seen.update(kwargs)
        raise RuntimeError("stop after the call")

    monkeypatch.setattr(forces_module, "solve_engine", fake_engine)
    vehicle = ha.Vehicle.from_preset("max1a")
    condition = FlightCondition.from_dynamic_pressure(mach=8.0, dynamic_pressure=100e3,
                                                      alpha=np.radians(1.0))
    with pytest.raises(RuntimeError, match="stop after the call"):
        # a unique ER keeps the per-vehicle engine cache from answering instead
        forces_module.vehicle_forces(vehicle, condition,
                                     Controls(equivalence_ratio=0.123 + len(mode) * 1e-3),
                                     1.0, ForceSettings(engine_mode=mode))
    assert seen["mode"] == mode
