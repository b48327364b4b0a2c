"""piecewise.js against flexjoint.solve_piecewise: every field within 1e-12 of its scale, the
segment end states bit-identical, the same refusals.

500 random torque histories (numpy ``default_rng(9)``): one to five segments with random
starts, torques u and load, random initial states, random joints in every regime, evaluated
on 0 to 2 s (with the segment starts themselves among the times). A field's scale is its
largest |value| over the times (at least 1e-300, so a field Python gives as exactly zero must
be zero); the energy residual's, a sum of terms that cancel, is the largest sum of their sizes. The state each segment starts from is also compared exactly: numpy's BLAS sums
Python's end-of-segment product in its own order, which the twin follows, so shaped commands
start their later segments from the very same numbers. This holds for histories with a net
motor torque and no load torque on an oscillating twist (rows of six terms, as lesson 10's
shaped steps); with a load torque exact.js's coefficients (a matrix-vector product numpy's BLAS
sums in its own order) may differ in the last bit, so those histories, like the others, are
held to the tolerance only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from jsrun import Batch, js_error, python_error

import flexjoint as fj
from flexjoint.core.piecewise import segment_table, solve_piecewise

RUNNER = Path(__file__).with_name("core_b.mjs")
FIELDS = ("theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "mean_angle", "mean_speed",
          "theta_ddot", "q_ddot", "spring_torque", "damper_torque", "transmitted_torque",
          "kinetic_energy", "spring_energy", "stored_energy", "relative_equilibrium_twist",
          "common_acceleration", "motor_work", "load_work", "damper_loss_exact", "u", "load",
          "energy_residual", "segment")
TOL = 1e-12


def histories():
    rng = np.random.default_rng(9)
    out = []
    for i in range(500):
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-2, 0), (-2, 0), (0, 2)))
        crit = fj.Joint(k=k, Jm=Jm, Jl=Jl).critical_damping
        c = 0.0 if i % 8 == 0 else float(10 ** rng.uniform(-2, 0.5)) * crit
        n = int(rng.integers(1, 6))
        starts = np.concatenate([[0.0], np.sort(rng.uniform(0.0, 1.5, n - 1))])
        segments = [[float(s), float(rng.normal())] + ([float(rng.normal())] if rng.random() < 0.5 else [])
                    for s in starts]
        initial = {name: float(rng.normal()) * (i % 3 != 0) for name in ("theta0", "q0", "theta_dot0", "q_dot0")}
        t = np.sort(np.concatenate([rng.uniform(0.0, 2.0, 60), starts]))
        out.append({"joint": {"k": k, "c": c, "Jm": Jm, "Jl": Jl}, "t": t, "segments": segments,
                    "initial": initial})
    return out


def within(ref, got, scale=None):
    ref, got = np.asarray(ref, dtype=float), np.asarray(got, dtype=float)
    scale = max(1e-300, float(np.max(np.abs(ref if scale is None else scale))))
    return ref.shape == got.shape and bool(np.all(np.abs(ref - got) <= TOL * scale))


def test_every_field_is_pythons():
    batch = histories()
    cases = [{"op": "piecewise", "fields": list(FIELDS), **h} for h in batch]
    results, _ = Batch(cases, runner=RUNNER).result()
    problems = []
    for h, result in zip(batch, results):
        r = solve_piecewise(fj.Joint(**h["joint"]), h["t"], h["segments"], **h["initial"])
        for f in FIELDS:
            scale = None
            if f == "energy_residual":   # a sum of terms that cancel: their size is its scale
                scale = sum(np.abs(np.asarray(getattr(r, g))) for g in (
                    "motor_work", "load_work", "stored_energy", "damper_loss_exact")) + r.initial_energy
            if not within(getattr(r, f), result["ok"][f], scale):
                problems.append((h["segments"], f))
    assert not problems, f"{len(problems)} fields differ, e.g. {problems[:3]}"


def test_later_segments_start_from_pythons_states():
    """The state at each segment's start, where the twist oscillates under a net torque."""
    batch = [h for h in histories() if fj.Joint(**h["joint"]).regime in ("underdamped", "undamped")
             and len(h["segments"]) > 1 and all(len(s) == 2 for s in h["segments"])]
    assert len(batch) > 20
    fields = ["theta", "q", "theta_dot", "q_dot"]
    cases = [{"op": "piecewise", "fields": fields, **h, "t": np.array([s[0] for s in h["segments"]])}
             for h in batch]
    results, _ = Batch(cases, runner=RUNNER).result()
    differ = 0
    for h, case, result in zip(batch, cases, results):
        r = solve_piecewise(fj.Joint(**h["joint"]), case["t"], h["segments"], **h["initial"])
        differ += any(not np.array_equal(getattr(r, f), result["ok"][f]) for f in fields)
    assert differ == 0, f"{differ} of {len(batch)} histories start a segment from another state"


BAD = [[], [[0.1, 1.0]], [[0.0, 1.0], [0.0, 2.0]], [[0.0, 1.0], [-1.0, 2.0]], [[0.0]],
       [[0.0, 1.0, 2.0, 3.0]], [[0.0, "a"]], [[0.0, float("nan")]], [[0.0, 1.0], [0.5, 1.0, float("inf")]],
       "segments", 3.0, [[0.0, 1.0], [0.2, 1.0], [0.1, 0.0]]]


@pytest.mark.parametrize("segments", BAD)
def test_the_same_refusals(segments):
    (result,), _ = Batch([{"op": "segmentTable", "segments": segments}], runner=RUNNER).result()
    ref = python_error(lambda: segment_table(segments))
    assert ref is not None and js_error(result) == ref
