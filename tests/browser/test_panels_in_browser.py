"""Lesson panels as a student (and a screen-reader or keyboard user) meets them, in Chromium.

Lesson 03's panel in JupyterLab at 1400x900: it fits the screen, its sliders are
long enough, named by their labels and read out with their units, one Tab stop
each, with a visible focus ring; a key press changes readouts and chart; the
static copy saved for GitHub is hidden. Lesson 06's choice slider reads out its
option ("0.005 s"). axe-core finds no serious or critical violation inside the
notebook outputs of a lesson and of the lab, in JupyterLab and on the Voila page,
and the Voila page shows no notebook-only text. Lesson 06's figures carry their
descriptions as alt text in JupyterLab (axe's image-alt passes on them). Lesson 03's
panel keeps computing after its kernel is shut down.

Each lesson opened here costs a JupyterLab page and a Run All (about 10 s of Chromium's
time), so the tests share the lessons they open: 03 and 06.
"""

from __future__ import annotations

import re

import pytest
from servers import (
    readouts_during_key_press,
    settle,
    wait_for_lab,
    wait_for_panel,
)

import flexjoint as fj

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(240)]

LESSON = "03_modal_decomposition.ipynb"
VIEWPORT = {"width": 1400, "height": 900}


def _open_lesson(notebook, name=LESSON):
    """The session's tab of lesson `name` (opened and run the first time), its panel in view."""
    page = notebook(name, wait=wait_for_panel, viewport=VIEWPORT)
    page.locator(".fj-panel").first.scroll_into_view_if_needed()
    settle_panel(page)
    return page


def settle_panel(page, quiet_ms=400):
    page.evaluate("""(quiet) => new Promise((resolve) => {
        const root = document.querySelector('.fj-panel');
        let timer = setTimeout(done, quiet);
        const obs = new MutationObserver(() => { clearTimeout(timer); timer = setTimeout(done, quiet); });
        function done() { obs.disconnect(); resolve(true); }
        obs.observe(root, {subtree: true, childList: true, attributes: true, characterData: true});
    })""", quiet_ms)


def _panel_facts(page) -> dict:
    return page.evaluate("""() => {
        const root = document.querySelector('.fj-panel');
        const box = root.getBoundingClientRect();
        const sliders = [...root.querySelectorAll('input[type=range]')].map(s => {
            const label = root.querySelector(`label[for="${s.id}"]`);
            return {id: s.id, label: label ? label.textContent : null,
                    width: s.getBoundingClientRect().width,
                    valuetext: s.getAttribute('aria-valuetext'), tabindex: s.tabIndex};
        });
        const figures = [...root.querySelectorAll('[role=img]')].map(f => ({
            name: f.getAttribute('aria-label'),
            described: (f.getAttribute('aria-describedby') || '').split(' ')
                .map(id => (document.getElementById(id) || {}).textContent || '').join(' ')}));
        const live = root.querySelector('.fj-readout-box');
        const cell = root.closest('.jp-Cell');
        const pngs = [...cell.querySelectorAll('img')].filter(i => i.offsetParent !== null).length;
        const statics = [...cell.querySelectorAll('.fj-static-view')];
        return {height: box.height, width: box.width, sliders, figures,
                live: live && live.getAttribute('aria-live'), canvases: root.querySelectorAll('canvas').length,
                pngs, statics: statics.length, staticShown: statics.filter(s => s.offsetParent !== null).length,
                extraFocusable: [...root.querySelectorAll('[tabindex], [contenteditable], input, button')]
                    .filter(e => e.type !== 'range' && e.tabIndex >= 0).length};
    }""")


def test_lesson_panel_fits_the_screen_and_is_accessible(notebook):
    page = _open_lesson(notebook)
    facts = _panel_facts(page)
    # one screen: the whole panel within a 1400x900 viewport, long slider tracks
    assert facts["height"] <= 900 - 150 and facts["width"] <= 1400 - 300, facts
    assert [s["label"] for s in facts["sliders"]] == ["k (N m/rad)", "u (N m)", "load τl (N m)"]
    assert all(s["width"] >= 250 for s in facts["sliders"]), facts["sliders"]
    assert [s["valuetext"] for s in facts["sliders"]] == ["8.0 N m/rad", "0.00 N m", "0.00 N m"]
    # the live panel replaces its static copy
    assert facts["pngs"] == 0 and facts["statics"] == 1 and facts["staticShown"] == 0, facts
    assert facts["canvases"] == 2 and facts["live"] == "polite" and facts["extraFocusable"] == 0
    for figure in facts["figures"]:
        assert "against Time (s)" in figure["name"] and "θ and q" in figure["described"], figure

    # keyboard: focus the first slider, the arrow key moves it, Tab goes to the next slider
    page.locator(".fj-panel .fj-slider-k input").focus()
    page.keyboard.press("ArrowRight")
    expected = fj.fmt(fj.Joint(k=8.5).natural_frequency_hz)
    page.wait_for_function(
        "(v) => document.querySelector('.fj-panel .fj-readout-box').textContent.includes(v)",
        arg=expected, timeout=10_000)
    settle_panel(page)
    k = page.locator(".fj-panel .fj-slider-k input")
    assert k.get_attribute("aria-valuetext") == "8.5 N m/rad"
    page.keyboard.press("Tab")
    focused = page.evaluate("""() => { const e = document.activeElement; const s = getComputedStyle(e);
        return {id: e.id, outline: s.outlineStyle, width: parseFloat(s.outlineWidth)}; }""")
    assert focused["id"].endswith("-u"), focused                 # one Tab stop per slider
    assert focused["outline"] != "none" and focused["width"] >= 2, focused   # visible focus ring
    assert not page.page_errors, page.page_errors


