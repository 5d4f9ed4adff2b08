"""The explorers of lessons 06-10, driven without a browser.

Each test sets controls the way a student would and checks the moved meshes against an
independent oracle (scipy.spatial.transform) applied to the original vertices. One explorer of
each kind is built per module (small render sizes) and shared.
"""

from __future__ import annotations

import base64
import html
import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import kfanim as kf
from kfanim.widgets._key_pair import _nose
from kfanim.widgets._scene_frame import SAMPLES
from kfanim.widgets.angles import angles_explorer, fixed_euler_explorer
from kfanim.widgets.gimbal import euler_interpolation_explorer, gimbal_explorer
from kfanim.widgets.matrix_lerp import (
    PAIRS,
    ZERO_COLUMN,
    angle_text,
    column_angles,
    matrix_lerp_explorer,
)
from kfanim.widgets.rigid import rigid_transform_explorer
from kfanim.widgets.slerp import (
    ORIENTATION_METHODS,
    interpolation_comparison_explorer,
    orientation_path,
)

MESH = kf.default_mesh()
SMALL = (160, 120)
WIDE = (320, 110)


def points(explorer, name: str) -> np.ndarray:
    return np.asarray(explorer.meshes[name].points)


def expect_pose(explorer, name: str, matrix, translation=(0.0, 0.0, 0.0), atol=1e-9):
    expected = MESH.vertices @ np.asarray(matrix).T + np.asarray(translation)
    assert np.allclose(points(explorer, name), expected, atol=atol), name


def set_controls(explorer, **values):
    with explorer.hold():
        for name, value in values.items():
            explorer.controls[name].value = value


def degree_sliders(explorer):
    return [c for c in explorer.controls.values() if getattr(c, "readout_format", "") == ".0f"]


def check_bundle(explorer):
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"].startswith(f"<{type(explorer).__name__}: an interactive")
    png = base64.b64decode(bundle["image/png"])
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def check_extremes(explorer):
    for slider in degree_sliders(explorer):
        start = slider.value
        for value in (slider.min, slider.max, 90.0, -90.0):
            slider.value = value
            assert explorer.last_error is None, (slider.description, value, explorer.last_error)
        slider.value = start


# -- 05 ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rigid():
    return rigid_transform_explorer(size=SMALL)


def test_rigid_transform_moves_the_mesh_by_r_x_plus_t(rigid):
    set_controls(rigid, angle1_0=30.0, angle1_1=-45.0, angle1_2=100.0, t1_x=0.5, t1_y=-0.2,
                 t1_z=0.1, angle2_0=0.0, angle2_1=0.0, angle2_2=0.0, t2_x=0.0, t2_y=0.0,
                 t2_z=0.0)  # fmt: skip
    R1 = Rotation.from_euler("xyz", [30.0, -45.0, 100.0], degrees=True).as_matrix()
    expect_pose(rigid, "mesh", R1, [0.5, -0.2, 0.1])
    assert rigid.viewer._actors[id(rigid.meshes["first"])].visibility is False  # no second step
    for k in range(3):  # the arrows are the columns of R
        points = np.asarray(rigid.axes.arrow_points(k))
        tip = points[np.argmax(points @ R1[:, k])]
        assert np.allclose(tip, [0.5, -0.2, 0.1] + rigid.axes.length * R1[:, k], atol=1e-5)


def test_two_rigid_transformations_compose_to_a_rigid_one(rigid):
    set_controls(rigid, angle1_0=30.0, angle1_1=-45.0, angle1_2=100.0, t1_x=0.5, t1_y=-0.2,
                 t1_z=0.1, angle2_0=-60.0, angle2_1=20.0, angle2_2=5.0, t2_x=0.0, t2_y=0.3,
                 t2_z=-0.4)  # fmt: skip
    first = Rotation.from_euler("xyz", [30.0, -45.0, 100.0], degrees=True)
    second = Rotation.from_euler("xyz", [-60.0, 20.0, 5.0], degrees=True)
    t1, t2 = np.array([0.5, -0.2, 0.1]), np.array([0.0, 0.3, -0.4])
    expected = (
        second.apply(first.apply(np.array(MESH.vertices)) + t1) + t2
    )  # x -> R2 (R1 x + t1) + t2
    assert np.allclose(points(rigid, "mesh"), expected, atol=1e-9)
    expect_pose(rigid, "first", first.as_matrix(), t1)
    assert rigid.viewer._actors[id(rigid.meshes["first"])].visibility is True
    assert "det R = 1.000:" in rigid.readout.value
    shown = re.search(r"I\|\| = (0|(\d)&times;10<sup>(-\d+)</sup>),", rigid.readout.value)
    assert shown, rigid.readout.value  # rounding only: 0 or a few times 10^-16, not 0.000000
    assert shown.group(1) == "0" or float(f"{shown.group(2)}e{shown.group(3)}") < 1e-12


