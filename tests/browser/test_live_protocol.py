"""The live view's contract with its model, event by event, in a blank Chromium page.

The course's module (``course_js()``, what CourseView ships: uPlot, ``live.js`` and every lesson's browser
view) runs against a stand-in model: Backbone's get/set/on, with ``save_changes()``
recording what would be sent to the kernel and ``kernel(state)`` playing an update from
it. So a test can check what a running kernel cannot be made to show on purpose: that a
move is computed and drawn before anything is sent, that a drag sends at most once a
frame, that the kernel's own moves are drawn, and that a value the view refuses is said
plainly instead of breaking the page.
"""

from __future__ import annotations

import pytest

from flexjoint.lessons import modal
from flexjoint.lessons.browser import course_js

pytestmark = [pytest.mark.browser, pytest.mark.timeout(120)]

HARNESS = """async ([code, state]) => {
    class Model {
        constructor(s) { this.s = s; this.h = {}; this.sent = []; this.diff = {}; }
        get(k) { return this.s[k]; }
        set(k, v) { this.s[k] = v; this.diff[k] = v; this.fire(k); }
        fire(k) { (this.h['change:' + k] || []).forEach(f => f()); }
        on(e, f) { (this.h[e] ||= []).push(f); }
        off() {}
        save_changes() {
            if (Object.keys(this.diff).length) this.sent.push(JSON.parse(JSON.stringify(this.diff)));
            this.diff = {};
        }
        send() {}
        kernel(state) { for (const k in state) { this.s[k] = state[k]; this.fire(k); } }
    }
    const url = URL.createObjectURL(new Blob([code], {type: 'text/javascript'}));
    const live = await import(url);
    const host = document.createElement('div');
    host.style.width = '900px';
    document.body.appendChild(host);
    window.m = new Model(state);
    live.render({model: window.m, el: host});
}"""


@pytest.fixture
def view(page):
    panel = modal.panel()
    page.set_content("<!doctype html><html><body></body></html>")
    page.evaluate(HARNESS, [course_js(),
                            {"spec": panel.widget.spec, "values": panel.widget.values}])
    yield page
    assert not page.page_errors, page.page_errors


def _readout(page, label):
    return page.evaluate("""(label) => [...document.querySelectorAll('.fj-readout-table tr')]
        .find(r => r.querySelector('th').textContent === label).querySelector('td').textContent""",
        label)


def test_a_key_press_is_drawn_before_anything_is_sent(view):
    label = "Natural frequency (Hz)"
    assert _readout(view, label) == modal.panel().readout_values()[label]
    seen = view.evaluate("""() => {
        const input = document.querySelector('.fj-slider-k input');
        input.focus();
        input.value = '8.5';
        input.dispatchEvent(new Event('input'));      // what a key press fires
        return {frame: document.querySelector('.fj-live').dataset.frame, sent: m.sent.length};
    }""")
    panel = modal.panel()
    panel.set(k=8.5)
    assert _readout(view, label) == panel.readout_values()[label]   # computed in that event
    assert seen["sent"] == 0                                         # nothing waited for
    view.wait_for_function("() => m.sent.length === 1")             # the kernel learns it
    assert view.evaluate("() => m.sent[0].values.k") == 8.5


def test_a_drag_sends_at_most_once_a_frame_and_ends_on_the_last_value(view):
    view.evaluate("""() => {
        const input = document.querySelector('.fj-slider-k input');
        for (const v of [9, 9.5, 10, 10.5, 11]) {
            input.value = String(v);
            input.dispatchEvent(new Event('input'));
        }
    }""")
    view.wait_for_function("() => m.sent.length >= 1")
    view.wait_for_timeout(100)
    sent = view.evaluate("() => m.sent")
    assert len(sent) == 1 and sent[-1]["values"]["k"] == 11.0
    panel = modal.panel()
    panel.set(k=11.0)
    label = "Natural frequency (Hz)"
    assert _readout(view, label) == panel.readout_values()[label]


def test_a_move_made_by_the_kernel_is_drawn(view):
    view.evaluate("() => m.kernel({values: {k: 16.0, u: 0.5, load: 0.0}})")   # panel.set
    panel = modal.panel()
    panel.set(k=16.0, u=0.5)
    for label in ("Natural frequency (Hz)", "Common acceleration (rad/s²)"):
        assert _readout(view, label) == panel.readout_values()[label]
    assert view.locator(".fj-slider-k input").get_attribute("aria-valuetext") == "16.0 N m/rad"
    assert view.evaluate("() => m.sent.length") == 0            # nothing echoed back


def test_a_value_the_view_refuses_says_why_and_keeps_the_charts(view):
    frame = view.evaluate("() => document.querySelector('.fj-live').dataset.frame")
    view.evaluate("() => m.kernel({values: {k: -1.0, u: 0.0, load: 0.0}})")   # a tampered page
    text = view.locator(".fj-readout-box").inner_text()
    assert text.startswith("Cannot compute:") and "k (N m/rad) must be greater than 0" in text
    assert view.evaluate("() => document.querySelector('.fj-live').dataset.frame") == frame
    view.evaluate("() => m.kernel({values: {k: 8.0, u: 0.0, load: 0.0}})")    # and back
    assert _readout(view, "Natural frequency (Hz)") == "3.558813"