def test_a_key_press_on_a_panel_shows_its_readouts_without_waiting(notebook):
    page = _open_lesson(notebook)
    name = page.evaluate("() => document.querySelector('.fj-panel .fj-control')"
                         ".className.match(/fj-slider-(\\S+)/)[1]")
    seen = readouts_during_key_press(page, ".fj-panel", name)
    settle_panel(page)
    assert seen["during"] != seen["before"]
    assert page.locator(".fj-panel .fj-readout-box").first.text_content() == seen["during"]
    assert not page.page_errors, page.page_errors


def test_choice_slider_reads_out_its_option(notebook):
    page = _open_lesson(notebook, "06_numerical_check.ipynb")
    h = page.locator(".fj-panel .fj-slider-h input")
    assert h.get_attribute("aria-valuetext") == "0.005 s"
    h.focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function("() => document.querySelector('.fj-panel .fj-slider-h input')"
                           ".getAttribute('aria-valuetext') === '0.0025 s'", timeout=10_000)
    page.wait_for_function("() => document.querySelector('.fj-panel .fj-readout-box')"
                           ".textContent.includes('Largest error')", timeout=10_000)


def _axe_problems(page, context) -> list:
    from axe_playwright_python.sync_playwright import Axe

    results = Axe().run(page, context=context)
    return [f"{v['id']} ({v['impact']}): {len(v['nodes'])} node(s), e.g. "
            f"{v['nodes'][0]['html'][:160]}"
            for v in results.response["violations"] if v["impact"] in ("serious", "critical")]


def test_axe_finds_no_serious_violation_in_lesson_and_lab_outputs(notebook):
    page = _open_lesson(notebook)
    assert _axe_problems(page, ".jp-OutputArea") == []
    page = notebook("07_lab.ipynb")
    settle(page)
    assert _axe_problems(page, ".jp-OutputArea") == []


def _wait_for_figures(page, timeout=60_000, count=2):
    """Wait until the lesson's figures are shown in its outputs (JupyterLab renders them as HTML)."""
    page.wait_for_function(
        "(n) => document.querySelectorAll('.jp-OutputArea-output img').length >= n",
        arg=count, timeout=timeout)


def test_axe_finds_no_figure_without_alt_text_in_a_lesson(notebook):
    # Lesson 06's figures are Charts: JupyterLab shows their text/html, an <img> whose alt is
    # the description (it ignores the alt in the output's metadata, which gave 20 images
    # without one across the lessons).
    page = _open_lesson(notebook, "06_numerical_check.ipynb")
    _wait_for_figures(page)
    figures = page.evaluate("""() => [...document.querySelectorAll('.jp-OutputArea-output img')]
        .map(i => ({alt: (i.getAttribute('alt') || '').trim(), drawn: i.naturalWidth > 0}))""")
    assert len(figures) >= 2, figures
    assert all(len(f["alt"]) > 40 and f["drawn"] for f in figures), figures   # src kept too
    results = _axe(page, ".jp-OutputArea")
    assert [v["id"] for v in results["violations"] if v["id"] == "image-alt"] == []
    assert "image-alt" in {rule["id"] for rule in results["passes"]}
    assert _axe_problems(page, ".jp-OutputArea") == []


def _axe(page, context) -> dict:
    from axe_playwright_python.sync_playwright import Axe

    return Axe().run(page, context=context).response


def test_voila_lab_page_reads_stand_alone_and_passes_axe(voila_page):
    page = voila_page
    page.set_viewport_size(VIEWPORT)
    settle(page)
    text = page.inner_text("body")
    assert not re.search(r"\bkernel|\bcells?\b|GitHub|JupyterLab", text), text[:2000]
    visible_links = page.evaluate("""() => [...document.querySelectorAll('a[href]')]
        .filter(a => a.offsetParent !== null).map(a => a.getAttribute('href'))""")
    assert not [h for h in visible_links if ".ipynb" in h], visible_links
    assert _axe_problems(page, "body") == []


