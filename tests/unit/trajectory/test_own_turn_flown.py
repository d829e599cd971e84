"""An own-turn schedule of MAX-1B flown in time with the full vehicle (slow).

The 100 kPa own-turn optimum on 6 nodes rides the own-turn envelope, where the
vehicle's own limit lies within the envelope's half-step: two of its 11 samples do
not trim (the first midpoint and the Mach 6 node, engine limits). At 0.95 of its
accelerations every sample trims on its own turn, and the flight checks the
own-turn pricing of a schedule next to the optimum. So does the own-turn optimum kept
0.5 m/s² below the envelope (:class:`~hyperascent.trajectory.EnvelopeMargin`): an optimum
that flies.
"""

from __future__ import annotations

import numpy as np
import pytest

from hyperascent.trajectory import EnvelopeMargin, normal_balance, optimize_ascent
from hyperascent.trajectory._optimize_inputs import checked_problem
from hyperascent.trajectory._optimize_turns import TurningProblem, turning_trajectory


@pytest.mark.slow
def test_max1b_own_turn_schedule_flown_in_time(max1b):
    """0.95 × the 6-node own-turn optimum at 100 kPa, half tanks: 11 trims on the schedule's
    own turn, all converged; 1911.79 kg flown against 1928.89 kg priced on its own turns
    (−0.89 %: the trapezoid in speed on 6 nodes against Simpson in time with the
    midpoints); the node fuel flows +0.14 to +0.84 % above the surrogate's own-turn
    prices (ν 1.01–1.05). 262 s on the two-core host."""
    from hyperascent.trajectory.simulate import simulate
    from hyperascent.vehicle import Vehicle

    own = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=6, spacing="mach", own_turn=True)
    problem = checked_problem(max1b, 4.5, 7.0, 100e3, 0.5, 6, None, "mach")
    turning = TurningProblem(problem, float(max1b.empty_mass))
    schedule = turning_trajectory(turning, 0.95 * own.acceleration, method="direct",
                                  converged=True, message="0.95 of the own-turn optimum")
    assert normal_balance(schedule, max1b).fuel_used == pytest.approx(schedule.fuel_used,
                                                                      rel=1e-9)
    flown = simulate(Vehicle.from_preset("max1b"), schedule)
    assert flown.converged.all()
    assert flown.fuel_used == pytest.approx(schedule.fuel_used, rel=0.02)
    node_flows = np.asarray(flown.fuel_mass_flow)[::2] / schedule.fuel_mass_flow - 1.0
    assert np.abs(node_flows).max() < 0.02


@pytest.mark.slow
def test_max1b_own_turn_optimum_with_a_margin_flown_in_time(max1b):
    """The 6-node own-turn optimum at 100 kPa kept 0.5 m/s² below the envelope (EnvelopeMargin,
    the refined map's half step): 1947.40 kg, +1.70 % for the reserve; every one of its 11
    samples trims on its own turn, 1922.01 kg flown (−1.30 %: the trapezoid in speed on 6
    nodes against Simpson in time), node fuel flows within 0.74 % of the surrogate's
    own-turn prices. 227 s on the two-core host beside a map build."""
    from hyperascent.trajectory.simulate import simulate
    from hyperascent.vehicle import Vehicle

    free = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=6, spacing="mach", own_turn=True)
    kept = optimize_ascent(EnvelopeMargin(max1b, 0.5), 4.5, 7.0, 100e3, 0.5, nodes=6,
                           spacing="mach", own_turn=True)
    assert kept.converged and kept.fuel_used / free.fuel_used - 1.0 == pytest.approx(
        0.0170, abs=0.002)
    flown = simulate(Vehicle.from_preset("max1b"), kept)
    assert flown.converged.all()
    assert flown.fuel_used == pytest.approx(kept.fuel_used, rel=0.02)
    node_flows = np.asarray(flown.fuel_mass_flow)[::2] / kept.fuel_mass_flow - 1.0
    assert np.abs(node_flows).max() < 0.02
