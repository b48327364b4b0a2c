"""readouts.js and lab.js against flexjoint.readouts and flexjoint.lab: identical strings.

For 700 experiments read at one instant -- the presets of fj.PRESETS at several times, random
lab settings on the sliders' steps, random joints and states beyond the lab's ranges, and
values made to hit formatting edges (exact binary ties at 3 decimals in the status sentence,
zeta = 0.0625 exactly, tiny negative readouts that must not show as -0.000000, an angle of
1e22 rad past toFixed's 1e21, c = -0.0, a damped frequency that has no value) -- the keys and
their order, every string (regime, status, format_readouts' table, the lab's rows, report
and regime line) are identical to Python's and every number agrees within 1e-12 of its
scale (test_exact's definition). For 100 lab frames (presets and random slider settings),
the readouts' HTML, the regime line's HTML, the report and the charts' description are
identical, and the chart series agree within 1e-12 of their scale.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flexjoint as fj
from flexjoint.lessons import lab
from flexjoint.lessons.lab import GRID, LabState, Settings, readout_html, status_html
from flexjoint.core.readouts import NO_VALUE
from jsrun import Batch
from .test_exact import FIELDS, _scales

READOUT_FIELDS = [k for k in fj.readouts(fj.solve(fj.Joint(k=8.0), 0.1)) if k in FIELDS]
LAB_STEPS = {"k": (1.0, 32.0, 0.5), "c": (0.0, 1.5, 0.01), "twist": (-0.2, 0.2, 0.0025),
             "u": (-1.0, 1.0, 0.05), "load": (-1.0, 1.0, 0.05), "theta_dot0": (-5.0, 5.0, 0.1),
             "q_dot0": (-5.0, 5.0, 0.1), "time": (0.0, 1.0, 0.01)}


def _on_step(rng, name):
    low, high, step = LAB_STEPS[name]
    n = int(rng.integers(0, round((high - low) / step) + 1))
    return round(low + n * step, 10) + 0.0


def _lab_settings(rng):
    s = {name: _on_step(rng, name) for name in LAB_STEPS}
    kind = int(rng.integers(0, 4))
    if kind == 0:
        s["u"] = s["load"]          # balanced torques
    elif kind == 1:
        s["theta_dot0"] = s["q_dot0"] = 0.0
    return s


def _experiments():
    """(joint params, time, solve inputs) read at one instant."""
    rng = np.random.default_rng(31)
    out = []
    for p in fj.PRESETS.values():
        for t in (p.time, 0.0, 0.05, 0.0625, 0.125, 0.375, 1.0):
            out.append(({"k": p.k, "c": p.c}, t, {"theta0": p.twist, "u": p.u, "load": p.load}))
    for _ in range(300):
        s = _lab_settings(rng)
        out.append(({"k": s["k"], "c": s["c"]}, s["time"],
                    {"theta0": s["twist"], "theta_dot0": s["theta_dot0"], "q_dot0": s["q_dot0"],
                     "u": s["u"], "load": s["load"]}))
    for i in range(300):
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-3, 0.5), (-3, 0.5), (-1, 4)))
        crit = fj.Joint(k=k, Jm=Jm, Jl=Jl).critical_damping
        zeta = float(rng.choice([0.0, 10 ** rng.uniform(-3, 3), 1.0, 1.0 + 5e-10]))
        x = rng.uniform(-1, 1, 6) * np.array([1, 1, 10, 10, k, k]) * float(rng.choice([1e-3, 1.0]))
        inputs = dict(zip(("theta0", "q0", "theta_dot0", "q_dot0", "u", "load"), map(float, x)))
        if i % 3 == 0:
            inputs["load"] = inputs["u"]
        out.append(({"k": k, "c": zeta * crit, "Jm": Jm, "Jl": Jl},
                    float(10 ** rng.uniform(-4, 1)), inputs))
    half = {"Jm": 0.5, "Jl": 0.5}  # J = 1, mu = 0.25: at k = 1 the critical damping is 1 exactly
    out += [
        ({"k": 1.0, "c": 0.0625, **half}, 0.5, {"u": 0.5625, "load": 0.5}),        # 0.062, not 0.063
        ({"k": 1.0, "c": 1.0625, **half}, 0.5, {"u": -0.5, "load": -0.4375}),
        ({"k": 1.0, "c": 0.3125, **half}, 0.0625, {"theta_dot0": 0.0625, "q_dot0": 0.0625}),
        ({"k": 1.0, "c": 0.0, **half}, 0.0625, {"theta0": 0.0625, "q0": 0.0625, "u": 0.25, "load": 0.25}),
        ({"k": 1.0, "c": 0.0, **half}, 0.125, {"theta0": 0.0625, "q0": 0.0625}),
        ({"k": 8.0, "c": 0.2}, 0.1, {"theta0": -1e-9}),                             # tiny negatives
        ({"k": 8.0, "c": 0.2}, 0.1, {"theta0": -4e-7, "q0": -4e-7, "u": -1e-7, "load": -1e-7}),
        ({"k": 8.0, "c": 0.2}, 0.1, {"theta0": 1e22, "q0": 1e22}),                 # past 1e21
        ({"k": 8.0, "c": -0.0}, 0.1, {"theta0": 0.1}),                              # c = -0.0
        ({"k": 8.0, "c": 2.0}, 0.1, {"theta0": 0.1}),                               # no damped frequency
        ({"k": 8.0}, 0.0, {}),                                                      # nothing moves
    ]
    return out


def _lab_frames():
    rng = np.random.default_rng(32)
    frames = [{"k": p.k, "c": p.c, "twist": p.twist, "u": p.u, "load": p.load, "time": t}
              for p in fj.PRESETS.values() for t in (p.time, 0.0, 0.125, 1.0)]
    frames += [_lab_settings(rng) for _ in range(80)]
    return frames


def _python_readouts(joint, t, inputs):
    j = fj.Joint(**joint)
    r = fj.solve(j, t, **inputs)
    values = fj.readouts(r)
    return r, values, {"status": fj.status(r), "table": fj.format_readouts(values, t),
                       "regime_text": _regime_text(j), "report": _report(values, t, j)}


def _regime_text(joint):
    """Python's LabState.regime_text() for any joint (it reads only self.joint)."""
    s = LabState.__new__(LabState)
    s.joint = joint
    return s.regime_text()


