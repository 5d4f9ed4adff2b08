"""kfanim.scene: the backend choice, the off-screen viewer, and the scene helpers.

Small render sizes keep these fast; a module-scoped viewer is shared where the tests only read.
"""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from scipy.spatial.transform import Rotation

import kfanim as kf
from kfanim import scene, surface

SIZE = (160, 120)


@pytest.fixture(scope="module")
def mesh():
    return kf.default_mesh()


@pytest.fixture(scope="module")
def viewer(mesh):
    v = scene.Viewer(size=SIZE, backend_name="image")
    v.poly = v.add_mesh(mesh)
    v.look_at()
    yield v
    v.close()


def png_pixels(data: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


# -- which backend ----------------------------------------------------------------------------
@pytest.mark.parametrize("value", ["image", "trame", " Trame "])
def test_the_environment_variable_decides_first(monkeypatch, value):
    monkeypatch.setenv("KFANIM_3D_BACKEND", value)
    assert scene.backend() == value.strip().lower()


def test_an_unknown_backend_name_is_refused(monkeypatch):
    monkeypatch.setenv("KFANIM_3D_BACKEND", "vtkjs")
    with pytest.raises(ValueError, match=r"KFANIM_3D_BACKEND must be one of 'image', 'trame'; "
                                         r"got 'vtkjs'"):  # fmt: skip
        scene.backend()


def test_without_a_front_end_the_backend_is_image(monkeypatch):
    monkeypatch.delenv("KFANIM_3D_BACKEND", raising=False)
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    assert not scene.live_frontend()
    assert scene.backend() == "image"
    monkeypatch.setattr(scene, "LIVE_DEFAULT", "trame")  # even if trame were the live default
    assert scene.backend() == "image"


def test_in_a_live_front_end_the_live_default_is_used(monkeypatch):
    monkeypatch.delenv("KFANIM_3D_BACKEND", raising=False)
    monkeypatch.setenv("JPY_SESSION_NAME", "lesson.ipynb")
    assert scene.live_frontend()
    assert scene.backend() == scene.LIVE_DEFAULT
    monkeypatch.setattr(scene, "LIVE_DEFAULT", "trame")
    assert scene.backend() == "trame"
    monkeypatch.setattr(scene, "_trame_usable", lambda: False)
    assert scene.backend() == "image"


def test_behind_jupyterhub_the_trame_url_goes_through_the_proxy(monkeypatch):
    pv = scene.pv
    monkeypatch.setenv("JUPYTERHUB_SERVICE_PREFIX", "/user/student/")
    monkeypatch.setattr(pv.global_theme.trame, "server_proxy_enabled", False)
    monkeypatch.setattr(pv.global_theme.trame, "server_proxy_prefix", None)
    scene._configure_trame_proxy()
    assert pv.global_theme.trame.server_proxy_enabled
    assert pv.global_theme.trame.server_proxy_prefix == "/user/student/proxy/"


# -- the viewer -------------------------------------------------------------------------------
def test_viewer_renders_off_screen_into_an_image_widget(viewer):
    import ipywidgets

    viewer.render()
    pixels = viewer.pixels()
    assert pixels.shape == (SIZE[1], SIZE[0], 3) and pixels.dtype == np.uint8
    assert (pixels < 200).any(), "the mesh must be visible on the white background"
    from kfanim.canvas import FrameCanvas

    assert isinstance(viewer.widget, FrameCanvas) and isinstance(
        viewer.widget, ipywidgets.DOMWidget
    )
    sent = []
    viewer.widget.send = lambda message, buffers=None: sent.append((message, buffers))
    viewer.widget._on_frame_message(viewer.widget, {"type": "ready"}, [])  # a view appears
    ((message, buffers),) = sent
    assert message["mime"] == "image/jpeg" and buffers[0][:2] == b"\xff\xd8"
    assert (message["x"], message["y"], message["width"], message["height"]) == (0, 0, *SIZE)
    png = viewer.screenshot()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert np.array_equal(png_pixels(png), pixels)


def test_an_unknown_backend_name_for_one_viewer_is_refused():
    with pytest.raises(ValueError, match=r"backend_name must be one of 'image', 'trame'"):
        scene.Viewer(size=SIZE, backend_name="gl")


def test_set_points_moves_the_same_polydata_in_place_and_changes_the_picture(viewer, mesh):
    poly = viewer.poly
    vtk_points = poly.GetPoints().GetData()
    viewer.set_points(poly, mesh.vertices)
    viewer.render()
    before = viewer.pixels().copy()
    turned = Rotation.from_euler("YXZ", [70.0, 30.0, 20.0], degrees=True).as_matrix()
    viewer.set_points(poly, mesh.transformed(turned, (0.1, 0.0, 0.0)))
    viewer.render()
    assert poly is viewer.poly and poly.GetPoints().GetData() is vtk_points
    assert np.allclose(poly.points, mesh.vertices @ turned.T + [0.1, 0.0, 0.0])
    assert np.array_equal(mesh.vertices, kf.default_mesh().vertices)  # the original is kept
    changed = np.abs(viewer.pixels().astype(int) - before).max(axis=2) > 30
    assert changed.mean() > 0.01, "the picture must change when the pose changes"


def _filter_output(poly):
    """VTK's normals filter run on ``poly`` as it is now: (points, normals), sorted by point."""
    import pyvista as pv

    normals = surface._smooth_normals(poly)
    normals.Update()
    out = pv.wrap(normals.GetOutput())
    rows = np.c_[out.points, out.point_data["Normals"]]
    return rows[np.lexsort(rows.T[::-1])]


def _drawn(viewer, poly):
    surface = viewer._surfaces[id(poly)]
    rows = np.c_[surface.shown.points, surface.shown.point_data["Normals"]]
    return rows[np.lexsort(rows.T[::-1])]


@settings(max_examples=25, deadline=None)
@given(
    angles=st.tuples(*[st.floats(-180.0, 180.0)] * 3),
    scale=st.floats(0.05, 20.0),
    shift=st.tuples(*[st.floats(-5.0, 5.0)] * 3),
)
def test_a_smooth_mesh_moved_rigidly_is_drawn_as_vtks_normals_filter_draws_it(
    viewer, mesh, angles, scale, shift
):
    # The oracle: VTK's own vtkPolyDataNormals (splitting and consistency) run afresh on the
    # moved mesh. A rigid motion and a uniform scale keep every edge angle, so the split is
    # the same and the points and normals must agree to float32 precision.
    v = viewer
    turned = Rotation.from_euler("ZYX", angles, degrees=True).as_matrix() * scale
    v.set_points(v.poly, mesh.transformed(turned, shift))
    mine, vtk = _drawn(v, v.poly), _filter_output(v.poly)
    assert mine.shape == vtk.shape
    extent = 1.0 + float(np.abs(mine[:, :3]).max())
    assert np.abs(mine[:, :3] - vtk[:, :3]).max() <= 1e-5 * extent
    assert np.abs(mine[:, 3:] - vtk[:, 3:]).max() <= 1e-4


@pytest.mark.parametrize(
    "matrix",
    [np.zeros((3, 3)), np.diag([1.0, 1.0, 0.0]), np.outer([1.0, 0.0, 0.0], [1.0, 1.0, 1.0])],
    ids=["to a point", "flat", "to a line"],
)
def test_a_smooth_mesh_squashed_to_a_plane_line_or_point_has_finite_normals(viewer, mesh, matrix):
    # Matrix interpolation (notebook 07) passes through singular matrices: triangles of zero
    # area add nothing, and a point whose triangles all collapsed gets a zero normal, not NaN.
    v = viewer
    v.set_points(v.poly, mesh.transformed(matrix))
    normals = np.asarray(v._surfaces[id(v.poly)].shown.point_data["Normals"])
    assert np.isfinite(normals).all()
    lengths = np.linalg.norm(normals, axis=1)
    assert np.all((np.abs(lengths - 1.0) < 1e-5) | (lengths == 0.0))
    v.render()
    assert np.isfinite(v.pixels()).all()


def test_a_smooth_mesh_looks_as_it_did_with_vtks_filter_in_the_pipeline(mesh):
    import pyvista as pv

    turned = Rotation.from_euler("YXZ", [70.0, 30.0, 20.0], degrees=True).as_matrix()
    pictures = []
    for kind in ("numpy", "filter"):
        v = scene.Viewer(size=SIZE, backend_name="image")
        if kind == "numpy":
            poly = v.add_mesh(mesh)
        else:  # the old way: the filter in the pipeline, run on each render after a change
            poly = scene.polydata(mesh)
            actor = v.plotter.add_mesh(surface._smooth_normals(poly), color=scene.COLORS["mesh"])
            actor.prop.interpolation = "phong"
            v._actors[id(poly)] = actor
        v.look_at()
        v.render()
        v.set_points(poly, mesh.transformed(turned, (0.1, 0.0, 0.0)))
        if kind == "filter":
            assert isinstance(poly, pv.PolyData)
        v.render()
        pictures.append(v.pixels().astype(int))
        v.close()
    assert np.abs(pictures[0] - pictures[1]).max() <= 2


def test_a_smooth_surface_of_quads_is_drawn_and_follows_its_points():
    import pyvista as pv

    v = scene.Viewer(size=SIZE, backend_name="image")
    plane = pv.Plane(i_resolution=3, j_resolution=3)  # quads
    poly = v.add_mesh(plane)
    assert id(poly) in v._surfaces  # triangulated for its normals: the same points
    v.set_points(poly, np.array(plane.points) * 2.0)
    v.look_at()
    v.render()
    assert (v.pixels() < 250).any()
    v.close()


def test_hidden_meshes_are_not_drawn(mesh):
    v = scene.Viewer(size=SIZE, backend_name="image")
    poly = v.add_mesh(mesh)
    v.look_at()
    v.render()
    assert (v.pixels() < 200).any()
    v.set_visible(poly, False)
    v.render()
    assert (v.pixels() > 250).all()
    v.close()


def test_mouse_drag_turns_the_camera_wheel_zooms_and_double_click_resets(mesh):
    v = scene.Viewer(size=SIZE, backend_name="image")
    v.add_mesh(mesh)
    v.look_at()
    start = np.array(v.plotter.camera.position)
    v.handle_mouse({"type": "down", "x": 50, "y": 50})
    v.handle_mouse({"type": "move", "x": 90, "y": 60, "buttons": 1})
    v.handle_mouse({"type": "up", "x": 90, "y": 60})
    moved = np.array(v.plotter.camera.position)
    focus = np.array(v.plotter.camera.focal_point)
    assert not np.allclose(moved, start)
    assert np.linalg.norm(moved - focus) == pytest.approx(np.linalg.norm(start - focus), rel=1e-6)
    v.handle_mouse({"type": "move", "x": 10, "y": 10, "buttons": 1})
    assert np.allclose(v.plotter.camera.position, moved)  # no drag without a button press
    angle = v.plotter.camera.view_angle
    v.handle_mouse({"type": "wheel", "dy": -100, "x": 5, "y": 5})
    assert v.plotter.camera.view_angle < angle
    v.handle_mouse({"type": "dblclick", "x": 5, "y": 5})
    assert np.allclose(v.plotter.camera.position, start)
    v._on_mouse({"type": "move", "x": "not a number"})  # never raises
    v.close()


@pytest.mark.parametrize("dx", [1, 40, 300])
def test_a_drag_turns_the_camera_half_a_degree_per_pixel_in_any_number_of_moves(mesh, dx):
    v = scene.Viewer(size=SIZE, backend_name="image")
    v.add_mesh(mesh)
    v.look_at()
    camera = v.plotter.camera
    start = camera.azimuth
    v.handle_mouse({"type": "down", "x": 10, "y": 50, "button": 0, "buttons": 1})
    for step in range(1, 11):  # the pointer may leave the picture: the drag goes on
        v.handle_mouse({"type": "move", "x": 10 + dx * step / 10, "y": 50, "buttons": 1})
    v.handle_mouse({"type": "up", "x": 10 + dx, "y": 50, "button": 0})
    assert camera.azimuth - start == pytest.approx(-scene.DEGREES_PER_PIXEL * dx)
    v.close()


def test_subplots_get_their_own_camera_and_mouse_turns_only_one(mesh):
    v = scene.Viewer(size=(2 * SIZE[0], SIZE[1]), shape=(1, 2), backend_name="image")
    for index in range(2):
        v.subplot(index)
        v.add_mesh(mesh)
        v.add_title(f"view {index}")
    v.look_at()
    left, right = (np.array(r.camera.position) for r in v.plotter.renderers)
    v.handle_mouse({"type": "down", "x": 250, "y": 50})
    v.handle_mouse({"type": "move", "x": 290, "y": 50, "buttons": 1})
    assert np.allclose(v.plotter.renderers[0].camera.position, left)
    assert not np.allclose(v.plotter.renderers[1].camera.position, right)
    v.close()


# -- helpers ----------------------------------------------------------------------------------
def test_object_axes_point_along_the_columns_of_the_matrix():
    v = scene.Viewer(size=SIZE, backend_name="image")
    axes = v.add_object_axes(length=0.5)
    sheared = 0.5 * (np.eye(3) + np.array([[0, 1, 0], [0, 0, 1], [1, 0, 0]]))
    origin = np.array([0.2, -0.1, 0.3])
    axes.update(sheared, origin)
    for k in range(3):
        column = sheared[:, k]
        offsets = np.asarray(axes.arrow_points(k)) - origin
        along = offsets @ (column / np.linalg.norm(column))
        assert along.max() == pytest.approx(0.5 * np.linalg.norm(column), rel=1e-6)
        assert along.min() == pytest.approx(0.0, abs=1e-6)
        across = offsets - np.outer(along, column / np.linalg.norm(column))
        assert np.linalg.norm(across, axis=1).max() < 0.05  # thin, and as thin as before
    axes.update(np.zeros((3, 3)))  # a zero column collapses the arrow, no error
    v.close()


def test_the_world_axes_are_opaque_in_the_colours_of_70_percent_over_the_background():
    """A translucent actor costs every render a translucent pass (lesson 06's software render:
    5.8 ms with the axes at 0.7, 3.5 ms opaque), so they are mixed with the background."""
    from matplotlib.colors import to_rgb

    v = scene.Viewer(size=SIZE, backend_name="image")
    try:
        v.plotter.set_background("#ffeedd")
        axes = scene.WorldAxes(v, labels=False)
        actor = next(iter(v.plotter.renderer.actors.values()))
        assert actor.GetProperty().GetOpacity() == 1.0
        background = np.array(to_rgb("#ffeedd"))
        expected = [0.7 * np.array(to_rgb(scene.COLORS[n])) + 0.3 * background for n in "xyz"]
        assert np.array_equal(axes.lines.cell_data["colors"], np.round(255 * np.array(expected)))
    finally:
        v.close()


def test_ghosts_look_as_the_order_independent_translucency_draws_them(mesh):
    """Ghosts are blended as drawn (VTK's order-independent pass cost a third of a render):
    two overlapping ghosts of one colour over an opaque mesh look as that pass draws them."""
    v = scene.Viewer(size=(240, 180), backend_name="image")
    try:
        v.add_mesh(mesh)
        for angle in (35.0, 70.0):
            ghost = v.add_mesh(mesh, color=scene.COLORS["ghost"], opacity=0.3)
            turn = Rotation.from_euler("y", angle, degrees=True).as_matrix()
            v.set_points(ghost, np.asarray(mesh.vertices) @ turn.T)
        v.look_at()
        pictures = []
        for order_independent in (False, True):
            for renderer in v.plotter.renderers:
                renderer.SetUseOIT(order_independent)
            v.render()
            pictures.append(v.pixels().astype(int))
        drawn = np.abs(pictures[1] - 255).max(axis=2) > 8  # not background
        difference = np.abs(pictures[0] - pictures[1]).max(axis=2)
        assert drawn.mean() > 0.04  # the meshes fill part of the view
        assert np.mean(difference > 8) < 0.002 and difference.max() < 40
    finally:
        v.close()


def test_a_viewer_blends_translucent_actors_as_drawn():
    v = scene.Viewer(size=SIZE, shape=(1, 2), backend_name="image")
    try:
        assert [r.GetUseOIT() for r in v.plotter.renderers] == [False, False]
    finally:
        v.close()


@pytest.mark.parametrize(
    "factory",
    [
        "rigid_transform_explorer",
        "matrix_lerp_explorer",
        "angles_explorer",
        "fixed_euler_explorer",
        "gimbal_explorer",
        "euler_interpolation_explorer",
        "interpolation_comparison_explorer",
        "keypress_explorer",
    ],
)
def test_a_3d_explorer_draws_nothing_translucent_but_its_ghosts(factory):
    from matplotlib.colors import to_rgb

    viewer = getattr(kf.widgets, factory)().viewer
    ghost = to_rgb(scene.COLORS["ghost"])
    actors = [actor for renderer in viewer.plotter.renderers for actor in renderer.GetActors()]
    assert len(actors) >= 2
    for actor in actors:
        prop = actor.GetProperty()
        if actor.GetVisibility() and prop.GetOpacity() < 1.0:
            assert np.allclose(prop.GetColor(), ghost), (factory, prop.GetOpacity())


@pytest.mark.parametrize("order", ["yxz", "xyz", "zxz"])
def test_gimbal_rings_turn_nested_like_intrinsic_euler_angles(order):
    v = scene.Viewer(size=SIZE, backend_name="image")
    rig = v.add_gimbal_rig(order)
    angles = np.radians([40.0, -25.0, 70.0])
    rig.update(angles)
    for depth in range(3):
        partial = np.where(np.arange(3) <= depth, angles, 0.0)
        expected = Rotation.from_euler(order.upper(), partial).as_matrix()
        assert np.allclose(rig.matrices[depth], expected, atol=1e-12)
        assert np.allclose(rig.rings[depth].points, rig.templates[depth] @ expected.T)
    v.close()


def test_at_pitch_90_the_outer_and_inner_ring_axes_line_up():
    v = scene.Viewer(size=SIZE, backend_name="image")
    rig = v.add_gimbal_rig("yxz")
    rig.update(np.radians([30.0, 90.0, -50.0]))
    outer_axis = rig.matrices[0][:, 1]  # yaw turns about y
    inner_axis = rig.matrices[2][:, 2]  # roll turns about the inner ring's own z
    assert abs(outer_axis @ inner_axis) == pytest.approx(1.0)
    v.close()


def test_gimbal_rig_refuses_an_order_with_a_repeated_axis():
    v = scene.Viewer(size=SIZE, backend_name="image")
    with pytest.raises(ValueError, match=r"order 'xxy' turns about the x axis twice"):
        v.add_gimbal_rig("xxy")
    v.close()


def test_pose_strip_is_one_png_with_one_view_per_matrix():
    matrices = Rotation.from_euler("xyz", [[0, 0, 0], [10, 0, 0], [10, 45, 0]], degrees=True)
    picture = scene.pose_strip(matrices.as_matrix(), ["a", "b", "c"], size=(100, 90))
    pixels = png_pixels(picture.data)
    assert pixels.shape == (90, 300, 3)
    thirds = [pixels[:, i * 100 : (i + 1) * 100] for i in range(3)]
    assert not np.array_equal(thirds[0], thirds[1])


def test_the_scene_benchmark_runs_in_quick_mode():
    """It runs and gives one latency row per 3D explorer (the speed itself is not tested)."""
    from benchmarks import bench_scene
    from benchmarks._harness import Latency

    rows = bench_scene.run(quick=True)
    assert len(rows) == 7 and all(isinstance(row, Latency) for row in rows)
    assert all(row.target_ms == 50.0 and row.median_ms > 0 for row in rows)


def test_linked_views_turn_together_and_reset_together(mesh):
    v = scene.Viewer(size=(2 * SIZE[0], SIZE[1]), shape=(1, 2), backend_name="image")
    for index in range(2):
        v.subplot(index)
        v.add_mesh(mesh)
    v.look_at()
    v.link_views()
    start = np.array(v.plotter.renderers[0].camera.position)
    v.handle_mouse({"type": "down", "x": 250, "y": 50})
    v.handle_mouse({"type": "move", "x": 290, "y": 50, "buttons": 1})
    left, right = (np.array(r.camera.position) for r in v.plotter.renderers)
    assert np.allclose(left, right) and not np.allclose(left, start)
    v.handle_mouse({"type": "dblclick", "x": 5, "y": 5})
    assert all(np.allclose(r.camera.position, start) for r in v.plotter.renderers)
    v.close()


def test_renders_asked_for_in_another_thread_run_in_the_viewers_own(mesh):
    """ipykernel 7 may call widget callbacks in a subshell thread; OpenGL must stay in one."""
    import asyncio
    import threading

    async def main():
        v = scene.Viewer(size=SIZE, backend_name="image")
        v.add_mesh(mesh)
        v.look_at()
        seen = []
        render_window = v._render_window

        def spy():
            seen.append(threading.current_thread())
            render_window()

        v._render_window = spy
        others = [threading.Thread(target=v.render) for _ in range(5)]
        for thread in others:
            thread.start()
        for thread in others:
            thread.join()
        assert seen == []  # nothing rendered in the other threads
        await asyncio.sleep(0.05)
        assert seen == [threading.current_thread()]  # one render for the burst, in this thread
        v.render()  # the owner's own calls are direct
        assert len(seen) == 2
        v.close()

    asyncio.run(main())


def test_a_smooth_mesh_whose_faces_are_replaced_is_split_again(mesh):
    # The Studio loads another mesh into the same PolyData (copy_from): the drawn surface
    # follows at the next set_points, with the new faces and their normals.
    v = scene.Viewer(size=SIZE, backend_name="image")
    poly = v.add_mesh(mesh)
    tetra = kf.Mesh(
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    )
    poly.copy_from(scene.polydata(tetra))
    v.set_points(poly, tetra.vertices + 1.0)
    shown = v._surfaces[id(poly)].shown
    assert shown.n_cells == 4
    assert shown.n_points == 12  # every edge is sharp (90 or 55 degrees): each face its own points
    np.testing.assert_allclose(
        np.unique(np.asarray(shown.points), axis=0), np.unique(tetra.vertices + 1.0, axis=0)
    )
    normals = np.asarray(shown.point_data["Normals"])
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    v.close()
