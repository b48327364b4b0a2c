"""model.js and the refusals of the browser twin against Python.

* Joint's derived quantities (reduced inertia, natural and damped frequency in rad/s and Hz,
  period, damping ratio, critical damping, antiresonance, regime, repr) for random joints in
  every regime and at the edges of the critical band: bit for bit (they are the same
  sequence of correctly rounded operations in both).
* Refusals: for every value Python refuses -- in Joint (k <= 0, negative c, inertias <= 0,
  NaN and infinities, non-numbers, a missing k or an unknown name, four values too extreme
  together, including the divisions by zero and the overflow Python raises there), in solve
  (non-finite or non-number initial state and torques, quadrature_step <= 0, bad times, a
  response that would overflow, too many quadrature points, a joint that is not a Joint), in
  readouts, presets, Response.replace and the lab's settings -- JavaScript throws with Python's message and
  Python's exception class name. Values go as floats, since a JavaScript number is a
  Python float (an int 0 would print as 0 in Python and 0.0 in JavaScript).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import flexjoint as fj
from flexjoint.lessons.lab import LabState, Settings
from jsrun import Batch, js_error, python_error, run_js

JOINT_FIELDS = ("k", "c", "Jm", "Jl", "total_inertia", "reduced_inertia", "motor_share",
                "load_share", "natural_frequency", "natural_frequency_hz", "period",
                "critical_damping", "damping_ratio", "damped_frequency", "damped_frequency_hz",
                "antiresonance", "antiresonance_hz", "regime")
BAD_NUMBERS = [0.0, -0.0, -1.0, -5e-324, math.nan, math.inf, -math.inf, "8", None, True, False,
               [1.0], {"a": 1.0}, ""]


def _joints():
    rng = np.random.default_rng(7)
    out = [{"k": 8.0}, {"k": 8.0, "c": 0.2}, {"k": 8.0, "c": -0.0}, {"k": 1e-320, "Jm": 1.0, "Jl": 1.0}]
    for _ in range(600):
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-4, 2), (-4, 2), (-3, 6)))
        crit = fj.Joint(k=k, Jm=Jm, Jl=Jl).critical_damping
        zeta = float(rng.choice([0.0, 10 ** rng.uniform(-5, 4), 1.0, 1.0 + 1e-9, 1.0 - 1e-9,
                                 1.0 + 1.1e-9, 1.0 - 1.1e-9, 1.0 + 1e-12]))
        out.append({"k": k, "c": zeta * crit, "Jm": Jm, "Jl": Jl})
    return out


def _joint_refusals():
    cases = [{}, {"c": 0.2}, {"k": 8.0, "x": 1.0}, {"k": 8.0, "mass": 1.0}]
    for name in ("k", "c", "Jm", "Jl"):
        for bad in BAD_NUMBERS:
            if name == "c" and isinstance(bad, float) and bad == 0.0:
                continue  # 0 and -0 are valid dampings
            cases.append({"k": 8.0, name: bad})
    cases += [
        {"k": 1.0, "c": 1e100, "Jm": 1e-300, "Jl": 1e-300},   # ZeroDivisionError in Python
        {"k": 1e-300, "Jm": 1e-300, "Jl": 1e-300},
        {"k": 1.0, "c": 1e149, "Jm": 1e-10, "Jl": 1e-10},     # OverflowError in Python
        {"k": 1.0, "c": 1e151, "Jm": 1.0, "Jl": 1.0},
        {"k": 1e308, "Jm": 1e-300},
        {"k": 1.0, "Jm": 1e308, "Jl": 1e308},
        {"k": 5e-324, "Jm": 0.1, "Jl": 0.1},
    ]
    return cases


JOINT = {"k": 8.0, "c": 0.2}


def _solve_refusals():
    """(joint, t, inputs, fields) that Python refuses somewhere along the way."""
    cases = []
    for name in ("theta0", "q0", "theta_dot0", "q_dot0", "u", "load"):
        for bad in (math.nan, math.inf, -math.inf, "0.1", None, True, [0.1]):
            cases.append((JOINT, 0.1, {name: bad}, ["twist"]))
    for bad in (0.0, -0.0, -0.002, math.nan, math.inf, "0.002", None, False):
        cases.append((JOINT, 0.1, {"quadrature_step": bad}, ["twist"]))
    for t in (-1.0, -5e-324, math.nan, math.inf, -math.inf, [0.0, -1.0], [0.0, math.nan, -1.0],
              [1.0, math.inf], "0.1", None, True, [True, False], [0.0, "a"], [0.0, None],
              {"t": 1.0}, [[0.0, 1.0], [2.0]]):
        cases.append((JOINT, t, {}, ["twist"]))
    cases += [
        (JOINT, 1e200, {"u": 1.0}, ["twist"]),                      # overflow by t
        (JOINT, [0.0, 1e160], {"theta_dot0": 1e10}, ["twist"]),
        (JOINT, 1e6, {}, ["damper_loss"]),                          # Simpson: too many points
        (JOINT, [0.0, 1e5, 1e6], {"quadrature_step": 0.001}, ["damper_loss"]),
        (JOINT, 1e7, {}, ["damper_loss_exact"]),                    # too many panels
        (JOINT, 0.1, {"x": 1.0}, ["twist"]),                        # unknown keyword
        (JOINT, 0.1, {"theta": 1.0}, ["twist"]),
    ]
    return cases


def _python_solve(joint, t, inputs, fields):
    def run():
        r = fj.solve(joint if not isinstance(joint, dict) else fj.Joint(**joint), t, **inputs)
        for name in fields:
            getattr(r, name)
    return run


NOT_JOINTS = ["j", None, 8.0, {"k": 8.0}, [8.0], True]
BAD_SETTINGS = [{"k": 40.0}, {"k": 0.5}, {"c": -0.01}, {"c": 1.6}, {"twist": 0.3},
                {"u": -1.5}, {"load": 2.0}, {"theta_dot0": 6.0}, {"q_dot0": -5.5},
                {"time": 1.5}, {"time": -0.0001}, {"k": math.nan}, {"c": math.inf},
                {"k": "8"}, {"k": None}, {"k": True}, {"k": [8.0]}, {"x": 1.0},
                {"x": 1.0, "a": 2.0, "k": 8.0}]
BAD_PRESETS = ["x", "", "Free", None, 1.0, ["free"]]
BAD_REPLACES = [{"x": 1.0}, {"b": 1.0, "a": 2.0, "u": 0.5}, {"u": "0.5"}, {"t": -1.0},
                {"quadrature_step": 0.0}]


@pytest.fixture(scope="module")
def answers():
    joints, refusals, solves = _joints(), _joint_refusals(), _solve_refusals()
    cases = ([{"op": "joint", "params": p} for p in joints]
             + [{"op": "joint", "params": p} for p in refusals]
             + [{"op": "solve", "joint": j, "t": t, "inputs": i, "fields": f} for j, t, i, f in solves]
             + [{"op": "solveRaw", "joint": j, "t": 0.1} for j in NOT_JOINTS]
             + [{"op": "readouts", "joint": JOINT, "t": [0.0, 0.1], "inputs": {}}]
             + [{"op": "labSettings", "values": v} for v in BAD_SETTINGS]
             + [{"op": "preset", "name": n} for n in BAD_PRESETS]
             + [{"op": "replace", "joint": JOINT, "t": 0.1, "inputs": {}, "changes": c,
                 "fields": ["twist"]} for c in BAD_REPLACES])
    batch = Batch(cases)
    expected = ([None] * len(joints)
                + [python_error(lambda p=p: fj.Joint(**p)) for p in refusals]
                + [python_error(_python_solve(*case)) for case in solves]
                + [python_error(lambda j=j: fj.solve(j, 0.1)) for j in NOT_JOINTS]
                + [python_error(lambda: fj.readouts(fj.solve(fj.Joint(**JOINT), [0.0, 0.1])))]
                + [python_error(lambda v=v: LabState().update(**v) if set(v) - {"k", "c", "twist", "u", "load", "theta_dot0", "q_dot0", "time"}
                                else Settings(**v)) for v in BAD_SETTINGS]
                + [python_error(lambda n=n: fj.preset(n)) for n in BAD_PRESETS]
                + [python_error(lambda c=c: fj.solve(fj.Joint(**JOINT), 0.1).replace(**c).twist)
                   for c in BAD_REPLACES])
    results, _ = batch.result()
    return joints, cases, expected, results


def test_joint_derived_quantities_are_identical(answers):
    joints, _, _, results = answers
    regimes = set()
    for params, got in zip(joints, results):
        j = fj.Joint(**params)
        assert "ok" in got, (params, got)
        want = {name: getattr(j, name) for name in JOINT_FIELDS}
        have = {name: got["ok"][name] for name in JOINT_FIELDS}
        same = {name: (want[name] == have[name]) or (want[name] != want[name] and have[name] != have[name])
                for name in JOINT_FIELDS}
        assert all(same.values()), (params, {n: (want[n], have[n]) for n, ok in same.items() if not ok})
        assert got["ok"]["repr"] == repr(j)
        regimes.add(j.regime)
    assert regimes == {"undamped", "underdamped", "critical", "overdamped"}


def test_refusals_have_pythons_messages(answers):
    joints, cases, expected, results = answers
    checked = 0
    for case, want, got in zip(cases[len(joints):], expected[len(joints):], results[len(joints):]):
        assert want is not None, f"Python accepts {case}: not a refusal case"
        assert js_error(got) == want, case
        checked += 1
    assert checked >= 150
    kinds = {want[0] for want in expected[len(joints):]}
    assert {"ValueError", "TypeError", "ZeroDivisionError", "OverflowError"} <= kinds


def test_replace_changes_only_what_it_names():
    """Response.replace: the same experiment with the named inputs changed, as in Python."""
    start = {"theta0": 0.1, "theta_dot0": 1.0, "u": 0.2}
    changes = [{"u": 0.5}, {"t": [0.0, 0.3, 0.7]}, {"joint": {"k": 16.0, "c": 1.5}},
               {"load": -0.25, "quadrature_step": 0.001}, {}]
    fields = ["theta", "q", "twist", "damper_loss", "theta0", "u", "load", "quadrature_step"]
    results = run_js([{"op": "replace", "joint": JOINT, "t": [0.0, 0.1, 0.5], "inputs": start,
                       "changes": c, "fields": fields} for c in changes])[0]
    base = fj.solve(fj.Joint(**JOINT), [0.0, 0.1, 0.5], **start)
    for c, got in zip(changes, results):
        py = base.replace(**{k: fj.Joint(**v) if k == "joint" else v for k, v in c.items()})
        for name in fields:
            want, have = np.asarray(getattr(py, name)), np.asarray(got["ok"][name])
            assert np.allclose(have, want, rtol=1e-13, atol=1e-15), (c, name)
