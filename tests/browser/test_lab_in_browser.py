"""What a student sees: the lab in JupyterLab and as a Voila page, in headless Chromium.

Expected figures are the seed lesson's printed values; the stiffness step
is checked against :class:`flexjoint.Joint` computed here.
"""

from __future__ import annotations

import re

import pytest
from servers import (
    readout,
    settle,
)

import flexjoint as fj
from flexjoint.lessons.lab import panel_view

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(240)]

SEED_DEFAULT = {"theta": "-0.029382", "q": "0.032345", "twist": "-0.061727",
                "transmitted_torque": "-0.493818", "natural_frequency_hz": "3.558813",
                "stored_energy": "0.040000"}
SEED_DAMPED = {"twist": "-0.016094", "transmitted_torque": "-0.337821"}
LAB = "07_lab.ipynb"


def _charts_drawn(page) -> dict:
    """Count the lab's canvases and how many of them hold non-white pixels."""
    return page.evaluate("""() => {
        const canvases = [...document.querySelectorAll('.fj-lab .fj-charts canvas')];
        const inked = canvases.filter(c => {
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i+1] < 200 || d[i+2] < 200) return true;
            return false;
        }).length;
        const titles = [...document.querySelectorAll('.fj-lab .fj-chart-title')].map(e => e.textContent);
        const described = [...document.querySelectorAll('.fj-lab .fj-plot-description')]
            .filter(e => e.textContent.length > 40).length;
        return {canvases: canvases.length, inked, titles, described};
    }""")


def _static_copy_hidden(page) -> dict:
    """The copy saved for readers without a kernel: present in the page, but not shown."""
    return page.evaluate("""() => {
        const blocks = [...document.querySelectorAll('.fj-static-view')];
        const pngs = [...document.querySelectorAll('img')].filter(
            i => i.src.startsWith('data:image/png') && i.offsetParent !== null);
        return {blocks: blocks.length, shown: blocks.filter(b => b.offsetParent !== null).length,
                pngs: pngs.length};
    }""")


def _step_stiffness(page) -> str:
    """Press -> on the lab's k slider (8 -> 8.5 N m/rad); wait for and return the new frequency."""
    page.locator(".fj-lab .fj-slider-k input").first.focus()
    page.keyboard.press("ArrowRight")
    expected = fj.fmt(fj.Joint(k=8.5).natural_frequency_hz)
    page.wait_for_function(
        "(v) => document.querySelector('.fj-lab .fj-readouts [data-key=natural_frequency_hz]')"
        ".textContent.trim() === v", arg=expected, timeout=10_000)
    return expected


def _student_checks(page):
    settle(page)
    # The live lab replaces its static copy: the PNG in its own output is not drawn,
    # and the readout block saved after it is hidden by the lab's CSS.
    assert _static_copy_hidden(page) == {"blocks": 1, "shown": 0, "pngs": 0}
    for key, value in SEED_DEFAULT.items():
        assert readout(page, key) == value, key
    charts = _charts_drawn(page)
    assert charts["canvases"] == 3 and charts["inked"] == 3 and charts["described"] == 3, charts
    assert charts["titles"] == ["Spring twist", "Motor and load angles",
                                "Stored energy and the work done"]

    page.locator(".fj-lab .fj-preset-damped").first.click()
    page.wait_for_function(
        "() => document.querySelector('.fj-lab .fj-readouts [data-key=twist]')"
        ".textContent.trim() === '-0.016094'", timeout=10_000)
    settle(page)
    for key, value in SEED_DAMPED.items():
        assert readout(page, key) == value, key
    assert page.locator(".fj-lab .fj-live").first.get_attribute("data-cursor") == "0.10"

    before = readout(page, "natural_frequency_hz")
    expected = _step_stiffness(page)
    assert before == "3.558813" and readout(page, "natural_frequency_hz") == expected
    assert not page.page_errors, page.page_errors


