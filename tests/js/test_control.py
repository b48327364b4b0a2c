"""control.js, stability.js, polynomial.js and expm.js against flexjoint.core: the PD loop's
gains, polynomial, poles, stability, critical bandwidth, held load and exact step response.

* ``roots`` of 400 random real polynomials of degree 1 to 8 (numpy ``default_rng(11)``) match
  ``numpy.roots`` within 1e-9 of the largest root's modulus once both are sorted (the same
  eigenvalue problem, solved by another QR code: rounding of the eigenvalues of a companion
  matrix, well-separated roots only), real roots exactly real and complex ones exact pairs;
* ``expm`` of 200 random 5x5 matrices of 1-norm up to 1e3 matches Python's within 1e-13 of
  the largest entry;
* for 300 random joints, bandwidths and both encoders: the gains and the polynomial exactly;
  the critical bandwidth and the held load to the last bit (the same closed forms); ``stable``
  identical; the poles within 1e-13 of the largest pole's modulus (both polished on the same
  polynomial); the step response on 0..2 s within 1e-12 of each state's scale;
* the same refusals (a bad sensor, a NaN bandwidth, a NaN zeta).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from jsrun import Batch, python_error

import flexjoint as fj
from flexjoint.core import stability
from flexjoint.core.expm import expm

RUNNER = Path(__file__).with_name("core_b.mjs")
T = np.linspace(0.0, 2.0, 201)


def sorted_complex(z):
    z = np.asarray(z, dtype=complex)
    return z[np.lexsort((z.imag, z.real))]


def test_roots_are_numpys():
    rng = np.random.default_rng(11)
    polys = []
    for _ in range(400):
        n = int(rng.integers(1, 9))
        polys.append(rng.normal(size=n + 1) * 10 ** rng.uniform(-2, 2, size=n + 1))
    polys += [np.array([1.0, -6.0, 11.0, -6.0]), np.array([1.0, 0.0, 0.0, 0.0, 1.0]),
              np.array([0.0, 2.0, -4.0]), np.array([1.0, 3.0, 0.0, 0.0])]
    results, _ = Batch([{"op": "roots", "p": p} for p in polys], runner=RUNNER).result()
    bad = []
    for p, res in zip(polys, results):
        ref = np.roots(p)
        got = np.array([complex(a, b) for a, b in res["ok"]])
        # real roots exactly real, complex ones in exact conjugate pairs
        assert all(np.conj(z) in got for z in got if z.imag != 0), (p, got)
        if ref.size == 0:
            assert got.size == 0
            continue
        scale = np.abs(ref).max()
        # well-separated roots only: close ones are ill-conditioned for any method
        gaps = [np.abs(np.delete(ref, i) - r).min() if ref.size > 1 else scale
                for i, r in enumerate(ref)]
        if min(gaps) < 1e-3 * scale:
            continue
        if got.shape != ref.shape or np.abs(sorted_complex(got) - sorted_complex(ref)).max() > 1e-9 * scale:
            bad.append((p, ref, got))
    assert not bad, bad[:3]


def test_expm_is_pythons():
    rng = np.random.default_rng(12)
    Ms = [rng.normal(size=(5, 5)) * 10 ** rng.uniform(-2, 2.3) for _ in range(200)]
    results, _ = Batch([{"op": "expm", "M": M.reshape(-1), "m": 5} for M in Ms],
                       runner=RUNNER).result()
    for M, res in zip(Ms, results):
        ref = expm(M[None])[0]
        got = np.asarray(res["ok"]).reshape(5, 5)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * np.abs(ref).max())


def random_loops(n):
    rng = np.random.default_rng(13)
    out = []
    for _ in range(n):
        Jm, Jl, k = (float(10 ** rng.uniform(*r)) for r in ((-2, 0), (-2, 0), (0, 2)))
        joint = fj.Joint(k=k, Jm=Jm, Jl=Jl)
        c = 0.0 if rng.random() < 0.15 else float(rng.uniform(0.0, 1.5)) * joint.critical_damping
        wb = float(joint.antiresonance * 10 ** rng.uniform(-1.5, 1.0))
        out.append(({"k": k, "c": c, "Jm": Jm, "Jl": Jl}, wb, str(rng.choice(["motor", "load"])),
                    float(rng.choice([0.3, 0.7, 1.5]))))
    return out


def test_loops_are_pythons():
    loops = random_loops(300)
    t = T
    cases = [{"op": "pdLoop", "joint": j, "bandwidth": wb, "sensor": s, "zeta": z, "t": t, "r": 0.5}
             for j, wb, s, z in loops]
    results, _ = Batch(cases, runner=RUNNER).result()
    problems = []
    for (j, wb, s, z), res in zip(loops, results):
        loop = fj.pd_loop(fj.Joint(**j), wb, s, z)
        got = res["ok"]
        assert (got["Kp"], got["Kd"]) == (loop.Kp, loop.Kd)
        np.testing.assert_array_equal(got["characteristic"], loop.characteristic)
        assert got["critical_bandwidth"] == loop.critical_bandwidth
        assert got["stable"] == loop.stable
        poles = np.array([complex(a, b) for a, b in got["poles"]])
        scale = np.abs(loop.poles).max()
        near = np.array([np.abs(np.delete(loop.poles, i) - p).min() for i, p in enumerate(loop.poles)])
        if near.min() > 1e-4 * scale:   # a near-double pole is ill-conditioned for any method
            np.testing.assert_allclose(poles, loop.poles, rtol=0, atol=1e-13 * scale)
        try:
            step = loop.step(t, r=0.5)
        except ValueError:
            continue
        for name in ("theta", "q", "theta_dot", "q_dot"):
            ref = getattr(step, name)
            worst = np.abs(np.asarray(got[name]) - ref).max()
            if worst > 1e-12 * np.abs(ref).max():
                problems.append((j, wb, s, z, name, worst / np.abs(ref).max()))
    assert not problems, problems[:5]


def test_held_load_and_critical_bandwidth_to_the_last_bit():
    loops = random_loops(200)
    cases = [{"op": "held", "joint": j} for j, *_ in loops]
    cases += [{"op": "critical", "joint": j, "sensor": "load", "zeta": z} for j, _, _, z in loops]
    results, _ = Batch(cases, runner=RUNNER).result()
    for (j, *_), res in zip(loops, results[:len(loops)]):
        h = stability.held_load(fj.Joint(**j))
        assert res["ok"] == [h.antiresonance, h.damping_ratio, h.pole.real, h.pole.imag, h.bandwidth]
    for (j, _, _, z), res in zip(loops, results[len(loops):]):
        assert res["ok"] == stability.critical_bandwidth(fj.Joint(**j), "load", z)


@pytest.mark.parametrize("case", [
    {"bandwidth": 5.0, "sensor": "encoder", "zeta": 0.7},
    {"bandwidth": float("nan"), "sensor": "motor", "zeta": 0.7},
    {"bandwidth": -1.0, "sensor": "motor", "zeta": 0.7},
    {"bandwidth": 5.0, "sensor": "load", "zeta": float("nan")},
])
def test_refusals_are_pythons(case):
    joint = {"k": 8.0, "c": 0.2}
    (res,), _ = Batch([{"op": "pdLoop", "joint": joint, **case}], runner=RUNNER).result()
    ref = python_error(lambda: fj.pd_loop(fj.Joint(**joint), case["bandwidth"], case["sensor"],
                                          case["zeta"]))
    assert ref is not None and res["error"]["message"] == ref[1]
