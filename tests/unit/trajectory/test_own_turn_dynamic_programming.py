"""Dynamic programming on the schedule's own turns (``optimize_ascent(own_turn=True,
method="dynamic_programming")``): a global check of the own-turn direct method.

The programme (:mod:`hyperascent.trajectory._dynamic_programming_turns`) is checked
against brute force over its own levels, its node-local ν against the schedule's
(:class:`~hyperascent.trajectory._turns.PathTurns`), and its optimum against the
own-turn direct method, which ``test_own_turn.py`` checks against an independent
optimisation of the path's own forces.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.errors import ConvergenceError, InputError
from hyperascent.trajectory import normal_balance, optimize_ascent
from hyperascent.trajectory._dynamic_programming_turns import (
    _least_fuel_on,
    turning_dynamic_programming_schedule,
    turning_levels,
)
from hyperascent.trajectory._optimize_inputs import checked_problem
from hyperascent.trajectory._optimize_path import constant_dynamic_pressure_path
from hyperascent.trajectory._optimize_turns import TurningProblem
from hyperascent.trajectory._turns import PathTurns

EMPTY = 19300.0  # the force-only vehicle's empty mass [kg] (conftest.interior)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(2.0, 8.0), min_size=10, max_size=10))
def test_node_ratio_is_the_schedules_mass_ratio(accelerations):
    """ν of node i from (a_i−1, a_i, a_i+1) alone equals the schedule's ν_i (measured
    4e-15), or is NaN where the schedule's turn needs negative lift."""
    turns = PathTurns.on_path(constant_dynamic_pressure_path(100e3, 4.5, 7.0, 10))
    a = np.asarray(accelerations)
    n = a.size
    local = np.array([float(turns.node_ratio(i, None if i == 0 else a[i - 1], a[i],
                                             None if i == n - 1 else a[i + 1]))
                      for i in range(n)])
    try:
        whole = turns.mass_ratio(a)
    except (InputError, ConvergenceError):
        assert np.isnan(local).any()
        return
    assert local == pytest.approx(whole, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("window", [None, (2.3, 2.7)])
def test_dynamic_programme_equals_brute_force_over_its_levels(interior, window):
    """5 nodes, the ends held, 6 or 7 levels at each interior node (the global range, or a
    window near the optimum where neighbours' turns decide): the programme's schedule is
    the least fuel of all schedules on those levels that meet the direct method's
    constraints, each priced on its own turns by the direct method's fixed points
    (``TurningProblem``). Keeping the least u_i per pair instead of the fuel committed
    u_i + ½ ΔV_i r_i fails the window case."""
    problem = checked_problem(interior, 7.0, 8.0, 100e3, 0.5, 5, None, "mach")
    turning = TurningProblem(problem, EMPTY, end_accelerations=(2.4, 2.6))
    if window is None:
        grid = turning_levels(turning, 6)
        found, _message = turning_dynamic_programming_schedule(turning, 6, refinements=0)
    else:
        grid = [g if g.size == 1 else np.linspace(*window, 7)
                for g in turning_levels(turning, 6)]
        found = _least_fuel_on(turning, grid)
    best, best_a = np.inf, None
    for middle in itertools.product(*grid[1:-1]):
        a = np.array([grid[0][0], *middle, grid[-1][0]])
        try:
            profile = turning.fuel_profile(a)
        except (InputError, ConvergenceError):
            continue
        if np.all(turning.inequalities(a, profile) >= 0.0) and profile.burnt[-1] < best:
            best, best_a = float(profile.burnt[-1]), a
    assert best_a is not None
    assert found == pytest.approx(best_a, abs=1e-12)
    assert float(turning.fuel_profile(found).burnt[-1]) == pytest.approx(best, rel=1e-12)


def test_refined_windows_converge_on_the_direct_optimum(interior):
    """Interior optimum (a ≈ 2.5 m/s², 9 nodes): the global pass is off by its levels'
    spacing (0.27 m/s², 0.13 kg); three refined windows (spacing 0.002 m/s²) come to
    3.6e-5 kg (2e-8) of the own-turn direct optimum, never below it."""
    own = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach",
                          own_turn=True, starts=3)
    problem = checked_problem(interior, 7.0, 9.0, 100e3, 0.5, 9, None, "mach")
    turning = TurningProblem(problem, EMPTY, end_accelerations=tuple(
        float(v) for v in own.acceleration[[0, -1]]))
    gaps = []
    for refinements in (0, 1, 2, 3):
        a, _message = turning_dynamic_programming_schedule(turning, 21, refinements)
        gaps.append(float(turning.fuel_profile(a).burnt[-1]) - own.fuel_used)
    assert min(gaps) >= -1e-9 * own.fuel_used
    assert gaps[0] > 0.05 and gaps[-1] < 1e-7 * own.fuel_used
    assert np.all(np.diff(gaps) < 0.0)
    assert a == pytest.approx(own.acceleration, abs=2e-3)


