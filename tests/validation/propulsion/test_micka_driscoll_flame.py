"""Heat release of the Michigan combustor, Micka & Driscoll (2012), case 2, by the engine physics.

The case (PHYSICS.md; sources in ``data/CITATION_mixing.md``): crossflow
1413 K, 487 m/s, 0.62 kg/m^3 (p = rho R T = 251.5 kPa, M = 0.667: a subsonic,
ram-mode crossflow); one sonic H2 jet, 247 K, 1198 m/s, 0.504 kg/m^3,
d = 2.49 mm (phi = 0.345, J = 4.92); duct 25.4 x 38.1 mm. Published: about
90 % of the heat released by 300 mm, flame lift-off about 40 mm.

:func:`hyperascent.propulsion.jet_combustor.solve_jet_combustor` runs the
engine's combustor model on it: the jet-in-crossflow mixture-fraction field,
Eq. (1) with the Cantera-built progress-variable table, a constant-pressure
duct and autoignition by the Livengood-Wu induction integral. Nothing is fitted
to the case. What the model gives (``pytest -s`` prints it; docs/validation.md):

=============================  =========  =========  =========  ==============
reading of the decay law       lift-off   eta_q 0.5  eta_q 0.9  eta_q(300 mm)
=============================  =========  =========  =========  ==============
mole fraction (the engine's)   5.6 mm     9.0 mm     19.8 mm    0.973
mass fraction (alternative)    5.6 mm     28.5 mm    > 400 mm   0.809
experiment                     ~40 mm                ~300 mm    ~0.9
=============================  =========  =========  =========  ==============

So the model burns the fuel as fast as its mixing allows once the induction
delay of the most reactive mixture has passed; the lift-off it predicts is the
homogeneous ignition delay (13.8 us at Z = 0.006 from Cantera's reactor, times
487 m/s), seven times shorter than the measured one, which the authors tie to
the large strain rates of a 480 m/s crossflow (no strain enters the table).
The tests assert what the model must do (conservation, the ignition point of an
independent Cantera reactor, a monotone burn) and bound the comparison loosely.
"""

from __future__ import annotations

import math

import cantera as ct
import numpy as np
import pytest

from hyperascent.constants import AIR_MOLE_FRACTIONS, DEFAULT_MECHANISM
from hyperascent.errors import InputError
from hyperascent.gas.mechanism import solution
from hyperascent.propulsion.jet_combustor import solve_jet_combustor

CASE_2 = {
    "crossflow_temperature": 1413.0,
    "crossflow_density": 0.62,
    "crossflow_velocity": 487.0,
    "height": 25.4e-3,
    "width": 38.1e-3,
    "length": 0.4,
    "diameter": 2.49e-3,
    "jet_density": 0.504,
    "jet_velocity": 1198.0,
}
#: Published facts of the case (PHYSICS.md): heat released by 300 mm, lift-off.
MEASURED_HEAT_RELEASE_300MM = 0.9
MEASURED_LIFT_OFF = 0.040


@pytest.fixture(scope="module")
def mole():
    return solve_jet_combustor(**CASE_2)


@pytest.fixture(scope="module")
def mass():
    return solve_jet_combustor(**CASE_2, centreline_basis="mass")


@pytest.fixture(scope="module")
def anchored():
    return solve_jet_combustor(**CASE_2, ignition="anchored")


def test_case_inputs(mole):
    gas = solution(DEFAULT_MECHANISM)
    gas.TDX = 1413.0, 0.62, AIR_MOLE_FRACTIONS
    assert mole.pressure[0] == pytest.approx(gas.P, rel=1e-12)
    assert mole.pressure[0] == pytest.approx(251.5e3, rel=1e-3)
    assert mole.mach[0] == pytest.approx(0.667, abs=1e-3)  # subsonic crossflow
    assert mole.momentum_flux_ratio == pytest.approx(0.504 * 1198.0**2 / (0.62 * 487.0**2))
    fuel = 0.504 * 1198.0 * math.pi / 4 * 2.49e-3**2
    assert mole.fuel_mass_flow == pytest.approx(fuel, rel=1e-12)
    assert mole.air_mass_flow == pytest.approx(0.62 * 487.0 * 25.4e-3 * 38.1e-3, rel=1e-12)
    assert mole.equivalence_ratio == pytest.approx(0.345, abs=1e-3)


@pytest.mark.parametrize("name", ["mole", "mass", "anchored"])
def test_conservation_and_constant_pressure(name, request):
    result = request.getfixturevalue(name)
    assert result.completed, result.reason
    total = result.air_mass_flow + result.fuel_mass_flow
    assert result.mass_flow[-1] == pytest.approx(total, rel=1e-6)
    gas = solution(DEFAULT_MECHANISM)
    gas.TPX = 298.0, 101325.0, "H2:1"
    h_fuel = gas.enthalpy_mass  # total enthalpy of the fuel (T0 = 298 K)
    h0_air = result.total_enthalpy[0]
    expected = (result.air_mass_flow * h0_air + result.fuel_mass_flow * h_fuel) / total
    assert result.total_enthalpy[-1] == pytest.approx(expected, abs=1e-6 * abs(h0_air) + 1.0)
    assert np.ptp(result.pressure) == pytest.approx(0.0, abs=1e-9 * result.pressure[0])


