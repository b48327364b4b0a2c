"""Each lesson's panel means the same in both languages: its browser view against its Python view.

A lesson with a panel has ``panel_view(**values)`` in ``flexjoint/lessons/<name>.py`` and its
twin ``panelView(values)`` in ``flexjoint/lessons/<name>.js``, which the browser runs on every
slider move. For every such lesson (found by the two files, so a new lesson is covered
without editing this test), both are run at the panel's starting values, at each slider's
two ends and at :data:`SETTINGS` random settings on the sliders' own grid, and:

* every curve (x and y, broadcast as the chart receives them, before any float32 packing)
  agrees within :data:`RTOL` of that curve's scale, the largest magnitude it holds (a
  curve that is exactly zero must be exactly zero in both), or, for a curve that is the
  difference of two computed curves (:data:`DIFFERENCES`), within :data:`OPERAND_ULPS`
  units in the last place of its operands' scale, if that is more: each operand carries its
  own rounding (numpy's ``tan`` is glibc's, not correctly rounded in
  about 0.25 % of arguments; the browser's is), and their difference cannot be closer than
  that;
* every readout, the description, the note and the readouts' HTML are the same strings;
* every plot's labels, scales, cursor, limits and curves' keys, labels, colours, dashes
  and markers agree, and so does the chart spec the browser builds from them
  (``live.js``'s ``plotSpec`` against ``live.py``'s ``plot_spec``);
* values Python refuses, the browser refuses with the same message.
"""

from __future__ import annotations

import importlib
import inspect
import math
from pathlib import Path

import numpy as np
import pytest
from jsrun import Batch

from flexjoint.view.live import plot_spec
from flexjoint.view.panel import readout_html

pytestmark = pytest.mark.slow

LESSONS = Path(__file__).resolve().parents[2] / "flexjoint" / "lessons"
PANELS = Path(__file__).with_name("panels.mjs")
#: Random settings per panel, besides the starting values and each slider's two ends. They are
#: a Latin hypercube on the sliders' grids (:func:`grid_values`): every slider's range is cut
#: into this many equal strata and each stratum is visited once, in an order drawn for each
#: slider on its own, so every part of every range is reached, which as many independent
#: draws would not promise (200 of them left stretches of a 200-step slider unvisited).
SETTINGS = 64
#: Largest difference between the two languages, relative to a curve's scale.
RTOL = 1e-12
#: How far a difference of two computed curves may differ, in last places of its operands.
OPERAND_ULPS = 8
#: Curves that are a difference of two computed curves: (lesson, curve key) -> the scale of
#: the operands at the panel's values (rad). Lesson 06's error |RK4 - exact| twist is about
#: 2e-13 rad at h = 1e-4, where one last bit of the exact twist (0.1 rad) is 1e-17 rad.
DIFFERENCES = {
    ("numerical", "error"): lambda values: abs(importlib.import_module(
        "flexjoint.core.presets").preset("free").twist),
}


def twins():
    """Lessons with a Python panel and a browser view beside it."""
    out = []
    for js in sorted(LESSONS.glob("*.js")):
        py = js.with_suffix(".py")
        if py.exists() and "export function panelView" in js.read_text(encoding="utf-8"):
            module = importlib.import_module(f"flexjoint.lessons.{js.stem}")
            if hasattr(module, "panel") or hasattr(module, "Lab"):
                out.append(js.stem)
    return out


def build(name):
    """The lesson's panel (the lab: a Lab) and its sliders by name."""
    module = importlib.import_module(f"flexjoint.lessons.{name}")
    panel = module.panel() if hasattr(module, "panel") else module.Lab()
    return panel, {key: getattr(s, "slider", s) for key, s in panel.sliders.items()}


def grid_values(slider, rng, count):
    """`count` values on `slider`'s grid, one from each of `count` equal strata, shuffled."""
    if slider.options:
        points = [float(value) for _, value in slider.options]
    else:
        n = int(round((slider.max - slider.min) / slider.step))
        points = [round(slider.min + i * slider.step, slider.decimals + 2) for i in range(n + 1)]
    where = (np.arange(count) + rng.random(count)) / count  # one in each stratum of [0, 1)
    index = np.minimum((where * len(points)).astype(int), len(points) - 1)
    return [points[i] for i in rng.permutation(index)]