def _lab(notebook):
    """The session's opened lab, put back to its starting state (the Reset button)."""
    page = notebook(LAB)
    settle(page)
    frame = int(page.locator(".fj-lab .fj-live").first.get_attribute("data-frame"))
    page.locator(".fj-lab .fj-preset-reset").first.click()
    page.wait_for_function(
        "(n) => Number(document.querySelector('.fj-lab .fj-live').dataset.frame) > n",
        arg=frame, timeout=10_000)
    settle(page)
    assert readout(page, "twist") == SEED_DEFAULT["twist"]
    return page


def test_lab_in_jupyterlab(notebook, browser):
    _, blocked = browser
    page = notebook(LAB)             # opened here, for the first time in the session
    _student_checks(page)
    assert blocked == [], f"JupyterLab page tried to leave 127.0.0.1: {blocked}"


def test_burst_of_key_presses_ends_on_the_final_value(notebook):
    page = _lab(notebook)
    handle = page.locator(".fj-lab .fj-slider-k input").first
    handle.focus()
    for _ in range(20):
        page.keyboard.press("ArrowRight")
    settle(page, quiet_ms=600)
    shown_k = page.locator(".fj-lab .fj-slider-k .fj-shown").first.inner_text().strip()
    assert shown_k == "18.0"
    assert readout(page, "natural_frequency_hz") == fj.fmt(fj.Joint(k=18).natural_frequency_hz)
    image = page.evaluate("() => document.querySelector('.fj-lab .fj-charts canvas').toDataURL()")
    # Step away and back: a fresh render of k = 18 must be pixel-identical.
    page.keyboard.press("ArrowLeft")
    page.keyboard.press("ArrowRight")
    settle(page, quiet_ms=600)
    again = page.evaluate("() => document.querySelector('.fj-lab .fj-charts canvas').toDataURL()")
    assert image == again


def test_a_move_rewrites_only_the_readouts_that_change(notebook):
    # The readouts box is an aria-live region: replacing all of it on every key
    # press makes a screen reader read the whole box (note included) again.
    page = _lab(notebook)
    before = page.evaluate("""() => {
        const box = document.querySelector('.fj-lab .fj-readout-box');
        const nodes = [...box.querySelectorAll('*')];
        nodes.forEach((n, i) => { n.__fjMark = i; });
        return {count: nodes.length,
                texts: nodes.map(n => n.children.length ? null : n.textContent)};
    }""")
    _step_stiffness(page)
    settle(page)
    after = page.evaluate("""() => {
        const box = document.querySelector('.fj-lab .fj-readout-box');
        const nodes = [...box.querySelectorAll('*')];
        return {marks: nodes.map(n => n.__fjMark), atomic: [...box.querySelectorAll(
                    '.fj-readout, tr')].map(r => r.getAttribute('aria-atomic')),
                texts: nodes.map(n => n.children.length ? null : n.textContent)};
    }""")
    assert after["marks"] == list(range(before["count"])), "readout elements were replaced"
    changed = [i for i, (a, b) in enumerate(zip(before["texts"], after["texts"])) if a != b]
    assert changed and len(changed) < before["count"] // 2, changed   # the values, not the labels
    assert set(after["atomic"]) == {"true"}       # a changed value is read with its label
    assert not page.page_errors, page.page_errors


def _values(page) -> dict:
    """The lab's slider values as the page shows them (each slider's shown text)."""
    return page.evaluate("""() => Object.fromEntries([...document.querySelectorAll(
        '.fj-lab .fj-control')].map(row => [row.className.match(/fj-slider-(\\S+)/)[1],
        Number(row.querySelector('.fj-shown').textContent)]))""")


def _python_readouts(page) -> dict:
    """What Python's lab view shows at the page's values: {readout key: text}."""
    html = panel_view(**_values(page)).readouts_html
    return dict(re.findall(r'data-key="(\w+)">([^<]*)<', html))


def _seen_in_the_event(page, event, selector, act):
    """The readouts' text inside the first `event` on `selector` that `act()` causes."""
    page.evaluate("""([event, selector]) => {
        const target = document.querySelector(selector);
        const box = document.querySelector('.fj-lab .fj-readout-box');
        window.__fjSeen = null;
        target.addEventListener(event, () => { window.__fjSeen = box.textContent; },
                                {once: true});
    }""", [event, selector])
    act()
    page.wait_for_function("() => window.__fjSeen !== null", timeout=10_000)
    return page.evaluate("() => window.__fjSeen")


