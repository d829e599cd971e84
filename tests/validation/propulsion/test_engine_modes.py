"""Engine mode logic: scram limit, the two ram branches (supersonic core, sonic passage), unstart.

MAX-1A geometry (the paper's layout: injectors 0.14 m into the constant-area
section) with station-2 states of a Mach 3 isolator entrance (T2 = 900 K,
p2 = 70 kPa: a flight Mach of about 7 after the inlet). The sonic passage is
shown on MAX-1B, whose combustor is ram-capable (its injector row 1.2 m into an 8-deg
diverging section, docs/engine.md), at flight Mach 4.5. The
numbers are what the model gives (not tuned); the tests check the mode logic
and its continuity.
"""


import cantera as ct
import numpy as np
import pytest

import hyperascent as ha
from hyperascent.chemistry.store import default_table
from hyperascent.constants import DEFAULT_MECHANISM
from hyperascent.flight.condition import FlightCondition
from hyperascent.flight.forces import ForceSettings
from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion.engine import isolator_air_mass_flow, solve_engine
from hyperascent.propulsion.inlet import solve_inlet
from hyperascent.propulsion.isolator import isolator_limit
from hyperascent.propulsion.modes import mode_boundaries
from hyperascent.propulsion.waves.states import FlowState


@pytest.fixture(scope="module")
def table():
    return default_table()


@pytest.fixture(scope="module")
def flowpath():
    return ha.Vehicle.from_preset("max1a").flowpath


def solve(flowpath, table, mach, temperature, pressure, er, **kwargs):
    state = FlowState(mach, temperature, pressure, 0.0)
    return solve_engine(flowpath, state, isolator_air_mass_flow(flowpath, state), er,
                        table=table, reference_pressure=0.0, **kwargs)


def scram_limit(flowpath, table, mach, temperature, pressure, low=0.3, high=1.2, tol=0.02):
    """Largest ER with a scram solution, by bisection on feasibility."""
    while high - low > tol:
        mid = 0.5 * (low + high)
        if solve(flowpath, table, mach, temperature, pressure, mid, mode="scram").feasible:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


def test_choked_scram_and_unstart_at_high_er(flowpath, table):
    res = solve(flowpath, table, 3.0, 900.0, 70e3, 1.0)
    assert res.mode == "unstart" and res.converged and not res.feasible
    assert "no scram solution" in res.reason and "unstart" in res.reason
    limit = isolator_limit(ThermallyPerfectGas.air(), 3.0, 900.0)
    assert res.mach_3 == pytest.approx(limit.mach_3)  # the normal shock was tried last
    assert res.station_5 is None


def solve_ram_layout(table, mach, er, dynamic_pressure=75e3, alpha_deg=2.0):
    """MAX-1B behind its inlet at q (default 75 kPa), alpha (default 2 deg), ER ``er``."""
    flowpath = ha.Vehicle.from_preset("max1b").flowpath
    alpha = np.radians(alpha_deg)
    condition = FlightCondition.from_dynamic_pressure(mach=mach, dynamic_pressure=dynamic_pressure,
                                                      alpha=alpha)
    settings = ForceSettings()
    inlet = solve_inlet(flowpath, mach, condition.pressure, condition.temperature, alpha,
                        fan_waves=settings.fan_waves, min_strength=settings.min_strength)
    result = solve_engine(flowpath, inlet.station_2, inlet.mass_flow, er, table=table,
                          reference_pressure=0.0)
    return flowpath, inlet.station_2, result


@pytest.fixture(scope="module")
def ram_case(table):
    """Flight Mach 4.5, q = 75 kPa, alpha = 2 deg, ER 0.6 on MAX-1B."""
    return solve_ram_layout(table, 4.5, 0.6)


@pytest.fixture(scope="module")
def ram(ram_case):
    return ram_case[2]


