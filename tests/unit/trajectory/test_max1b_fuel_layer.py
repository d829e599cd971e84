"""The MAX-1B f = 0.7 layers (``max1b_refined_q50-100_f0.3-0.7_mach4.5-7.nc``).

The map adds trims at f = 0.7 to the refined map's eleven q lines (sessions 25-27). Its
trims check the first-order extension past the map's top fraction that own-turn pricing
uses (:class:`~hyperascent.trajectory._turn_pricing.Pricing`): a pull-up from the top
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
REFINED = DATA / "max1b_refined_q50-100_mach4.5-7.nc"
LAYERED = DATA / "max1b_refined_q50-100_f0.3-0.7_mach4.5-7.nc"
EMPTY = 19300.0  # MAX-1B's empty mass [kg] (Table 1)


@pytest.fixture(scope="module")
def refined():
    return load_map(REFINED)


@pytest.fixture(scope="module")
def layered_map():
    return load_map(LAYERED)


@pytest.fixture(scope="module")
def maps(refined, layered_map):
    return (refined.sel(dynamic_pressure=[100e3]), layered_map.sel(dynamic_pressure=[100e3]))


def test_the_layered_map_is_the_refined_map_with_f_07_at_every_q(refined, layered_map):
    """All eleven q: f = 0.3 and 0.5 seeded from the refined map (every variable to the last
    bit, never trimmed again), f = 0.7 new, trimmed at every Mach number of every q."""
    assert list(layered_map.fuel_fraction.values) == [0.3, 0.5, 0.7]
    assert np.array_equal(layered_map.dynamic_pressure.values, refined.dynamic_pressure.values)
    seeded = layered_map.sel(fuel_fraction=[0.3, 0.5])
    for name in layered_map.data_vars:
        assert seeded[name].equals(refined[name]), name
    trimmed = (layered_map.status.sel(fuel_fraction=0.7) == "trimmed").sum("acceleration")
    assert (trimmed >= 2).all()


@pytest.fixture(scope="module")
def surrogates(maps):
    eleven, layered = maps
    return Surrogate.from_map(eleven), Surrogate.from_map(layered)


def test_the_100_kpa_line_has_trims_at_f_07_at_every_mach(maps):
    """At least 4 trims at f = 0.7 at every Mach number of the 100 kPa line (its f = 0.3 and
    0.5 points are the refined map's: test_the_layered_map_is_the_refined_map_...)."""
    _eleven, layered = maps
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


@pytest.mark.slow
def test_the_vehicles_fuel_is_convex_in_its_turn_where_the_fit_is_not(surrogates):
    """The full MAX-1B at Mach 5.5, a = 4 m/s², f = 0.45, 100 kPa, on its constant-q γ,
    trimmed on turns whose mass ratio ν is 0.85, 1 and 1.15 (the tangential force held, the
    lift scaled): its fuel flow is convex in ν, as induced and trim drag are in the lift
    (measured 8.6915, 8.8993, 9.1419 kg/s: second difference +0.034 kg/s; on five ν from
    0.85 to 1.15 every second difference is positive). The 0.3–0.5 fit priced at the
    equivalent points is concave there (−0.005 to −0.002 kg/s on the same five ν), which is
    what lets fine-grid own-turn optima alternate their turns (about 2 minutes)."""
    from hyperascent.flight.trim import trim
    from hyperascent.trajectory._free_normal import MapTurn
    from hyperascent.trajectory._optimize_path import speed_and_altitude
    from hyperascent.vehicle import load_vehicle

    mach, a, f, q = 5.5, 4.0, 0.45, 100e3
    speed, altitude = speed_and_altitude(q, mach)
    climb = MapTurn.at(np.array([mach]), np.array([speed]), np.array([altitude]), q)
    gamma = float(climb.angle(np.array([a]))[0])
    vehicle, start, flows = load_vehicle("max1b"), None, []
    for nu in (1.0, 0.85, 1.15):
        normal = nu * float(climb.normal(np.array([a / nu]))[0][0])
        rate = (normal - float(climb.free_fall(np.array([gamma]))[0])) / speed
        result = trim(vehicle, mach, q, a, f, flight_path_angle=gamma, flight_path_rate=rate,
                      initial=start)
        assert result.converged
        start = result if start is None else start
        flows.append(float(result.fuel_mass_flow))
    middle, low, high = flows
    assert low + high - 2.0 * middle == pytest.approx(0.034, abs=0.01)
    two, _three = surrogates
    pricing = Pricing(two, 1.0, EMPTY)
    share = EMPTY / two.fuel_capacity
    fit = [float(pricing.flow(mach, a / nu, nu * f + (nu - 1.0) * share, q))
           for nu in (1.0, 0.85, 1.15)]
    assert fit[1] + fit[2] - 2.0 * fit[0] < 0.0


def test_own_turn_trajectories_say_where_the_fit_is_concave_in_the_lift(surrogates, interior):
    """The own-turn message counts the nodes whose fit is concave in the normal force at fixed
    tangential force (steps of ±5 %): none on the force-only vehicle, whose flow is linear in
    it; 23 of 26 on MAX-1B's 0.3–0.5 map at 100 kPa and 8 of 26 on the 0.3–0.7 map
    (measured), where the vehicle's trims are convex."""
    plain = optimize_ascent(interior, 7.0, 9.0, 100e3, 0.5, nodes=9, spacing="mach",
                            own_turn=True, starts=2)
    assert "concave" not in plain.message
    two, three = surrogates
    counts = []
    for model in (two, three):
        own = optimize_ascent(model, 4.5, 7.0, 100e3, 0.5, nodes=26, own_turn=True,
                              solver="ipopt", starts=4)
        words = own.message.split("concave in the lift at ")[1].split(" of ")
        counts.append(int(words[0]))
        assert words[1].startswith("26 nodes")
    assert counts[0] >= 20 and 4 <= counts[1] <= 12


#: The lines below 100 kPa (sessions 26-27): (q [kPa], f = 0.7 points trimmed, interior,
#: infeasible; the extension against the trims at f = 0.7: RMS, |mean| and worst bounds;
#: at the reach f = 0.6 against the three-fraction fit: RMS and worst bounds; the 26-node
#: own-turn optimum's change on the layered map, and bounds on its nodes where the fit is
#: concave in the lift: at least so many on the 0.3-0.5 map, at most so many on the layer).
LAYERS = {
    # measured: 2.46 % RMS, mean −0.73 %, worst +5.8 % (Mach 6, a = 0); 0.97 %, 2.2 %;
    # 2545.28 -> 2541.63 kg (−0.14 %), concave at 26 -> 5 of 26 nodes
    50: ((20, 9, 97), (0.027, 0.01, 0.065), (0.011, 0.025), (-1.43e-3, 24, 10)),
    # measured: 1.74 % RMS, mean −1.26 %, worst −3.75 % (Mach 6, a = 3); 0.70 %, 1.49 %;
    # 2429.89 -> 2423.53 kg (−0.26 %), concave at 22 -> 5 of 26 nodes
    55: ((20, 13, 93), (0.02, 0.015, 0.045), (0.008, 0.017), (-2.62e-3, 20, 10)),
    # measured: 1.80 % RMS, mean −1.27 %, worst −4.66 % (Mach 6.5, a = 1); 0.69 %, 1.41 %;
    # 2275.85 -> 2273.37 kg (−0.11 %), concave at 21 -> 10 of 26 nodes
    60: ((23, 15, 88), (0.02, 0.015, 0.055), (0.008, 0.016), (-1.09e-3, 19, 13)),
    # session 27 (the same run resumed): measured 1.90 % RMS, mean −1.16 %, worst −4.32 %
    # (Mach 6.5, a = 1); 0.69 %, 1.94 %; 2177.61 -> 2173.79 kg (−0.18 %), concave at
    # 14 -> 5 of 26 nodes
    65: ((27, 17, 82), (0.021, 0.015, 0.05), (0.008, 0.022), (-1.75e-3, 12, 8)),
    # measured: 2.45 % RMS, mean −1.23 %, worst −7.45 % (Mach 7, a = 1); 0.70 %, 1.66 %;
    # 2117.47 -> 2113.40 kg (−0.19 %), concave at 17 -> 9 of 26 nodes
    70: ((29, 17, 80), (0.027, 0.015, 0.08), (0.008, 0.019), (-1.92e-3, 15, 12)),
    # measured: 2.72 % RMS, mean −1.02 %, worst −7.66 % (Mach 7, a = 1); 0.62 %, 1.32 %;
    # 2064.84 -> 2063.22 kg (−0.08 %), concave at 14 -> 0 of 26 nodes
    75: ((30, 21, 75), (0.03, 0.013, 0.08), (0.007, 0.015), (-7.84e-4, 12, 3)),
    # measured: 3.10 % RMS, mean −0.87 %, worst +9.22 % (Mach 7, a = 0); 0.65 %, 1.71 %;
    # 2023.35 -> 2021.35 kg (−0.10 %), concave at 11 -> 5 of 26 nodes
    80: ((32, 24, 70), (0.034, 0.012, 0.1), (0.008, 0.02), (-9.88e-4, 9, 8)),
    # measured: 3.02 % RMS, mean −0.80 %, worst +8.28 % (Mach 7, a = 0); 0.49 %, 1.21 %;
    # 1993.73 -> 1992.95 kg (−0.04 %), concave at 21 -> 16 of 26 nodes
    85: ((33, 25, 68), (0.033, 0.011, 0.09), (0.006, 0.014), (-3.90e-4, 19, 19)),
    # measured: 2.90 % RMS, mean −0.32 %, worst +8.35 % (Mach 6.5, a = 0); 0.43 %, 1.09 %;
    # 1955.74 -> 1957.71 kg (+0.10 %), concave at 26 -> 17 of 26 nodes
    90: ((35, 27, 64), (0.032, 0.006, 0.09), (0.005, 0.013), (1.01e-3, 24, 20)),
    # measured: 2.71 % RMS, mean −0.40 %, worst +8.86 % (Mach 6.5, a = 0); 0.45 %, 1.67 %;
    # 1934.20 -> 1931.80 kg (−0.12 %), concave at 20 -> 11 of 26 nodes
    95: ((38, 29, 59), (0.03, 0.007, 0.095), (0.005, 0.019), (-1.24e-3, 18, 14)),
}


@pytest.fixture(scope="module", params=sorted(LAYERS))
def layer_maps(request, refined, layered_map):
    q = request.param
    return (q, refined.sel(dynamic_pressure=[q * 1e3]),
            layered_map.sel(dynamic_pressure=[q * 1e3]))


def _concave_nodes(trajectory) -> int:
    """Nodes where the own-turn message says the fit is concave in the lift (none: 0)."""
    words = trajectory.message.split("concave in the lift at ")
    return int(words[1].split(" of ")[0]) if len(words) > 1 else 0


def test_the_layers_f_07_points_by_status(layer_maps):
    """Each q line below 100 kPa (LAYERS): its 126 points at f = 0.7 trimmed, interior and
    infeasible as counted when the layer was trimmed."""
    q, _eleven, layered = layer_maps
    status = layered.status.sel(fuel_fraction=0.7).values.ravel()
    assert tuple(int((status == s).sum()) for s in ("trimmed", "interior", "infeasible")) \
        == LAYERS[q][0]


def test_extension_past_the_top_fraction_below_100_kpa(layer_maps):
    """The 0.3–0.5 surrogate's first-order extension against the trims at f = 0.7 (1.7–3.1 %
    RMS below 100 kPa, 2.23 % at 100 kPa; LAYERS), and at the reach, f = 0.6, against the
    0.3–0.7 surrogate (0.43–0.97 % RMS, falling with q to 0.36 % at 100 kPa: across f the
    trims curve more at low q)."""
    q, eleven, layered = layer_maps
    (rms, mean, worst), (reach_rms, reach_worst) = LAYERS[q][1:3]
    extended = Pricing(Surrogate.from_map(eleven), 1.0, EMPTY)
    three = Surrogate.from_map(layered)
    status = layered.status.sel(dynamic_pressure=q * 1e3, fuel_fraction=0.7)
    flow = layered.fuel_mass_flow.sel(dynamic_pressure=q * 1e3, fuel_fraction=0.7)
    far, reach = [], []
    for mach in layered.mach.values:
        for a in layered.acceleration.values:
            if str(status.sel(mach=mach, acceleration=a).values) != "trimmed":
                continue
            trim = float(flow.sel(mach=mach, acceleration=a))
            far.append(float(extended.flow(mach, a, 0.7, q * 1e3)) / trim - 1.0)
            reach.append(float(extended.flow(mach, a, 0.6, q * 1e3))
                         / float(three.fuel_mass_flow(mach, a, 0.6, q * 1e3)) - 1.0)
    far, reach = np.array(far), np.array(reach)
    assert far.size == LAYERS[q][0][0]
    assert np.sqrt(np.mean(far**2)) < rms and abs(far.mean()) < mean
    assert np.abs(far).max() < worst
    assert np.sqrt(np.mean(reach**2)) < reach_rms and np.abs(reach).max() < reach_worst


def test_the_layers_make_the_fit_less_concave_in_the_lift(layer_maps):
    """26 nodes, half tanks, Ipopt: on the 0.3–0.7 map the own-turn optimum moves by −0.26 to
    +0.10 % below 100 kPa (the map-turn optimum −0.16 to +0.11 %), and the fit is concave in
    the lift at fewer of its 26 nodes at every q (5 of 26 at 50 kPa instead of 26, none at
    75 kPa instead of 14, 17 at 90 kPa instead of 26; LAYERS)."""
    q, eleven, layered = layer_maps
    change, concave_before, concave_after = LAYERS[q][3]
    runs = [optimize_ascent(Surrogate.from_map(ds), 4.5, 7.0, q * 1e3, 0.5, nodes=26,
                            own_turn=True, solver="ipopt", starts=4)
            for ds in (eleven, layered)]
    assert runs[1].fuel_used / runs[0].fuel_used - 1.0 == pytest.approx(change, abs=3e-4)
    counts = [_concave_nodes(run) for run in runs]
    assert counts[0] >= concave_before and counts[1] <= concave_after
