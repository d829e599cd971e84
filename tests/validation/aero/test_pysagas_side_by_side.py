"""The external panel method side by side with PySAGAS (``hypysagas``) on MAX-1A.

PySAGAS's OPM solver runs in the same process on the same triangles (see
``hyperascent.bench.aero`` for its models and conventions as read from its
source). Where both codes use the same model (attached oblique shock,
Prandtl-Meyer expansion, freestream, zero pressure) the panel pressures must
agree to the root-finding tolerances measured on all eight conditions of the
issue (Mach 8 and 12, alpha -1, 0, 2, 4 deg, q = 100 kPa):

* oblique shock: |dCp| <= 5.4e-9 against PySAGAS as shipped (its secant
  iteration stops at xtol = 1e-6 rad on the shock angle), and
  |dCp| <= 1.5e-16, |dCp|/|Cp| <= 5.8e-12 against PySAGAS's own functions with
  the tolerance tightened to 1e-13 rad: the residual is PySAGAS's tolerance;
* Prandtl-Meyer: |dCp| <= 2.1e-14 (its bisection stops at 2e-12 in M);
* deflection angles: |d theta| <= 6.4e-15 rad.

The tolerances below keep a margin of 4-30 over those maxima. Where the models
differ (the 16 forward-facing sidewall leading-edge panels above detachment:
our modified Newtonian against PySAGAS's static pressure behind a normal
shock), the difference must be exactly that of the two formulas.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pysagas")

from hyperascent.aero.panel import external_forces
from hyperascent.aero.pressure import newtonian_cp_max
from hyperascent.bench import aero
from hyperascent.vehicle.vehicle import Vehicle

GAMMA = 1.4
#: The two conditions with the largest measured per-panel differences.
CONDITIONS = [(8.0, 4.0), (12.0, 0.0)]


@pytest.fixture(scope="module")
def vehicle():
    return Vehicle.from_preset("max1a")


@pytest.fixture(scope="module")
def panels(vehicle):
    return aero.external_panels(vehicle.mesh())


@pytest.fixture(scope="module")
def cells(panels):
    return aero.pysagas_cells(panels)


@pytest.fixture(scope="module", params=CONDITIONS, ids=lambda c: f"M{c[0]:g}-alpha{c[1]:g}")
def solved(request, vehicle, panels, cells):
    mach, alpha_deg = request.param
    alpha = np.radians(alpha_deg)
    _, pressure, temperature = aero.flight_freestream(mach, 100e3)
    cg = vehicle.mass_properties(1.0).cg_b
    ours = external_forces(
        vehicle.mesh(), mach, pressure, temperature, alpha, cg_b=cg, viscous=False
    )
    theirs = aero.run_pysagas(cells, mach, pressure, temperature, alpha, cg)
    q = 0.5 * GAMMA * pressure * mach**2
    return {
        "mach": mach,
        "ours": ours,
        "theirs": theirs,
        "cp_ours": ours.pressure_coefficient,
        "cp_theirs": (theirs["pressure"] - pressure) / q,
    }


def test_cells_are_our_panels_with_our_outward_normals(panels, cells):
    rotate = aero.PYSAGAS_FROM_BODY
    normals = np.array([cell.n.vec for cell in cells]) @ rotate.T
    centroids = np.array([cell.c.vec for cell in cells]) @ rotate.T
    areas = np.array([cell.A for cell in cells])
    assert len(cells) == len(panels) == 4400
    # PySAGAS's cell normal is inward for outward-wound triangles.
    np.testing.assert_allclose(normals, -panels.normals_b, atol=1e-14)
    np.testing.assert_allclose(centroids, panels.centroids_b, atol=1e-12)
    np.testing.assert_allclose(areas, panels.areas, rtol=1e-12)


def test_stl_route_gives_the_same_cells(panels, cells, tmp_path):
    from pysagas.geometry.parsers import STL

    path = aero.write_pysagas_stl(panels, tmp_path / "external.stl")
    loaded = STL.load_from_file(str(path), verbosity=0)
    assert len(loaded) == len(cells)  # no triangle dropped as degenerate
    direct = np.array([cell.n.vec for cell in cells])
    from_file = np.array([cell.n.vec for cell in loaded])
    # float32 vertices: normals agree to single precision, same order and orientation.
    assert np.abs(from_file - direct).max() < 1e-4
    assert np.all(np.einsum("ij,ij->i", from_file, direct) > 0.999)


def test_deflection_angles_agree(solved):
    theta = solved["theirs"]["theta"]
    assert np.abs(theta - solved["ours"].deflection).max() < 1e-13


def test_every_panel_uses_the_same_model_or_is_detached(solved, panels):
    pairs = set(
        zip(solved["ours"].regime.tolist(), solved["theirs"]["method"].tolist(), strict=True)
    )
    assert pairs <= aero.SAME_MODEL | {(2, 2)}
    detached = solved["ours"].regime == 2
    assert np.array_equal(detached, solved["theirs"]["method"] == 2)
    assert {panels.group_names[g] for g in panels.group[detached]} == {"sidewall leading edge"}


def test_oblique_shock_panels_agree_to_pysagas_tolerance(solved):
    oblique = (solved["ours"].regime == 1) & (solved["theirs"]["method"] == 3)
    assert oblique.sum() > 400
    diff = np.abs(solved["cp_theirs"][oblique] - solved["cp_ours"][oblique])
    assert diff.max() < 2e-8  # measured <= 5.4e-9 (PySAGAS secant, xtol 1e-6 rad)


def test_oblique_shock_residual_is_pysagas_secant_tolerance(solved):
    oblique = (solved["ours"].regime == 1) & (solved["theirs"]["method"] == 3)
    cp_ours = solved["cp_ours"][oblique]
    tight = aero.pysagas_oblique_cp(
        solved["mach"], solved["theirs"]["theta"][oblique], GAMMA, tolerance=1e-13
    )
    # Measured: |dCp| <= 1.5e-16, relative <= 5.8e-12 (on Cp ~ 1e-5 panels).
    assert np.all(np.abs(tight - cp_ours) <= 1e-15 + 1e-11 * np.abs(cp_ours))


def test_expansion_freestream_and_vacuum_panels_agree(solved):
    ours, method = solved["ours"].regime, solved["theirs"]["method"]
    cp_ours, cp_theirs = solved["cp_ours"], solved["cp_theirs"]
    expansion = (ours == 3) & (method == 1)
    assert expansion.sum() > 400
    assert np.abs(cp_theirs[expansion] - cp_ours[expansion]).max() < 1e-13  # measured 2.1e-14
    freestream = (ours == 0) & (method == 0)
    assert np.array_equal(cp_theirs[freestream], cp_ours[freestream])
    vacuum = (ours == 4) & (method == -1)
    assert vacuum.sum() == 48  # base and sidewall trailing edges, beyond both cut-offs
    np.testing.assert_allclose(cp_theirs[vacuum], cp_ours[vacuum], rtol=1e-15)


def test_detached_panels_differ_by_exactly_the_two_formulas(solved):
    mach = solved["mach"]
    detached = solved["ours"].regime == 2
    delta = solved["ours"].deflection[detached]
    newtonian = newtonian_cp_max(mach, GAMMA) * np.sin(delta) ** 2
    normal_shock = 4.0 * (mach**2 - 1.0) / ((GAMMA + 1.0) * mach**2)
    np.testing.assert_allclose(solved["cp_ours"][detached], newtonian, rtol=1e-12)
    np.testing.assert_allclose(solved["cp_theirs"][detached], normal_shock, rtol=1e-12)


def test_forces_at_mach_8_alpha_4(vehicle, panels):
    """Force level: all of the difference is the detached leading-edge faces, in closed form."""
    mach, alpha = 8.0, np.radians(4.0)
    (row,) = aero.compare_external_aero(
        vehicle, machs=(mach,), alphas=(alpha,), check_tolerance=False
    )
    ours, theirs = row["hyperascent"], row["pysagas"]
    scale = np.linalg.norm(ours["force_b"])
    # Where the models coincide the forces agree to round-off (measured 5e-5 N of 1.5e5 N).
    assert np.linalg.norm(row["difference_same_model"]["force_b"]) < 1e-8 * scale
    np.testing.assert_allclose(
        row["difference"]["force_b"], row["difference_other_model"]["force_b"], atol=1e-8 * scale
    )
    # The detached faces face forward (n = +x_b, delta = 90 deg - alpha): the difference is
    # axial only, q A (Cp_max cos^2 alpha - 4 (M^2 - 1) / ((gamma + 1) M^2)) > 0.
    names = np.array(panels.group_names)[panels.group]
    leading_edge = names == "sidewall leading edge"
    area = panels.areas[leading_edge].sum()
    q = row["dynamic_pressure_Pa"]
    expected = (
        q
        * area
        * (
            newtonian_cp_max(mach, GAMMA) * np.cos(alpha) ** 2
            - 4.0 * (mach**2 - 1.0) / ((GAMMA + 1.0) * mach**2)
        )
    )
    other = row["difference_other_model"]
    assert other["force_b"][0] == pytest.approx(expected, rel=1e-12)
    np.testing.assert_allclose(other["force_b"][1:], 0.0, atol=1e-12 * scale)
    difference = row["difference"]["force_b"]
    assert difference[0] == pytest.approx(expected, abs=1e-8 * scale)
    assert abs(difference[2]) < 1e-8 * scale
    # Its pitching moment is the axial force times the faces' height below the cg.
    height = panels.centroids_b[leading_edge, 2] - row["cg_b"][2]
    arm = height @ panels.areas[leading_edge] / area
    assert other["moment_b"][1] == pytest.approx(arm * expected, rel=1e-12)
    assert row["difference"]["moment_b"][1] == pytest.approx(arm * expected, abs=1e-7 * scale)
    # Symmetric vehicle at beta = 0: no side force, roll or yaw in either code.
    for code in (ours, theirs):
        assert abs(code["force_b"][1]) < 1e-9 * scale
        assert np.abs(code["moment_b"][[0, 2]]).max() < 1e-8 * scale
    # In wind axes: PySAGAS's lower drag and slightly higher lift are that axial force.
    lift, drag = row["difference"]["lift"], row["difference"]["drag"]
    assert lift == pytest.approx(expected * np.sin(alpha), abs=1e-8 * scale)
    assert drag == pytest.approx(-expected * np.cos(alpha), abs=1e-8 * scale)
    assert row["other_model_panels"] == 16
    assert row["other_model_area_share"] < 2e-4
