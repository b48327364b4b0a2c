"""libm.js: exp and pow10 correctly rounded, fma exact, pyHypot equal to Python's math.hypot.

The reference of the first two is the exact value rounded once (Python's ``decimal`` with
60 digits, then ``float(Fraction(...))``): 3,000 random arguments each (numpy
``default_rng(14)``) over the ranges the course uses, plus the hard spots (exp near 0,
lesson 8's frequencies). fma against the exact ``a*b + c`` of Fractions
(50,000 triples, many with cancellation), pyHypot against ``math.hypot`` (100,000 pairs over
wide ranges): both must be equal.
"""

from __future__ import annotations

import math
from decimal import Decimal, getcontext
from fractions import Fraction
from pathlib import Path

import numpy as np
from jsrun import Batch

RUNNER = Path(__file__).with_name("core_b.mjs")
getcontext().prec = 60


def _run(cases):
    return [r["ok"] for r in Batch(cases, runner=RUNNER).result()[0]]


def test_exp_pow10_are_correctly_rounded():
    rng = np.random.default_rng(14)
    exp_x = np.concatenate([rng.uniform(-40, 40, 2700), rng.normal(size=300) * 1e-12])
    pow_y = np.concatenate([rng.uniform(-5, 5, 2519), np.linspace(0.0, 3.0, 481)])
    got_exp, got_pow = _run([{"op": "libm", "fn": "exp", "x": exp_x},
                             {"op": "libm", "fn": "pow10", "x": pow_y}])
    want_exp = np.array([float(Fraction(Decimal(x).exp())) for x in exp_x])
    want_pow = np.array([float(Fraction((Decimal(y) * Decimal(10).ln()).exp())) for y in pow_y])
    assert np.array_equal(got_exp, want_exp), np.flatnonzero(got_exp != want_exp)[:5]
    assert np.array_equal(got_pow, want_pow), np.flatnonzero(got_pow != want_pow)[:5]


def test_fma_is_exact():
    rng = np.random.default_rng(15)
    a = rng.normal(size=50000) * 10.0 ** rng.integers(-20, 20, 50000)
    b = rng.normal(size=50000) * 10.0 ** rng.integers(-20, 20, 50000)
    c = -a * b * (1 + rng.normal(size=50000) * 1e-10)   # much cancellation
    c[::3] = rng.normal(size=c[::3].size)
    (got,) = _run([{"op": "libm", "fn": "fma", "x": a, "y": b, "z": c}])
    want = np.array([float(Fraction(x) * Fraction(y) + Fraction(z)) for x, y, z in zip(a, b, c)])
    assert np.array_equal(got, want)


def test_py_hypot_is_pythons():
    rng = np.random.default_rng(16)
    x = rng.normal(size=100000) * 10.0 ** rng.integers(-300, 300, 100000)
    y = rng.normal(size=100000) * 10.0 ** rng.integers(-300, 300, 100000)
    y[::2] = x[::2] * rng.uniform(0.1, 10, y[::2].size)
    (got,) = _run([{"op": "libm", "fn": "hypot", "x": x, "y": y}])
    want = np.array([math.hypot(u, v) for u, v in zip(x, y)])
    assert np.array_equal(got, want)
