"""Isolator + combustor engine (station 2 to 5): scram mode, Eq. (1) closure, balances, inputs."""

import math
from importlib.resources import files

import cantera as ct
import numpy as np
import pytest

import hyperascent as ha
from hyperascent.chemistry.store import default_table
from hyperascent.constants import DEFAULT_MECHANISM
from hyperascent.errors import InputError
from hyperascent.gas.thermo import ThermallyPerfectGas
from hyperascent.propulsion._engine_closure import (
    mixing_weights,
    mixing_weights_along,
    stoichiometric_fuel_air_ratio,
)
from hyperascent.propulsion.engine import EngineResult, isolator_air_mass_flow, solve_engine
from hyperascent.propulsion.mixing import JetInCrossflow
from hyperascent.propulsion.waves.states import FlowState


@pytest.fixture(scope="module")
def table():
    return default_table()


@pytest.fixture(scope="module")
def flowpath():
    return ha.Vehicle.from_preset("max1a").flowpath


def air_mass_flow(flowpath, mach, temperature, pressure):
    return isolator_air_mass_flow(flowpath, FlowState(mach, temperature, pressure, 0.0))


def solve(flowpath, table, mach, temperature, pressure, er, **kwargs):
    kwargs.setdefault("reference_pressure", 0.0)
    return solve_engine(flowpath, FlowState(mach, temperature, pressure, 0.0),
                        air_mass_flow(flowpath, mach, temperature, pressure), er,
                        table=table, **kwargs)


@pytest.fixture(scope="module")
def scram(flowpath, table):
    return solve(flowpath, table, 4.0, 1000.0, 50e3, 1.0)


@pytest.fixture(scope="module")
def unfuelled(flowpath, table):
    return solve(flowpath, table, 4.0, 1000.0, 50e3, 0.0)


def stream_thrust(result, k):
    s = result.states[k]
    prof = result.profiles
    i = int(np.argmin(abs(prof.x_b - s.x_b)))
    return s.pressure * prof.area[i] + prof.mass_flow[i] * s.velocity, prof.mass_flow[i]


def test_stoichiometric_ratio_of_the_project_air():
    assert stoichiometric_fuel_air_ratio() == pytest.approx(0.028334 / (1 - 0.028334), rel=1e-4)


def test_scram_mode_at_a_mach_9_like_state(scram):
    assert isinstance(scram, EngineResult)
    assert scram.mode == "scram" and scram.feasible and scram.converged
    assert "scram" in scram.reason
    assert scram.mach_5 > 1.0 and scram.mach_4 > 1.0 and scram.mach_3 > 1.0
    assert 0.5 < scram.combustion_efficiency < 1.0  # the paper: about 0.9 at Mach 9, ER 1
    assert 0.0 < scram.oxygen_fraction_5 < 0.232
    assert isinstance(scram.station_5, FlowState)
    assert scram.station_5.mach == pytest.approx(scram.mach_5)
    assert isinstance(scram.gas_5, ThermallyPerfectGas)
    assert scram.isolator_pressure_ratio == 1.0
    assert set(scram.states) == {2, 3, 4, 5}
    assert scram.n_rhs > 0 and scram.n_table_lookups > 0 and scram.wall_time > 0.0


def test_fuel_flow_is_er_times_stoichiometric(scram):
    f_st = stoichiometric_fuel_air_ratio()
    assert scram.fuel_mass_flow == pytest.approx(f_st * scram.air_mass_flow, rel=1e-12)


def test_mass_momentum_energy_balances(scram):
    prof = scram.profiles
    fuel = prof.mass_flow[-1] - prof.mass_flow[0]
    f_st = stoichiometric_fuel_air_ratio()
    assert fuel == pytest.approx(f_st * prof.mass_flow[0], rel=5e-3)
    # energy: mdot5 h05 = mdot2 h02 + mdot_f h0_f (adiabatic walls)
    gas = ct.Solution(DEFAULT_MECHANISM)
    gas.TPX = 298.0, 1e5, "H2:1"
    energy_in = prof.mass_flow[0] * prof.total_enthalpy[0] + fuel * gas.enthalpy_mass
    energy_out = prof.mass_flow[-1] * prof.total_enthalpy[-1]
    assert energy_out == pytest.approx(energy_in, abs=5e-3 * abs(prof.mass_flow[0]
                                                                 * prof.total_enthalpy[0]))
    # momentum, downstream: I5 - I2 = the x force of the walls on the gas, seen from the walls
    # as +x (thrust) with p_ref = 0; the normal fuel jets bring no axial momentum
    I2, _ = stream_thrust(scram, 2)
    I5, _ = stream_thrust(scram, 5)
    assert I5 - I2 == pytest.approx(scram.force_b[0], abs=1e-3 * I2)


def test_efficiency_rises_along_the_duct(scram, flowpath):
    prof = scram.profiles
    upstream = prof.x_b > flowpath.injector_x
    assert np.all(prof.efficiency[upstream] == 0.0)
    assert np.all(np.diff(prof.efficiency[~upstream]) >= -2e-3)
    assert prof.efficiency[-1] > 0.5


