"""Sampling a key-framed animation: ``Animation.sample`` against one frame at a time.

A 50-key animation with every kind of track (position by Catmull-Rom and an extra 3-D avar in
each of the other vector interpolations, orientation in each of the four modes, a per-axis
scale and a scalar avar) is sampled at 60 fps for 10 minutes of animation (36,000 frames;
``quick=True``: 10 s, 600 frames). kfanim: ``sample(60)``, every track evaluated for all frames
in one vectorized call. Reference: the same poses and avars computed one frame at a time,
``pose(t)`` and ``avars(t)`` in a Python loop (it evaluates the pose tracks twice per frame,
as user code would). Target: ratio well below 1 (0.05).
"""

from __future__ import annotations

import numpy as np

from kfanim.keyframes import Animation, Track

from ._harness import Comparison, median_time

KEYS = 50
FPS = 60.0


def _times(rng: np.random.Generator, duration: float) -> np.ndarray:
    """KEYS key times from 0 to ``duration``, unevenly spaced."""
    steps = rng.uniform(0.5, 1.5, KEYS - 1)
    return np.concatenate([[0.0], np.cumsum(steps) / steps.sum() * duration])


def benchmark_animation(duration: float, seed: int = 2024) -> Animation:
    """The animation sampled here: every vector interpolation, every orientation mode."""
    rng = np.random.default_rng(seed)
    times = _times(rng, duration)
    path = np.cumsum(rng.normal(size=(KEYS, 3)), axis=0)
    angles = np.cumsum(rng.normal(scale=0.3, size=(KEYS, 3)), axis=0)
    tracks = [Track("position", times, path, "catmull-rom")]
    for name in Track.INTERPOLATIONS["vector"]:
        if name == "catmull-rom":
            continue
        options = {"tangents": rng.normal(size=(KEYS, 3))} if name == "hermite" else {}
        if name == "kochanek-bartels":
            options = {"tension": 0.2, "continuity": -0.1, "bias": 0.3}
        tracks.append(Track(f"path-{name}", times, path, name, options=options))
    tracks.append(Track("orientation", times, angles, "slerp"))
    for mode in Track.INTERPOLATIONS["orientation"]:
        if mode != "slerp":
            tracks.append(Track(f"orientation-{mode}", times, angles, mode, "orientation"))
    tracks.append(Track("scale", times, rng.uniform(0.5, 1.5, size=(KEYS, 3)), "linear"))
    tracks.append(Track("throttle", times, rng.uniform(0.0, 1.0, KEYS), "catmull-rom"))
    return Animation(tracks, fps=FPS, name="benchmark")


def per_frame(animation: Animation, fps: float):
    """The reference: every frame's pose and avars, one frame at a time."""
    times = animation.frame_times(fps)
    poses = np.empty((times.size, 4, 4))
    avars = []
    for k, t in enumerate(times):
        poses[k] = animation.pose(t)
        avars.append(animation.avars(t))
    return times, poses, avars


def run(quick: bool = False) -> list[Comparison]:
    """One row: ``sample(60)`` vs a per-frame loop over 36,000 frames (quick: 600).

    The loop takes about a minute for 36,000 frames, so it runs once (a warm-up would not
    change a minute-long loop); ``sample`` is the median of 5 runs after a warm-up.
    """
    duration = 10.0 if quick else 600.0
    animation = benchmark_animation(duration)
    frames = animation.frame_times(FPS).size
    name = (
        f"Animation.sample, {KEYS} keys, {len(animation.tracks)} tracks, {frames} frames "
        f"at {FPS:g} fps"
    )
    ours = median_time(lambda: animation.sample(FPS), repeat=3 if quick else 5)
    reference = median_time(lambda: per_frame(animation, FPS), repeat=1, warmup=0)
    return [Comparison(name, ours, "per-frame loop pose(t) + avars(t)", reference, target=0.05)]


if __name__ == "__main__":
    for row in run(quick=True):
        print(
            f"{row.name}: {row.kfanim_s * 1e3:.1f} ms vs {row.reference_s * 1e3:.1f} ms "
            f"({row.reference}); ratio {row.ratio:.4f}"
        )
