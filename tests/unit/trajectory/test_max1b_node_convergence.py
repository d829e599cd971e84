"""Node convergence of MAX-1B's 100 kPa optimum with SLSQP and Ipopt (docs/models/trajectory.md).

The direct method on the eleven-q map (examples/data), Mach 4.5 -> 7 at 100 kPa, half
tanks, nodes evenly spaced in Mach number. Eq. (15) is the trapezoid rule, so the fuel
converges as h^2: each doubling of the intervals divides the change by 4. SLSQP's
subproblems are dense (O(n^3)); Ipopt's full-space form is sparse and reaches 1001 nodes
in about a second a start.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from hyperascent.maps import load_map
from hyperascent.trajectory.optimize import optimize_ascent
from hyperascent.trajectory.surrogate import Surrogate

pytest.importorskip("casadi")

MAP = Path(__file__).resolve().parents[3] / "examples" / "data" / "max1b_q50-100_mach4.5-7.nc"
#: Fuel [kg] of the optimum at 26, 51, 101, 201, 401 and 1001 nodes (docs/models/trajectory.md).
QUOTED = {26: 1883.458, 51: 1882.943, 101: 1882.815, 201: 1882.783, 401: 1882.775,
          1001: 1882.773}


@pytest.fixture(scope="module")
def surrogate():
    return Surrogate.from_map(load_map(MAP))


def optimum(surrogate, nodes, solver, starts=2):
    return optimize_ascent(surrogate, 4.5, 7.0, 100e3, 0.5, "direct", nodes=nodes,
                           spacing="mach", solver=solver, starts=starts)


@pytest.mark.parametrize("nodes", [26, 101])
def test_ipopt_and_slsqp_find_one_optimum(surrogate, nodes):
    slsqp, ipopt = (optimum(surrogate, nodes, solver) for solver in ("slsqp", "ipopt"))
    assert slsqp.converged and ipopt.converged
    assert ipopt.fuel_used == pytest.approx(slsqp.fuel_used, rel=1e-8)
    assert abs(ipopt.acceleration - slsqp.acceleration).max() < 1e-3  # [m/s^2]
    assert ipopt.fuel_used == pytest.approx(QUOTED[nodes], abs=5e-4)


def test_fuel_converges_as_h_squared_to_1001_nodes(surrogate):
    fuel = {n: optimum(surrogate, n, "ipopt", starts=1).fuel_used for n in (101, 201, 401, 1001)}
    for n, value in fuel.items():
        assert value == pytest.approx(QUOTED[n], abs=5e-4)
    # trapezoid: F(h) = F0 + c h^2 with h = 1 / (n - 1)
    c = (fuel[201] - fuel[401]) / (1 / 200**2 - 1 / 400**2)
    ratio = (fuel[101] - fuel[201]) / (fuel[201] - fuel[401])
    assert ratio == pytest.approx(4.0, rel=0.05)
    predicted = c * (1 / 400**2 - 1 / 1000**2)
    assert fuel[401] - fuel[1001] == pytest.approx(predicted, rel=0.1)
