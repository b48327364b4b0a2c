"""How fast the lab and a lesson panel answer a slider, measured in one real browser run.

Starts JupyterLab on 127.0.0.1 (random port and token, temporary config),
opens a notebook holding the lab, lesson 03's panel (``modal.panel``,
the slowest panel before it moved to the browser) and a peer -- a bare
ipywidgets slider whose kernel callback writes its value into an HTML label,
the round-trip floor -- runs it in headless Chromium (Playwright) and, for
each of N key presses on a focused slider, times from the ``keydown`` event to

* the chart: the live view's canvases redrawn (its ``data-frame`` counter moves);
* the readout: the first change of the readouts box.

An arrow key moves a slider one step, and the kernel has already sent the
readouts one step either side of the focused slider (``LiveView.look_ahead``),
so those show in the key press's own frame. A jump (PageUp / PageDown, a
tenth of the range) lands on no such entry and waits for the kernel's
answer; it is measured too, against the peer in the same round.

The lab's and the panel's stiffness sliders and the peer are pressed in turn,
press by press, so all three see the same machine load; each readout is also
divided by the peer's time in the same round. Each press waits 150 ms after
the focus moves (JupyterLab's own reaction to a focus change is not part of a
slider's latency). The stiffness starts a new experiment on every step
(solve, float32 curves, readouts); the lab's replay-time slider only moves the
cursor and the readouts. Then 20 fast presses check that the final view
matches the final value. The last line is::

    lesson-panel median N ms, lab median M ms

(key press to changed chart, stiffness sliders). Targets: the panel at most
60 ms and at most 1.3x the lab; readouts at most 30 ms. A readout cannot beat
the round trip, so where the peer alone takes longer than 30 ms -- a slow or
busy machine -- the readout target becomes at most 1.3x the peer's time in the
same round (the ratio is printed either way).
Run: ``python bench/lab_latency.py [--samples 20]``. Needs /usr/bin/chromium.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "browser"))
import nbformat  # noqa: E402
import servers  # noqa: E402

import flexjoint as fj  # noqa: E402

BENCH_NOTEBOOK = "lab_latency.ipynb"

PEER = '''import ipywidgets as w
peer = w.FloatSlider(value=0.5, min=0, max=1, step=0.01, description="peer")
peer.add_class("peer-slider")
peer_out = w.HTML("0.50")
peer_out.add_class("peer-out")
peer.observe(lambda ch: setattr(peer_out, "value", f"{ch['new']:.2f}"), names="value")
w.VBox([peer, peer_out])'''

ARM = """([chartSel, textSel]) => {
    const charts = document.querySelector(chartSel);
    const text = document.querySelector(textSel);
    const r = window.__fj = {key: null, chart: null, text: null};
    const frame0 = charts ? charts.dataset.frame : null;
    const stop = [];
    if (charts) {
        const oc = new MutationObserver(() => {
            if (r.chart === null && charts.dataset.frame !== frame0) r.chart = performance.now();
        });
        oc.observe(charts, {attributes: true, attributeFilter: ['data-frame']});
        stop.push(oc);
    }
    const ot = new MutationObserver(() => { if (r.text === null) r.text = performance.now(); });
    ot.observe(text, {subtree: true, childList: true, characterData: true});
    stop.push(ot);
    r.stop = () => stop.forEach(o => o.disconnect());
    document.addEventListener('keydown', () => { r.key = performance.now(); },
                              {capture: true, once: true});
}"""


def _notebook() -> str:
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("from flexjoint.lessons.lab import Lab\nlab = Lab()\nlab"),
                nbformat.v4.new_code_cell("from flexjoint import widgets\n"
                                          "panel = modal.panel()\npanel"),
                nbformat.v4.new_code_cell(PEER)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    return nbformat.writes(nb)


#: Wait after moving the focus to another slider, before the key press (ms).
FOCUS_SETTLE_MS = 150


def _press(page, handle, chart_sel, text_sel, key):
    """One key press on a focused slider: (key -> chart ms or None, key -> readout ms).

    The focus moves first and the page is left alone for
    :data:`FOCUS_SETTLE_MS`: a focus moving into another output makes
    JupyterLab change the active cell and scroll, main-thread work that would
    otherwise land inside the measured interval (a student presses keys on the
    slider already in focus).
    """
    page.evaluate("(h) => document.querySelector(h).focus()", handle)
    page.wait_for_timeout(FOCUS_SETTLE_MS)
    page.evaluate(ARM, [chart_sel, text_sel])
    page.keyboard.press(key)
    done = ("() => window.__fj.key !== null && window.__fj.text !== null && "
            + ("window.__fj.chart !== null" if chart_sel else "true"))
    page.wait_for_function(done, timeout=10_000)
    r = page.evaluate("() => { window.__fj.stop(); return window.__fj; }")
    page.wait_for_timeout(150)
    return (r["chart"] - r["key"] if chart_sel else None), r["text"] - r["key"]


def _measure(page, handle, chart_sel, text_sel, samples, keys=("ArrowRight", "ArrowLeft")):
    charts, texts = [], []
    for i in range(samples):
        chart, text = _press(page, handle, chart_sel, text_sel, keys[i % len(keys)])
        texts.append(text)
        if chart_sel:
            charts.append(chart)
    return charts, texts


def _alternate(page, targets, samples, keys=("ArrowRight", "ArrowLeft")):
    """Measure several sliders press by press in turn: {name: (charts, texts)}.

    A target is ``(handle, chart selector, readout selector)``, optionally
    followed by its own keys (default `keys`)."""
    out = {name: ([], []) for name in targets}
    for i in range(samples):
        for name, (handle, chart_sel, text_sel, *own) in targets.items():
            these = own[0] if own else keys
            chart, text = _press(page, handle, chart_sel, text_sel, these[i % len(these)])
            out[name][0].append(chart)
            out[name][1].append(text)
    return out


def _burst(page):
    """20 fast presses on the stiffness slider; does the view end on the final value?"""
    k0 = float(page.locator(".fj-lab .fj-slider-k .fj-shown").first.inner_text())
    page.locator(".fj-lab .fj-slider-k input").first.focus()
    for _ in range(20):
        page.keyboard.press("ArrowRight")
    servers.settle(page, quiet_ms=600)
    shown = float(page.locator(".fj-lab .fj-slider-k .fj-shown").first.inner_text())
    freq = servers.readout(page, "natural_frequency_hz")
    image = page.evaluate("() => document.querySelector('.fj-lab .fj-charts canvas').toDataURL()")
    page.keyboard.press("ArrowLeft")
    page.keyboard.press("ArrowRight")
    servers.settle(page, quiet_ms=600)
    again = page.evaluate("() => document.querySelector('.fj-lab .fj-charts canvas').toDataURL()")
    ok = (shown == min(k0 + 20 * 0.5, 32.0)
          and freq == fj.fmt(fj.Joint(k=shown).natural_frequency_hz) and image == again)
    return ok, shown, freq


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=20, help="key presses per slider")
    args = parser.parse_args(argv)
    if not servers.CHROMIUM.exists():
        print(f"{servers.CHROMIUM} is missing: apt-get install -y chromium", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        home = Path(tmp)
        with servers.jupyter_lab(home, {BENCH_NOTEBOOK: _notebook()}) as server, \
                servers.chromium(home) as (context, blocked):
            page = context.new_page()
            servers.open_lab_in_jupyterlab(page, server, name=BENCH_NOTEBOOK)
            page.locator(".peer-out").first.wait_for()
            servers.settle(page)
            lab_live, panel_live = ".fj-lab .fj-live", ".fj-panel .fj-live"
            turns = _alternate(page, {
                "lab": (".fj-lab .fj-slider-k input", lab_live, ".fj-lab .fj-readout-box"),
                "panel": (".fj-panel .fj-slider-k input", panel_live,
                          ".fj-panel .fj-readout-box"),
                "peer": (".peer-slider .noUi-handle", None, ".peer-out")}, args.samples)
            k_chart, k_text = turns["lab"]
            p_chart, p_text = turns["panel"]
            floor = turns["peer"][1]
            t_chart, t_text = _measure(page, ".fj-lab .fj-slider-time input", lab_live,
                                       ".fj-lab .fj-readout-box", args.samples)
            jumps = ("PageUp", "PageDown")
            leaps = _alternate(page, {
                "lab": (".fj-lab .fj-slider-k input", lab_live, ".fj-lab .fj-readout-box",
                        jumps),
                "panel": (".fj-panel .fj-slider-k input", panel_live,
                          ".fj-panel .fj-readout-box", jumps),
                "peer": (".peer-slider .noUi-handle", None, ".peer-out")}, args.samples)
            ok, k_final, freq = _burst(page)
    med = statistics.median

    def paired(texts, floor=floor):  # median over rounds of readout / the peer's, same round
        return med(a / b for a, b in zip(texts, floor))

    def verdict(ok):
        return "PASS" if ok else "FAIL"

    print(f"samples per slider: {args.samples} (key press -> changed page content, ms)")
    print(f"peer (bare slider -> kernel -> HTML label) median {med(floor):.1f} ms")
    print(f"replay-time slider: chart median {med(t_chart):.1f} ms, readout median "
          f"{med(t_text):.1f} ms")
    print(f"lab stiffness slider: chart {med(k_chart):.1f} ms = {med(k_chart) / med(floor):.2f}x "
          f"peer, readout {med(k_text):.1f} ms = {paired(k_text):.2f}x peer "
          f"(max chart {max(k_chart):.1f} ms)")
    ratio = med(p_chart) / med(k_chart)
    print(f"lesson 03 panel stiffness slider: chart {med(p_chart):.1f} ms = {ratio:.2f}x the lab "
          f"(target <= 60 ms and <= 1.3x: {verdict(med(p_chart) <= 60 and ratio <= 1.3)}), "
          f"readout {med(p_text):.1f} ms = {paired(p_text):.2f}x peer")
    for name, texts in (("lab", k_text), ("lesson-panel", p_text)):
        if med(floor) <= 30:    # the round trip leaves room: the absolute target applies
            target = f"target <= 30 ms: {verdict(med(texts) <= 30)}"
        else:                   # no kernel answer can beat the round trip: compare with it
            target = (f"the peer alone takes over 30 ms, so the target is <= 1.3x the peer: "
                      f"{verdict(paired(texts) <= 1.3)}")
        print(f"{name} readouts: {med(texts):.1f} ms = {paired(texts):.2f}x the peer in the same "
              f"round ({target})")
    leap_floor = leaps["peer"][1]
    for name, label in (("lab", "lab"), ("panel", "lesson-panel")):
        texts = leaps[name][1]
        print(f"{label} readouts after a jump (PageUp/PageDown, no entry ahead: a kernel round "
              f"trip): {med(texts):.1f} ms = {paired(texts, leap_floor):.2f}x the peer in the "
              f"same round ({med(leap_floor):.1f} ms)")
    print(f"burst of 20 presses: final k = {k_final:g} N m/rad, natural frequency {freq} Hz, "
          f"final chart identical to a fresh render: {'yes' if ok else 'NO'}")
    print(f"requests leaving 127.0.0.1: {len(blocked)}")
    print(f"lesson-panel median {med(p_chart):.0f} ms, lab median {med(k_chart):.0f} ms")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
