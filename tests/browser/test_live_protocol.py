"""The live view's message protocol, message by message, in a blank Chromium page.

The module the kernel ships (``LiveView._esm``: vendored uPlot and ``live.js``)
runs against a stand-in model: it keeps the browser's writes and lets a test
play the kernel's messages in any order, which a running kernel cannot be made
to do on purpose. Each test ends by checking what the page shows once every
message is handled.
"""

from __future__ import annotations

import pytest

from flexjoint.view.live import LiveView
from flexjoint.view.panel import slider

pytestmark = [pytest.mark.browser, pytest.mark.timeout(120)]

#: A stand-in for the widget model: Backbone's get/set/on and change events,
#: save_changes() records what would be sent; kernel(state) plays an update.
HARNESS = """async ([code, state]) => {
    class Model {
        constructor(s) { this.s = s; this.h = {}; this.sent = []; this.msgs = []; this.diff = {}; }
        get(k) { return this.s[k]; }
        set(k, v) {
            if (JSON.stringify(this.s[k]) === JSON.stringify(v)) return;
            this.s[k] = v; this.diff[k] = v; this.fire(k);
        }
        fire(k) { (this.h['change:' + k] || []).forEach(f => f()); }
        on(e, f) { (this.h[e] ||= []).push(f); }
        off() {}
        save_changes() {
            if (Object.keys(this.diff).length) this.sent.push(JSON.parse(JSON.stringify(this.diff)));
            this.diff = {};
        }
        send(c) { this.msgs.push(c); }
        kernel(state) {
            for (const k in state) this.s[k] = state[k];
            for (const k in state) this.fire(k);
        }
    }
    const url = URL.createObjectURL(new Blob([code], {type: 'text/javascript'}));
    const live = (await import(url)).default;
    const host = document.createElement('div');
    document.body.appendChild(host);
    window.m = new Model(state);
    live.render({model: window.m, el: host});
}"""

SPEC = {"layout": "panel", "plots": [],
        "controls": [{**slider("k", 8.0, 2.0, 32.0, 0.5, "N m/rad").spec(), "name": "k"},
                     {**slider("c", 0.5, 0.0, 1.5, 0.01, "N m s/rad").spec(), "name": "c"}]}


def _entry(k, c=0.5):
    return {"values": {"k": k, "c": c}, "readouts": f"<p>R({k:g})</p>", "status": ""}


@pytest.fixture
def view(page):
    page.set_content("<!doctype html><html><body></body></html>")
    page.evaluate(HARNESS, [LiveView._esm, {
        "spec": SPEC, "values": {"k": 8.0, "c": 0.5}, "readouts": "<p>R(8)</p>", "status": "",
        "frame": {}, "ahead": {}, "data": None}])
    yield page
    assert not page.page_errors, page.page_errors


def _sliders(page):
    return page.evaluate("() => [...document.querySelectorAll('input.fj-range')].map("
                         "i => i.getAttribute('aria-valuetext'))")


def _readouts(page):
    return page.locator(".fj-readout-box").inner_text()


def _sent(page):
    return page.evaluate("() => m.sent")


def test_a_burst_that_comes_back_to_the_values_in_flight_does_not_stall(view):
    page = view
    page.focus("input.fj-range")
    for key in ("ArrowRight", "ArrowRight", "ArrowLeft"):     # 8.5 in flight, then 9, then 8.5
        page.keyboard.press(key)
    assert _sent(page) == [{"values": {"k": 8.5, "c": 0.5}, "request": 1}]
    page.evaluate("() => m.kernel({readouts: '<p>R(8.5)</p>'})")
    page.evaluate("() => m.kernel({frame: {ack: 1}})")
    # nothing new to ask: no request without values (the kernel would never answer it)
    assert _sent(page) == [{"values": {"k": 8.5, "c": 0.5}, "request": 1}]
    assert _readouts(page) == "R(8.5)" and _sliders(page)[0] == "8.5 N m/rad"
    page.keyboard.press("ArrowRight")        # the next press goes out at once, not after 4 s
    assert _sent(page)[-1] == {"values": {"k": 9.0, "c": 0.5}, "request": 2}


def test_a_rebuild_while_a_change_waits_shows_the_waiting_values(view):
    page = view
    page.focus("input.fj-range")
    page.keyboard.press("ArrowRight")        # 8.5 in flight
    page.keyboard.press("ArrowRight")        # 9 waits
    page.evaluate("(s) => m.kernel({spec: s})", {**SPEC, "title": "Another regime"})
    assert _sliders(page) == ["9.0 N m/rad", "0.50 N m s/rad"]
    assert page.evaluate("() => document.activeElement.id").endswith("-k")


def test_readouts_ahead_show_at_once_and_older_answers_do_not_overwrite_them(view):
    page = view
    page.evaluate("(a) => m.kernel({ahead: a})", {"name": "k", "entries": [_entry(8.5),
                                                                          _entry(7.5)]})
    page.focus("input.fj-range")
    page.keyboard.press("ArrowRight")        # 8.5: in `ahead`
    assert _readouts(page) == "R(8.5)"
    page.keyboard.press("ArrowRight")        # 9: not in `ahead`, waits behind 8.5
    assert _readouts(page) == "R(8.5)"
    page.evaluate("() => m.kernel({readouts: '<p>R(8.5)</p>'})")
    page.evaluate("() => m.kernel({frame: {ack: 1}})")      # 9 goes out now
    page.evaluate("(a) => m.kernel({ahead: a})", {"name": "k", "entries": [_entry(9.0),
                                                                          _entry(8.0)]})
    assert _readouts(page) == "R(9)"         # shown from the new `ahead` before its answer
    page.keyboard.press("ArrowLeft")         # 8.5: waits behind 9, not in `ahead`
    page.evaluate("() => m.kernel({readouts: '<p>R(9)</p>'})")    # the answer to 9 is shown
    assert _readouts(page) == "R(9)"
    page.evaluate("() => m.kernel({frame: {ack: 2}})")
    page.evaluate("() => m.kernel({readouts: '<p>R(8.5)</p>', frame: {ack: 3}})")
    assert _readouts(page) == "R(8.5)" and _sliders(page)[0] == "8.5 N m/rad"
    assert [s["values"]["k"] for s in _sent(page)] == [8.5, 9.0, 8.5]