def test_rigid_explorer_extremes_and_bundle(rigid):
    check_extremes(rigid)
    check_bundle(rigid)


# -- 06 ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def lerp():
    return matrix_lerp_explorer(size=(3 * SMALL[0], SMALL[1]))


PERMUTATION = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


def test_lerped_matrix_shrinks_and_shears_the_mesh(lerp):
    set_controls(lerp, keys=list(lerp.presets)[0], u=0.5)
    half = 0.5 * (np.eye(3) + PERMUTATION)  # the lesson's example
    expect_pose(lerp, "lerp", half)
    assert "det = 0.250" in lerp.readout.value  # det((I + P) / 2) = 1/4
    nearest = Rotation.from_matrix(half).as_matrix()  # scipy: the nearest rotation
    expect_pose(lerp, "svd", nearest)
    cross = lerp.matrices()["cross"]
    assert np.allclose(cross @ cross.T, np.eye(3)) and np.linalg.det(cross) == pytest.approx(1)
    assert np.allclose(np.cross(cross[:, 0], half[:, 0]), 0.0)  # "cross" keeps a's direction
    expect_pose(lerp, "cross", cross)


def test_lerp_plot_shows_determinant_lengths_and_angles_with_a_cursor(lerp):
    set_controls(lerp, keys=list(lerp.presets)[1], u=0.25)
    u = np.linspace(0.0, 1.0, SAMPLES)
    R2 = Rotation.from_euler("y", 90.0, degrees=True).as_matrix()
    lerped = (1.0 - u)[:, None, None] * np.eye(3) + u[:, None, None] * R2
    assert np.allclose(lerp.lines["det"].get_ydata(), np.linalg.det(lerped))
    assert np.allclose(lerp.lines["a"].get_ydata(), np.linalg.norm(lerped[:, :, 0], axis=1))
    a, b = lerped[:, :, 0], lerped[:, :, 1]
    cosine = np.einsum("ij,ij->i", a, b) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
    assert np.allclose(lerp.lines["ab"].get_ydata(), np.degrees(np.arccos(cosine)))
    assert list(lerp.cursors[0].get_xdata()) == [0.25, 0.25]
    expect_pose(lerp, "lerp", 0.75 * np.eye(3) + 0.25 * R2)


def test_a_singular_lerp_shows_a_message_and_never_raises(lerp):
    singular = next(name for name in lerp.presets if "180" in name)
    set_controls(lerp, keys=singular, u=0.5)
    assert lerp.last_error is not None and "cannot be re-orthonormalized" in lerp.last_error
    assert lerp.viewer._actors[id(lerp.meshes["svd"])].visibility is False
    expect_pose(lerp, "lerp", np.diag([0.0, 1.0, 0.0]))  # the mesh collapses onto the y axis
    lerp.controls["u"].value = 0.3
    assert lerp.last_error is None
    assert lerp.viewer._actors[id(lerp.meshes["svd"])].visibility is True
    for value in (0.0, 1.0):
        lerp.controls["u"].value = value
        assert lerp.last_error is None
    check_bundle(lerp)