def _readouts_in_sight(page, root) -> list:
    """Each slider of the view under `root`, scrolled to the middle of the screen: where its
    readouts are then (they must be on the screen and beside the charts, not under them)."""
    return page.evaluate("""(root) => [...document.querySelectorAll(root + ' input[type=range]')]
        .map((input) => {
            input.scrollIntoView({block: 'center'});
            const view = input.closest('.fj-live');
            const box = view.querySelector('.fj-readout-box').getBoundingClientRect();
            const charts = view.querySelector('.fj-charts').getBoundingClientRect();
            return {slider: input.id, top: Math.round(box.top), bottom: Math.round(box.bottom),
                    left: Math.round(box.left), chartsRight: Math.round(charts.right),
                    height: window.innerHeight, width: window.innerWidth};
        })""", root)


@pytest.mark.parametrize("viewport", [{"width": 1280, "height": 720}, VIEWPORT],
                         ids=["1280x720", "1400x900"])
def test_the_readouts_stay_beside_the_figure_in_sight_of_every_slider(notebook, viewport):
    # JupyterLab's default layout (the file browser open): an 848 px notebook column at
    # 1280x720. Wherever a student moves a slider, the readouts are on the screen too.
    for name, root in ((LESSON, ".fj-panel"), ("07_lab.ipynb", ".fj-lab")):
        page = notebook(name, wait=wait_for_panel if root == ".fj-panel" else wait_for_lab)
        page.set_viewport_size(viewport)
        page.wait_for_timeout(300)                 # JupyterLab lays itself out again
        for where in _readouts_in_sight(page, root):
            visible = min(where["bottom"], where["height"]) - max(where["top"], 0)
            assert visible >= 120, (name, where)   # the top rows at least: in sight
            assert where["left"] >= where["chartsRight"], (name, where)   # beside, not under
    page.set_viewport_size(VIEWPORT)


def _kernel_of(server, name) -> str:
    import json
    import urllib.request

    with urllib.request.urlopen(f"{server.url}api/sessions?token={server.token}") as reply:
        sessions = json.load(reply)
    return next(s["kernel"]["id"] for s in sessions if s["path"].endswith(name))


def _run_cell(page, code) -> str:
    """Add a code cell at the end of the open notebook, run it, return what it printed."""
    page.keyboard.press("Escape")
    page.locator(".jp-Notebook .jp-Cell").last.locator(".jp-InputPrompt").click()
    page.keyboard.press("b")                           # a new cell below, command mode
    page.keyboard.press("Enter")                       # edit it
    page.keyboard.type(code)
    page.keyboard.press("Control+Enter")                # run it and stay on it (Shift+Enter adds a cell)
    out = page.locator(".jp-Notebook .jp-CodeCell").last.locator(".jp-OutputArea-output")
    out.first.wait_for(timeout=30_000)
    return out.first.inner_text()


def _slider_value(page, name) -> float:
    """The number a panel slider reads out (its ``aria-valuetext`` without the unit)."""
    text = page.locator(f".fj-panel .fj-slider-{name} input").get_attribute("aria-valuetext")
    return float(text.split()[0])


def test_a_panel_answers_after_its_kernel_is_shut_down(jupyterlab, notebook, _opened):
    # The kernel learns a slider move; then the kernel goes (a culled hub server, a crash,
    # Kernel > Shut Down) and the panel keeps computing in the browser, as Python would.
    # Lesson 03's tab is shared and earlier tests moved its sliders: the values come from
    # the kernel. The tab has no kernel afterwards, so the session forgets it.
    from flexjoint.lessons import modal

    page = _open_lesson(notebook)
    try:
        _kernel_goes_and_the_panel_stays(jupyterlab, page, modal)
    finally:
        del _opened[LESSON]  # closed by the context at the end of the session


def _kernel_goes_and_the_panel_stays(jupyterlab, page, lesson):
    import ast
    import urllib.request

    before = _slider_value(page, "k")
    page.locator(".fj-panel .fj-slider-k input").focus()
    page.keyboard.press("ArrowRight")
    settle_panel(page)
    values = ast.literal_eval(_run_cell(page, "print(panel.values)").strip())
    assert values["k"] == _slider_value(page, "k") > before  # the kernel has learnt the move
    kernel = _kernel_of(jupyterlab, LESSON)
    page.locator(".lm-MenuBar-itemLabel", has_text="Kernel").click()
    page.get_by_role("menuitem", name="Shut Down Kernel").click()
    page.locator("#jp-main-statusbar").get_by_text("No Kernel").wait_for(timeout=30_000)
    with urllib.request.urlopen(f"{jupyterlab.url}api/kernels?token={jupyterlab.token}") as r:
        assert kernel not in r.read().decode(), "the server still runs the lesson's kernel"
    page.locator(".fj-panel").first.scroll_into_view_if_needed()
    seen = readouts_during_key_press(page, ".fj-panel", "k")
    moved = _slider_value(page, "k")
    assert moved > values["k"]
    want = dict(lesson.panel_view(**{**values, "k": moved}).readouts)
    assert seen["during"] != seen["before"]
    for label, value in want.items():
        assert value in seen["during"], (label, value)
