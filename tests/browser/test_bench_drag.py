"""The browser benchmark's generated drag (``benchmarks.bench_browser.DRAG_JS``), on a page of
its own: where its moves go, and how it counts the values a dragged slider shows.

A slider drag that offers fewer new values per second than its target cannot meet it, whatever
the explorer does (03's tension slider has steps of 0.05: a sine over two thirds of its track
offered ~34 new values a second). So a slider is swept at constant speed (a triangle wave)
over most of its track, and the values it showed are counted.
"""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import bench_browser as bb

# A stand-in slider: the readout shows the pointer's x snapped to steps of 20 px; every move's
# x and time are kept.
PAGE = """<!doctype html><body style="margin:0">
<div class="widget-slider" style="position:absolute;left:100px;top:100px;width:400px;height:30px">
  <div class="noUi-handle" style="width:20px;height:30px;background:#888"></div>
  <div class="widget-readout">0</div>
</div>
<div id="plain" style="position:absolute;left:100px;top:300px;width:400px;height:100px"></div>
<script>
  window.moves = [];
  const record = (event) => {
    // the event's own time: when the drag script made it (a listener can run much later)
    window.moves.push([event.clientX, event.clientY, event.timeStamp]);
    const readout = document.querySelector('.widget-readout');
    if (event.target.closest('.widget-slider')) {
      readout.textContent = String(Math.round(event.clientX / 20));
    }
  };
  document.addEventListener('pointermove', record);
</script></body>"""


def _drag(page, press, center, swing, triangle, seconds=1.5):
    args = [*press, *center, *swing, bb.DRAG_PERIOD_MS, seconds * 1000.0, triangle]
    start, end, moves, values = page.evaluate(bb.DRAG_JS, args)
    recorded = np.array(page.evaluate("window.moves.splice(0)"), dtype=float)
    return start, end, moves, values, recorded


def test_a_slider_is_swept_at_constant_speed_and_its_new_values_are_counted(page):
    page.set_content(PAGE)
    center, swing = (300.0, 115.0), (bb.SLIDER_SWING * 400.0, 0.0)
    start, end, moves, values, xy = _drag(page, (110.0, 115.0), center, swing, triangle=True)
    assert end - start >= 1500.0 and moves == len(xy) > 20
    x, t = xy[:, 0], xy[:, 2] - start
    # A triangle of amplitude dx about the centre, rising from it: x(t) is known exactly.
    phase = (t / bb.DRAG_PERIOD_MS + 0.25) % 1.0
    wave = np.where(phase < 0.5, 4 * phase - 1, 3 - 4 * phase)
    # The event is made a moment after its position was computed, and on a busy machine a
    # moment can be long: most moves within 1 px, the median within 0.5 px (a sine of the same
    # swing is up to 38 px away from this triangle, 27 px in the median)
    off = np.abs(x - (center[0] + swing[0] * wave))
    assert np.mean(off <= 1.0) >= 0.9 and np.median(off) <= 0.5
    assert np.all(np.abs(x - center[0]) <= swing[0] + 1e-6) and np.ptp(x) > 1.6 * swing[0]
    # Constant speed: between turns, a move's distance is proportional to its time.
    speed = np.abs(np.diff(x)) / np.diff(t)
    assert np.median(speed) == pytest.approx(4 * swing[0] / bb.DRAG_PERIOD_MS, rel=0.05)
    # The values counted are the readout's changes after each move.
    readouts = np.round(x / 20).astype(int)
    assert values == int(np.count_nonzero(np.diff(np.concatenate([[0], readouts]))))
    assert 0 < values < moves


def test_a_sine_drag_on_a_canvas_counts_no_values(page):
    page.set_content(PAGE)
    center, swing = (300.0, 350.0), (0.0, -25.0)
    start, _end, moves, values, xy = _drag(page, center, center, swing, triangle=False)
    assert values == -1 and moves == len(xy) > 20  # not a slider: nothing to count
    t = xy[:, 2] - start
    expected = center[1] + swing[1] * np.sin(2 * np.pi * t / bb.DRAG_PERIOD_MS)
    off = np.abs(xy[:, 1] - expected)
    assert np.mean(off <= 0.5) >= 0.9 and np.median(off) <= 0.25
    assert np.allclose(xy[:, 0], center[0])


def test_the_machine_probes_measure_the_page_and_the_cpu(page):
    page.set_content(PAGE)
    idle = page.evaluate(bb.IDLE_FRAMES_JS, 500)
    assert 5.0 < idle < 250.0  # headless chromium draws at about 60 frames a second
    small, large = bb.cpu_loop_ms(2_000, 3), bb.cpu_loop_ms(400_000, 3)
    assert 0.0 < small < large  # 200 times the work takes longer