def _cantera_ignition_delay(mixture_fraction, temperature, pressure):
    """Time of the largest dT/dt of Cantera's constant-pressure reactor [s]."""
    gas = solution(DEFAULT_MECHANISM)
    gas.TPX = temperature, pressure, AIR_MOLE_FRACTIONS
    h_air, y_air = gas.enthalpy_mass, gas.Y.copy()
    gas.TPX = 300.0, pressure, "H2:1"  # the table's fuel temperature
    h_fuel, y_fuel = gas.enthalpy_mass, gas.Y.copy()
    z = mixture_fraction
    gas.HPY = z * h_fuel + (1 - z) * h_air, pressure, z * y_fuel + (1 - z) * y_air
    reactor = ct.IdealGasConstPressureReactor(gas, clone=False)
    net = ct.ReactorNet([reactor])
    net.rtol, net.atol = 1e-10, 1e-20
    t, T = [0.0], [reactor.T]
    while net.time < 1e-3 and reactor.T < T[0] + 400.0:
        net.step()
        t.append(net.time)
        T.append(reactor.T)
    t, T = np.array(t), np.array(T)
    return float(t[1:][np.argmax(np.diff(T) / np.diff(t))])


def test_lift_off_is_the_induction_length_of_the_most_reactive_mixture(mole):
    """The model's lift-off equals u tau_ign,min from an independent Cantera reactor.

    tau_ign,min is the shortest homogeneous ignition delay over the mixture
    fractions present (Mastorakos 2009's most reactive mixture fraction), here
    13.8 us at Z ~ 0.006. The model interpolates its table's ignition rate
    linearly between air temperatures 1300 and 1600 K and pressures 200 and
    500 kPa (an Arrhenius rate is convex, so the interpolation shortens the
    delay): 25 % allowed.
    """
    z = np.array([0.002, 0.004, 0.005, 0.006, 0.007, 0.008, 0.01, 0.015, 0.02])
    taus = [_cantera_ignition_delay(zi, 1413.0, mole.pressure[0]) for zi in z]
    tau_min = min(taus)
    velocity = float(np.mean(mole.velocity[mole.distance <= mole.ignition_distance]))
    expected = velocity * tau_min
    print(f"\ntau_ign,min = {tau_min * 1e6:.2f} us at Z = {z[int(np.argmin(taus))]}; "
          f"u tau = {expected * 1e3:.2f} mm; model lift-off {mole.ignition_distance * 1e3:.2f} mm")
    assert mole.ignition_distance == pytest.approx(expected, rel=0.25)
    assert mole.ignition_distance > CASE_2["diameter"]  # lifted, not anchored


def test_no_heat_release_before_ignition_and_a_monotone_burn(mole, mass, anchored):
    for result in (mole, mass, anchored):
        before = result.distance < result.ignition_distance
        assert np.all(np.abs(result.heat_release_fraction[before]) < 1e-9)
        assert np.all(result.heat_release_fraction <= 1.0)
        # the section variance of Z never rises (no unmixing), so the burn never goes back;
        # before that constraint the mass reading's eta_m fell from 0.684 to 0.659 between
        # 50 and 90 mm, where its plume reaches the far wall
        assert np.all(np.diff(result.combustion_efficiency) > -1e-4)
    assert anchored.ignition_distance == pytest.approx(CASE_2["diameter"], rel=1e-12)
    # the lifted flame trails the anchored one
    assert mole.distance_to_heat_release(0.5) > anchored.distance_to_heat_release(0.5)


def test_against_the_published_facts(mole, mass):
    """Loose bounds: the model is not tuned to the case (the module docstring's table)."""
    rows = []
    for label, result in (("mole", mole), ("mass", mass)):
        rows.append(f"{label}: lift-off {result.ignition_distance * 1e3:.1f} mm, eta_q 0.5 at "
                    f"{result.distance_to_heat_release(0.5) * 1e3:.1f} mm, 0.9 at "
                    f"{result.distance_to_heat_release(0.9) * 1e3:.1f} mm, eta_q(300 mm) "
                    f"{result.heat_release_at(0.3):.3f}")
    print("\n" + "\n".join(rows))
    for result in (mole, mass):
        # most of the heat is out by 300 mm, as measured (~90 %)
        assert 0.75 < result.heat_release_at(0.3) <= 1.0
        # the model's lift-off is the homogeneous induction length, shorter than measured
        assert result.ignition_distance < MEASURED_LIFT_OFF
    # the slow-mixing reading releases less by 300 mm than the fast one
    assert mass.heat_release_at(0.3) < mole.heat_release_at(0.3) - 0.1


def test_a_straight_duct_chokes():
    """Subsonic heat addition at constant area drives M to 1 (Rayleigh): the solve stops there."""
    result = solve_jet_combustor(**CASE_2, geometry="constant_area")
    assert result.choked and not result.completed
    assert "thermally choked" in result.reason
    assert result.distance[-1] < CASE_2["length"]
    assert result.mach[-1] > result.mach[0]


@pytest.mark.parametrize(("field", "value"), [
    ("crossflow_velocity", -1.0), ("length", 1e-3), ("geometry", "conical"),
    ("ignition", "spark"), ("closure", "delta"),
])
def test_bad_input_names_the_field(field, value):
    with pytest.raises(InputError, match=field):
        solve_jet_combustor(**{**CASE_2, field: value})