def settings(name):
    """The panel's starting values, each slider at both ends, then random grid points."""
    panel, sliders = build(name)
    start = dict(panel.widget.values)
    out = [start]
    for key, s in sliders.items():
        ends = ([s.options[0][1], s.options[-1][1]] if s.options else [s.min, s.max])
        out += [{**start, key: float(v)} for v in ends]
    rng = np.random.default_rng(sum(map(ord, name)))  # a fixed draw per lesson
    columns = {key: grid_values(s, rng, SETTINGS) for key, s in sliders.items()}
    out += [{key: column[i] for key, column in columns.items()} for i in range(SETTINGS)]
    return panel, out


def listed(x):
    """Tuples (matplotlib line styles) as lists, as JSON carries them."""
    if isinstance(x, tuple):
        return [listed(v) for v in x]
    return x


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= RTOL * np.maximum(1.0, np.abs(a))))


def data(curve_x, curve_y):
    x, y = np.broadcast_arrays(np.asarray(curve_x, dtype=float), np.asarray(curve_y, dtype=float))
    return np.atleast_1d(x), np.atleast_1d(y)


def within_scale(ref, got, operands=0.0):
    ref, got = np.asarray(ref, dtype=float), np.asarray(got, dtype=float)
    if ref.shape != got.shape:
        return f"shape {got.shape} instead of {ref.shape}"
    finite = np.isfinite(ref)
    if not np.array_equal(finite, np.isfinite(got)) or not np.array_equal(ref[~finite],
                                                                          got[~finite]):
        return "the non-finite values differ"
    if not finite.any():
        return None
    scale = float(np.max(np.abs(ref[finite])))
    worst = float(np.max(np.abs(ref[finite] - got[finite])))
    allowed = max(RTOL * scale, OPERAND_ULPS * np.spacing(operands))
    if worst > allowed or (allowed == 0.0 and worst != 0.0):
        return f"off by {worst:.3g}, {worst / scale if scale else math.inf:.3g} of the scale {scale:.3g}"
    return None


def differences(py, js, py_html, js_out, specs_py, operands=lambda key: 0.0):
    """Everything in which the browser's view differs from Python's, as sentences.

    ``operands(key)`` is the scale of the operands of a curve that is a difference
    (:data:`DIFFERENCES`), else 0.
    """
    out = []
    jv = js_out["view"]
    for field in ("description", "note", "readouts_html", "status_html"):
        if (jv.get(field) or "") != (getattr(py, field) or ""):
            out.append(f"{field}: {jv.get(field)!r} instead of {getattr(py, field)!r}")
    if [list(r) for r in jv["readouts"]] != [list(r) for r in py.readouts]:
        out.append(f"readouts: {jv['readouts']} instead of {[list(r) for r in py.readouts]}")
    if js_out["readouts_html"] != py_html:
        out.append("the readouts' HTML differs")
    if len(jv["plots"]) != len(py.plots):
        return out + [f"{len(jv['plots'])} plots instead of {len(py.plots)}"]
    for i, (pp, jp) in enumerate(zip(py.plots, jv["plots"])):
        for field in ("xlabel", "ylabel", "xscale", "yscale", "cursor_label"):
            if jp[field] != getattr(pp, field):
                out.append(f"plot {i} {field}: {jp[field]!r} instead of {getattr(pp, field)!r}")
        for field in ("cursor", "ylim"):
            if not close(getattr(pp, field), jp[field]):
                out.append(f"plot {i} {field}: {jp[field]!r} instead of {getattr(pp, field)!r}")
        if [c["key"] for c in jp["curves"]] != [c.key for c in pp.curves]:
            out.append(f"plot {i} curve keys: {[c['key'] for c in jp['curves']]}")
            continue
        for pc, jc in zip(pp.curves, jp["curves"]):
            for field in ("label", "color", "dashed", "marker"):
                if jc[field] != getattr(pc, field):
                    out.append(f"curve {pc.key} {field}: {jc[field]!r} instead of "
                               f"{getattr(pc, field)!r}")
            if listed(jc["linestyle"]) != listed(pc.linestyle):
                out.append(f"curve {pc.key} linestyle: {jc['linestyle']!r} instead of "
                           f"{pc.linestyle!r}")
            (px, py_), (jx, jy) = data(pc.x, pc.y), data(jc["x"], jc["y"])
            for axis, ref, got in (("x", px, jx), ("y", py_, jy)):
                problem = within_scale(ref, got, operands(pc.key) if axis == "y" else 0.0)
                if problem:
                    out.append(f"curve {pc.key} {axis}: {problem}")
        if js_out["specs"][i] != specs_py[i]:
            out.append(f"plot {i}'s chart spec differs: {js_out['specs'][i]} instead of "
                       f"{specs_py[i]}")
    return out


