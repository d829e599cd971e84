"""The time-domain check of a schedule: Simpson in time against closed-form fuel integrals."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hyperascent.atmosphere import altitude_for_dynamic_pressure, us76
from hyperascent.errors import InputError
from hyperascent.trajectory.simulate import mach_for_speed, simulate

CAPACITY = 23800.0
EMPTY = 19300.0
Q = 100e3


class FakeVehicle:
    """Only what simulate needs of a vehicle: the tank capacity."""

    def mass_properties(self, fuel_fraction):
        return SimpleNamespace(fuel_mass=fuel_fraction * CAPACITY)


def quadratic_trim(c0=2.0, c1=1.0, c2=0.5):
    """A trim whose fuel flow is c0 + c1 a + c2 a^2 [kg/s], independent of the mass."""
    calls = []

    def trim(vehicle, *, mach, dynamic_pressure, acceleration, fuel_fraction, initial=None,
             **options):
        calls.append((mach, acceleration, fuel_fraction, initial, options))
        return SimpleNamespace(converged=True, reason="converged",
                               fuel_mass_flow=c0 + c1 * acceleration + c2 * acceleration**2)

    trim.calls = calls
    return trim


def schedule(speed, acceleration, fuel_fraction=1.0, q=Q, mdot=None):
    speed = np.asarray(speed, dtype=float)
    acceleration = np.broadcast_to(np.asarray(acceleration, dtype=float), speed.shape)
    time = np.concatenate([[0.0], np.cumsum(2 * np.diff(speed) / (acceleration[1:]
                                                                  + acceleration[:-1]))])
    return SimpleNamespace(
        speed=speed, acceleration=acceleration, dynamic_pressure=np.full(speed.shape, q),
        altitude=np.zeros(speed.shape), flight_path_angle=np.zeros(speed.shape),
        fuel_fraction=np.full(speed.shape, fuel_fraction),
        fuel_mass_flow=np.ones(speed.shape) if mdot is None else mdot, time=time,
        fuel_used=1000.0)


def test_constant_acceleration_fuel_and_time_are_exact():
    trim = quadratic_trim()
    a = 2.0
    sim = simulate(FakeVehicle(), schedule([2200.0, 2600.0, 3000.0], a), trim_function=trim)
    mdot = 2.0 + 1.0 * a + 0.5 * a**2
    assert sim.total_time == pytest.approx(800.0 / a, rel=1e-12)
    assert sim.fuel_used == pytest.approx(mdot * 800.0 / a, rel=1e-12)
    assert sim.all_converged
    assert sim.is_node.sum() == 3 and sim.time.size == 5


def test_acceleration_linear_in_time_simpson_is_exact_for_a_quadratic_fuel_flow():
    """a(t) linear on a segment, mdot quadratic in a: mdot(t) is quadratic, Simpson is exact."""
    c0, c1, c2 = 2.0, 1.0, 0.5
    a0, a1, v0, v1 = 1.0, 3.0, 2200.0, 2600.0
    sim = simulate(FakeVehicle(), schedule([v0, v1], [a0, a1]), trim_function=quadratic_trim())
    dt = 2 * (v1 - v0) / (a0 + a1)
    # ∫ c0 + c1 a + c2 a^2 dt with a = a0 + (a1 - a0) t/dt:
    exact = dt * (c0 + c1 * 0.5 * (a0 + a1) + c2 * (a0**2 + a0 * a1 + a1**2) / 3.0)
    assert sim.total_time == pytest.approx(dt, rel=1e-12)
    assert sim.fuel_used == pytest.approx(exact, rel=1e-12)
    # The midpoint sample is at V(dt/2) of the linear-in-time acceleration.
    middle = sim.speed[~sim.is_node][0]
    assert middle == pytest.approx(v0 + a0 * dt / 2 + 0.5 * (a1 - a0) / dt * (dt / 2) ** 2)


def mass_dependent_trim(k=2e-4):
    """mdot = k (empty mass + fuel on board): exponential fuel decay at any acceleration."""

    def trim(vehicle, *, mach, dynamic_pressure, acceleration, fuel_fraction, initial=None,
             **options):
        return SimpleNamespace(converged=True, reason="converged",
                               fuel_mass_flow=k * (EMPTY + fuel_fraction * CAPACITY))

    return trim


def test_fuel_on_board_is_followed_to_second_order():
    """dm/dt = -k (m_e + m): m(t) = (m_e + m_0) e^{-kt} - m_e; the fuel prediction is 2nd order.

    With k t = 0.32 over the whole schedule (the fuel flow changes by a quarter)
    the relative error is 1.35e-2 / n^2 for n segments.
    """
    k, a = 2e-4, 1.0
    errors = []
    for segments in (2, 4, 8):
        speed = np.linspace(2200.0, 3800.0, segments + 1)
        sim = simulate(FakeVehicle(), schedule(speed, a, fuel_fraction=0.8),
                       trim_function=mass_dependent_trim(k))
        m0 = 0.8 * CAPACITY
        exact = m0 - ((EMPTY + m0) * np.exp(-k * sim.total_time) - EMPTY)
        errors.append(abs(sim.fuel_used - exact) / exact)
        assert errors[-1] < 0.016 / segments**2
    orders = np.log2(np.asarray(errors[:-1]) / np.asarray(errors[1:]))
    assert np.all(orders > 1.9)


def test_warm_starts_and_free_dynamic_pressure_pass_the_schedule_along():
    trim = quadratic_trim()
    traj = schedule([2200.0, 2600.0], 2.0)
    traj.dynamic_pressure = np.array([60e3, 90e3])
    traj.flight_path_angle = np.radians([1.0, 3.0])
    sim = simulate(FakeVehicle(), traj, trim_function=trim)
    assert sim.dynamic_pressure[~sim.is_node][0] == pytest.approx(75e3)
    gammas = [call[4]["flight_path_angle"] for call in trim.calls]
    assert gammas[1] == pytest.approx(np.radians(2.0))
    assert trim.calls[0][3] is None and trim.calls[1][3] is not None


def test_failed_trims_are_reported_not_hidden():
    def trim(vehicle, **kwargs):
        return SimpleNamespace(converged=False, reason="at a limit: elevon", fuel_mass_flow=9.0)

    sim = simulate(FakeVehicle(), schedule([2200.0, 2600.0], 2.0), trim_function=trim)
    assert not sim.all_converged
    assert np.isnan(sim.fuel_used)
    assert "elevon" in sim.reasons[0]


def test_a_failed_trim_does_not_stop_the_flight():
    """After a trim fails (NaN flow) the later samples still get a finite fuel on board (the
    schedule's own flow stands in for the failed one in that prediction only): the flight goes
    on to the end, the failure is recorded, and the simulated fuel is NaN, not a guess."""
    fractions = []

    def trim(vehicle, **kwargs):
        fraction = kwargs["fuel_fraction"]
        if not np.isfinite(fraction):
            raise AssertionError("a NaN fuel fraction reached the trim")
        fractions.append(fraction)
        failed = len(fractions) == 2  # the first segment's midpoint
        return SimpleNamespace(converged=not failed, reason="engine limit" if failed
                               else "converged", fuel_mass_flow=5.0)

    sim = simulate(FakeVehicle(), schedule([2200.0, 2400.0, 2600.0], 2.0), trim_function=trim)
    assert len(fractions) == 5 and np.all(np.diff(fractions) < 0.0)
    assert list(sim.converged) == [True, False, True, True, True]
    assert np.isnan(sim.fuel_used)


def test_errors_name_the_field():
    bad = schedule([2200.0, 2600.0], 2.0)
    bad.acceleration = np.array([2.0, 0.0])
    with pytest.raises(InputError, match=r"trajectory\.acceleration"):
        simulate(FakeVehicle(), bad, trim_function=quadratic_trim())
    with pytest.raises(InputError, match="trajectory"):
        simulate(FakeVehicle(), object(), trim_function=quadratic_trim())


@settings(max_examples=30, deadline=None)
@given(mach=st.floats(4.0, 14.0), q=st.floats(40e3, 130e3))
def test_mach_for_speed_inverts_the_constant_q_speed(mach, q):
    altitude = altitude_for_dynamic_pressure(q, mach)
    speed = mach * float(us76(altitude).speed_of_sound)
    assert mach_for_speed(speed, q) == pytest.approx(mach, rel=1e-9)


@pytest.mark.slow
def test_simulate_with_the_real_trim_on_a_short_schedule():
    """Two trims of the cg -19 m test vehicle at Mach 8: fuel within 2 % of constant-flow."""
    from importlib.resources import files

    import hyperascent as ha

    text = (files("hyperascent.vehicle") / "presets" / "max1a.toml").read_text()
    vehicle = ha.Vehicle.from_toml(text.replace("center_of_mass_b = [-12.88,",
                                                "center_of_mass_b = [-19.0,"))
    v0 = 8.0 * float(us76(altitude_for_dynamic_pressure(Q, 8.0)).speed_of_sound)
    sim = simulate(vehicle, schedule([v0, v0 + 20.0], 0.5), progress=False)
    assert sim.all_converged
    assert sim.fuel_used == pytest.approx(np.mean(sim.fuel_mass_flow) * sim.total_time, rel=0.02)


def _constant_q_schedule(mach, acceleration):
    """Nodes on the 100 kPa path with γ from Eq. (11), as the optimisers build them."""
    from hyperascent.flight.constant_q import flight_path_angle
    from hyperascent.trajectory._optimize_path import speed_and_altitude

    speed, altitude = speed_and_altitude(Q, np.asarray(mach, dtype=float))
    traj = schedule(speed, acceleration)
    traj.altitude = altitude
    traj.flight_path_angle = flight_path_angle(speed, traj.acceleration, Q)
    return traj


def test_the_trims_fly_the_schedule_s_own_turn():
    """γ̇ = γ̇_q(a) + (ȧ / a) tan γ at constant q (sin γ = a (dh/dV)_q / V, differentiated
    in time): with a rising linearly in time on each segment, the midpoints' rate is
    this with ȧ the segment's slope, to the chord's O(ΔV²); at constant a it is Eq. (12)."""
    from hyperascent.flight.constant_q import flight_path_angle, flight_path_rate

    mach = np.linspace(7.0, 8.0, 41)
    steady = _constant_q_schedule(mach, 2.0)
    trim = quadratic_trim()
    flown = simulate(FakeVehicle(), steady, trim_function=trim)
    rates = np.array([call[4]["flight_path_rate"] for call in trim.calls])
    expected = flight_path_rate(flown.speed, flown.acceleration, Q)
    assert rates == pytest.approx(expected, rel=1e-4)

    rising = _constant_q_schedule(mach, np.linspace(1.0, 3.0, mach.size))
    trim = quadratic_trim()
    flown = simulate(FakeVehicle(), rising, trim_function=trim)
    rates = np.array([call[4]["flight_path_rate"] for call in trim.calls])
    mid = ~flown.is_node
    dt = np.diff(rising.time)
    slope = np.diff(rising.acceleration) / dt  # ȧ on each segment [m/s^3]
    a, v = flown.acceleration[mid], flown.speed[mid]
    gamma = flight_path_angle(v, a, Q)
    expected = flight_path_rate(v, a, Q) + slope / a * np.tan(gamma)
    assert rates[mid] == pytest.approx(expected, rel=1e-4)
    assert np.all(rates[mid] > 1.2 * flight_path_rate(v, a, Q))  # the ȧ term is no rounding

    trim = quadratic_trim()
    simulate(FakeVehicle(), rising, trim_function=trim, own_turn=False)
    assert all("flight_path_rate" not in call[4] for call in trim.calls)  # Eq. (12) in the trim