def test_a_weak_shock_train_carries_the_fuel_just_past_the_scram_limit(flowpath, table):
    """ER 0.55 at M2 = 3: scram chokes; a supersonic core behind a weak train burns it.

    The core burns at constant pressure while separated, fills the duct, and stays
    supersonic to station 5 (measured: M3 = 1.913, p3/p2 = 3.42, eta_c 0.984; before
    session 10 the train started from station 2 without the isolator's friction and
    a weaker one, M3 = 2.997, p3/p2 = 1.005, was enough: faster than the attached
    flow's M = 2.865 at station 3).
    """
    assert not solve(flowpath, table, 3.0, 900.0, 70e3, 0.55, mode="scram").feasible
    res = solve(flowpath, table, 3.0, 900.0, 70e3, 0.55)
    assert res.mode == "ram" and res.feasible and "supersonic core" in res.reason
    limit = isolator_limit(ThermallyPerfectGas.air(), 3.0, 900.0)
    assert 1.0 < res.mach_3 < 3.0
    assert 1.0 < res.isolator_pressure_ratio < limit.pressure_ratio
    assert 0.9 < res.combustion_efficiency <= 1.0
    prof = res.profiles
    assert np.all(prof.mach[prof.x_b <= flowpath.stations[3]] > 1.0)  # supersonic 3 to 5
    assert np.isnan(res.sonic_x)
    fuel = prof.mass_flow[-1] - prof.mass_flow[0]
    assert fuel == pytest.approx(res.fuel_mass_flow * prof.mass_flow[0] / res.air_mass_flow,
                                 rel=5e-3)
    gas = ct.Solution(DEFAULT_MECHANISM)
    gas.TPX = 298.0, 1e5, "H2:1"
    e_in = prof.mass_flow[0] * prof.total_enthalpy[0] + fuel * gas.enthalpy_mass
    assert prof.mass_flow[-1] * prof.total_enthalpy[-1] == pytest.approx(
        e_in, abs=5e-3 * abs(prof.mass_flow[0] * prof.total_enthalpy[0]))


@pytest.mark.slow
def test_no_ram_band_with_the_heat_released_at_constant_area(flowpath, table):
    """A normal shock keeps mass flux, stream thrust and h0: the flow behind it is on the
    Rayleigh line of the flow ahead, so heat released at constant area chokes both at the
    same ER. With the paper's layout the unstart limit sits at the scram limit, apart from
    the weak-train sliver (docs/engine.md)."""
    state = FlowState(3.0, 900.0, 70e3, 0.0)
    b = mode_boundaries(flowpath, state, isolator_air_mass_flow(flowpath, state),
                        reference_pressure=0.0, equivalence_ratio_range=(0.3, 1.5),
                        tolerance=0.02, table=table)
    assert 0.3 < b.scram_limit < b.unstart_limit
    assert b.unstart_limit - b.scram_limit < 0.15


def test_the_weakest_train_keeps_the_scram_isolator_and_its_friction(table):
    """Just past MAX-1B's scram limit (Mach 4.5: ER 0.215 scram, 0.23 ram) the isolator is
    the scram one, attached and with its wall friction, ahead of a vanishing train.

    The fuel is injected downstream of station 3, so the isolator flow does not
    depend on ER. Until session 10 the ram-mode control volume started at station
    2 without friction and the isolator carried no shear in ram mode (measured:
    1.7 kN of friction missing here, part of a 2.7 kN thrust step at the handover).
    """
    flowpath, _, scram = solve_ram_layout(table, 4.5, 0.215)
    _, _, ram = solve_ram_layout(table, 4.5, 0.23)
    assert scram.mode == "scram" and ram.mode == "ram" and "supersonic core" in ram.reason
    friction_scram = scram.surfaces["isolator"].force_b[0]
    friction_ram = ram.surfaces["isolator"].force_b[0]
    assert friction_scram < 0.0 and friction_ram == pytest.approx(friction_scram, rel=1e-3)
    assert ram.shock_train_length < 0.01 * ram.isolator_length
    assert ram.mach_3 == pytest.approx(scram.states[3].mach, rel=2e-3)
    assert ram.mach_3 < scram.states[3].mach  # a train, however weak, decelerates the flow
    prof = ram.profiles
    x2, x3 = flowpath.stations[2], flowpath.stations[3]
    ahead = (prof.x_b < x2) & (prof.x_b > x3 + ram.shock_train_length)
    assert np.count_nonzero(ahead) > 3 and np.all(prof.shear_body[ahead] > 0.0)


