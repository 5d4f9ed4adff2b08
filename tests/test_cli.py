"""``kfanim render``: frames written (read back with imageio), MP4 by suffix, bad input.

Renders are tiny (96x72, 4 fps) so the tests stay fast; the frame count is duration x fps.
"""

from __future__ import annotations

import io
import json
import math
import re
import subprocess
import sys

import imageio.v2 as imageio_v2
import imageio.v3 as iio
import numpy as np
import pytest

import kfanim as kf
from kfanim import cli, render

TINY = ["--fps", "4", "--size", "96x72"]


def expected_frames(animation, fps):
    return math.ceil(round(animation.duration * fps, 9))


def short_animation():
    track = kf.Track("position", [0.0, 1.0, 2.0], [[0, 0, 0], [1, 0.5, 0], [2, 0, 0]])
    return kf.Animation([track], fps=10.0, name="hop")


def test_render_without_options_uses_the_bundled_animation_and_mesh(tmp_path, capsys):
    out = tmp_path / "default.gif"
    assert cli.main(["render", str(out), *TINY]) == 0
    frames = iio.imread(out, index=None)
    assert frames.shape[:3] == (expected_frames(kf.default_animation(), 4), 72, 96)
    assert frames.shape[0] == 24  # the bundled 6 s animation at 4 fps
    assert len({frame.tobytes() for frame in frames}) == frames.shape[0]  # every frame differs
    captured = capsys.readouterr()
    assert "24/24 frames" in captured.err  # the progress bar
    assert f"wrote {out}" in captured.out
    assert not list(tmp_path.glob(".*partial*"))  # no temporary file left behind


