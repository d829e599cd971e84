"""The vehicle surface mesh: closed, outward, symmetric, with the published dimensions."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from hyperascent import InputError, Vehicle
from hyperascent.vehicle.geometry import SurfaceMesh, build_mesh

TAIL_COMPONENTS = ("tail left", "tail right", "rudder left", "rudder right")


@pytest.fixture(scope="module", params=["max1a", "max1b"])
def vehicle(request):
    return Vehicle.from_preset(request.param)


@pytest.fixture(scope="module")
def mesh(vehicle) -> SurfaceMesh:
    return vehicle.mesh()


def _component_trimesh(mesh: SurfaceMesh, name: str) -> trimesh.Trimesh:
    part = trimesh.Trimesh(mesh.vertices, mesh.faces[mesh.component_mask(name)], process=False)
    part.remove_unreferenced_vertices()
    return part


def _used_vertices(mesh: SurfaceMesh, face_mask: np.ndarray) -> np.ndarray:
    return mesh.vertices[np.unique(mesh.faces[face_mask])]


# ---------------------------------------------------------------- closed and outward


def test_whole_mesh_is_watertight_and_consistently_wound(mesh):
    whole = mesh.to_trimesh()
    assert whole.is_watertight
    assert whole.is_winding_consistent
    assert len(whole.faces) == len(mesh.faces)


@pytest.mark.parametrize(
    "component",
    ["fuselage", "engine module", "wing left", "wing right", "elevon left", "elevon right",
     "tail left", "tail right", "rudder left", "rudder right"],
)
def test_every_component_is_a_closed_outward_volume(mesh, component):
    part = _component_trimesh(mesh, component)
    assert part.is_watertight
    assert part.is_winding_consistent
    assert part.is_volume
    assert part.volume > 0.0
    assert mesh.component_volume(component) == pytest.approx(part.volume, rel=1e-12)


def test_no_degenerate_faces(mesh):
    assert mesh.areas.min() > 1e-12
    assert np.all(np.isfinite(mesh.normals_b))
    assert np.allclose(np.linalg.norm(mesh.normals_b, axis=1), 1.0)


def test_arrays_are_consistent(mesh):
    m = len(mesh.faces)
    for array in (mesh.group, mesh.propulsive, mesh.wetted, mesh.component, mesh.areas):
        assert array.shape == (m,)
    assert mesh.normals_b.shape == mesh.centroids_b.shape == (m, 3)
    assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.vertices)
    assert mesh.group.max() < len(mesh.group_names)
    # Each surface group lies on one component.
    for index, name in enumerate(mesh.group_names):
        assert len(np.unique(mesh.component[mesh.group == index])) == 1, name


def test_area_and_volume_are_reported_and_positive(vehicle, mesh):
    volumes = {name: mesh.component_volume(name) for name in mesh.component_names}
    print(
        f"\n{vehicle.name}: {len(mesh.faces)} faces, wetted area {mesh.area:.2f} m^2 "
        f"(propulsive {mesh.areas[mesh.propulsive].sum():.2f} m^2), volume {mesh.volume:.3f} m^3"
    )
    for name, volume in volumes.items():
        print(f"  {name:14s} {volume:9.4f} m^3")
    assert mesh.area > 0.0 and mesh.volume > 0.0
    assert mesh.volume == pytest.approx(sum(volumes.values()), rel=1e-12)
    assert mesh.area < mesh.areas.sum()
    assert mesh.volume == pytest.approx(mesh.to_trimesh().volume, rel=1e-12)


# ---------------------------------------------------------------- symmetry


def test_every_vertex_has_a_mirror_vertex(mesh):
    distance, _ = cKDTree(mesh.vertices).query(mesh.vertices * [1.0, -1.0, 1.0])
    assert distance.max() < 1e-9


def _mirror_name(name: str) -> str:
    return name.replace(" left", " @").replace(" right", " left").replace(" @", " right")


def test_faces_pair_up_with_their_mirror_images(mesh):
    mirror_group = np.array([mesh.group_names.index(_mirror_name(n)) for n in mesh.group_names])
    for name in mesh.component_names:
        faces = np.flatnonzero(mesh.component_mask(name))
        mirrored = np.flatnonzero(mesh.component_mask(_mirror_name(name)))
        tree = cKDTree(mesh.centroids_b[mirrored])
        distance, partner = tree.query(mesh.centroids_b[faces] * [1.0, -1.0, 1.0])
        partner = mirrored[partner]
        assert distance.max() < 1e-9, name
        assert len(np.unique(partner)) == len(faces)  # one to one
        assert np.allclose(mesh.areas[partner], mesh.areas[faces], rtol=1e-9)
        assert np.allclose(mesh.normals_b[partner], mesh.normals_b[faces] * [1.0, -1.0, 1.0])
        assert np.array_equal(mesh.group[partner], mirror_group[mesh.group[faces]])
        assert np.array_equal(mesh.wetted[partner], mesh.wetted[faces])
    for side in ("elevon", "rudder", "wing", "tail"):
        left = mesh.areas[mesh.group_mask(f"{side} left")].sum()
        right = mesh.areas[mesh.group_mask(f"{side} right")].sum()
        assert left == pytest.approx(right, rel=1e-12)
        assert mesh.component_volume(f"{side} left") == pytest.approx(
            mesh.component_volume(f"{side} right"), rel=1e-12
        )


# ---------------------------------------------------------------- published dimensions


def test_bounding_box_matches_the_published_dimensions(mesh):
    low, high = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    assert high[0] == pytest.approx(0.0, abs=1e-12)
    assert high[0] - low[0] == pytest.approx(28.5, abs=1e-9)
    assert high[1] - low[1] == pytest.approx(6.00, abs=1e-9)
    tails = np.isin(mesh.component, [mesh.component_names.index(name) for name in TAIL_COMPONENTS])
    z = _used_vertices(mesh, ~tails)[:, 2]
    assert z.max() - z.min() == pytest.approx(2.79, abs=5e-3)  # published to 3 figures


def test_nose_leading_edge_is_straight_and_2_14_m_wide(mesh):
    nose = mesh.vertices[np.abs(mesh.vertices[:, 0]) < 1e-12]
    assert np.all(np.abs(nose[:, 2]) < 1e-12)
    assert nose[:, 1].min() == pytest.approx(-1.07, abs=1e-12)
    assert nose[:, 1].max() == pytest.approx(1.07, abs=1e-12)


def test_engine_is_2_14_m_wide(mesh):
    inner = _used_vertices(mesh, mesh.group_mask("cowl inner"))
    assert inner[:, 1].min() == pytest.approx(-1.07, abs=1e-12)
    assert inner[:, 1].max() == pytest.approx(1.07, abs=1e-12)
    sidewalls = _used_vertices(mesh, mesh.group_mask("sidewall inner"))
    assert np.allclose(np.abs(sidewalls[:, 1]), 1.07, atol=1e-12)


def _angle_to_body_z_deg(mesh, group):
    normals = mesh.normals_b[mesh.group_mask(group)]
    assert np.all(normals[:, 2] > 0.0)  # lower surfaces face down (+z)
    return np.degrees(np.arccos(normals[:, 2]))


def test_ramp_and_combustor_wall_angles_follow_the_file(vehicle, mesh):
    inlet = vehicle.config.engine.inlet
    for index, angle in enumerate(inlet.ramp_angles_deg):
        assert np.allclose(_angle_to_body_z_deg(mesh, f"ramp {index + 1}"), angle, atol=1e-9)
    divergence = _angle_to_body_z_deg(mesh, "combustor divergent")
    assert np.allclose(divergence, vehicle.config.engine.combustor.divergence_angle_deg,
                       atol=1e-9)
    if vehicle.name == "MAX-1A":
        assert np.allclose(divergence, 4.0, atol=1e-9)  # published
    assert np.allclose(_angle_to_body_z_deg(mesh, "isolator"), 0.0, atol=1e-6)


def test_max1a_external_ramps_are_4_7_and_11_9_deg():
    mesh = Vehicle.from_preset("max1a").mesh()
    assert np.allclose(_angle_to_body_z_deg(mesh, "ramp 1"), 4.7, atol=1e-9)
    assert np.allclose(_angle_to_body_z_deg(mesh, "ramp 2"), 11.9, atol=1e-9)


def test_lower_flat_strip_is_the_body_side_flowpath_wall(vehicle, mesh):
    flowpath = vehicle.flowpath
    for name in flowpath.body_side_names:
        points = _used_vertices(mesh, mesh.group_mask(name))
        assert np.all(np.abs(points[:, 1]) <= 0.5 * vehicle.config.engine.width + 1e-12)
        assert np.allclose(points[:, 2], flowpath.body_side_z(points[:, 0]), atol=1e-12)
    inner = _used_vertices(mesh, mesh.group_mask("cowl inner"))
    assert np.allclose(inner[:, 2], flowpath.cowl_inner_z(inner[:, 0]), atol=1e-12)
    outer = _used_vertices(mesh, mesh.group_mask("cowl outer"))
    assert np.allclose(outer[:, 2], flowpath.cowl_outer_z(outer[:, 0]), atol=1e-12)
    assert outer[:, 0].max() == pytest.approx(flowpath.stations[1], abs=1e-12)
    assert outer[:, 0].min() == pytest.approx(flowpath.stations[6], abs=1e-12)


# ---------------------------------------------------------------- flags


def test_propulsive_faces_are_exactly_the_engine_model_groups(vehicle, mesh):
    expected = {"cowl inner", "sidewall inner", "cowl outer"}
    expected |= set(vehicle.flowpath.body_side_names)
    propulsive = {mesh.group_names[index] for index in np.unique(mesh.group[mesh.propulsive])}
    external = {mesh.group_names[index] for index in np.unique(mesh.group[~mesh.propulsive])}
    assert propulsive == expected
    assert not propulsive & external  # the flag is constant over each group


def test_faces_pressed_against_another_component_are_not_wetted(mesh):
    dry = {mesh.group_names[index] for index in np.unique(mesh.group[~mesh.wetted])}
    kinds, sides = ("wing", "elevon", "tail", "rudder"), ("left", "right")
    fins = [f"{kind} {side}" for kind in kinds for side in sides]
    expected = {"sidewall top", "fuselage lower"}
    pressed = {f"{fin} {end}" for fin in fins for end in ("root", "interface")}
    expected |= pressed
    assert dry == expected
    for name in ("sidewall top", *pressed):
        assert not mesh.wetted[mesh.group_mask(name)].any()
    # The dry part of the fuselage is the strip under the sidewall tops.
    dry_fuselage = mesh.areas[mesh.group_mask("fuselage lower") & ~mesh.wetted].sum()
    sidewall_top = mesh.areas[mesh.group_mask("sidewall top")].sum()
    assert dry_fuselage == pytest.approx(sidewall_top, rel=1e-3)
    for fin in ("wing right", "tail right"):  # the split faces of fixed part and control surface
        movable = fin.replace("wing", "elevon").replace("tail", "rudder")
        assert mesh.areas[mesh.group_mask(f"{fin} interface")].sum() == pytest.approx(
            mesh.areas[mesh.group_mask(f"{movable} interface")].sum(), rel=1e-12
        )


# ---------------------------------------------------------------- control surfaces


def test_control_surfaces_are_the_four_components(vehicle, mesh):
    names = {"elevon left", "elevon right", "rudder left", "rudder right"}
    assert set(mesh.control_surfaces) == names
    for name, surface in mesh.control_surfaces.items():
        assert surface.name == name
        assert np.array_equal(np.sort(surface.faces), np.flatnonzero(mesh.component_mask(name)))
    limits = {"elevon": vehicle.config.wing.elevon_deflection_limit_deg,
              "rudder": vehicle.config.tail.rudder_deflection_limit_deg}
    for name, surface in mesh.control_surfaces.items():
        assert surface.deflection_limit == pytest.approx(math.radians(limits[name.split()[0]]))


@pytest.mark.parametrize("name", ["elevon left", "elevon right", "rudder left", "rudder right"])
def test_hinge_line_lies_along_the_split_from_root_to_tip(mesh, name):
    surface = mesh.control_surfaces[name]
    axis, point = surface.hinge_axis_b, surface.hinge_point_b
    assert np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-12)
    vertices = _used_vertices(mesh, mesh.component_mask(name))
    distance = np.linalg.norm(np.cross(vertices - point, axis), axis=1)
    on_line = vertices[distance < 1e-9]
    assert len(on_line) >= 2
    assert np.min(np.linalg.norm(vertices - point, axis=1)) < 1e-12  # the hinge point is a vertex
    # The line runs from a vertex of the root face to a vertex of the tip face.
    for end in ("root", "tip"):
        distance, _ = cKDTree(_used_vertices(mesh, mesh.group_mask(f"{name} {end}"))).query(on_line)
        assert distance.min() < 1e-12, end
    # They lie on the split faces shared with the fixed part.
    fixed = name.replace("elevon", "wing").replace("rudder", "tail")
    interface = _used_vertices(mesh, mesh.group_mask(f"{fixed} interface"))
    distance, _ = cKDTree(interface).query(on_line)
    assert distance.max() < 1e-12


@pytest.mark.parametrize("name", ["elevon left", "elevon right", "rudder left", "rudder right"])
def test_positive_deflection_is_trailing_edge_down_or_left(mesh, name):
    surface = mesh.control_surfaces[name]
    vertices = _used_vertices(mesh, mesh.component_mask(name))
    trailing_edge = vertices[vertices[:, 0] < vertices[:, 0].min() + 1e-9]
    moved = surface.rotate(trailing_edge, math.radians(5.0)) - trailing_edge
    if name.startswith("elevon"):
        assert np.all(moved[:, 2] > 0.0)  # down
    else:
        assert np.all(moved[:, 1] < 0.0)  # left
    assert np.allclose(surface.rotate(trailing_edge, 0.0), trailing_edge)
    rotation = surface.rotation_matrix(0.3)
    assert np.allclose(rotation @ rotation.T, np.eye(3))
    assert np.allclose(rotation @ surface.hinge_axis_b, surface.hinge_axis_b)


def test_deflected_mesh_stays_closed_and_keeps_volumes(mesh):
    deflected = mesh.deflected({"elevon right": 0.2, "elevon left": -0.1, "rudder left": 0.15})
    assert deflected.to_trimesh().is_watertight
    for name in ("elevon right", "elevon left", "rudder left", "wing right"):
        assert deflected.component_volume(name) == pytest.approx(mesh.component_volume(name))
    unmoved = deflected.component_mask("fuselage")
    assert np.array_equal(deflected.centroids_b[unmoved], mesh.centroids_b[unmoved])
    with pytest.raises(InputError, match="control surface"):
        mesh.deflected({"flap": 0.1})


def test_group_mask_refuses_an_unknown_name(mesh):
    with pytest.raises(InputError, match="group"):
        mesh.group_mask("canard")


# ---------------------------------------------------------------- resolution, caching, STL


@pytest.mark.parametrize("preset", ["max1a", "max1b"])
def test_area_and_volume_converge_as_the_panels_shrink(preset):
    vehicle = Vehicle.from_preset(preset)
    meshes = [vehicle.mesh(panel_length) for panel_length in (1.0, 0.5, 0.25, 0.125)]
    counts = [len(m.faces) for m in meshes]
    assert all(a < b for a, b in itertools.pairwise(counts))
    for quantity in ("volume", "area"):
        values = np.array([getattr(m, quantity) for m in meshes])
        change = np.abs(np.diff(values) / values[1:])
        print(f"{preset} {quantity}: {values} relative changes {change}")
        assert change[-1] < change[0]
        assert change[-1] < 1e-2
    # Refining the sections as well converges faster (second order).
    fine = [vehicle.mesh(0.5 / 2**k, 12 * 2**k) for k in range(3)]
    volumes = np.array([m.volume for m in fine])
    change = np.abs(np.diff(volumes) / volumes[1:])
    assert change[1] < 0.5 * change[0] and change[1] < 1e-3


def test_default_mesh_is_cached_and_others_are_not(vehicle):
    assert vehicle.mesh() is vehicle.mesh()
    assert vehicle.mesh(vehicle.config.mesh.panel_length) is vehicle.mesh()
    assert vehicle.mesh(1.0) is not vehicle.mesh(1.0)
    coarse = vehicle.mesh(2.0, 4)
    assert len(coarse.faces) < len(vehicle.mesh().faces)


def test_bad_resolution_is_refused(vehicle):
    for panel_length in (0.0, -1.0, float("nan"), 50.0):
        with pytest.raises(InputError, match="panel_length"):
            build_mesh(vehicle.config, vehicle.flowpath, panel_length=panel_length)
    for section_points in (2, 3.5, 500, True):
        with pytest.raises(InputError, match="section_points"):
            build_mesh(vehicle.config, vehicle.flowpath, section_points=section_points)


def test_stl_export_reads_back_with_the_same_faces_and_volume(vehicle, tmp_path):
    path = vehicle.export_stl(tmp_path / "vehicle.stl")
    assert path.exists()
    assert path.read_bytes()[:5] != b"solid"  # binary STL
    loaded = trimesh.load(path, file_type="stl")
    mesh = vehicle.mesh()
    assert len(loaded.faces) == len(mesh.faces)
    assert loaded.volume == pytest.approx(mesh.volume, rel=1e-6)
    coarse = vehicle.export_stl(tmp_path / "coarse.stl", panel_length=2.0)
    assert len(trimesh.load(coarse).faces) == len(vehicle.mesh(2.0).faces)
