"""The course without a kernel: ``python -m flexjoint site`` built, served and read in Chromium.

The site is built once from the lessons' stored outputs into a temporary folder and
served by ``python -m http.server`` on 127.0.0.1 (a free port); the session's headless
Chromium aborts, and records, every request that leaves 127.0.0.1, and the tests assert
there was none. The contents page links every lesson in order. On every lesson page:

* every figure has an alt text and every equation was typeset (MathML, no ``$`` left);
* every panel (the lab too) was mounted live: a panel whose browser view the course
  bundle lacks, or whose saved outputs name no builder, fails here (each lesson is its
  own test, so the report lists which ones);
* on each panel one arrow key on its first slider (or the first that moves) redraws the
  chart (the canvases' pixels change) and changes the readouts, which then read exactly
  what Python's view gives for the values the sliders now hold.

A failing lesson page leaves its screenshot in ``test-artifacts/`` (the ``page`` fixture).
"""

from __future__ import annotations

import importlib
import json
import sys

import pytest
import servers

from flexjoint.cli import main
from flexjoint.view.panel import readout_html

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(300)]

NOTEBOOKS = servers.REPO / "notebooks"
LESSONS = sorted(p.name for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


@pytest.fixture(scope="module")
def site(tmp_path_factory, browser):
    """``(url, blocked)``: the site built into a temporary folder and served on 127.0.0.1."""
    out = tmp_path_factory.mktemp("site")
    assert main(["site", "--out", str(out), "--notebooks", str(NOTEBOOKS)]) == 0
    port = servers.free_port()
    argv = [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1",
            "--directory", str(out)]
    server = servers.Server(argv, f"http://127.0.0.1:{port}/", "", "index.html",
                            servers._isolated_env(out.parent / "http-home"),
                            out.parent / "http.server.log", str(out))
    try:
        yield server.url, browser[1]
    finally:
        server.stop()


def _open(page, url):
    page.goto(url)
    # site.js has run: it marks the page once every panel is mounted (or found missing)
    page.wait_for_function("() => document.documentElement.dataset.fjMounted !== undefined",
                           timeout=30_000)


def test_contents_page_links_every_lesson_in_order(site, page):
    url, blocked = site
    seen = len(blocked)
    page.goto(url + "index.html")
    links = page.evaluate("() => [...document.querySelectorAll('main ol a')]"
                          ".map(a => [a.getAttribute('href'), a.textContent])")
    assert [href for href, _ in links] == [name.replace(".ipynb", ".html") for name in LESSONS]
    for (href, title), name in zip(links, LESSONS):
        assert title.startswith(name[:2] + " · "), (href, title)
        assert page.request.get(url + href).status == 200, href
    assert blocked[seen:] == []


def _panels(page) -> list:
    return page.evaluate("""() => [...document.querySelectorAll('.fj-site-panel')].map(b => ({
        builder: b.dataset.fjPanel || null, live: b.dataset.fjLive || null,
        message: (b.querySelector('.fj-site-message:not([hidden])') || {}).textContent || '',
        view: (() => { const m = b.querySelector('.fj-mount');
                       return m ? JSON.parse(m.dataset.fjState).spec.view || null : null; })()}))""")


def _snapshot(page, n) -> dict:
    """Panel `n`: its canvases' pixels, readouts, status line, frame count and slider values."""
    return page.evaluate("""(n) => {
        const box = document.querySelectorAll('.fj-site-panel')[n];
        const live = box.querySelector('.fj-live');
        const spec = JSON.parse(box.querySelector('.fj-mount').dataset.fjState).spec;
        const values = {};
        for (const ctl of spec.controls) {
            const input = live.querySelector(`.fj-slider-${ctl.name} input.fj-range`);
            values[ctl.name] = ctl.options ? ctl.values[Number(input.value)] : Number(input.value);
        }
        return {pixels: [...live.querySelectorAll('canvas')].map(c => c.toDataURL()),
                readouts: live.querySelector('.fj-readout-box').textContent,
                status: live.querySelector('.fj-status-line').textContent,
                description: live.querySelector('.fj-charts > .fj-description').textContent,
                frame: Number(live.dataset.frame), values,
                controls: spec.controls.map(c => c.name)};
    }""", n)


def _press(page, n, name, key) -> dict:
    """Press `key` on slider `name` of panel `n`; the panel once it has drawn the new values."""
    before = _snapshot(page, n)
    page.locator(".fj-site-panel").nth(n).locator(f".fj-slider-{name} input.fj-range").focus()
    page.keyboard.press(key)
    # a moved slider draws in the same task; two frames later the canvases hold it
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    after = _snapshot(page, n)
    return after if after["values"] != before["values"] else None


def _python_view(builder: str, values: dict):
    """What Python's view of the panel named `builder` shows at `values`."""
    module_name, _, function = builder.partition(":")
    module = importlib.import_module(module_name)
    panel = getattr(module, function)()
    if hasattr(panel, "set") and hasattr(panel, "current"):
        panel.set(**values)
        return panel.current
    return module.panel_view(**values)        # the lab: its panel_view is its Python view


def _text_of(page, markup: str) -> str:
    return page.evaluate("(h) => { const t = document.createElement('template');"
                         " t.innerHTML = h; return t.content.textContent; }", markup)


@pytest.mark.parametrize("name", LESSONS)
def test_lesson_page_reads_and_every_panel_moves(site, page, name):
    url, blocked = site
    seen = len(blocked)
    _open(page, url + name.replace(".ipynb", ".html"))

    # figures carry their descriptions; equations are typeset
    images = page.evaluate("() => [...document.querySelectorAll('main img')]"
                           ".map(i => (i.getAttribute('alt') || '').trim())")
    assert images and all(len(alt) > 20 for alt in images), images
    words = page.evaluate("() => [...document.querySelectorAll('.fj-markdown-cell, .fj-markdown')]"
                          ".map(e => e.textContent).join(' ')")
    assert "$" not in words, words[max(0, words.find("$") - 80):words.find("$") + 80]
    assert page.locator("main math merror").count() == 0
    source = json.loads((NOTEBOOKS / name).read_text(encoding="utf-8"))
    if any("$" in "".join(c["source"]) for c in source["cells"] if c["cell_type"] == "markdown"):
        assert page.locator("main math").count() > 0

    # every panel is live: none left static, none missing its browser view
    panels = _panels(page)
    assert panels, "every lesson shows a panel"
    problems = [p for p in panels if p["live"] != "true"]
    assert problems == [], (f"{name}: panels not live (a missing browser view fails here "
                            f"until every lesson has one): {problems}")

    for n, panel in enumerate(panels):
        box = page.locator(".fj-site-panel").nth(n)
        box.scroll_into_view_if_needed()
        assert box.locator(".fj-site-static").is_hidden()          # the static copy gave way
        start = _snapshot(page, n)
        moved = None
        for control in start["controls"]:
            moved = _press(page, n, control, "ArrowRight") or _press(page, n, control, "ArrowLeft")
            if moved:
                break
        assert moved, f"{panel['builder']}: no slider moved with the arrow keys"
        assert moved["frame"] > start["frame"]
        assert moved["pixels"] != start["pixels"], f"{panel['builder']}: the chart was not redrawn"
        assert moved["readouts"] != start["readouts"], f"{panel['builder']}: readouts unchanged"
        view = _python_view(panel["builder"], moved["values"])
        assert moved["readouts"] == _text_of(page, readout_html(view)), moved["values"]
        assert moved["status"] == _text_of(page, view.status_html or "")
        assert moved["description"] == view.description
    assert not page.page_errors, page.page_errors
    assert blocked[seen:] == [], blocked[seen:]


def test_a_lesson_page_passes_axe(site, page):
    """axe-core finds no violation at all on a lesson page with figures, a panel and equations."""
    from axe_playwright_python.sync_playwright import Axe

    url, _ = site
    _open(page, url + "01_two_coordinates.html")
    results = Axe().run(page).response
    assert [f"{v['id']} ({v['impact']}): {v['nodes'][0]['html'][:160]}"
            for v in results["violations"]] == []
    assert "image-alt" in {rule["id"] for rule in results["passes"]}    # it had images to check