def test_no_fuel_no_heat_release(unfuelled):
    assert unfuelled.mode == "scram"
    assert unfuelled.fuel_mass_flow == 0.0
    assert unfuelled.combustion_efficiency == 0.0
    assert np.all(unfuelled.profiles.water_fraction == 0.0)
    h0 = unfuelled.profiles.total_enthalpy
    assert np.allclose(h0, h0[0], rtol=1e-6)
    # friction only: the flow slows and the stagnation pressure falls
    assert unfuelled.mach_5 > 1.0


def test_surfaces_by_segment_name(scram):
    names = set(scram.surfaces)
    assert {"isolator", "combustor constant area", "combustor divergent", "cowl duct",
            "isolator and combustor sidewalls"} <= names
    total = sum(s.force_b for s in scram.surfaces.values())
    assert np.allclose(total, scram.force_b)
    # the divergent walls carry thrust (+x) and friction drags (-x) the isolator walls
    assert scram.surfaces["combustor divergent"].pressure_force_b[0] > 0.0
    assert scram.surfaces["isolator"].friction_force_b[0] < 0.0


def test_reference_pressure_shifts_the_pressure_force(flowpath, table, unfuelled):
    shifted = solve(flowpath, table, 4.0, 1000.0, 50e3, 0.0, reference_pressure=2e4,
                    friction=True)
    div = flowpath.duct_height(flowpath.stations[5]) - flowpath.duct_height(flowpath.stations[4])
    expected = -2e4 * div * flowpath.width  # p_ref over the projected area of the divergence
    assert shifted.force_b[0] - unfuelled.force_b[0] == pytest.approx(expected, rel=1e-3)


def test_thermal_choking_means_no_scram_solution(flowpath, table):
    res = solve(flowpath, table, 3.0, 900.0, 70e3, 1.0, mode="scram")
    assert res.mode == "none" and not res.feasible
    assert "choked" in res.reason
    assert res.station_5 is None and math.isnan(res.mach_5)


def test_mixing_weights_conserve_the_mean(flowpath, table):
    injector = ha.Vehicle.from_preset("max1a").config.engine.injectors
    jic = JetInCrossflow.from_flowpath(flowpath, injector, crossflow_density=0.3,
                                       crossflow_velocity=1600.0, fuel_mass_flow=4.0)
    nodes = np.asarray(table.mixture_fraction)
    for x in (0.05, 0.5, 2.0):
        stats = jic.cross_section_statistics(x)
        for closure in ("field", "beta", "mean"):
            w = mixing_weights(jic, nodes, x, closure)
            assert w.sum() == pytest.approx(1.0)
            assert np.all(w >= 0.0)
            assert float(w @ nodes) == pytest.approx(stats.mean, rel=2e-2)


def _weighted_variance(w, nodes):
    mean = float(w @ nodes)
    return float(w @ (nodes - mean) ** 2), mean


@pytest.mark.parametrize("closure", ["field", "beta"])
def test_the_mixing_weights_never_unmix(table, closure):
    """The Michigan duct with the mass reading of the decay law: the modelled field's
    variance rises by 12 % from 60 to 90 mm where the plume reaches the far wall; the weights
    built along x keep it non-increasing and keep the mean (the fuel)."""
    jic = JetInCrossflow(diameter=2.49e-3, n_jets=1, width=38.1e-3, height=25.4e-3,
                         jet_density=0.504, jet_velocity=1198.0, crossflow_density=0.62,
                         crossflow_velocity=487.0, centreline_basis="mass")
    nodes = np.asarray(table.mixture_fraction)
    x = np.concatenate([[0.0], np.geomspace(1e-3, 0.04, 12), np.linspace(0.05, 0.4, 36)])
    raw = np.array([mixing_weights(jic, nodes, xi, closure) for xi in x])
    along = mixing_weights_along(jic, nodes, x, closure)
    raw_var = np.array([_weighted_variance(w, nodes)[0] for w in raw])
    var, mean = np.array([_weighted_variance(w, nodes) for w in along]).T
    # the defect is there to fix: +10 % from 50 to 90 mm
    assert np.max(raw_var / np.minimum.accumulate(raw_var)) > 1.05
    # the cap is on the field's variance; the weights' variance adds the node spacing's
    # (hat functions on the table's 20 nodes), which moves it by up to 0.2 %
    assert np.all(np.diff(var) <= 5e-3 * var[:-1])
    np.testing.assert_allclose(mean, [float(w @ nodes) for w in raw], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(along.sum(axis=1), 1.0, rtol=1e-12)
    assert np.all(along >= 0.0)
    # where the field does not unmix the weights are the field's own
    keep = np.concatenate([[True], 0.99 * np.minimum.accumulate(raw_var)[:-1] > raw_var[1:]])
    np.testing.assert_allclose(along[keep], raw[keep], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"equivalence_ratio": -0.1}, "equivalence_ratio"),
        ({"equivalence_ratio": 9.0}, "equivalence_ratio"),
        ({"mode": "rocket"}, "mode"),
        ({"air_mass_flow": 1.0}, "air_mass_flow"),
        ({"closure": "pdf"}, "closure"),
        ({"wall_temperature": 10.0}, "wall_temperature"),
        ({"reference_pressure": -1.0}, "reference_pressure"),
    ],
)
def test_bad_input_is_named(flowpath, table, kwargs, name):
    args = {"equivalence_ratio": 1.0, "air_mass_flow": air_mass_flow(flowpath, 3.5, 1100, 6e4),
            "reference_pressure": 0.0}
    args.update(kwargs)
    with pytest.raises(InputError, match=name):
        solve_engine(flowpath, FlowState(3.5, 1100.0, 6e4, 0.0), args.pop("air_mass_flow"),
                     args.pop("equivalence_ratio"), table=table, **args)


