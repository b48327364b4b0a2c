"""numeric.js against flexjoint.core.numeric.simulate: RK4 states bit-identical, same refusals.

The twin's inner loop does Python's IEEE operations in Python's order (``numeric._rk4``), so
every state of every step must be *equal*, not close: 600 random experiments (numpy
``default_rng(6)``: random inertias, stiffness, damping from none to heavy, initial state,
torques, steps and durations of up to 2,000 steps, a few beyond RK4's stability limit) and
lesson 6's free release at each of its panel's steps and their halves. The trajectory's
derived rows (twist, transmitted torque, stored energy) are equal too. Bad inputs get
Python's exception type and message.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from jsrun import Batch, js_error, python_error

import flexjoint as fj
from flexjoint.core.numeric import simulate
from flexjoint.lessons.numerical import RK4_PANEL_STEPS

RUNNER = __import__("pathlib").Path(__file__).with_name("core_b.mjs")
ROWS = ("twist", "transmitted_torque", "stored_energy")


def _random_case(rng):
    Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-2.5, 0), (-2.5, 0), (-0.5, 2.5)))
    c = 0.0 if rng.random() < 0.2 else float(10 ** rng.uniform(-3, 1))
    joint = {"k": k, "c": c, "Jm": Jm, "Jl": Jl}
    steps = int(rng.integers(1, 2001))
    h = float(rng.choice([1e-4, 2.5e-4, 5e-4, 1e-3, 2e-3, 0.01]))
    options = {name: float(rng.normal()) for name in ("theta0", "q0", "theta_dot0", "q_dot0", "u", "load")}
    options["h"] = h
    return {"joint": joint, "duration": steps * h, "options": options}


def cases():
    rng = np.random.default_rng(6)
    out = [_random_case(rng) for _ in range(600)]
    free = {"k": 8.0}
    for h in RK4_PANEL_STEPS:
        for step in (h, h / 2):
            out.append({"joint": free, "duration": 0.5, "options": {"h": step, "theta0": 0.1}})
    return out


def python(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return simulate(fj.Joint(**case["joint"]), case["duration"], **case["options"])


def test_rk4_is_bit_identical_to_python():
    batch = cases()
    run = Batch([{"op": "simulate", **c} for c in batch], runner=RUNNER)
    results, _ = run.result()
    problems = []
    for case, result in zip(batch, results):
        ref = python(case)
        got = result.get("ok")
        if got is None:
            problems.append((case, result))
            continue
        if not np.array_equal(got["t"], ref.t) or not all(
                np.array_equal(g, r, equal_nan=True) for g, r in zip(got["state"], ref.state)):
            problems.append((case, "state differs"))
        for row in ROWS:
            if python_error(lambda: getattr(ref, row)) is not None:
                continue   # Python refuses a row of a run that blew up (nan twist); no reference
            if not np.array_equal(got[row], getattr(ref, row), equal_nan=True):
                problems.append((case, f"{row} differs"))
        if not np.array_equal(got["final"], ref.final, equal_nan=True):
            problems.append((case, "final differs"))
    assert not problems, f"{len(problems)} of {len(batch)} differ, e.g. {problems[:2]}"


BAD = [
    ({"k": 8.0}, -0.1, {}),
    ({"k": 8.0}, 0.1, {"h": 0.0}),
    ({"k": 8.0}, 0.1, {"h": -1e-3}),
    ({"k": 8.0}, 0.1, {"h": 0.03}),
    ({"k": 8.0}, 0.1005, {"h": 0.001}),
    ({"k": 8.0}, 2000.0, {"h": 1e-4}),
    ({"k": 8.0}, 0.1, {"h": 1e-3, "theta0": float("nan")}),
    ({"k": 8.0}, 0.1, {"h": 1e-3, "u": float("inf")}),
    ({"k": 8.0}, 0.1, {"h": 1e-3, "load": "1"}),
    ({"k": 8.0}, float("inf"), {}),
    ({"k": 8.0}, "1", {}),
    ("not a joint", 0.1, {}),
    ({"k": 8.0}, 0.0, {"h": 1e-3}),
]


@pytest.mark.parametrize("joint, duration, options", BAD)
def test_the_same_refusals(joint, duration, options):
    (result,), _ = Batch([{"op": "simulate", "joint": joint, "duration": duration, "options": options}],
                         runner=RUNNER).result()
    py_joint = fj.Joint(**joint) if isinstance(joint, dict) else joint
    ref = python_error(lambda: simulate(py_joint, duration, **options))
    if ref is None:   # Python accepts (a zero duration): so must the twin
        assert "ok" in result, result
        return
    assert js_error(result) == ref
