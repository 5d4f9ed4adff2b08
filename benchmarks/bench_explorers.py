"""Explorer latency: from a slider change (setting ``.value``) to a finished redraw.

"Finished" means the Agg rendering is done and the frame is encoded for the browser: each
canvas is first given a page that draws and acknowledges every frame at once
(``_harness.connect_page``), so a blit also encodes and sends the picture as it does in
JupyterLab. The
slider values sweep back and forth as a student's drag does. Target: median <= 16 ms (one
frame at 60 Hz).
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Latency, connect_page, latency

TARGET_MS = 16.0


def _live(explorer):
    """Give the canvas a page that keeps up (every frame is encoded and sent)."""
    connect_page(explorer.figure.canvas)
    explorer.update(full=True)
    return explorer


def _sweep(low: float, high: float, count: int = 24) -> np.ndarray:
    """Values from low to high and back, like a slider dragged to and fro."""
    there = np.linspace(low, high, count)
    return np.concatenate([there, there[-2:0:-1]])


def _cases():
    from kfanim import widgets

    def bspline():
        explorer = widgets.bspline_explorer()
        explorer.controls["mode"].value = "moved"
        return explorer

    def counts():
        up = np.arange(3, 16)
        return np.concatenate([up, up[-2:0:-1]])

    return [
        ("avars explorer: time", widgets.avars_explorer, "t", _sweep(0.0, 5.0)),
        ("linear explorer: time", widgets.linear_explorer, "t", _sweep(0.0, 4.0)),
        ("hermite explorer: u", widgets.hermite_explorer, "u", _sweep(0.0, 1.0)),
        ("hermite explorer: key value", widgets.hermite_explorer, "value", _sweep(1.0, 2.0)),
        ("hermite explorer: tangent scale", widgets.hermite_explorer, "scale", _sweep(0.5, 1.5)),
        ("catmull-rom explorer: key time", widgets.catmull_rom_explorer, "time", _sweep(1.5, 2.5)),
        (
            "catmull-rom explorer: tension",
            widgets.catmull_rom_explorer,
            "tension",
            _sweep(-0.5, 0.5),
        ),
        ("polynomial explorer: keys", widgets.polynomial_explorer, "count", counts()),
        ("bezier explorer: u", widgets.bezier_explorer, "u", _sweep(0.0, 1.0)),
        ("bspline explorer: knot", bspline, "knot", _sweep(0.3, 0.7)),
        (
            "local/global explorer: key value",
            widgets.local_global_explorer,
            "value",
            _sweep(0.5, 2.5),
        ),
    ]


def _drag_case(explorer, steps: int) -> Latency:
    """Mouse drag of a Hermite key: one motion event -> finished redraw."""
    from matplotlib.backend_bases import MouseEvent

    ax = explorer.axes["curve"]
    canvas = explorer.figure.canvas

    def send(kind, x, y, button=None):
        px, py = ax.transData.transform((x, y))
        canvas.callbacks.process(kind, MouseEvent(kind, canvas, px, py, button=button))

    send("button_press_event", explorer.times[1], explorer.values[1], button=1)
    path = _sweep(1.0, 1.8)

    def step(i):
        send("motion_notify_event", explorer.times[1], path[i % path.size])

    row = latency("hermite explorer: mouse drag of a key", step, n=steps, target_ms=TARGET_MS)
    send("button_release_event", explorer.times[1], explorer.values[1], button=1)
    return row


def run(quick: bool = False) -> list:
    """One Latency row per explorer control (median and 95th percentile, ms)."""
    from kfanim import widgets

    steps = 4 if quick else 60
    rows = []
    made = {}  # one explorer per factory: its controls are measured one after the other
    for name, factory, control, values in _cases():
        if factory not in made:
            made[factory] = _live(factory())
        explorer = made[factory]
        widget = explorer.controls[control]

        def step(i, widget=widget, values=values):
            widget.value = values[i % values.size].item()

        rows.append(latency(name, step, n=steps, target_ms=TARGET_MS, warmup=1 if quick else 3))
        if explorer.last_error is not None:  # a benchmark that hit a bad state is no benchmark
            raise RuntimeError(f"{name}: the explorer showed an error: {explorer.last_error}")
    rows.append(_drag_case(made[widgets.hermite_explorer], steps))
    return rows


if __name__ == "__main__":  # pragma: no cover
    for row in run():
        print(
            f"{row.name:40s} median {row.median_ms:6.2f} ms  p95 {row.p95_ms:6.2f} ms"
            f"  {'ok' if row.met else 'SLOW'}"
        )
