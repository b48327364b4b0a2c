"""Helpers to run the browser twins (``flexjoint/**/*.js``) in Node and compare them with Python.

Each test module sends one JSON batch of cases to one Node process (``runner.mjs`` for the
core's twins, ``panels.mjs`` for the lessons' views) through :func:`run_js` and compares the
answers with the Python reference computed in the test.

The codec carries what JSON cannot: ``{"$float": "nan" | "inf" | "-inf" | "-0"}`` and
``{"$f64": base64}`` for a float64 array (little-endian bytes), in both directions.

Without ``node`` on the PATH the tests are skipped, unless ``FLEXJOINT_REQUIRE_NODE=1``
makes that a failure.
"""

from __future__ import annotations

import base64
import json
import math
import os
import shutil
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

RUNNER = Path(__file__).with_name("runner.mjs")


def encode(value):
    """A Python value as the runner's JSON (floats JSON cannot carry and arrays as objects)."""
    if isinstance(value, np.ndarray):
        data = np.ascontiguousarray(value, dtype="<f8").tobytes()
        return {"$f64": base64.b64encode(data).decode("ascii")}
    if isinstance(value, (float, np.floating)):
        x = float(value)
        if math.isnan(x):
            return {"$float": "nan"}
        if math.isinf(x):
            return {"$float": "inf" if x > 0 else "-inf"}
        if x == 0.0 and math.copysign(1.0, x) < 0:
            return {"$float": "-0"}
        return x
    if isinstance(value, dict):
        return {k: encode(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [encode(v) for v in value]
    return value


def decode(obj):
    """``json.loads`` object hook undoing :func:`encode`."""
    if "$float" in obj and len(obj) == 1:
        return {"nan": math.nan, "inf": math.inf, "-inf": -math.inf, "-0": -0.0}[obj["$float"]]
    if "$f64" in obj and len(obj) == 1:
        return np.frombuffer(base64.b64decode(obj["$f64"]), dtype="<f8").copy()
    return obj


def node_path():
    """Path of ``node``, or skip (fail with FLEXJOINT_REQUIRE_NODE=1) when there is none."""
    path = shutil.which("node")
    if path is None:
        message = ("node (Node.js 20) is not on the PATH: the browser twin's tests run "
                   "flexjoint's .js twins in it; set FLEXJOINT_REQUIRE_NODE=1 to make this a "
                   "failure")
        if os.environ.get("FLEXJOINT_REQUIRE_NODE") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return path


class Batch:
    """One Node process running a batch of cases; :meth:`result` waits for its answers.

    Started before the Python reference is computed, so Node and Python run side by side.
    """

    def __init__(self, cases, runner=RUNNER):
        self.n = len(cases)
        proc = subprocess.Popen([node_path(), str(runner)], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        data = json.dumps(encode({"cases": cases}))
        self._answer = {}

        def talk():
            try:
                self._answer["io"] = proc.communicate(data, timeout=120)
            except subprocess.TimeoutExpired:
                proc.kill()
                self._answer["io"] = proc.communicate()
            self._answer["code"] = proc.returncode

        self._thread = threading.Thread(target=talk, daemon=True)
        self._thread.start()

    def result(self):
        """``(results, elapsed_ms)``: one ``{"ok": value}`` or ``{"error": {"name", "message",
        "pyType"}}`` per case, and the time Node spent on the cases, ms."""
        self._thread.join()
        stdout, stderr = self._answer["io"]
        if self._answer["code"] != 0:
            raise AssertionError(f"node failed ({self._answer['code']}):\n{stderr[-4000:]}")
        out = json.loads(stdout, object_hook=decode)
        assert len(out["results"]) == self.n
        return out["results"], out["elapsed_ms"]


def run_js(cases, runner=RUNNER):
    """Run `cases` (dicts with an ``op``) in one Node process; return (results, elapsed_ms)."""
    return Batch(cases, runner).result()


def python_error(func):
    """``(type name, str(err))`` of what `func()` raises, or None when it returns."""
    try:
        func()
    except Exception as err:  # noqa: BLE001 - the reference's exception, whatever it is
        return type(err).__name__, str(err)
    return None


def js_error(result):
    """``(pyType, message)`` of a runner result that is an error, or None."""
    if "error" not in result:
        return None
    return result["error"]["pyType"] or f"JS {result['error']['name']}", result["error"]["message"]
