"""What one lab frame costs in the browser twin (JavaScript, in Node) and in Python (a script).

Run: ``.venv/bin/python bench/evaluator.py [--rounds N] [--frames N]``

One lab frame is everything the lab computes when a slider moves: the experiment solved on
the 1001-point grid with the series the charts draw (twist, relative-equilibrium twist,
motor and load angles, stored energy, cumulative damper loss, motor and signed load work),
the readouts at the replay time (Simpson and exact damper loss, energy residual...), the
status sentence, the regime line, the readouts' and regime line's HTML and the charts'
description.

* JavaScript: ``labFrame(settings)`` of ``flexjoint/lessons/lab.js`` in one Node process
  (it also builds the plain-text report, which the Python frame below does not).
* Python, the peer, measured in the same run: ``LabState(Settings(...))`` (fj.solve on the
  grid), ``series()``, ``readout_html``, ``status_html`` and ``description()`` -- what
  ``Lab._push`` computes, without the widget's messages.

Both cycle through the same settings (the five presets and random slider settings in every
regime), in interleaved rounds so a busy neighbour on the shared machine slows both alike;
every frame is timed on its own and the medians are compared. Before timing, the script
checks that the two frames show the same readouts' HTML for every setting. Prints the
medians (with the 10th and 90th percentiles), their ratio, and PASS/FAIL against the 1 ms
target for the JavaScript frame; exits 1 on FAIL. BLAS runs on one thread.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

import flexjoint as fj  # noqa: E402
from flexjoint.lessons.lab import LabState, Settings, readout_html, status_html  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TARGET_MS = 1.0

#: A Node process that answers one JSON line per request: {"check": [settings...]} -> the
#: frames' readout HTML; {"time": [settings...], "frames": n} -> n per-frame times in ms.
NODE_SERVER = r"""
import { labFrame } from "%s";
import { createInterface } from "node:readline";
const lines = createInterface({ input: process.stdin });
for await (const line of lines) {
  const request = JSON.parse(line);
  if (request.check) {
    console.log(JSON.stringify(request.check.map((s) => labFrame(s).readoutHtml)));
  } else {
    const settings = request.time;
    const times = new Array(request.frames);
    let sink = 0;
    for (let i = 0; i < request.frames; i++) {
      const t0 = performance.now();
      const frame = labFrame(settings[i %% settings.length]);
      times[i] = performance.now() - t0;
      sink += frame.series.loss[1000];
    }
    console.log(JSON.stringify({ times, sink }));
  }
}
"""


def lab_settings(n_random=20, seed=5):
    """The presets and random slider settings (every regime), as dicts of floats."""
    out = [{"k": p.k, "c": p.c, "twist": p.twist, "u": p.u, "load": p.load, "time": p.time}
           for p in fj.PRESETS.values()]
    rng = np.random.default_rng(seed)
    for i in range(n_random):
        k = 1.0 + 0.5 * int(rng.integers(0, 63))
        c = [0.0, 0.2, 0.01 * int(rng.integers(1, 151)), 1.5][i % 4]
        out.append({"k": k, "c": c, "twist": round(-0.2 + 0.0025 * int(rng.integers(0, 161)), 4),
                    "u": round(-1.0 + 0.05 * int(rng.integers(0, 41)), 2),
                    "load": round(-1.0 + 0.05 * int(rng.integers(0, 41)), 2),
                    "theta_dot0": round(-5.0 + 0.1 * int(rng.integers(0, 101)), 1),
                    "q_dot0": round(-5.0 + 0.1 * int(rng.integers(0, 101)), 1),
                    "time": round(0.01 * int(rng.integers(0, 101)), 2)})
    return out


def python_frame(settings):
    """What the Python lab computes for one frame (Lab._push without the widget)."""
    state = LabState(Settings(**settings))
    state.series()
    return readout_html(state), status_html(state), state.description()


class Node:
    """One Node process running NODE_SERVER."""

    def __init__(self):
        node = shutil.which("node")
        if node is None:
            sys.exit("bench/evaluator.py needs node (Node.js 20) on the PATH")
        lab = (ROOT / "flexjoint" / "lessons" / "lab.js").as_uri()
        self.proc = subprocess.Popen([node, "--input-type=module", "-e", NODE_SERVER % lab],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.version = subprocess.run([node, "--version"], capture_output=True,
                                      text=True).stdout.strip()

    def ask(self, request):
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        return json.loads(self.proc.stdout.readline())

    def close(self):
        self.proc.stdin.close()
        self.proc.wait(timeout=10)


def percentiles(samples):
    q = np.percentile(samples, [10, 50, 90])
    return float(q[0]), float(q[1]), float(q[2])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=20, help="interleaved rounds (default 20)")
    parser.add_argument("--frames", type=int, default=100,
                        help="frames per round and side (default 100)")
    args = parser.parse_args(argv)
    settings = lab_settings()
    node = Node()
    try:
        js_html = node.ask({"check": settings})
        same = [a == python_frame(s)[0] for a, s in zip(js_html, settings)]
        if not all(same):
            sys.exit(f"the JavaScript and Python frames differ for {settings[same.index(False)]}")
        # warm-up: the JIT in Node, the caches in Python
        node.ask({"time": settings, "frames": 2000})
        for s in settings:
            python_frame(s)
        js, py = [], []
        for _ in range(args.rounds):
            js += node.ask({"time": settings, "frames": args.frames})["times"]
            for i in range(args.frames):
                t0 = time.perf_counter_ns()
                python_frame(settings[i % len(settings)])
                py.append((time.perf_counter_ns() - t0) / 1e6)
    finally:
        node.close()
    j10, j50, j90 = percentiles(js)
    p10, p50, p90 = percentiles(py)
    n = args.rounds * args.frames
    print(f"One lab frame (1001 points; {len(settings)} settings: the presets and random "
          f"slider settings; {n} frames a side in {args.rounds} interleaved rounds)")
    print(f"  JavaScript, labFrame in Node {node.version}: median {j50:.3f} ms "
          f"(p10 {j10:.3f}, p90 {j90:.3f})")
    print(f"  Python {sys.version.split()[0]}, LabState + series + readout_html + status_html "
          f"+ description: median {p50:.3f} ms (p10 {p10:.3f}, p90 {p90:.3f})")
    print(f"  ratio JavaScript / Python: {j50 / p50:.2f}")
    print(f"  mean JavaScript frame {statistics.fmean(js):.3f} ms, Python {statistics.fmean(py):.3f} ms")
    passed = j50 <= TARGET_MS
    print(f"{'PASS' if passed else 'FAIL'}: the JavaScript frame's median {j50:.3f} ms "
          f"{'<=' if passed else '>'} {TARGET_MS:g} ms")
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