@pytest.mark.slow
def test_ram_mode_between_the_scram_limit_and_unstart(ram_case):
    flowpath, state, ram = ram_case
    assert ram.mode == "ram" and ram.feasible and ram.converged
    assert "no scram solution" in ram.reason and "ram mode" in ram.reason
    limit = isolator_limit(ThermallyPerfectGas.air(), state.mach, state.temperature)
    assert limit.mach_3 <= ram.mach_3 < 1.0
    assert 1.0 < ram.isolator_pressure_ratio <= limit.pressure_ratio
    assert ram.mach_5 > 1.0
    assert isinstance(ram.station_5, FlowState)
    assert 0.5 < ram.combustion_efficiency <= 1.0
    assert flowpath.stations[5] < ram.sonic_x < flowpath.stations[3]


@pytest.mark.slow
def test_ram_mode_reports_whether_the_shock_train_fits(ram_case):
    """Waltrup-Billig "checks the length" (PHYSICS.md): reported, with the reason's note."""
    flowpath, _, ram = ram_case
    assert ram.isolator_length == pytest.approx(flowpath.stations[2] - flowpath.stations[3])
    assert ram.shock_train_length > 0.0
    # docs/engine.md: a 3.9 m train for this rise, inside MAX-1B's 4 m isolator (sized
    # for it); MAX-1A's 2.4 m isolator would not hold it
    assert ram.shock_train_length == pytest.approx(3.92, abs=0.05)
    assert ram.isolator_length == pytest.approx(4.0)
    assert ram.shock_train_fits is True
    assert "longer than the isolator" not in ram.reason


def test_no_shock_train_outside_ram_mode(flowpath, table):
    res = solve(flowpath, table, 3.0, 900.0, 70e3, 0.3)
    assert res.mode == "scram"
    assert res.shock_train_fits is None and np.isnan(res.shock_train_length)


@pytest.mark.slow
def test_ram_mode_passes_smoothly_through_mach_1(ram):
    up, down = ram.sonic_slopes
    assert up > 0.0 and down > 0.0  # accelerating on both sides
    prof = ram.profiles
    sub = prof.mach < 1.0
    assert np.any(sub) and np.any(~sub)
    # one subsonic-to-supersonic transition in the combustor
    assert np.count_nonzero(np.diff(sub.astype(int)) == -1) == 1
    # dM/ds (s downstream = -x) on the last subsonic profile interval and on the first
    # supersonic one clear of the zero-length conjugate step (M > 1.03); the secants of
    # sonic_slopes straddle that step's restart (measured here 0.92 and 2.03 1/m)
    s, mach = -prof.x_b, prof.mach
    last = int(np.nonzero(sub)[0][-1])
    first = last + 1 + int(np.nonzero(mach[last + 1:] > 1.03)[0][0])
    slope_sub = (mach[last] - mach[last - 1]) / (s[last] - s[last - 1])
    slope_sup = (mach[first + 1] - mach[first]) / (s[first + 1] - s[first])
    assert slope_sup == pytest.approx(slope_sub, rel=0.3)  # measured 0.86 and 0.97 1/m


@pytest.mark.slow
def test_ram_mode_balances(ram_case):
    flowpath, _, ram = ram_case
    prof = ram.profiles
    width = flowpath.width

    def thrust(k):
        s = ram.states[k]
        area = width * float(flowpath.duct_height(s.x_b))
        i = int(np.argmin(abs(prof.x_b - s.x_b)))
        return s.pressure * area + prof.mass_flow[i] * s.velocity

    assert prof.mass_flow[-1] - prof.mass_flow[0] == pytest.approx(
        ram.fuel_mass_flow * prof.mass_flow[0] / ram.air_mass_flow, rel=5e-3)
    assert thrust(5) - thrust(2) == pytest.approx(ram.force_b[0], abs=5e-3 * thrust(2))
    gas = ct.Solution(DEFAULT_MECHANISM)
    gas.TPX = 298.0, 1e5, "H2:1"
    fuel = prof.mass_flow[-1] - prof.mass_flow[0]
    e_in = prof.mass_flow[0] * prof.total_enthalpy[0] + fuel * gas.enthalpy_mass
    assert prof.mass_flow[-1] * prof.total_enthalpy[-1] == pytest.approx(
        e_in, abs=5e-3 * abs(prof.mass_flow[0] * prof.total_enthalpy[0]))