@pytest.mark.parametrize("name", twins())
def test_the_browser_view_is_the_python_view(name):
    panel, cases = settings(name)
    table = panel.widget.spec.get("table")
    batch = Batch([{"op": "view", "lesson": name, "values": v, "table": table} for v in cases],
                  runner=PANELS)
    module = importlib.import_module(f"flexjoint.lessons.{name}")
    results, _ = batch.result()
    problems = []
    for values, result in zip(cases, results):
        try:
            py = module.panel_view(**values)
        except (ValueError, TypeError, ArithmeticError) as err:
            if "error" not in result or result["error"]["message"] != str(err):
                problems.append((values, f"Python refuses ({err}); the browser gives {result}"))
            continue
        if "error" in result:
            problems.append((values, f"the browser refuses: {result['error']}"))
            continue
        specs = [plot_spec(p, f"plot{i}") for i, p in enumerate(py.plots)]
        found = differences(py, result["ok"], readout_html(py), result["ok"], specs,
                            lambda key, v=values: DIFFERENCES.get((name, key), lambda _: 0.0)(v))
        if found:
            problems.append((values, found[:4]))
    assert len(cases) >= SETTINGS
    assert not problems, f"{len(problems)} of {len(cases)} settings differ, e.g. {problems[:3]}"


def test_every_lesson_panel_has_its_browser_view():
    """A lesson with a panel has its twin beside it (the browser computes every panel)."""
    missing = []
    for py in sorted(LESSONS.glob("*.py")):
        if py.stem.startswith("_") or py.stem in ("common", "browser"):
            continue
        if "def panel(" in py.read_text(encoding="utf-8") and py.stem not in twins():
            missing.append(py.stem)
    assert missing == [], f"lessons without a browser view beside their panel: {missing}"


@pytest.mark.parametrize("name", twins())
def test_a_value_that_is_not_a_number_is_refused_alike(name):
    """Every numeric parameter of a view, set to NaN, is refused by name in both languages.

    A view shows no "—" for a parameter it was given: Python raises a message naming the
    parameter (and its unit), and the browser raises the same message.
    """
    module = importlib.import_module(f"flexjoint.lessons.{name}")
    panel, _ = build(name)
    params = dict.fromkeys([p.name for p in inspect.signature(module.panel_view).parameters.values()
                            if type(p.default) is float] + list(panel.widget.values))
    cases = [{param: math.nan} for param in params]
    table = panel.widget.spec.get("table")
    results, _ = Batch([{"op": "view", "lesson": name, "values": v, "table": table}
                        for v in cases], runner=PANELS).result()
    problems = []
    for values, result in zip(cases, results):
        (param,) = values
        try:
            module.panel_view(**values)
            problems.append(f"Python shows a view for {param} = nan")
            continue
        except (ValueError, TypeError) as err:
            message = str(err)
        if param not in message.split(" ", 1)[0] and not message.startswith("Cannot"):
            problems.append(f"{param} = nan: the message does not name it: {message}")
        if "error" not in result or result["error"]["message"] != message:
            problems.append(f"{param} = nan: Python says {message!r}, the browser {result}")
    assert params
    assert not problems, problems
