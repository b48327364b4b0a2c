"""shaping.js against flexjoint.core.shaping: shapers, shaped steps, residual vibration,
sensitivity and settling time as Python's, and the same refusals.

* ZV and ZVD designs for 300 random underdamped joints (numpy ``default_rng(10)``): times and
  amplitudes within 1e-15 relative (K = exp(-zeta pi/sqrt(1 - zeta^2)) is correctly rounded
  here, glibc's exp almost always is), the shaped steps' stairs likewise;
* residual vibration of random histories within 1e-12 of the plain step's (the amplitude a
  step of the same size leaves, the quantity it is compared with);
* lesson 10's every design point (each k of its slider, ZV and ZVD, c = 0.2): the residual
  vibration the command leaves on the joint it was designed for is rounding noise (about
  1e-17 rad), and it must be Python's noise exactly, as the panel marks it;
* shaper_sensitivity over lesson 10's ratios within 1e-12 of the largest value of the curve;
* settling_time and tolerance_band exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from jsrun import Batch, js_error, python_error

import flexjoint as fj
from flexjoint.core.shaping import (residual_vibration, settling_time, shaped_step, shaper,
                                    shaper_sensitivity, tolerance_band)
from flexjoint.lessons.shaping import SENSITIVITY_RATIOS

RUNNER = Path(__file__).with_name("core_b.mjs")


def underdamped(rng, n):
    out = []
    for _ in range(n):
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-2, 0), (-2, 0), (0, 2)))
        crit = fj.Joint(k=k, Jm=Jm, Jl=Jl).critical_damping
        c = 0.0 if rng.random() < 0.1 else float(rng.uniform(0.0, 0.95)) * crit
        out.append({"k": k, "c": c, "Jm": Jm, "Jl": Jl})
    return out


def rel(ref, got, tol):
    ref, got = np.asarray(ref, dtype=float), np.asarray(got, dtype=float)
    return ref.shape == got.shape and bool(np.all(np.abs(ref - got) <= tol * np.maximum(np.abs(ref), 1e-300)))


def test_shapers_and_their_steps():
    joints = underdamped(np.random.default_rng(10), 300)
    cases = [{"op": "shaper", "joint": p, "kind": kind} for p in joints for kind in ("zv", "zvd")]
    results, _ = Batch(cases, runner=RUNNER).result()
    for case, result in zip(cases, results):
        s = shaper(fj.Joint(**case["joint"]), case["kind"])
        got = result["ok"]
        assert rel(s.times, got["times"], 1e-15) and rel(s.amplitudes, got["amplitudes"], 1e-15), case
        assert got["delay"] == s.delay and got["damped_frequency"] == s.damped_frequency
        assert got["damping_ratio"] == s.damping_ratio
        assert rel(s.shape_step(1.0), got["step"], 1e-15) and rel(s.shape_step(0.7), got["step2"], 1e-15)


def test_residual_vibration_of_random_histories():
    rng = np.random.default_rng(11)
    joints = underdamped(rng, 300)
    cases = []
    for p in joints:
        n = int(rng.integers(1, 5))
        starts = np.concatenate([[0.0], np.sort(rng.uniform(0, 1.0, n - 1))])
        segments = [[float(s), float(rng.normal())] for s in starts]
        initial = {"theta0": float(rng.normal()), "q_dot0": float(rng.normal())} if rng.random() < 0.3 else {}
        cases.append({"op": "residual", "joint": p, "segments": segments, "initial": initial})
    cases += [{"op": "residual", "joint": p, "segments": [[0.0, 1.0]], "initial": {}} for p in joints]
    results, _ = Batch(cases, runner=RUNNER).result()
    plain = {}
    for case, result in zip(cases[len(joints):], results[len(joints):]):
        plain[str(case["joint"])] = residual_vibration(fj.Joint(**case["joint"]), [(0.0, 1.0)])
    for case, result in zip(cases, results):
        j = fj.Joint(**case["joint"])
        R = residual_vibration(j, case["segments"], **case["initial"])
        size = max(abs(s[1]) for s in case["segments"]) + sum(abs(v) for v in case["initial"].values())
        assert abs(result["ok"] - R) <= 1e-12 * plain[str(case["joint"])] * max(size, 1.0) * 10, case


def test_every_design_point_of_lesson_10_leaves_pythons_noise():
    cases = [{"op": "designResidual", "k": float(k), "c": 0.2, "kind": kind}
             for k in np.arange(2.0, 32.5, 0.5) for kind in ("zv", "zvd")]
    results, _ = Batch(cases, runner=RUNNER).result()
    differ = []
    for case, result in zip(cases, results):
        j = fj.Joint(k=case["k"], c=0.2)
        R = residual_vibration(j, shaped_step(j, case["kind"], 1.0))
        assert R < 1e-15
        if result["ok"] != R:
            differ.append((case["k"], case["kind"], R, result["ok"]))
    assert not differ, f"{len(differ)} of {len(cases)} design points: {differ[:4]}"


def test_sensitivity_over_lesson_10s_ratios():
    joints = [{"k": float(k), "c": 0.2} for k in (2.0, 8.0, 20.0, 32.0)] + underdamped(np.random.default_rng(12), 20)
    cases = [{"op": "sensitivity", "joint": p, "kind": kind, "ratios": SENSITIVITY_RATIOS}
             for p in joints for kind in ("zv", "zvd")]
    results, _ = Batch(cases, runner=RUNNER).result()
    for case, result in zip(cases, results):
        try:
            ref = shaper_sensitivity(fj.Joint(**case["joint"]), case["kind"], SENSITIVITY_RATIOS)
        except ValueError as err:   # a ratio makes the true joint overdamped
            assert result["error"]["message"] == str(err)
            continue
        assert np.all(np.abs(ref - result["ok"]) <= 1e-12 * np.max(ref)), case


def test_settling_time_and_tolerance_band():
    rng = np.random.default_rng(13)
    t = np.linspace(0, 1, 1001)
    cases, refs = [], []
    for _ in range(200):
        eq = float(rng.uniform(0.01, 0.2))
        twist = eq + eq * 0.3 * np.exp(-rng.uniform(1, 30) * t) * np.cos(rng.uniform(5, 60) * t)
        band = float(rng.choice([0.01, 0.05, 0.2]))
        cases.append({"op": "settling", "t": t, "twist": twist, "equilibrium": eq, "band": band})
        refs.append(settling_time(t, twist, eq, band))
    v = np.abs(SENSITIVITY_RATIOS - 1.0) * 0.4
    cases.append({"op": "tolerance", "ratios": SENSITIVITY_RATIOS, "values": v, "limit": 0.05})
    refs.append(list(tolerance_band(SENSITIVITY_RATIOS, v, 0.05)))
    cases.append({"op": "tolerance", "ratios": SENSITIVITY_RATIOS, "values": v + 0.1, "limit": 0.05})
    refs.append(python_error(lambda: tolerance_band(SENSITIVITY_RATIOS, v + 0.1, 0.05)))
    results, _ = Batch(cases, runner=RUNNER).result()
    for ref, result in zip(refs[:-1], results[:-1]):
        assert result["ok"] == ref
    assert js_error(results[-1]) == refs[-1]


BAD = [("shaper", {"joint": {"k": 8.0, "c": 0.2}, "kind": "zvdd"}),
       ("shaper", {"joint": {"k": 8.0, "c": 5.0}, "kind": "zv"}),
       ("shaper", {"joint": "joint", "kind": "zv"}),
       ("sensitivity", {"joint": {"k": 8.0, "c": 0.2}, "kind": "zv", "ratios": [1.0, -0.5]}),
       ("sensitivity", {"joint": {"k": 8.0, "c": 0.2}, "kind": "zv", "ratios": [0.01]}),
       ("residual", {"joint": {"k": 8.0, "c": 5.0}, "segments": [[0.0, 1.0]], "initial": {}}),
       ("residual", {"joint": {"k": 8.0, "c": 0.2}, "segments": [[0.5, 1.0]], "initial": {}}),
       ("shapedStep", {"joint": {"k": 8.0, "c": 0.2}, "kind": "zv", "u": float("nan")})]


def _python(op, a):
    j = fj.Joint(**a["joint"]) if isinstance(a["joint"], dict) else a["joint"]
    if op == "shaper":
        return lambda: shaper(j, a["kind"])
    if op == "sensitivity":
        return lambda: shaper_sensitivity(j, a["kind"], a["ratios"])
    if op == "residual":
        return lambda: residual_vibration(j, a["segments"])
    return lambda: shaped_step(j, a["kind"], a["u"])


@pytest.mark.parametrize("op, args", BAD)
def test_the_same_refusals(op, args):
    (result,), _ = Batch([{"op": op, **args}], runner=RUNNER).result()
    ref = python_error(_python(op, args))
    assert ref is not None and js_error(result) == ref