def test_an_angle_next_to_a_zero_length_column_is_undefined(lerp):
    rng = np.random.default_rng(6)
    for _ in range(20):  # the class: any column shorter than the tolerance, any matrix
        matrix = rng.normal(size=(3, 3))
        short = int(rng.integers(3))
        matrix[:, short] *= rng.choice([0.0, 1e-12, 1e-10])
        angles = column_angles(kf.orthonormality(matrix))
        norms = np.linalg.norm(matrix, axis=0)
        cos = [matrix[:, i] @ matrix[:, j] / max(norms[i] * norms[j], 1e-300) for i, j in PAIRS]
        for k, (i, j) in enumerate(PAIRS):
            if short in (i, j):
                assert np.isnan(angles[k]) and angle_text(angles[k]) == "undefined"
            else:  # the oracle: arccos of the normalized dot product
                assert angles[k] == pytest.approx(np.degrees(np.arccos(cos[k])), abs=1e-6)
    long = np.diag([ZERO_COLUMN * 10, 1.0, 1.0])  # just above the tolerance: measured
    assert np.allclose(column_angles(kf.orthonormality(long)), 90.0)
    singular = next(name for name in lerp.presets if "180" in name)
    set_controls(lerp, keys=singular, u=0.5)  # I -> 180 about y: columns a and c vanish
    assert "(c, a) = undefined, undefined, undefined" in lerp.readout.value
    assert "90.0" not in lerp.readout.value.split("angles (a, b)")[1]
    assert np.isnan(lerp.dots["right"].get_ydata()).all()  # no dot drawn at a made-up 90
    lerp.controls["u"].value = 0.3
    assert "undefined" not in lerp.readout.value


def test_your_own_keys_come_first_and_must_be_rotations():
    R2 = Rotation.from_euler("z", 60, degrees=True).as_matrix()
    explorer = matrix_lerp_explorer(np.eye(3), R2, u=1.0, size=(3 * 80, 60))
    assert explorer.controls["keys"].value == "your keys"
    expect_pose(explorer, "lerp", R2)
    with pytest.raises(ValueError, match="R must be a rotation"):
        matrix_lerp_explorer(np.eye(3), 2 * np.eye(3), size=(3 * 80, 60))


# -- 07 ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def angles():
    return angles_explorer(size=SMALL)


def test_the_lessons_example_step_by_step(angles):
    set_controls(angles, order="xyz", convention="fixed", angle0=10.0, angle1=45.0, angle2=90.0)
    steps = [[0, 0, 0], [10, 0, 0], [10, 45, 0], [10, 45, 90]]
    for step, partial in enumerate(steps):
        angles.controls["step"].value = step
        expected = Rotation.from_euler("xyz", partial, degrees=True).as_matrix()  # extrinsic
        expect_pose(angles, "mesh", expected)
    assert "R<sub>z</sub>(θ₃) R<sub>y</sub>(θ₂) R<sub>x</sub>(θ₁)" in angles.readout.value
    assert angles.controls["angle0"].description == "θ₁ (world x)"
    angles.controls["step"].value = 2  # the second turn is about the world y axis
    assert np.allclose(np.abs(np.asarray(angles.meshes["axis"].points)[:, 1]), 1.25)


@pytest.mark.parametrize("order", kf.AXIS_ORDERS)
def test_every_order_and_both_conventions_match_scipy(angles, order):
    values = [25.0, -70.0, 130.0]
    for convention, scipy_order in (("fixed", order), ("euler", order.upper())):
        set_controls(angles, order=order, convention=convention, angle0=values[0],
                     angle1=values[1], angle2=values[2], step=3)  # fmt: skip
        expected = Rotation.from_euler(scipy_order, values, degrees=True).as_matrix()
        expect_pose(angles, "mesh", expected)


def test_euler_steps_turn_about_the_moved_axes(angles):
    set_controls(angles, order="yxz", convention="euler", angle0=40.0, angle1=30.0,
                 angle2=60.0, step=2)  # fmt: skip
    yawed = Rotation.from_euler("Y", 40.0, degrees=True).as_matrix()
    assert np.allclose(angles.step_axis(2), yawed[:, 0])  # pitch about the yawed x axis
    line = np.asarray(angles.meshes["axis"].points)
    assert np.allclose(line[1] / np.linalg.norm(line[1]), yawed[:, 0], atol=1e-6)
    assert "R<sub>y</sub>(ψ) R<sub>x</sub>(θ)" in angles.readout.value  # yaw, pitch
    assert angles.controls["angle1"].description == "θ pitch (own x)"