def test_every_slider_event_is_answered_in_its_own_task(notebook):
    # The browser computes (lab.js): whatever moves a slider -- a key, a page jump, the
    # ends, a drag, a preset, Reset -- shows its readouts inside that event, before the page
    # could handle any kernel message; they are what Python's lab view gives there.
    page = _lab(notebook)
    k = ".fj-lab .fj-slider-k input"
    events = [("ArrowRight", "input", k), ("PageUp", "input", k), ("End", "input", k),
              ("Home", "input", k)]
    for key, event, selector in events:
        page.locator(selector).focus()
        seen = _seen_in_the_event(page, event, selector, lambda: page.keyboard.press(key))
        want = _python_readouts(page)
        assert want["natural_frequency_hz"] in seen, (key, _values(page))
        assert readout(page, "natural_frequency_hz") == want["natural_frequency_hz"], key
    assert _values(page)["k"] == 1.0                           # Home: the slider's low end
    # a 25 px drag of the replay time, then a preset and Reset (buttons)
    box = page.locator(".fj-lab .fj-slider-time input").bounding_box()
    y = box["y"] + box["height"] / 2
    x = box["x"] + box["width"] * 0.1

    def drag():
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + 25, y, steps=5)
        page.mouse.up()

    seen = _seen_in_the_event(page, "input", ".fj-lab .fj-slider-time input", drag)
    settle(page)
    assert _values(page)["time"] > 0.1 and readout(page, "twist") == _python_readouts(page)["twist"]
    for button in ("damped", "reset"):
        selector = f".fj-lab .fj-preset-{button}"
        seen = _seen_in_the_event(page, "click", selector,
                                  lambda: page.locator(selector).first.click())
        want = _python_readouts(page)
        assert want["twist"] in seen and want["transmitted_torque"] in seen, button
    assert readout(page, "twist") == SEED_DEFAULT["twist"]     # Reset: the free release
    assert not page.page_errors, page.page_errors


def test_reset_after_moving_only_a_speed_redraws_the_charts(notebook):
    # New curves under the same description and cursor: the charts must still be redrawn.
    page = _lab(notebook)
    start = page.evaluate("() => document.querySelector('.fj-lab canvas').toDataURL()")
    page.locator(".fj-lab .fj-slider-theta_dot0 input").first.focus()
    page.keyboard.press("ArrowRight")
    settle(page)
    moved = page.evaluate("() => document.querySelector('.fj-lab canvas').toDataURL()")
    frame = int(page.locator(".fj-lab .fj-live").first.get_attribute("data-frame"))
    page.locator(".fj-lab .fj-preset-reset").first.click()
    page.wait_for_function(
        "(n) => Number(document.querySelector('.fj-lab .fj-live').dataset.frame) > n",
        arg=frame, timeout=10_000)
    settle(page)
    assert moved != start
    assert page.evaluate("() => document.querySelector('.fj-lab canvas').toDataURL()") == start
    assert not page.page_errors, page.page_errors


def test_lab_as_voila_page_offline(browser, voila_page):
    _, blocked = browser
    page = voila_page
    page.set_viewport_size({"width": 1400, "height": 2200})  # the context's own size
    # The static report is the notebook's last output: every cell has run.
    page.wait_for_function("() => [...document.querySelectorAll('pre')]"
                           ".some(p => p.textContent.includes('Energy balance residual'))",
                           timeout=60_000)
    assert page.locator(".jp-CodeMirrorEditor, .cm-editor").count() == 0, "code is visible"
    assert "import Lab" not in page.inner_text("body"), "code is visible"
    _student_checks(page)
    # Every request that would leave the machine was aborted, and the lab still
    # worked. Voila's template links Font Awesome CSS from a CDN; its bundle
    # already carries the fonts and the lab uses no icons, so that is all it may try.
    print("blocked requests:", blocked)
    assert all("fontawesome" in url or "font-awesome" in url for url in blocked), blocked
