"""model.js's gear reflection and static hold against model.py's, over random inputs.

``reflectRotorInertia``, ``rotorAngle``, ``motorTorque`` and ``staticHold`` (the twins of
``reflect_rotor_inertia``, ``rotor_angle``, ``motor_torque`` and ``static_hold``, which the
lessons' browser views use) are one or two correctly rounded operations in the same order
in both languages, so they agree bit for bit, numbers and arrays alike (``-0`` included).
For every value Python refuses (a gear ratio or rotor inertia that is not a finite number
> 0, a reflected inertia outside floating-point range, a load that is not a finite number,
a joint that is not a Joint) JavaScript throws Python's message and exception class name.
Values go as floats, since a JavaScript number is a Python float.
"""

from __future__ import annotations

import math

import numpy as np

import flexjoint as fj
from flexjoint.core.model import motor_torque, reflect_rotor_inertia, rotor_angle, static_hold
from jsrun import Batch, js_error, python_error

RUNNER = "model_functions.mjs"
BAD = [0.0, -0.0, -1.0, -5e-324, math.nan, math.inf, -math.inf, "10", None, True, False]
NOT_FINITE = [math.nan, math.inf, -math.inf, "0.5", None, True, [0.5]]


def _cases():
    """(op, args) pairs: random inputs over many decades, then the refusals."""
    rng = np.random.default_rng(20)
    cases = []
    for _ in range(400):
        N = float(10 ** rng.uniform(-3, 4))
        J = float(10 ** rng.uniform(-8, 1))
        x = float(rng.choice([-1.0, 1.0]) * 10 ** rng.uniform(-6, 4))
        joint = {"k": float(10 ** rng.uniform(-2, 4)), "c": float(rng.uniform(0, 2)),
                 "Jm": float(10 ** rng.uniform(-3, 0)), "Jl": float(10 ** rng.uniform(-3, 0))}
        cases += [("reflect_rotor_inertia", [J, N]), ("rotor_angle", [x, N]),
                  ("motor_torque", [x, N]), ("static_hold", [joint, x])]
    grid = rng.normal(size=7) * 3.0
    for N in (1.0, 10.0, 40.0, 0.5, 3.7):
        cases += [("rotor_angle", [grid, N]), ("motor_torque", [grid, N]),
                  ("rotor_angle", [-0.0, N]), ("motor_torque", [-0.0, N]),
                  ("rotor_angle", [0.0, N]), ("motor_torque", [0.0, N])]
    cases += [("static_hold", [{"k": 8.0}, load]) for load in (0.0, -0.0, 0.5, -1.0, 1e-300)]
    for bad in BAD:
        cases += [("reflect_rotor_inertia", [2e-4, bad]), ("reflect_rotor_inertia", [bad, 10.0]),
                  ("reflect_rotor_inertia", [bad, bad]), ("rotor_angle", [1.0, bad]),
                  ("motor_torque", [0.5, bad])]
    cases += [("reflect_rotor_inertia", [1.0, 1e200]), ("reflect_rotor_inertia", [1e-10, 1e-200]),
              ("reflect_rotor_inertia", [1e300, 1e10]), ("reflect_rotor_inertia", [5e-324, 0.5])]
    cases += [("static_hold", [{"k": 8.0}, bad]) for bad in NOT_FINITE]
    cases += [("static_hold", [{"raw": raw}, 0.5]) for raw in (None, 8.0, {"k": 8.0}, "joint")]
    return cases


def _python(op, args):
    if op == "static_hold":
        p, load = args
        joint = p["raw"] if "raw" in p else fj.Joint(**p)
        return static_hold(joint, load)._asdict()
    return {"reflect_rotor_inertia": reflect_rotor_inertia, "rotor_angle": rotor_angle,
            "motor_torque": motor_torque}[op](*args)


def _same(ref, got):
    """Bit for bit: the same floats (signs of zero included), arrays of the same shape."""
    if isinstance(ref, dict):
        return isinstance(got, dict) and ref.keys() == got.keys() and all(
            _same(ref[k], got[k]) for k in ref)
    ref = np.asarray(ref, dtype=float)
    got = np.asarray(got, dtype=float)
    return ref.shape == got.shape and np.array_equal(ref.view(np.int64), got.view(np.int64))


def test_the_gear_reflection_and_the_static_hold_are_pythons():
    cases = _cases()
    batch = Batch([{"op": op, "args": args} for op, args in cases], runner=_runner())
    results, _ = batch.result()
    problems, refused = [], 0
    for (op, args), result in zip(cases, results):
        error = python_error(lambda: _python(op, args))
        if error is not None:
            refused += 1
            if js_error(result) != error:
                problems.append((op, args, error, result))
            continue
        if "error" in result or not _same(_python(op, args), result["ok"]):
            problems.append((op, args, _python(op, args), result))
    assert refused == 70  # every refusal listed in _cases
    assert not problems, f"{len(problems)} of {len(cases)} differ, e.g. {problems[:3]}"


def _runner():
    from pathlib import Path

    return Path(__file__).with_name(RUNNER)