def test_python_dash_m_kfanim_render_writes_the_file(tmp_path):
    save_path = tmp_path / "hop.json"
    kf.save_animation(short_animation(), save_path)
    out = tmp_path / "hop.gif"
    result = subprocess.run(
        [sys.executable, "-m", "kfanim", "render", str(out), "--animation", str(save_path), *TINY],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    assert iio.imread(out, index=None).shape[0] == 8  # 2 s at 4 fps
    assert "Traceback" not in result.stderr


def test_mp4_by_the_suffix(tmp_path):
    save_path = tmp_path / "hop.json"
    kf.save_animation(short_animation(), save_path)
    out = tmp_path / "hop.mp4"
    assert cli.main(["render", str(out), "--animation", str(save_path), *TINY]) == 0
    with open(out, "rb") as file:
        assert file.read(12)[4:8] == b"ftyp"  # an ISO media (MP4) file
    reader = imageio_v2.get_reader(out, format="FFMPEG")
    try:
        assert reader.count_frames() == 8
        assert reader.get_meta_data()["size"] == (96, 72)
    finally:
        reader.close()


def test_fps_defaults_to_the_animations(tmp_path):
    out = tmp_path / "hop.gif"
    render.render_animation(short_animation(), kf.default_mesh(), out, size=(32, 24))
    assert iio.imread(out, index=None).shape[0] == 20  # 2 s at the animation's 10 fps
    assert iio.immeta(out)["duration"] == 100  # ms per frame


def test_progress_is_reported_for_every_frame(tmp_path):
    calls = []
    render.render_animation(
        short_animation(),
        kf.default_mesh(),
        tmp_path / "p.gif",
        fps=3,
        size=(32, 24),
        progress=lambda done, total: calls.append((done, total)),
    )
    assert calls == [(k, 6) for k in range(1, 7)]


def test_text_progress_bar():
    stream = io.StringIO()
    bar = cli.TextProgress(stream, width=10)
    bar(5, 10)
    bar(10, 10)
    assert stream.getvalue() == "\r[#####.....]  5/10 frames\r[##########] 10/10 frames\n"


def test_camera_sees_every_posed_corner():
    animation, mesh = kf.default_animation(), kf.default_mesh()
    times = animation.frame_times(10)
    points = render.motion_points(animation, mesh, times)
    position, focus = render.camera_for(points, aspect=4 / 3, view_angle=30.0)
    towards = (position - focus) / np.linalg.norm(position - focus)
    right = np.cross([0.0, 1.0, 0.0], towards)
    right /= np.linalg.norm(right)
    up = np.cross(towards, right)
    relative = points - position
    depth = -(relative @ towards)
    assert (depth > 0).all()
    assert (np.abs(relative @ up) / depth <= np.tan(np.radians(15.0)) + 1e-9).all()
    assert (np.abs(relative @ right) / depth <= np.tan(np.radians(15.0)) * 4 / 3 + 1e-9).all()
    # every vertex of every frame lies inside the box of the posed corners
    poses = animation.pose(times)
    vertices = np.einsum("fij,nj->fni", poses[:, :3, :3], mesh.vertices) + poses[:, None, :3, 3]
    assert (vertices.reshape(-1, 3) >= points.min(axis=0) - 1e-9).all()
    assert (vertices.reshape(-1, 3) <= points.max(axis=0) + 1e-9).all()


# -- bad input ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["render", "out.gif", "--size", "96"], "expected WIDTHxHEIGHT such as 640x480"),
        (["render", "out.gif", "--size", "8x8"], "between 16 and 4096 pixels"),
        (["render", "out.gif", "--fps", "-2"], r"must lie between 0\.01 and 240 frames"),
        (["render", "out.gif", "--fps", "fast"], "expected a number of frames per second; got"),
        (["render", "out.gif", "--fps", "60"], r"a \.gif takes 0\.01 to 50 frames per second"),
        (["render", "out.png"], r"usage: kfanim render.*OUT must end in \.gif or \.mp4; got"),
        (["render"], "the following arguments are required: OUT"),
        (["paint", "out.gif"], "invalid choice: 'paint'"),
        ([], "the following arguments are required: COMMAND"),
    ],
)
def test_bad_arguments_exit_2_with_a_clear_message(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert "usage: kfanim" in err
    assert re.search(message, err, re.DOTALL), err
    assert not list(tmp_path.iterdir())


def test_help_exits_0(capsys):
    assert cli.main(["render", "--help"]) == 0
    assert "--animation FILE" in capsys.readouterr().out


def write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("option", "make", "message"),
    [
        ("--animation", lambda d: d / "missing.json", "missing.json: no such file"),
        (
            "--animation",
            lambda d: write(d / "broken.json", '{"format": "kfanim-anim'),
            "broken.json: invalid JSON",
        ),
        (
            "--animation",
            lambda d: write(
                d / "v9.json", json.dumps({**kf.default_animation().to_dict(), "version": 9})
            ),
            "v9.json",
        ),
        ("--mesh", lambda d: d / "missing.obj", "missing.obj"),
        (
            "--mesh",
            lambda d: write(d / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"),
            "bad.obj",
        ),
    ],
)
def test_bad_files_exit_1_naming_the_file(tmp_path, capsys, option, make, message):
    path = make(tmp_path)
    out = tmp_path / "out.gif"
    assert cli.main(["render", str(out), option, str(path), *TINY]) == 1
    err = capsys.readouterr().err
    assert err.startswith("kfanim render: error: ")
    assert message in err, err
    assert "Traceback" not in err
    assert not out.exists()


def test_a_missing_output_folder_exits_1(tmp_path, capsys):
    out = tmp_path / "no" / "such" / "folder" / "out.gif"
    assert cli.main(["render", str(out), *TINY]) == 1
    err = capsys.readouterr().err
    assert "does not exist" in err and "Traceback" not in err


def test_render_animation_validates_its_arguments(tmp_path):
    animation, mesh = short_animation(), kf.default_mesh()
    with pytest.raises(ValueError, match=r"path suffix must be one of '\.gif', '\.mp4'"):
        render.render_animation(animation, mesh, tmp_path / "a.avi")
    with pytest.raises(ValueError, match="fps must be a positive number; got 0.0"):
        render.render_animation(animation, mesh, tmp_path / "a.gif", fps=0)
    with pytest.raises(ValueError, match="size must lie between 16 and 4096"):
        render.render_animation(animation, mesh, tmp_path / "a.gif", size=(10, 4000))
    with pytest.raises(ValueError, match=r"size must be two integers \(width, height\)"):
        render.render_animation(animation, mesh, tmp_path / "a.gif", size=(10,))
    assert not list(tmp_path.iterdir())


def test_an_interrupted_render_leaves_no_file(tmp_path):
    def stop(done, total):
        if done == 3:
            raise KeyboardInterrupt

    out = tmp_path / "cut.gif"
    with pytest.raises(KeyboardInterrupt):
        render.render_animation(
            short_animation(), kf.default_mesh(), out, fps=4, size=(32, 24), progress=stop
        )
    assert list(tmp_path.iterdir()) == []  # neither the file nor its partial copy
