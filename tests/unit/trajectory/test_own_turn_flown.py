"""An own-turn schedule of MAX-1B flown in time with the full vehicle (slow).

The 100 kPa own-turn optimum on 6 nodes rides the own-turn envelope, where the
vehicle's own limit lies within the envelope's half-step: two of its 11 samples do
not trim (the first midpoint and the Mach 6 node, engine limits). At 0.95 of its
accelerations every sample trims on its own turn, and the flight checks the
own-turn pricing of a schedule next to the optimum.
"""

from __future__ import annotations

import numpy as np
import pytest

from hyperascent.trajectory import normal_balance, optimize_ascent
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
