"""How fast the lab and the lesson panels answer a slider, near the kernel and far from it.

One JupyterLab on 127.0.0.1 (random port and token, temporary config) serves a notebook
holding the lab, the panels of lessons 03 (modal), 04 (damping), 08 (encoder, Bode) and
10 (shaping), and a peer -- a bare ipywidgets slider whose kernel callback writes its value
into an HTML label: the kernel round trip. Two headless Chromium tabs open it:

* **direct**: straight to the server;
* **remote**: through a proxy on 127.0.0.1 that holds every chunk 50 ms in each direction
  (a ~100 ms round trip, a hub far away), the order kept.

In each tab, for each view, the same events in turn -- an arrow key, a PageUp jump and a
25 px mouse drag on its first slider -- and for each the time from the event (``keydown``,
or the ``pointerdown`` that starts the drag: pressing on the track already moves the value) to

* the figure: the live view's charts redrawn (its ``data-frame`` counter moves);
* the readouts: the first change of the readouts box.

Views, routes and events are interleaved press by press, so all see the same machine
load. The panels compute in the browser (their browser views), so neither the route nor
the kernel should show in their times; the peer shows what a kernel round trip costs on
each route. The lab's browser view is also timed by itself in the same Chromium: one
frame (1001 instants solved exactly, the energy ledger, the readouts) at random settings:
the median of 40 blocks' means, 10 frames a block (the page's clock ticks in 0.1 ms).

Targets: every median at most 25 ms on both routes, remote at most 1.2x direct; the lab
frame at most 1 ms. The last line is::

    remote: lab N ms, panels M ms; direct: lab N ms, panels M ms

(the largest median, over events and figure/readouts, of the lab and of the panels).
Run: ``python bench/lab_latency.py [--samples 12]``. Needs /usr/bin/chromium.
"""

from __future__ import annotations

import argparse
import asyncio
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "browser"))
import nbformat  # noqa: E402
import servers  # noqa: E402


BENCH_NOTEBOOK = "lab_latency.ipynb"
#: One-way delay of the remote route, s.
DELAY = 0.050
#: The views measured: name -> the live view's root selector.
VIEWS = {"lab": ".fj-lab", "03 modal": ".fj-panel.bench-modal",
         "04 damping": ".fj-panel.bench-damping", "08 encoder": ".fj-panel.bench-encoder",
         "10 shaping": ".fj-panel.bench-shaping"}
EVENTS = ("arrow", "PageUp", "drag")

PEER = '''import ipywidgets as w
peer = w.FloatSlider(value=0.5, min=0, max=1, step=0.01, description="peer")
peer.add_class("peer-slider")
peer_out = w.HTML("0.50")
peer_out.add_class("peer-out")
peer.observe(lambda ch: setattr(peer_out, "value", f"{ch['new']:.2f}"), names="value")
w.VBox([peer, peer_out])'''


def _notebook() -> str:
    nb = nbformat.v4.new_notebook()
    cells = ["from flexjoint.lessons.lab import Lab\nlab = Lab()\nlab"]
    for name in ("modal", "damping", "encoder", "shaping"):
        cells.append(f"from flexjoint.lessons import {name}\np_{name} = {name}.panel()\n"
                     f"p_{name}.widget.add_class('bench-{name}')\np_{name}")
    cells.append(PEER)
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    return nbformat.writes(nb)


class DelayProxy:
    """A TCP proxy on 127.0.0.1 that holds each chunk `delay` s in each direction."""

    def __init__(self, target_port: int, delay: float = DELAY):
        self.target, self.delay = target_port, delay
        self.port = servers.free_port()
        self.loop = asyncio.new_event_loop()
        started = threading.Event()
        self.thread = threading.Thread(target=self._run, args=(started,), daemon=True)
        self.thread.start()
        started.wait(10)

    def _run(self, started):
        asyncio.set_event_loop(self.loop)
        server = self.loop.run_until_complete(
            asyncio.start_server(self._client, "127.0.0.1", self.port))
        self.serving = self.loop.create_task(server.serve_forever())
        started.set()
        try:
            self.loop.run_until_complete(self.serving)
        except asyncio.CancelledError:
            pass
        finally:  # end every connection's pumps before the loop closes, quietly
            pending = asyncio.all_tasks(self.loop)
            for task in pending:
                task.cancel()
            self.loop.run_until_complete(asyncio.gather(*pending, return_exceptions=True))
            self.loop.close()

    async def _pump(self, reader, writer):
        queue = asyncio.Queue()

        async def send():
            while True:
                due, data = await queue.get()
                if data is None:
                    break
                await asyncio.sleep(max(0.0, due - time.monotonic()))
                writer.write(data)
                await writer.drain()
            writer.close()

        sender = asyncio.ensure_future(send())
        try:
            while data := await reader.read(65536):
                queue.put_nowait((time.monotonic() + self.delay, data))
        except (ConnectionError, OSError):
            pass
        queue.put_nowait((0.0, None))
        await sender

    async def _client(self, reader, writer):
        # A connection's task must end normally even when stop() cancels it: asyncio's stream
        # callback asks a finished client task for its exception, which for a cancelled task
        # prints a CancelledError traceback.
        try:
            up_reader, up_writer = await asyncio.open_connection("127.0.0.1", self.target)
            await asyncio.gather(self._pump(reader, up_writer), self._pump(up_reader, writer),
                                 return_exceptions=True)
        except (OSError, asyncio.CancelledError):
            writer.close()

    def stop(self):
        self.loop.call_soon_threadsafe(self.serving.cancel)
        self.thread.join(10)


