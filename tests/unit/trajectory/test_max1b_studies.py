"""Ram-scram ascents of MAX-1B, Mach 4.5 -> 7, on a real map (examples/data, docs/studies.md).

The paper's §IV.D (Figs. 16-19) flies MAX-1B from Mach 4.5 to 7 through the
ram-scram transition and finds: a lower dynamic pressure keeps the engine in ram
mode to a higher Mach number; the best constant q is below 100 kPa (55 kPa);
free altitude beats every constant q, also with both ends held at 100 kPa. This
map (q = 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100 kPa x Mach 4.5:7:6 x a 0:10:11 x fuel
0.3, 0.5, both engine modes; the ram-mode isolator with its friction, session 10; extended from
a <= 4 to a <= 6 m/s^2 in session 11, by the paper's best q, 55 kPa, in session
12, to a <= 10 m/s^2 and by 60 kPa in session 13, by 90 kPa in session 14, by 80 and 70 kPa
in session 15, by 85 kPa in session 16, by 65 and 95 kPa in sessions 16-17: Fig. 17's 11) lets us
check those findings with the numbers docs/studies.md quotes (26 nodes evenly
spaced in Mach number, tanks half full at Mach 4.5). On it the best constant q is
below 100 kPa at a constant 1 or 2 m/s^2 (70 kPa at both) but not on the envelope,
where 100 kPa burns 9.3 % less than 75 kPa and 4.2 % less than 90 kPa: the envelope
grows with q faster than ram mode's advantage at low q (the paper finds the
opposite for its MAX-1B, 55 kPa best), and free altitude rides the 100 kPa bound but for
two nodes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hyperascent as ha
from hyperascent.maps import load_map
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.surrogate import Surrogate

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1b_q50-100_mach4.5-7.nc"
NODES = 26
FUEL = 0.5
#: Constant-q optima [kg] and the free-altitude paths A and B [kg] (docs/studies.md).
QUOTED_CONSTANT_Q = {50e3: 2579.3, 55e3: 2426.5, 60e3: 2343.8, 65e3: 2186.9, 70e3: 2114.7,
                     75e3: 2076.0, 80e3: 2041.8, 85e3: 1987.6, 90e3: 1966.3, 95e3: 1924.0,
                     100e3: 1883.5}
#: Constant-acceleration schedules [kg] at 1 and 2 m/s^2 (docs/studies.md).
QUOTED_CONSTANT_A = {1.0: {50e3: 4285.7, 55e3: 4233.9, 60e3: 4226.3, 65e3: 4215.6, 70e3: 4203.4,
                           75e3: 4241.3, 80e3: 4263.5, 85e3: 4286.9, 90e3: 4320.1,
                           95e3: 4353.6, 100e3: 4400.1},
                     2.0: {50e3: 2914.8, 55e3: 2888.5, 60e3: 2877.8, 65e3: 2844.6, 70e3: 2798.7,
                           75e3: 2817.2, 80e3: 2809.3, 85e3: 2816.8, 90e3: 2827.8,
                           95e3: 2839.5, 100e3: 2859.1}}
#: Trims between the 90 and 100 kPa lines (session 13, `hyperascent trim --vehicle max1b`,
#: ram mode): (M, q [Pa], a [m/s^2], f, fuel flow [kg/s]). The cubic across q of the
#: five-q map put them 12-19 % low and drew the free-altitude path there (docs/studies.md).
TRIMS_BETWEEN_Q_LINES = ((5.8, 92.4e3, 6.28, 0.47, 14.50), (6.0, 91.8e3, 6.50, 0.465, 16.75),
                         (6.2, 91.8e3, 6.53, 0.459, 18.92))
DYNAMIC_PRESSURES = (50e3, 55e3, 60e3, 65e3, 70e3, 75e3, 80e3, 85e3, 90e3, 95e3, 100e3)


@pytest.fixture(scope="module")
def surrogate():
    return Surrogate.from_map(load_map(MAP))


@pytest.fixture(scope="module")
def direct(surrogate):
    """The direct optimum at each constant q of the map (shared by the tests below)."""
    return {q: run(surrogate, q, "direct") for q in DYNAMIC_PRESSURES}


def run(surrogate, q, method, **options):
    return optimize_ascent(surrogate, 4.5, 7.0, q, FUEL, method, nodes=NODES, spacing="mach",
                           **options)


def test_the_map_is_of_the_current_preset_in_both_modes():
    ds = load_map(MAP)
    assert ds.attrs["vehicle_file_hash"] == ha.Vehicle.from_preset("max1b").file_hash
    assert list(ds["dynamic_pressure"].values) == list(DYNAMIC_PRESSURES)
    assert ds.sizes["mach"] == 6 and ds.sizes["acceleration"] == 11
    assert float(ds["acceleration"].max()) == 10.0
    # every line's envelope ends below the map's top, so the grid does not bound the optima
    trimmed = (ds["status"] == "trimmed").sel(acceleration=10.0)
    assert not bool(trimmed.any())
    modes = set(np.asarray(ds["mode"].values).ravel()) - {""}
    assert modes == {"ram", "scram"}


def test_the_envelope_grows_with_q_and_with_less_fuel_on_board():
    """The highest trimmed acceleration of every (fuel, Mach) line does not fall with q
    (thrust minus drag scales with the air the vehicle meets, about q, at a fixed mass), and
    the lighter vehicle (30 % tanks) reaches at least the heavier one's (50 %) at every
    (q, Mach): a = (T - D) / m. On the 11-q grid both hold at all 120 and 66 pairs."""
    ds = load_map(MAP)
    top = (ds["acceleration"].where(ds["status"] == "trimmed").max("acceleration")
           .transpose("dynamic_pressure", "fuel_fraction", "mach").values)
    assert np.all(np.isfinite(top))
    assert np.all(np.diff(top, axis=0) >= 0.0)
    light, heavy = (list(ds["fuel_fraction"].values).index(f) for f in (0.3, 0.5))
    assert np.all(top[:, light, :] >= top[:, heavy, :])
    assert np.all(top[-1] > top[0])  # 100 kPa reaches more than 50 kPa on every line


def test_a_lower_dynamic_pressure_keeps_ram_mode_to_a_higher_mach_number():
    """At a = 1 m/s^2, half tanks: ram at every Mach number at 50, 55, 60 kPa; scram from Mach
    6.5 on at 65 kPa, from 6.0 on at 70 kPa, from 5.5 on at 75, 80, 85, 90 and 95 kPa (the paper's
    §IV.D: less air, more ER for the same thrust, thermal choking)."""
    line = load_map(MAP).sel(fuel_fraction=0.5, acceleration=1.0)
    ram = {q: [str(m) == "ram" for m in line["mode"].sel(dynamic_pressure=q).values]
           for q in DYNAMIC_PRESSURES}
    assert all(ram[50e3][1:]) and all(ram[55e3][1:]) and all(ram[60e3][1:])
    last_ram = {q: max(i for i, r in enumerate(flags) if r) for q, flags in ram.items()}
    assert (last_ram[50e3] >= last_ram[55e3] >= last_ram[60e3] > last_ram[65e3] > last_ram[70e3]
            > last_ram[75e3] >= last_ram[80e3] >= last_ram[85e3] >= last_ram[90e3]
            >= last_ram[95e3] >= last_ram[100e3])


def test_constant_q_optima_agree_and_a_constant_acceleration_is_best_below_100_kpa(surrogate,
                                                                                 direct):
    fuel, constant = {}, {1.0: {}, 2.0: {}}
    for q in DYNAMIC_PRESSURES:
        best = direct[q]
        for method in ("sequential", "dynamic_programming"):
            assert run(surrogate, q, method).fuel_used == pytest.approx(best.fuel_used, rel=1e-3)
        assert best.fuel_used <= run(surrogate, q, "max_acceleration").fuel_used * (1 + 1e-9)
        for a in constant:
            constant[a][q] = run(surrogate, q, "constant", acceleration=a).fuel_used
        # lower constant accelerations cost much more (the paper's Table 2 and Fig. 17)
        assert constant[1.0][q] > 1.3 * best.fuel_used
        fuel[q] = best.fuel_used
    assert fuel == pytest.approx(QUOTED_CONSTANT_Q, abs=0.5)
    for a, by_q in constant.items():  # ram mode at the lower q pays at a given acceleration
        assert by_q == pytest.approx(QUOTED_CONSTANT_A[a], abs=0.5)
        assert min(by_q, key=by_q.get) < 100e3
    # on the envelope the highest q is best (not the paper's finding): by 9.3 %
    assert min(fuel, key=fuel.get) == 100e3
    envelope_fuel = [fuel[q] for q in DYNAMIC_PRESSURES]
    assert envelope_fuel == sorted(envelope_fuel, reverse=True)  # falls at every step up in q
    assert fuel[75e3] / fuel[100e3] - 1.0 == pytest.approx(0.1022, abs=0.002)


def test_between_q_lines_the_surrogate_agrees_with_trims_and_with_a_held_out_line(surrogate):
    """Linear in q (docs/models/surrogate.md): the trims between 90 and 100 kPa within issue
    9's 2 % (1.0, 1.6, 0.9 % measured; the cubic across q of the five-q map was 12-19 % off),
    and each interior q line predicted from the others (55: 2.0 %, 60: 2.7 %, 65: 3.0 %, 70: 2.9 %,
    75: 2.8 %, 80: 2.5 %, 85: 2.4 %, 90: 2.3 %, 95: 2.3 % RMS over its trimmed fuel flows;
    the 70, 80, 85, 90, 65 and 95 kPa lines were predicted to 2.9, 2.5, 2.4, 2.35, 3.0 and
    2.3 % before they were trimmed;
    the cubic across
    q gave 5.3 % for 90 kPa, and 17 % for 75 kPa on the five-q map, whose neighbours were
    then 60 and 100)."""
    for mach, q, a, f, trimmed in TRIMS_BETWEEN_Q_LINES:
        assert float(surrogate.fuel_mass_flow(mach, a, f, q)) == pytest.approx(trimmed, rel=0.02)
    ds = load_map(MAP)
    for q, rms in ((55e3, 0.025), (60e3, 0.035), (65e3, 0.035), (70e3, 0.035), (75e3, 0.035),
                   (80e3, 0.03), (85e3, 0.03), (90e3, 0.03), (95e3, 0.03)):
        without = Surrogate.from_map(ds.drop_sel(dynamic_pressure=q), variables=[])
        line = ds.sel(dynamic_pressure=q)
        trimmed = line["status"].values == "trimmed"
        f, mach, a = (g[trimmed] for g in np.meshgrid(
            line["fuel_fraction"].values, line["mach"].values, line["acceleration"].values,
            indexing="ij"))
        error = without.fuel_mass_flow(mach, a, f, q) / line["fuel_mass_flow"].values[trimmed] - 1
        assert np.sqrt(np.mean(error**2)) < rms


def test_free_altitude_rides_the_100_kpa_bound_but_at_two_grid_mach_numbers(surrogate, direct):
    """Trajectories A (ends free) and B (both ends at 100 kPa) of the paper's Fig. 19.

    With the fuel flow linear in q between the lines, both fly at the upper bound but for
    at most two nodes and burn what the 100 kPa optimum burns to 0.03 %: on this vehicle
    the envelope's growth with q outweighs ram mode's advantage at low q (the paper's paths
    leave 100 kPa). With the 95 kPa line (session 17) A dips to 94.9 kPa at Mach 4.5 and to
    95.0 kPa at Mach 5.5, B at Mach 5.5, saving 0.54 and 0.06 kg (1882.92 and 1883.40
    against 1883.46 kg): at those grid Mach numbers the 95 and 100 kPa lines reach the same
    grid acceleration with half tanks (3 and 6 m/s^2) and 95 kPa burns 1-2 % less at it, a
    gain well inside the grid envelope's bias (-1.5 to +0.5 % on the optima, docs/studies.md).
    Without the 95 kPa line both rode the bound at every node (1883.46 kg, sessions 16-17).
    All this without the climb's gravity (climb_gravity=False, sessions 13-19); with it,
    test_with_the_climb_s_gravity_an_open_start_descends_from_50_kpa.
    """
    best = direct[100e3].fuel_used
    a = run(surrogate, "free", "direct", dynamic_pressure_bounds=(50e3, 100e3),
            climb_gravity=False)
    b = run(surrogate, "free", "direct", dynamic_pressure_bounds=(50e3, 100e3),
            dynamic_pressure_start=100e3, dynamic_pressure_end=100e3, climb_gravity=False)
    for path, off_bound in ((a, 2), (b, 1)):
        assert path.fuel_used == pytest.approx(best, rel=5e-4)
        assert path.fuel_used <= best * (1 + 1e-9)  # free altitude is never worse
        q = np.asarray(path.dynamic_pressure)
        assert np.all((q >= 50e3 - 1.0) & (q <= 100e3 + 1e-6))
        below = q < 100e3 - 1.0
        assert int(below.sum()) == off_bound
        assert np.all(q[below] > 94e3)  # to the 95 kPa line, where its envelope ties
        assert np.all(np.abs(path.flight_path_angle) <= np.radians(4.0) + 1e-9)
    assert a.fuel_used < b.fuel_used < best
    assert b.dynamic_pressure[0] == pytest.approx(100e3)
    assert b.dynamic_pressure[-1] == pytest.approx(100e3)


def test_with_the_climb_s_gravity_an_open_start_descends_from_50_kpa(surrogate, direct):
    """The map's fuel flow at the acceleration of the path's own γ (the default): A starts at
    50 kPa (a higher start at Mach 4.5 has more energy), descends with its segments at the
    4 deg bound and rides 100 kPa from Mach 5.0 on (but at Mach 5.4-5.6), about 1.6 % below
    the 100 kPa optimum (SLSQP 1854.21 kg; Ipopt 1853.86 on this kinked surrogate,
    docs/models/trajectory.md); B, held at 100 kPa at both ends, is within 0.01 % of that
    optimum (1883.30 against 1883.46 kg)."""
    best = direct[100e3].fuel_used
    a = run(surrogate, "free", "direct", dynamic_pressure_bounds=(50e3, 100e3))
    b = run(surrogate, "free", "direct", dynamic_pressure_bounds=(50e3, 100e3),
            dynamic_pressure_start=100e3, dynamic_pressure_end=100e3)
    assert a.fuel_used == pytest.approx(1854.21, abs=0.01)
    assert b.fuel_used == pytest.approx(best, rel=1e-4) and b.fuel_used <= best * (1 + 1e-9)
    assert a.dynamic_pressure[0] == pytest.approx(50e3, rel=1e-9)
    later = np.asarray(a.dynamic_pressure)[5:] < 100e3 - 1.0  # but about Mach 5.5, where the
    dip = np.asarray(a.mach)[5:][later]  # 95 and 100 kPa lines tie
    assert dip.size <= 3 and np.all((dip > 5.35) & (dip < 5.65))
    for path in (a, b):
        assert np.all(np.abs(path.flight_path_angle) <= np.radians(4.0) + 1e-9)


@pytest.mark.slow
def test_the_50_kpa_optimum_flown_in_time_is_within_2_percent(surrogate):
    """Issue 9's check on the ram-mode ascent: 11 ram-mode trims (about 15 minutes on a core).

    Session 11: 2577.8 kg flown against 2614.8 kg predicted on the same 6 nodes (+1.4 %,
    the 6-node trapezoid in speed against Simpson in time) and 2579.3 kg on 26 nodes; the
    trimmed fuel flows within 0.82 % of the surrogate's at the nodes."""
    schedule = optimize_ascent(surrogate, 4.5, 7.0, 50e3, FUEL, "direct", nodes=6,
                               spacing="mach")
    flown = ha.simulate(ha.Vehicle.from_preset("max1b"), schedule, progress=False)
    assert flown.all_converged
    assert abs(flown.fuel_error) < 0.02
    assert np.all(np.abs(flown.node_fuel_flow_error) < 0.02)
    assert flown.fuel_used == pytest.approx(run(surrogate, 50e3, "direct").fuel_used, rel=0.02)