def _report(values, t, joint):
    """Python's LabState.report() for any experiment: it reads only readouts(), settings.time
    and joint, so a bare LabState gets those (a time outside the lab's range too)."""
    s = LabState.__new__(LabState)
    s.joint, s.settings = joint, Settings()
    object.__setattr__(s.settings, "time", t)
    s.readouts = lambda: values
    return s.report()


@pytest.fixture(scope="module")
def answers():
    experiments, frames = _experiments(), _lab_frames()
    cases = ([{"op": "readouts", "joint": j, "t": t, "inputs": i} for j, t, i in experiments]
             + [{"op": "lab", "values": f, "series": True} for f in frames])
    batch = Batch(cases)
    py_readouts = [_python_readouts(*e) for e in experiments]
    py_frames = []
    for f in frames:
        state = LabState(Settings(**f))
        py_frames.append((state, {"values": state.readouts(), "report": state.report(),
                                  "regime_text": state.regime_text(), "status": state.status(),
                                  "description": state.description(),
                                  "readout_html": readout_html(state),
                                  "status_html": status_html(state)}))
    results, _ = batch.result()
    return experiments, frames, py_readouts, py_frames, results


def _number_errors(py_values, js_values, r):
    scales = _scales(r, READOUT_FIELDS)
    return {k: abs(js_values[k] - py_values[k]) / scales[k] for k in READOUT_FIELDS}