def test_a_repeated_axis_order_is_refused_with_the_reason():
    with pytest.raises(ValueError, match=r"order 'xxy' turns about the x axis twice in a row"):
        angles_explorer(order="xxy", size=SMALL)


def test_angles_explorer_extremes_and_bundle(angles):
    angles.controls["step"].value = 3
    check_extremes(angles)
    check_bundle(angles)


def test_fixed_xyz_equals_euler_zyx_on_the_mesh():
    explorer = fixed_euler_explorer(size=WIDE)
    for order in ("xyz", "zxz", "yzx"):
        set_controls(explorer, order=order, angle0=10.0, angle1=45.0, angle2=90.0)
        expected = Rotation.from_euler(order, [10.0, 45.0, 90.0], degrees=True).as_matrix()
        expect_pose(explorer, "fixed", expected)
        expect_pose(explorer, "euler", expected)
        assert np.allclose(points(explorer, "fixed"), points(explorer, "euler"), atol=1e-12)
    check_extremes(explorer)
    check_bundle(explorer)


# -- 08 ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def gimbal():
    return gimbal_explorer(size=SMALL)


def test_gimbal_mesh_follows_yaw_pitch_roll(gimbal):
    set_controls(gimbal, angle0=30.0, angle1=20.0, angle2=-40.0)
    expected = Rotation.from_euler("YXZ", [30.0, 20.0, -40.0], degrees=True)
    expect_pose(gimbal, "mesh", expected.as_matrix())
    assert np.allclose(gimbal.rig.matrices[2], expected.as_matrix())


def test_the_gauge_shows_the_core_measure(gimbal):
    for pitch in (0.0, 20.0, 60.0, 89.0, 90.0):
        gimbal.controls["angle1"].value = pitch
        measure = float(kf.gimbal_lock_measure(gimbal.angles(), "yxz", kind="euler"))
        assert gimbal.gauge.value == pytest.approx(1.0 - measure)
    assert gimbal.gauge.value == pytest.approx(1.0) and gimbal.gauge.bar_style == "danger"


def sigma_min_by_scipy(degrees, order="yxz"):
    """The smallest singular value of J = [axis 1, axis 2 after turn 1, axis 3 after 1, 2]."""
    first = np.eye(3)["xyz".index(order[0])]
    turn1 = Rotation.from_euler(order[0], degrees[0], degrees=True)
    turn2 = Rotation.from_euler(order[1], degrees[1], degrees=True)
    second = turn1.apply(np.eye(3)["xyz".index(order[1])])
    third = (turn1 * turn2).apply(np.eye(3)["xyz".index(order[2])])
    jacobian = np.column_stack([first, second, third])
    return float(np.linalg.svd(jacobian, compute_uv=False).min())


def test_one_lock_scale_in_both_lesson_08_explorers(gimbal, euler_lerp):
    """0 = free, 1 = locked, said under the gauge and in both readouts."""

    def text(widget):
        return html.unescape(widget.value).replace("\xa0", " ")

    assert gimbal.gauge.description == "gimbal lock"
    shown, todo = [], [gimbal.view]
    while todo:  # every HTML text in the explorer's view
        widget = todo.pop()
        todo.extend(getattr(widget, "children", ()))
        if isinstance(getattr(widget, "value", None), str):
            shown.append(text(widget))
    scale = [label for label in shown if label.endswith(">0 = free, 1 = locked</div>")]
    assert len(scale) == 1, shown  # the gauge's own label, apart from the readout
    for pitch in (0.0, 45.0, 90.0):
        set_controls(gimbal, angle0=30.0, angle1=pitch, angle2=10.0)
        closeness = 1.0 - sigma_min_by_scipy([30.0, pitch, 10.0])
        assert gimbal.gauge.value == pytest.approx(closeness, abs=1e-9)
        assert f"= {closeness:.2f} (0 = free, 1 = locked)" in text(gimbal.readout)
    assert gimbal.gauge.value == pytest.approx(1.0)  # locked: the gauge is full
    through = next(name for name in euler_lerp.presets if "through lock" in name)
    set_controls(euler_lerp, keys=through, u=0.5)  # lerped pitch 90: locked
    assert "closeness to gimbal lock 1.00 (0 = free, 1 = locked)" in text(euler_lerp.readout)
    set_controls(euler_lerp, keys=through, u=0.0)  # pitch 45
    expected = 1.0 - sigma_min_by_scipy([0.0, 45.0, 0.0])
    assert f"closeness to gimbal lock {expected:.2f} (0 = free" in text(euler_lerp.readout)
    assert "measure" not in euler_lerp.readout.value


