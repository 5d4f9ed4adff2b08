"""Readable in a real JupyterLab and chromium: no control label cut off ("number of ke..."),
lesson 08's angle sliders kept together (never one alone on a second row), lesson 09's gauge
says what its ends mean, right under it.

Measured in the page, in the font chromium really uses: an element whose text is wider than
its box (``scrollWidth > clientWidth``) shows an ellipsis. ``assert_readable`` runs right after
Run All Cells, in the browser test of each lesson with explorers that had cut labels (04,
06-10): one run of the notebook for both (a notebook run is most of a browser test's time).
"""

from __future__ import annotations

# Every visible control label and toggle button: cut off when its text is wider than its box.
CUT_LABELS_JS = """() => {
    const selector = '.widget-label, .jupyter-widget-label, .widget-toggle-button, '
        + '.jupyter-widget-toggle-button, .widget-button, .jupyter-button';
    const cut = [];
    for (const el of document.querySelectorAll(selector)) {
        if (!el.offsetParent || !el.textContent.trim()) continue;
        if (el.scrollWidth > el.clientWidth + 1) {
            cut.push(`${el.textContent.trim()} (${el.scrollWidth} > ${el.clientWidth} px)`);
        }
    }
    return cut;
}"""

# The left and top of the sliders labelled theta_1, theta_2, theta_3 of every FixedEuler explorer.
ANGLE_SLIDERS_JS = """() => {
    const boxes = [];
    for (const el of document.querySelectorAll('.widget-slider, .jupyter-widget-slider')) {
        const label = el.querySelector('.widget-label, .jupyter-widget-label');
        const text = label ? label.textContent.trim() : '';
        if (['\u03b8\u2081', '\u03b8\u2082', '\u03b8\u2083'].includes(text)) {
            const r = el.getBoundingClientRect();
            boxes.push({text, left: Math.round(r.left), top: Math.round(r.top)});
        }
    }
    return boxes;
}"""


def assert_readable(page, shots, notebook: str) -> None:
    """After Run All Cells of ``notebook``: no visible control label is cut off, and the
    lesson's own layout checks (08: the angle sliders in one column; 09: the gauge's scale)."""
    page.wait_for_timeout(1000)
    shots.take(page, "run-all")
    cut = page.evaluate(CUT_LABELS_JS)
    if notebook.startswith("08"):
        boxes = page.evaluate(ANGLE_SLIDERS_JS)
        assert len(boxes) >= 3, boxes
        for first in range(0, len(boxes) - 2, 3):  # theta_1, theta_2, theta_3 of one explorer
            one, two, three = boxes[first : first + 3]
            assert one["left"] == two["left"] == three["left"], boxes  # one column
            assert one["top"] < two["top"] < three["top"], boxes
        explorer = page.locator(".kfanim-explorer").filter(has_text="fixed order").first
        explorer.scroll_into_view_if_needed()
        shots.take(explorer, "fixed-euler-controls")
    if notebook.startswith("09"):  # the gauge says what its 0 and 1 mean, beside it
        gimbal = page.locator(".kfanim-explorer").filter(has_text="pitch to 90").first
        gimbal.scroll_into_view_if_needed()
        scale = gimbal.get_by_text("0\u00a0=\u00a0free, 1\u00a0=\u00a0locked").first
        assert scale.is_visible()
        gauge = gimbal.locator(".widget-hprogress, .jupyter-widget-hprogress").first
        below = scale.bounding_box()["y"] - gauge.bounding_box()["y"]
        assert 0 < below < 60, below  # right under the gauge
        shots.take(gimbal, "gimbal-gauge")
    assert cut == [], f"control labels cut off: {cut}"