@pytest.mark.slow
def test_scram_limit_moves_continuously_with_mach_2(flowpath, table):
    # the same stagnation temperature, three isolator-entrance Mach numbers
    limits = []
    for mach in (2.9, 3.0, 3.1):
        temperature = 900.0 * (1 + 0.2 * 9.0) / (1 + 0.2 * mach**2)
        limits.append(scram_limit(flowpath, table, mach, temperature, 70e3))
    assert all(0.3 < er < 1.2 for er in limits)
    steps = np.diff(limits)
    assert np.all(np.abs(steps) < 0.25)  # continuous: no jump between neighbours


@pytest.mark.slow
def test_a_core_filling_the_duct_at_sonic_speed_is_a_choke_not_an_error(table):
    """Mach 5.5, ER 1.3 on MAX-1B: a supersonic-core trial fills the duct at
    M = 1.006, where the attached ODEs cannot start; it counts as a choke, not the
    inlet-Mach error it gave before. Every subsonic M3 stays subsonic, so the passage is
    sought across M3 = 1 (a core that turns subsonic while burning, then chokes): the
    boundary is at M3 1.27, and its supersonic restart chokes again, so no steady solution."""
    _, _, result = solve_ram_layout(table, 5.5, 1.3)
    assert result.mode == "none" and not result.feasible
    assert "inlet.velocity" not in result.reason
    assert "supersonic branch after the sonic point" in result.reason
    assert 1.0 < result.mach_3 < 1.4


@pytest.mark.slow
def test_the_supersonic_core_window_the_coarse_scan_steps_over_is_found(table):
    """Mach 5.5, ER 0.9 on MAX-1B: the five-point scan goes from a choking
    core (M3 2.26) straight to one that turns subsonic and never reattaches (M3 1.64).
    Between them cores reach station 5 supersonic (measured: M3 2.067, p3/p2 4.55,
    eta_c 0.897); before the window search this point had no solution ("none")."""
    flowpath, _, result = solve_ram_layout(table, 5.5, 0.9)
    assert result.mode == "ram" and result.feasible and "supersonic core" in result.reason
    assert 1.64 < result.mach_3 < 2.26
    assert 0.85 < result.combustion_efficiency <= 1.0
    prof = result.profiles
    assert np.all(prof.mach[prof.x_b <= flowpath.stations[3]] > 1.0)
    assert result.shock_train_fits


@pytest.mark.slow
def test_mach_7_lines_end_at_the_engine_limit_below_the_trim_bound_on_er(table):
    """MAX-1B at Mach 7, q = 100 kPa, alpha = 2.466 deg (the map's last trim at half
    tanks, a = 8 m/s^2, ER 2.71; docs/studies.md): ram mode still burns ER 2.8, and
    no engine solution exists from ER 2.9 up to past the trim's bound of 3 (measured
    to 3.5), so the next acceleration, whose trim asked for ER 3.13, is past an engine
    limit and the bound ER <= 3 does not cut the envelope.
    """
    ram = solve_ram_layout(table, 7.0, 2.8, dynamic_pressure=100e3, alpha_deg=2.466)[2]
    assert ram.mode == "ram" and ram.feasible
    for er in (2.9, 3.1):
        result = solve_ram_layout(table, 7.0, er, dynamic_pressure=100e3, alpha_deg=2.466)[2]
        assert result.mode == "none" and not result.feasible, (er, result.reason)