def test_subsonic_station_2_is_rejected(flowpath, table):
    with pytest.raises(InputError, match=r"station_2\.mach"):
        solve_engine(flowpath, FlowState(0.8, 1100.0, 6e4, 0.0), 100.0, 1.0, table=table,
                     reference_pressure=0.0)


def test_autoignition_burns_later_than_the_anchored_flame(flowpath, table, scram):
    """ignition="autoignition": no water before the Livengood-Wu point; by station 5 the
    burn is mixing-limited, so the efficiency hardly depends on where the flame lit."""
    lifted = solve(flowpath, table, 4.0, 1000.0, 50e3, 1.0, ignition="autoignition")
    assert lifted.mode == "scram"
    assert lifted.combustion_efficiency == pytest.approx(scram.combustion_efficiency, abs=1e-3)
    x_inj = flowpath.injector_x
    for result in (scram, lifted):
        prof = result.profiles
        first_water = prof.x_b[np.nonzero(prof.water_fraction > 1e-6)[0][0]]
        assert first_water <= x_inj  # downstream of the injectors (x_b decreases downstream)
    first = {id(r): r.profiles.x_b[np.nonzero(r.profiles.water_fraction > 1e-6)[0][0]]
             for r in (scram, lifted)}
    assert first[id(lifted)] < first[id(scram)] - 0.05  # lit 0.19 m against 0.04 m downstream


def test_cold_air_does_not_autoignite(flowpath, table):
    """docs/engine.md: at M2 = 2.5, T2 = 800 K the table does not autoignite: nothing burns."""
    result = solve(flowpath, table, 2.5, 800.0, 50e3, 0.5, ignition="autoignition",
                   mode="scram")
    assert result.combustion_efficiency == pytest.approx(0.0, abs=1e-9)


def _max1a_with_injectors_at(distance):
    text = (files("hyperascent.vehicle") / "presets" / "max1a.toml").read_text()
    text = text.replace("distance_from_combustor_entrance = 0.14",
                        f"distance_from_combustor_entrance = {distance}")
    return ha.Vehicle.from_toml(text).flowpath


def test_injectors_in_the_diverging_combustor_burn_what_chokes_the_constant_area(table):
    """A row 0.6 m into the 4-deg section (1.8 m past station 3) heats an expanded flow.

    At M2 = 3, T2 = 900 K, ER 0.6 the paper's layout (0.14 m past station 3)
    chokes thermally in scram mode. Supersonic flow speeds up in the diverging
    section before it meets the fuel, and the Rayleigh line of a faster flow
    holds more heat before M = 1: the same fuel burns supersonically
    (eta_c 0.965 measured), with the balances of station 2 to 5 kept.
    """
    published = _max1a_with_injectors_at(0.14)
    downstream = _max1a_with_injectors_at(1.8)
    assert published.stations[4] > downstream.injector_x > published.stations[5]
    choked = solve(published, table, 3.0, 900.0, 70e3, 0.6, mode="scram")
    assert not choked.feasible and "thermally choked" in choked.reason
    res = solve(downstream, table, 3.0, 900.0, 70e3, 0.6, mode="scram")
    assert res.mode == "scram" and res.feasible and res.mach_5 > 1.0
    assert 0.9 < res.combustion_efficiency <= 1.0
    prof = res.profiles
    # no heat release upstream of the row: the total enthalpy is that of the air
    upstream = prof.x_b > downstream.injector_x + 1e-9
    assert np.allclose(prof.total_enthalpy[upstream], prof.total_enthalpy[0], rtol=1e-6)
    fuel = prof.mass_flow[-1] - prof.mass_flow[0]
    assert fuel == pytest.approx(0.6 * stoichiometric_fuel_air_ratio() * prof.mass_flow[0],
                                 rel=5e-3)
    I2, _ = stream_thrust(res, 2)
    I5, _ = stream_thrust(res, 5)
    assert I5 - I2 == pytest.approx(res.force_b[0], abs=1e-3 * I2)
