"""Lesson 10's shaping panel in JupyterLab at 1400x900, as a keyboard user meets it.

The lesson runs top to bottom in the session's JupyterLab (``servers.jupyter_lab``
serves every lesson beside the lab). Its panel fits the screen, its three
sliders are named by their labels and read out with their units (the shaper slider
reads "ZV", not a number); an arrow key on the true stiffness changes the readouts to
the core's figures for the new joint and redraws the chart; the shaper slider steps to
ZVD and the readouts show its three impulses, and the focus stays on it while the
panel is laid out again for ZVD's chart.
"""

from __future__ import annotations

import pytest
from servers import wait_for_panel

import flexjoint as fj

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(300)]

LESSON = "10_move_without_ringing.ipynb"
VIEWPORT = {"width": 1400, "height": 900}


def _readouts(page) -> str:
    return page.locator(".fj-panel .fj-readout-box").inner_text()


def _wait_for_readout(page, text):
    page.wait_for_function(
        "(v) => document.querySelector('.fj-panel .fj-readout-box').textContent.includes(v)",
        arg=text, timeout=15_000)


def _chart_pixels(page) -> str:
    """The first chart's canvas as a data URL (changes whenever uPlot redraws it differently)."""
    return page.evaluate("() => document.querySelector('.fj-panel canvas').toDataURL()")


def test_shaping_panel_slider_changes_chart_and_readouts(notebook):
    page = notebook(LESSON, wait=wait_for_panel, viewport=VIEWPORT)
    panel = page.locator(".fj-panel").first
    panel.scroll_into_view_if_needed()
    box = panel.bounding_box()
    assert box["height"] <= 900 - 150 and box["width"] <= 1400 - 300, box

    labels = page.evaluate("""() => [...document.querySelectorAll('.fj-panel input[type=range]')]
        .map(s => [document.querySelector(`label[for="${s.id}"]`).textContent,
                   s.getAttribute('aria-valuetext')])""")
    assert labels == [["assumed k (N m/rad)", "8.0 N m/rad"], ["true k (N m/rad)", "8.0 N m/rad"],
                      ["shaper", "ZV"]]
    assert "0.7139 / 0.2861" in _readouts(page) and "0.1463" in _readouts(page)

    # one arrow key on the true stiffness: 8.0 -> 8.5 N m/rad
    before = _chart_pixels(page)
    frame = int(page.locator(".fj-panel .fj-live").get_attribute("data-frame"))
    page.locator(".fj-panel .fj-slider-k_true input").focus()
    page.keyboard.press("ArrowRight")
    joint = fj.Joint(k=8.0, c=0.2)
    share = fj.fmt(100 * float(fj.shaper_sensitivity(joint, "zv", 8.5 / 8.0)), 2)
    _wait_for_readout(page, fj.fmt(fj.Joint(k=8.5, c=0.2).damped_frequency_hz, 4))
    _wait_for_readout(page, share)
    page.wait_for_function(
        "(n) => Number(document.querySelector('.fj-panel .fj-live').dataset.frame) > n",
        arg=frame, timeout=15_000)
    assert page.locator(".fj-panel .fj-slider-k_true input").get_attribute(
        "aria-valuetext") == "8.5 N m/rad"
    assert "k = 8.5 N m/rad" in page.locator(".fj-panel .fj-description").first.inner_text()
    assert _chart_pixels(page) != before

    # the shaper slider steps through its named options
    page.locator(".fj-panel .fj-slider-kind input").focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function("() => document.querySelector('.fj-panel .fj-slider-kind input')"
                           ".getAttribute('aria-valuetext') === 'ZVD'", timeout=15_000)
    _wait_for_readout(page, "0.5097 / 0.4085 / 0.0818")
    assert "0.2927" in _readouts(page)
    # ZVD has another chart key, so the view was laid out again: the focus stays on
    # the slider, and the next arrow key goes on from there
    assert page.evaluate("() => document.activeElement.closest('.fj-slider-kind') !== null")
    page.keyboard.press("ArrowLeft")
    page.wait_for_function("() => document.querySelector('.fj-panel .fj-slider-kind input')"
                           ".getAttribute('aria-valuetext') === 'ZV'", timeout=15_000)
    _wait_for_readout(page, "0.7139 / 0.2861")
    assert not page.page_errors, page.page_errors