def test_at_pitch_90_yaw_and_roll_make_the_same_motion(gimbal):
    set_controls(gimbal, angle0=25.0, angle1=0.0, angle2=10.0)
    assert gimbal.measures()["axes_angle"] == pytest.approx(90.0)
    gimbal.controls["lock"].click()
    assert gimbal.controls["angle1"].value == 90.0
    found = gimbal.measures()
    assert found["axes_angle"] == pytest.approx(0.0, abs=1e-6)
    assert found["nudge_gap"] == pytest.approx(0.0, abs=1e-6)
    assert "<b>locked:</b>" in gimbal.readout.value
    # measured independently: yaw +10 degrees ends where roll -10 degrees ends
    yawed = Rotation.from_euler("YXZ", [35.0, 90.0, 10.0], degrees=True)
    rolled = Rotation.from_euler("YXZ", [25.0, 90.0, 0.0], degrees=True)
    assert (yawed.inv() * rolled).magnitude() == pytest.approx(0.0, abs=1e-7)


def test_gimbal_extremes_never_raise_and_bundle(gimbal):
    check_extremes(gimbal)
    set_controls(gimbal, angle0=180.0, angle1=90.0, angle2=-180.0)
    assert gimbal.last_error is None
    check_bundle(gimbal)


@pytest.fixture(scope="module")
def euler_lerp():
    return euler_interpolation_explorer(size=WIDE)


def scipy_paths(start, end, u, order="yxz"):
    """The Euler-angle lerp and the slerp between two keys, by scipy."""
    w = np.asarray(u, dtype=float)[..., None]
    lerped = Rotation.from_euler(order.upper(), (1 - w) * np.asarray(start) + w * np.asarray(end))
    keys = Rotation.from_euler(order.upper(), np.stack([start, end]))
    return lerped.as_matrix(), Slerp([0.0, 1.0], keys)(u).as_matrix()


@pytest.mark.parametrize("preset", range(4))
def test_euler_lerp_and_slerp_on_the_same_keys(euler_lerp, preset):
    name = list(euler_lerp.presets)[preset]
    for u in (0.0, 0.3, 1.0):
        set_controls(euler_lerp, keys=name, u=u)
        start, end = euler_lerp.presets[name]
        lerped, slerped = scipy_paths(start, end, u)
        expect_pose(euler_lerp, "euler-lerp", lerped)
        expect_pose(euler_lerp, "slerp", slerped)
    assert euler_lerp.last_error is None


def test_the_flip_turns_the_long_way_round(euler_lerp):
    set_controls(euler_lerp, keys=list(euler_lerp.presets)[0], u=0.5)
    text = euler_lerp.readout.value
    assert "the two orientations are 10.0&deg; apart" in text
    turned = float(text.split("Euler-angle lerp ")[1].split("&deg;")[0])
    assert turned > 150.0  # about 196 degrees of tumbling between keys 10 degrees apart
    nose_path = np.asarray(euler_lerp.paths["slerp"].points)
    start, end = euler_lerp.presets[list(euler_lerp.presets)[0]]
    _, slerped = scipy_paths(start, end, np.linspace(0, 1, SAMPLES))
    assert np.allclose(nose_path, slerped @ _nose(MESH), atol=1e-6)
    check_bundle(euler_lerp)


# -- 09 ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def compare():
    return interpolation_comparison_explorer(size=(4 * 80, 80))


def test_four_interpolations_of_the_same_keys(compare):
    name = list(compare.presets)[0]
    set_controls(compare, keys=name, u=0.4)
    start, end = compare.presets[name]
    keys = Rotation.from_euler("YXZ", np.stack([start, end])).as_matrix()
    lerped = 0.6 * keys[0] + 0.4 * keys[1]
    expect_pose(compare, "matrix-lerp", lerped)
    repaired = kf.reorthonormalize(lerped, "cross")
    expect_pose(compare, "matrix-lerp-reortho", repaired)
    euler, slerped = scipy_paths(start, end, 0.4)
    expect_pose(compare, "euler-lerp", euler)
    expect_pose(compare, "slerp", slerped)


