"""frequency.js against flexjoint.core.frequency: the transfer functions bit-identical, the rest
within 2e-15 of their scale, the same refusals; geomspace and unique as numpy's.

The complex values theta, q and twist are basic IEEE operations in numpy's order (including
numpy's complex division), so they must be equal. Magnitudes go through C's hypot and log10,
phases through atan2 (V8's own, which differ from glibc's in the last bit; a continuous phase
adds three angles), so those are held to ``2e-15`` of their scale (the largest finite |value| of the batch, at least 1): 400 random
joints (numpy ``default_rng(8)``, every damping regime, random inertias) over lesson 8's
frequencies with the antiresonance and resonance added, 0 rad/s, and frequencies far beyond
the resonance; every lesson-8 joint's load_per_motor at its antiresonance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from jsrun import Batch, js_error, python_error

import flexjoint as fj
from flexjoint.core.frequency import frequency_response, load_per_motor
from flexjoint.lessons.encoder import BODE_OMEGA, bode_omega

RUNNER = Path(__file__).with_name("core_b.mjs")
TOL = 2e-15
OUT = ("theta", "q", "twist")


def joints():
    rng = np.random.default_rng(8)
    out = []
    for i in range(400):
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-2.5, 0), (-2.5, 0), (-0.5, 2.5)))
        crit = fj.Joint(k=k, Jm=Jm, Jl=Jl).critical_damping
        c = 0.0 if i % 10 == 0 else float(10 ** rng.uniform(-3, 0.5)) * crit
        out.append({"k": k, "c": c, "Jm": Jm, "Jl": Jl})
    return out


def omega_for(p):
    j = fj.Joint(**p)
    return np.concatenate([[0.0], bode_omega(j), [1e6, 1e12, 1e300]])


def close(ref, got):
    ref, got = np.asarray(ref, dtype=float), np.asarray(got, dtype=float)
    finite = np.isfinite(ref)
    if not np.array_equal(finite, np.isfinite(got)) or not np.array_equal(ref[~finite], got[~finite]):
        return False
    scale = max(1.0, float(np.max(np.abs(ref[finite]), initial=0.0)))
    return bool(np.all(np.abs(ref[finite] - got[finite]) <= TOL * scale))


def test_the_frequency_response_is_pythons():
    ps = joints()
    batch = [{"op": "frequency", "joint": p, "omega": omega_for(p)} for p in ps]
    results, _ = Batch(batch, runner=RUNNER).result()
    problems = []
    for p, case, result in zip(ps, batch, results):
        fr = frequency_response(fj.Joint(**p), case["omega"])
        got = result["ok"]
        for o in OUT:
            ref = getattr(fr, o)
            if not (np.array_equal(got[o]["re"], ref.real) and np.array_equal(got[o]["im"], ref.imag)):
                problems.append((p, f"{o} is not bit-identical"))
            for name, want in ((f"{o}_mag", fr.magnitude(o)), (f"{o}_db", fr.magnitude_db(o)),
                               (f"{o}_angle", fr.phase(o)), (f"{o}_phase", fr.phase(o, unwrapped=True)),
                               (f"{o}_deg", fr.phase_deg(o))):
                if not close(want, got[name]):
                    problems.append((p, name))
    assert not problems, f"{len(problems)} differ, e.g. {problems[:3]}"


def test_load_per_motor_at_every_lesson_8_antiresonance():
    ps = [{"k": k, "c": c, "Jm": 0.08 / r, "Jl": 0.08} for k in np.arange(1.0, 32.5, 2.5)
          for c in (0.01, 0.2, 1.0) for r in (0.25, 4.0, 16.0)]
    batch = [{"op": "loadPerMotor", "joint": p, "omega": fj.Joint(**p).antiresonance} for p in ps]
    batch += [{"op": "loadPerMotor", "joint": p, "omega": bode_omega(fj.Joint(**p))} for p in ps]
    results, _ = Batch(batch, runner=RUNNER).result()
    for case, result in zip(batch, results):
        want = load_per_motor(fj.Joint(**case["joint"]), case["omega"])
        assert close(want, result["ok"]), case


def test_geomspace_and_unique_are_numpys():
    cases = [{"op": "geomspace", "start": 1.0, "stop": 1000.0, "num": 481},
             {"op": "geomspace", "start": 0.1, "stop": 100.0, "num": 301},
             {"op": "geomspace", "start": 2.0, "stop": 7.0, "num": 50}]
    values = np.concatenate([BODE_OMEGA, [10.0, 10.0, 3.5, 1000.0, 1.0]])
    cases.append({"op": "unique", "values": values})
    results, _ = Batch(cases, runner=RUNNER).result()
    for case, result in zip(cases[:3], results[:3]):
        assert np.array_equal(result["ok"], np.geomspace(case["start"], case["stop"], case["num"]))
    assert np.array_equal(results[3]["ok"], np.unique(values))


def test_spacing_and_order_bound_are_numpys_and_readouts():
    from flexjoint.core.readouts import order_bound
    rng = np.random.default_rng(5)
    values = np.concatenate([[0.0, -0.0, 1.0, -1.0, 0.04, 5e-324, 2.0 ** -1022, 1e300],
                             10.0 ** rng.uniform(-300, 300, 200) * rng.choice([-1, 1], 200)])
    results, _ = Batch([{"op": "spacing", "values": values},
                        {"op": "orderBound", "values": values[1:]}], runner=RUNNER).result()
    assert np.array_equal(results[0]["ok"], np.spacing(values))
    assert results[1]["ok"] == [order_bound(v) for v in values[1:]]


BAD = [("theta", [-1.0]), ("theta", [float("nan")]), ("theta", "x"), ("theta", [1.0, "a"]),
       ("speed", [1.0]), ("q", [float("inf"), 1.0])]


@pytest.mark.parametrize("output, omega", BAD)
def test_the_same_refusals(output, omega):
    (result,), _ = Batch([{"op": "frequencyOutput", "joint": {"k": 8.0, "c": 0.2}, "omega": omega,
                           "output": output}], runner=RUNNER).result()
    ref = python_error(lambda: frequency_response(fj.Joint(k=8.0, c=0.2), omega).magnitude(output))
    assert js_error(result) == ref


def test_a_joint_that_is_not_one():
    (result,), _ = Batch([{"op": "frequencyOutput", "joint": "joint", "omega": [1.0],
                           "output": "theta"}], runner=RUNNER).result()
    assert js_error(result) == python_error(lambda: frequency_response("joint", [1.0]))
