"""Trim: the controls and attitude that hold MAX-1A in steady accelerated flight.

``ha.trim`` solves the six rigid-body equations (speed, flight-path and heading
rates; roll, pitch and yaw accelerations) for alpha, the equivalence ratio, the
elevon and the lateral unknowns at a Mach number, dynamic pressure,
acceleration and fuel load, along the constant-q path (flight-path angle from
Eq. (11) of the paper).

The MAX-1A preset has the centre of mass of the paper's Table 1
(x = -12.88 m). With its tanks full it holds Mach 8 at q = 100 kPa but cannot
accelerate (thrust-limited; docs/vehicle-design.md), so this trim is with
the tanks half full.

Run: python examples/trim.py
"""

from __future__ import annotations

import math

import hyperascent as ha

vehicle = ha.Vehicle.from_preset("max1a")
FUEL = 0.5  # fuel on board over the tank capacity

# One trim: Mach 8, q = 100 kPa, accelerating at 1 m/s^2 with half-full tanks.
t = ha.trim(vehicle, mach=8.0, dynamic_pressure=100e3, acceleration=1.0, fuel_fraction=FUEL)
print(f"converged: {t.converged} ({t.reason}) after {t.evaluations} force evaluations")
print(f"alpha {math.degrees(t.alpha):.3f} deg, ER {t.equivalence_ratio:.4f}, "
      f"elevon {math.degrees(t.elevon):.3f} deg")
print(f"fuel flow {t.fuel_mass_flow:.3f} kg/s; engine {t.engine.mode}, "
      f"thrust {t.engine.thrust / 1e3:.1f} kN, Isp {t.engine.specific_impulse:.0f} s")
print(f"flight-path angle {math.degrees(t.condition.flight_path_angle):.4f} deg at "
      f"{t.condition.altitude / 1e3:.3f} km")
# The residual of each of the six equations at the trimmed point (target subtracted).
print("residuals:", ", ".join(f"{name} {value:.2e}" for name, value in t.residual.items()))

# The trimmed condition and controls are ordinary inputs: re-evaluating the
# equations of motion there gives back the requested acceleration.
rates = ha.state_derivatives(vehicle, t.condition, t.controls, fuel_fraction=FUEL)
print(f"re-evaluated: dV/dt {rates.speed_rate:.4f} m/s^2, "
      f"pitch acceleration {rates.pitch_acceleration:.2e} rad/s^2")
