"""kfanim.scene.Viewer.set_pose: a mesh moved as a whole by its actor's matrix.

The oracle for every picture is the same scene drawn the other way: the moved points written
into the mesh (``set_points``, whose normals ``tests/test_scene.py`` checks against VTK's own
normals filter). A pose must look the same, leave the mesh's points where ``set_points`` would
put them, and hand over to drawn points wherever a matrix cannot carry the normals.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import kfanim as kf
from kfanim import scene

SIZE = (160, 120)
CAMERA = [(2.6, 1.7, 3.1), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]


@pytest.fixture(scope="module")
def mesh():
    return kf.default_mesh()


def _viewer(mesh) -> tuple[scene.Viewer, object]:
    v = scene.Viewer(size=SIZE, backend_name="image")
    poly = v.add_mesh(mesh)
    v.plotter.camera_position = CAMERA
    v.plotter.renderer.ResetCameraClippingRange = lambda *a: None  # the same clipping in both
    v.plotter.camera.clipping_range = (0.1, 20.0)
    return v, poly


@pytest.fixture(scope="module")
def pair(mesh):
    """Two viewers of the same mesh: one moved with set_pose, one with set_points."""
    posed, points = _viewer(mesh), _viewer(mesh)
    yield posed, points
    posed[0].close()
    points[0].close()


def _pictures(pair, mesh, matrix, shift):
    (pv_, poly), (ref, ref_poly) = pair
    pv_.set_pose(poly, matrix, shift)
    ref.set_points(ref_poly, mesh.transformed(matrix, shift))
    pv_.render()
    ref.render()
    return pv_.pixels().astype(int), ref.pixels().astype(int), poly, ref_poly


def _assert_same_picture(a, b, tolerance=3, share=0.002):
    difference = np.abs(a - b).max(axis=2)
    assert (difference > tolerance).mean() <= share, (
        f"{(difference > tolerance).mean():.4f} of the pixels differ by more than {tolerance}"
    )


rotations = st.tuples(*[st.floats(-180.0, 180.0)] * 3).map(
    lambda a: Rotation.from_euler("ZYX", a, degrees=True).as_matrix()
)
shifts = st.tuples(*[st.floats(-0.4, 0.4)] * 3).map(np.array)


@settings(max_examples=25, deadline=None)
@given(turn=rotations, scale=st.floats(0.3, 1.5), shift=shifts)
def test_a_rotated_scaled_mesh_looks_as_its_moved_points_look(pair, mesh, turn, scale, shift):
    matrix = turn * scale
    posed, reference, poly, ref_poly = _pictures(pair, mesh, matrix, shift)
    assert np.allclose(poly.points, ref_poly.points, atol=1e-6)  # the mesh's points: moved
    assert pair[0][0]._actors[id(poly)].user_matrix[:3, :3] == pytest.approx(matrix)
    _assert_same_picture(posed, reference)


@settings(max_examples=15, deadline=None)
@given(turn=rotations, stretch=st.tuples(*[st.floats(0.4, 1.6)] * 3), shift=shifts)
def test_a_sheared_or_stretched_mesh_looks_as_its_moved_points_look(
    pair, mesh, turn, stretch, shift
):
    # The normals of a linear map's image are its inverse transpose times the normals; the
    # recomputed normals of the moved points differ only by how the triangles around a point
    # are weighed, so a few edge pixels may differ by a little more.
    matrix = turn @ np.diag(stretch) @ Rotation.from_euler("x", 35, degrees=True).as_matrix()
    posed, reference, poly, ref_poly = _pictures(pair, mesh, matrix, shift)
    assert np.allclose(poly.points, ref_poly.points, atol=1e-6)
    _assert_same_picture(posed, reference, tolerance=12, share=0.01)


@pytest.mark.parametrize(
    "matrix",
    [np.zeros((3, 3)), np.diag([1.0, 1.0, 0.0]), np.diag([1.0, 1.0, 1e-9]),
     np.outer([1.0, 0.0, 0.0], [1.0, 1.0, 1.0])],
    ids=["to a point", "flat", "nearly flat", "to a line"],
)  # fmt: skip
def test_a_matrix_that_squashes_space_flat_moves_the_drawn_points_instead(pair, mesh, matrix):
    (v, poly), _ = pair
    v.set_pose(poly, np.eye(3))  # posed first: the hand-over must undo the actor's matrix
    v.set_pose(poly, matrix, (0.1, 0.0, 0.0))
    assert np.allclose(poly.points, mesh.transformed(matrix, (0.1, 0.0, 0.0)))
    assert np.array_equal(v._actors[id(poly)].user_matrix, np.eye(4))
    surface = v._surfaces[id(poly)]
    assert np.allclose(surface.shown.points, np.asarray(poly.points)[surface.ids])
    assert np.isfinite(np.asarray(surface.shown.point_data["Normals"])).all()


def test_a_pose_after_drawn_points_draws_the_mesh_as_added_again(pair, mesh):
    # posed -> squashed (drawn points) -> posed again must look like a viewer posed once.
    turn = Rotation.from_euler("YXZ", [50.0, -20.0, 75.0], degrees=True).as_matrix()
    (v, poly), _ = pair
    v.set_pose(poly, turn)
    v.set_pose(poly, np.diag([1.0, 0.0, 1.0]))
    v.set_pose(poly, turn, (0.1, 0.2, 0.0))
    v.render()
    fresh, fresh_poly = _viewer(mesh)
    fresh.set_pose(fresh_poly, turn, (0.1, 0.2, 0.0))
    fresh.render()
    assert np.array_equal(v.pixels(), fresh.pixels())
    fresh.close()


def test_set_points_after_a_pose_draws_exactly_those_points(pair, mesh):
    (v, poly), (ref, ref_poly) = pair
    turn = Rotation.from_euler("z", 40, degrees=True).as_matrix()
    v.set_pose(poly, turn)
    moved = mesh.transformed(np.diag([1.2, 0.8, 1.0]), (0.0, 0.1, 0.0))
    v.set_points(poly, moved)
    ref.set_points(ref_poly, moved)
    v.render()
    ref.render()
    assert np.array_equal(v._actors[id(poly)].user_matrix, np.eye(4))
    assert np.array_equal(v.pixels(), ref.pixels())


@pytest.mark.parametrize(
    ("matrix", "translation"),
    [(np.eye(2), None), (np.eye(3), (1.0, 2.0)), (np.ones((3, 4)), None),
     (np.full((3, 3), np.nan), None), (np.eye(3), (0.0, np.inf, 0.0))],
    ids=["2x2", "2-vector", "3x4", "NaN matrix", "infinite shift"],
)  # fmt: skip
def test_a_bad_pose_is_refused_and_changes_nothing(pair, matrix, translation):
    (v, poly), _ = pair
    v.set_pose(poly, Rotation.from_euler("y", 20, degrees=True).as_matrix())
    before, pose = np.array(poly.points), np.array(v._actors[id(poly)].user_matrix)
    with pytest.raises(ValueError, match="set_pose needs a 3x3 matrix|must be finite"):
        v.set_pose(poly, matrix, translation)
    assert np.array_equal(poly.points, before)
    assert np.array_equal(v._actors[id(poly)].user_matrix, pose)


def test_a_flat_mesh_the_caller_owns_is_moved_by_its_points(mesh):
    # A PolyData added flat without posable= is drawn itself (the Studio replaces such
    # meshes' data in place): set_pose then writes the moved points, as set_points does.
    import pyvista as pv

    v = scene.Viewer(size=SIZE, backend_name="image")
    owned = v.add_mesh(pv.Sphere(radius=0.2), smooth=False)
    rest = np.array(owned.points)
    v.set_pose(owned, np.eye(3), (0.5, 0.0, 0.0))
    assert np.allclose(owned.points, rest + [0.5, 0.0, 0.0])
    assert np.array_equal(v._actors[id(owned)].user_matrix, np.eye(4))
    assert v._actors[id(owned)].mapper.dataset is owned
    flat = v.add_mesh(mesh, smooth=False)  # a Mesh: a PolyData made here, drawn as a copy
    turn = Rotation.from_euler("x", 90, degrees=True).as_matrix()
    v.set_pose(flat, turn)
    assert np.allclose(flat.points, mesh.transformed(turn))
    assert v._actors[id(flat)].user_matrix[:3, :3] == pytest.approx(turn)
    v.close()


@settings(max_examples=20, deadline=None)
@given(turn=rotations, origin=shifts, stretch=st.floats(0.2, 1.8))
def test_object_axes_are_posed_for_a_rotation_and_rebuilt_for_any_other_matrix(
    turn, origin, stretch
):
    v = scene.Viewer(size=SIZE, backend_name="image")
    axes = v.add_object_axes(length=0.5)
    actor = v._actors[id(axes.body)]
    for matrix, posed in ((turn, True), (turn @ np.diag([stretch, 1.0, 1.0]), False)):
        if not posed and abs(stretch - 1.0) < 1e-6:
            continue
        axes.update(matrix, origin)
        assert (id(axes.body) in v._posed) is posed
        expected = np.eye(4)
        if posed:
            expected[:3, :3], expected[:3, 3] = matrix, origin
        assert np.allclose(actor.user_matrix, expected)
        for k in range(3):
            offsets = np.asarray(axes.arrow_points(k)) - origin
            column = matrix[:, k]
            along = offsets @ (column / np.linalg.norm(column))
            assert along.max() == pytest.approx(0.5 * np.linalg.norm(column), rel=1e-6)
            across = offsets - np.outer(along, column / np.linalg.norm(column))
            assert np.linalg.norm(across, axis=1).max() < 0.05  # as thin whatever the length
    v.close()


def test_gimbal_rings_and_markers_are_posed_not_rebuilt():
    v = scene.Viewer(size=SIZE, backend_name="image")
    rig = v.add_gimbal_rig("yxz")
    marker = v.add_marker((0.3, 0.0, 0.0))
    rest = np.array(marker.points)
    rig.update(np.radians([30.0, 60.0, -45.0]))
    v.set_pose(marker, None, (0.0, 0.2, 0.0))
    for ring, template, matrix in zip(rig.rings, rig.templates, rig.matrices, strict=True):
        assert id(ring) in v._posed
        assert np.allclose(ring.points, template @ matrix.T)
    assert np.allclose(marker.points, rest + [0.0, 0.2, 0.0])
    assert id(marker) in v._posed
    v.close()


def test_a_mesh_whose_points_were_replaced_is_not_posed_from_stale_points(mesh):
    # The Studio replaces meshes' data in place (another mesh, more ghosts): the points as
    # added no longer describe it, so a pose is refused rather than drawn from them.
    import pyvista as pv

    v = scene.Viewer(size=SIZE, backend_name="image")
    ghosts = v.add_mesh(pv.Sphere(radius=0.2), smooth=False)
    ghosts.copy_from(pv.Sphere(radius=0.2, theta_resolution=8, phi_resolution=8))
    before = np.array(ghosts.points)
    with pytest.raises(ValueError, match="set_pose moves the 842 points the mesh was added"):
        v.set_pose(ghosts, np.eye(3), (0.1, 0.0, 0.0))
    assert np.array_equal(ghosts.points, before)
    v.close()