def test_readouts_and_strings_are_identical(answers):
    experiments, _, py_readouts, _, results = answers
    assert len(experiments) >= 500
    worst = 0.0
    for e, (r, values, strings), got in zip(experiments, py_readouts, results):
        assert "ok" in got, (e, got)
        js = got["ok"]
        assert list(js["values"]) == list(values), e                  # same keys, same order
        for key, want in values.items():
            have = js["values"][key]
            if key in READOUT_FIELDS:
                continue
            if isinstance(want, float):  # JSON brings 0.0 as 0; the codec keeps -0.0
                assert isinstance(have, (int, float)) and not isinstance(have, bool), (e, key)
                assert have == want and math.copysign(1, have) == math.copysign(1, want), (e, key)
            else:
                assert have == want and type(have) is type(want), (e, key, want, have)
        worst = max(worst, *_number_errors(values, js["values"], r).values())
        for name in ("status", "table", "regime_text", "report"):
            assert js[name] == strings[name], (e, name)
        assert js["status"] == values["status"]
        rows = [[key, f"{label} ({unit})" if unit else label, fj.fmt(values[key])]
                for key, label, unit in lab._READOUT_ROWS]
        assert js["rows"]["readouts"] == rows
        assert js["rows"]["energy"] == [[key, label, fj.fmt(values[key])]
                                        for key, label in lab._ENERGY_ROWS]
    assert worst <= 1e-12, worst


def test_the_edges_are_in_the_batch(answers):
    _, _, py_readouts, _, _ = answers
    statuses = [values["status"] for _, values, _ in py_readouts]
    assert any("(\N{GREEK SMALL LETTER ZETA} = 0.062)" in s for s in statuses)
    assert any("u - load = 0.062 N m" in s for s in statuses)
    assert any("at 0.062 rad/s:" in s for s in statuses)
    assert any("never moves from 0.062 rad" in s for s in statuses)
    tables = [strings["table"] for _, _, strings in py_readouts]
    assert any("Readouts at t = 0.062 s" in t for t in tables)
    assert any("10000000000000000000000.000000" in t for t in tables)
    assert any(NO_VALUE in t for t in tables)
    assert any(values["damping_ratio"] == 0.0 and math.copysign(1, values["damping_ratio"]) < 0
               for _, values, _ in py_readouts)  # c = -0.0
    reports = [strings["report"] for _, _, strings in py_readouts]
    assert any(r.startswith("Readouts at 0.12 s") for r in reports)
    # tiny negative readouts are there, and shown without a minus sign
    assert any(0 > v > -5e-7 for _, values, _ in py_readouts for v in values.values()
               if isinstance(v, float))


def test_lab_frames_are_identical(answers):
    _, frames, _, py_frames, results = answers
    results = results[-len(frames):]
    worst = 0.0
    for f, (state, want), got in zip(frames, py_frames, results):
        assert "ok" in got, (f, got)
        js = got["ok"]
        for name in ("report", "regime_text", "status", "description", "readout_html",
                     "status_html"):
            assert js[name] == want[name], (f, name)
        assert list(js["values"]) == list(want["values"])
        series = state.series()
        assert np.array_equal(js["series"]["twist_eq"], series["twist_eq"])
        r = state.response
        scales = _scales(r, ("twist", "theta", "q", "stored_energy", "motor_work", "load_work"))
        scales.update(loss=max(float(np.max(np.abs(series["loss"]))), 1e-300))
        for key, field in (("twist", "twist"), ("theta", "theta"), ("q", "q"),
                           ("stored", "stored_energy"), ("motor_work", "motor_work"),
                           ("load_work", "load_work"), ("loss", "loss")):
            err = float(np.max(np.abs(js["series"][key] - series[key]))) / scales[field]
            worst = max(worst, err)
            assert err <= 1e-12, (f, key, err)
        assert js["series"]["twist"].shape == GRID.shape
    print(f"\nlab frames: {len(frames)}, worst series error {worst:.1e} of scale")