def test_angular_speed_is_constant_only_for_slerp(compare):
    name = list(compare.presets)[0]
    set_controls(compare, keys=name, u=0.5)
    start, end = compare.presets[name]
    keys = Rotation.from_euler("YXZ", np.stack([start, end]))
    total = np.degrees((keys[0].inv() * keys[1]).magnitude())
    slerp_speed = compare.lines["slerp"].get_ydata()
    assert np.allclose(slerp_speed, total, rtol=1e-6)
    for method in ("matrix-lerp", "matrix-lerp-reortho", "euler-lerp"):
        speed = compare.lines[method].get_ydata()
        assert np.ptp(speed) > 10.0, method
    assert list(compare.cursor.get_xdata()) == [0.5, 0.5]


def test_comparison_presets_extremes_and_bundle(compare):
    for name in compare.presets:
        for u in (0.0, 0.5, 1.0):
            set_controls(compare, keys=name, u=u)
            assert compare.last_error is None, (name, u, compare.last_error)
    check_bundle(compare)


def test_orientation_path_is_the_keyframes_track():
    start, end = np.radians([10.0, 20.0, 30.0]), np.radians([-50.0, 60.0, 10.0])
    u = np.linspace(0.0, 1.0, 7)
    for method in ORIENTATION_METHODS.values():
        track = kf.Track("o", [0.0, 1.0], [start, end], interpolation=method, kind="orientation",
                         options={"order": "yxz", "convention": "euler"})  # fmt: skip
        assert np.allclose(orientation_path(start, end, u, method), track.matrices(u))


def test_callbacks_never_raise_into_the_notebook(gimbal, monkeypatch):
    def broken(angles, order, kind):
        raise ValueError("angles must be finite; angles[0] = nan")

    monkeypatch.setattr(kf.rotations, "gimbal_lock_measure", broken)
    gimbal.controls["angle0"].value = 12.0
    assert "angles must be finite" in gimbal.last_error
    assert "kfanim-error" in gimbal.status.value


def test_a_slider_moved_from_another_thread_updates_in_the_scenes_thread():
    import asyncio
    import threading

    async def main():
        explorer = gimbal_explorer(size=SMALL)
        updates = explorer.updates
        mover = threading.Thread(target=setattr, args=(explorer.controls["angle1"], "value", 60.0))
        mover.start()
        mover.join()
        assert explorer.updates == updates  # handed over, not run in the other thread
        await asyncio.sleep(0.05)
        assert explorer.updates == updates + 1 and explorer.last_error is None
        expected = Rotation.from_euler("YXZ", [30.0, 60.0, 0.0], degrees=True).as_matrix()
        expect_pose(explorer, "mesh", expected)
        explorer.viewer.close()

    asyncio.run(main())


def test_a_3d_explorers_plot_leaves_before_its_scene_is_rendered():
    """In the kernel, a canvas sends at the event loop's next turn; a 3D explorer's update runs
    in that loop's thread and renders its scene after updating its plot, so the plot's new
    picture waited for the render (30 ms in the browser). It now leaves first."""
    import asyncio

    from benchmarks._harness import connect_page

    async def order_of_events() -> list[str]:
        explorer = interpolation_comparison_explorer()
        events: list[str] = []
        canvas = explorer.figure.canvas
        connect_page(canvas)
        drawn = canvas.send
        canvas.send = lambda message, buffers=None: (
            events.append(message.get("type")) or drawn(message, buffers)
        )
        render = explorer.viewer._render_window
        explorer.viewer._render_window = lambda: (events.append("render"), render())[1]
        await asyncio.sleep(0)  # what the construction pushed
        events.clear()
        explorer.controls["u"].value = 0.3
        await asyncio.sleep(0)
        return events

    events = asyncio.run(order_of_events())
    assert "frame" in events and "render" in events, events
    assert events.index("frame") < events.index("render"), events