ARM = """([root, start]) => {
    const view = document.querySelector(root + ' .fj-live') || document.querySelector(root);
    const text = document.querySelector(root + ' .fj-readout-box') || document.querySelector(root);
    const r = window.__fj = {start: null, chart: null, text: null};
    const frame0 = view.dataset.frame;
    const oc = new MutationObserver(() => {
        if (r.chart === null && view.dataset.frame !== frame0) r.chart = performance.now(); });
    oc.observe(view, {attributes: true, attributeFilter: ['data-frame']});
    const ot = new MutationObserver(() => { if (r.text === null) r.text = performance.now(); });
    ot.observe(text, {subtree: true, childList: true, characterData: true});
    r.stop = () => { oc.disconnect(); ot.disconnect(); };
    document.addEventListener(start, () => { if (r.start === null) r.start = performance.now(); },
                              {capture: true});
}"""


def _event(page, root, slider, event, i):
    """One event on `slider` of the view at `root`: (ms to the figure or None, ms to the readouts)."""
    handle = page.locator(slider).first
    handle.focus()
    page.wait_for_timeout(120)       # JupyterLab's own answer to a focus change is not timed
    start = "pointerdown" if event == "drag" else "keydown"   # a press on the track moves the value
    page.evaluate(ARM, [root, start])
    if event == "drag":
        box = handle.bounding_box()
        y = box["y"] + box["height"] / 2
        x = box["x"] + box["width"] * (0.3 if i % 2 == 0 else 0.7)
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + (25 if i % 2 == 0 else -25), y, steps=5)
        page.mouse.up()
    else:
        key = {"arrow": ("ArrowRight", "ArrowLeft"), "PageUp": ("PageUp", "PageDown")}[event]
        page.keyboard.press(key[i % 2])
    chart = root != ".peer-out"        # the peer has no chart
    done = ("() => window.__fj.start !== null && window.__fj.text !== null"
            + (" && window.__fj.chart !== null" if chart else ""))
    page.wait_for_function(done, timeout=15_000)
    r = page.evaluate("() => { window.__fj.stop(); return window.__fj; }")
    page.wait_for_timeout(120)
    return (r["chart"] - r["start"] if chart else None), r["text"] - r["start"]