def test_max1b_own_turn_dynamic_programme_finds_the_direct_optimum(max1b):
    """MAX-1B refined map, 100 kPa, half tanks, 11 nodes: the programme's schedule, which
    needs no start, is the own-turn direct optimum to within its final level spacing;
    its fuel is its normal balance."""
    direct = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, nodes=11, own_turn=True, starts=2)
    grid = optimize_ascent(max1b, 4.5, 7.0, 100e3, 0.5, "dynamic_programming", nodes=11,
                           own_turn=True)
    assert grid.own_turn and grid.method == "dynamic_programming"
    # never below it but for the envelope's tolerance (ENVELOPE_TOLERANCE, 1e-12 of a;
    # measured: 1.0e-11 below, both on the own-turn envelope at every inner node)
    assert -1e-9 <= grid.fuel_used / direct.fuel_used - 1.0 < 1e-4
    assert grid.acceleration == pytest.approx(direct.acceleration, abs=0.01)
    balance = normal_balance(grid, max1b)
    assert balance.covered.all()
    assert balance.fuel_used == pytest.approx(grid.fuel_used, rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize(("q", "measured"), [(100e3, 0.0), (70e3, 7.7e-6), (50e3, 0.0)])
def test_max1b_own_turn_dynamic_programme_at_three_dynamic_pressures(max1b, q, measured):
    """26 nodes: at 100 and 50 kPa the programme's schedule is the own-turn direct optimum,
    the own-turn envelope schedule (fuel equal to 1e-15, schedules to 4e-13 m/s^2); at 70
    kPa it burns 7.7e-6 more (0.016 kg, schedules within 0.0024 m/s^2). 17–22 s each on
    the two-core host. (Before ENVELOPE_TOLERANCE the envelope level failed at some nodes
    by round-off: 1.5e-5, 4.2e-5 and 5.0e-5 more.)"""
    direct = optimize_ascent(max1b, 4.5, 7.0, q, 0.5, nodes=26, own_turn=True)
    grid = optimize_ascent(max1b, 4.5, 7.0, q, 0.5, "dynamic_programming", nodes=26,
                           own_turn=True)
    gap = grid.fuel_used / direct.fuel_used - 1.0
    assert -1e-9 <= gap < max(2.0 * measured, 1e-9)
    assert grid.acceleration == pytest.approx(direct.acceleration, abs=0.005)


def test_own_turn_dynamic_programme_levels(interior):
    """21 levels a node by default (also for a NumPy True), at least 5."""
    grid = optimize_ascent(interior, 7.0, 8.0, 100e3, 0.5, "dynamic_programming", nodes=5,
                           spacing="mach", own_turn=np.True_)
    assert grid.own_turn and "x 21 levels" in grid.message
    with pytest.raises(InputError) as error:
        optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, "dynamic_programming", nodes=5,
                        own_turn=True, levels=3)
    assert error.value.name == "levels"