def _lab_frame_median(page) -> float:
    from flexjoint.lessons.browser import ENTRY
    from flexjoint.view.bundle import bundle
    from flexjoint.view.live import UPLOT_JS

    code = bundle(ENTRY.with_name("lab.js"), prelude=UPLOT_JS.read_text(encoding="utf-8"))
    return page.evaluate("""async (code) => {
        const url = URL.createObjectURL(new Blob([code], {type: 'text/javascript'}));
        const lab = await import(url);
        let seed = 7;
        const rand = () => { seed = (seed * 16807) % 2147483647; return seed / 2147483647; };
        // performance.now() ticks in 0.1 ms steps on a page that is not cross-origin
        // isolated: time blocks of 10 frames (their GC pauses included) and take the median
        // block's mean, after 2 blocks of warm-up.
        const times = [];
        for (let b = 0; b < 42; b++) {
            const block = [];
            for (let i = 0; i < 10; i++) {
                block.push({k: 1 + Math.round(rand() * 62) / 2, c: Math.round(rand() * 150) / 100,
                            twist: Math.round((rand() - 0.5) * 40) / 100,
                            u: Math.round((rand() - 0.5) * 40) / 20, load: 0.0,
                            theta_dot0: 0.0, q_dot0: 0.0, time: Math.round(rand() * 100) / 100});
            }
            const t0 = performance.now();
            for (const values of block) lab.panelView(values);
            if (b >= 2) times.push((performance.now() - t0) / 10);
        }
        times.sort((a, b) => a - b);
        return times[times.length >> 1];
    }""", code)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=12, help="events of each kind per view")
    args = parser.parse_args(argv)
    if not servers.CHROMIUM.exists():
        print(f"{servers.CHROMIUM} is missing: apt-get install -y chromium", file=sys.stderr)
        return 2
    results = {(route, view, event): ([], []) for route in ("direct", "remote")
               for view in [*VIEWS, "peer"] for event in EVENTS}
    with tempfile.TemporaryDirectory(prefix="fj-bench-") as tmp:
        home = Path(tmp)
        with servers.jupyter_lab(home, {BENCH_NOTEBOOK: _notebook(),
                                        "remote_" + BENCH_NOTEBOOK: _notebook()}) as server, \
                servers.chromium(home) as (context, blocked):
            proxy = DelayProxy(int(server.url.rsplit(":", 1)[1].rstrip("/")))
            try:
                remote = servers.Server.__new__(servers.Server)
                remote.url, remote.token = f"http://127.0.0.1:{proxy.port}/", server.token
                pages = {}
                for route, srv, name in (("direct", server, BENCH_NOTEBOOK),
                                         ("remote", remote, "remote_" + BENCH_NOTEBOOK)):
                    page = pages[route] = context.new_page()
                    page.set_viewport_size({"width": 1400, "height": 900})
                    servers.open_lab_in_jupyterlab(page, srv, name=name, timeout=180_000)
                    page.locator(".peer-out").first.wait_for()
                    servers.settle(page)
                for i in range(args.samples):
                    for event in EVENTS:
                        for route, page in pages.items():
                            for view, root in VIEWS.items():
                                slider = f"{root} input[type=range]"
                                chart, text = _event(page, root, slider, event, i)
                                results[(route, view, event)][0].append(chart)
                                results[(route, view, event)][1].append(text)
                            if event != "drag":    # the peer: a noUi handle, keys only
                                _, text = _event(page, ".peer-out", ".peer-slider .noUi-handle",
                                                 event, i)
                                results[(route, "peer", event)][1].append(text)
                frame_ms = _lab_frame_median(pages["direct"])
            finally:
                proxy.stop()
    med = statistics.median
    print(f"events per view and kind: {args.samples}; remote route: {1000 * DELAY:.0f} ms each "
          "way (median ms from the event to the changed figure / readouts)")
    worst = {}
    ok = True
    for view in VIEWS:
        for event in EVENTS:
            line = [f"{view:>11} {event:>6}:"]
            for route in ("direct", "remote"):
                charts, texts = results[(route, view, event)]
                c, t = med(charts), med(texts)
                worst[(route, view)] = max(worst.get((route, view), 0.0), c, t)
                ok &= c <= 25 and t <= 25
                line.append(f"{route} figure {c:5.1f} readouts {t:5.1f}")
            d = max(med(results[("direct", view, event)][0]), med(results[("direct", view, event)][1]))
            r = max(med(results[("remote", view, event)][0]), med(results[("remote", view, event)][1]))
            ok &= r <= 1.2 * d
            line.append(f"remote/direct {r / d:.2f}")
            print("  ".join(line))
    for event in ("arrow", "PageUp"):
        d = med(results[("direct", "peer", event)][1])
        r = med(results[("remote", "peer", event)][1])
        print(f"       peer {event:>6}: direct {d:5.1f} ms, remote {r:5.1f} ms (a kernel round trip)")
    print(f"lab browser view, one frame of 1001 instants: median {frame_ms:.3f} ms "
          f"(target <= 1 ms: {'PASS' if frame_ms <= 1.0 else 'FAIL'})")
    print(f"requests leaving 127.0.0.1: {len(blocked)}")
    print(f"every median <= 25 ms and remote <= 1.2x direct: {'PASS' if ok else 'FAIL'}")
    panels = [v for v in VIEWS if v != "lab"]
    print(f"remote: lab {worst[('remote', 'lab')]:.0f} ms, panels "
          f"{max(worst[('remote', v)] for v in panels):.0f} ms; direct: lab "
          f"{worst[('direct', 'lab')]:.0f} ms, panels {max(worst[('direct', v)] for v in panels):.0f} ms")
    return 0 if ok and frame_ms <= 1.0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
