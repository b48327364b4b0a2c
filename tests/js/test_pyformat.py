"""pyformat.js against Python's own format(), repr() and flexjoint.fmt, string for string.

Values: random doubles of every magnitude (random bit patterns too), exact binary ties for
every precision used (where JavaScript's toFixed/toExponential round half up and Python rounds
half to even), and the edges: 1e-7, 1e16, 1e21, negative zero, subnormals, the largest double,
infinities and NaN. Specs: every one flexjoint's readouts and messages use (``grep`` for
``:g``, ``:.3g``, ``:.2e``, ``:.1f``...) and more. All cases go to one Node process.
"""

from __future__ import annotations

import math
from decimal import ROUND_HALF_UP, Context, Decimal

import numpy as np
import pytest

import flexjoint as fj
from flexjoint.core.readouts import NO_VALUE
from jsrun import run_js

SPECS = ["", "g", ".1g", ".2g", ".3g", ".6g", ".10g", ".17g", "f", ".0f", ".1f", ".2f", ".3f",
         ".4f", ".6f", ".10f", ".20f", "e", ".0e", ".1e", ".2e", ".3e", ".6e", ".16e"]
EDGES = [0.0, -0.0, 1e-7, -1e-7, 1e-5, 1e-4, 0.0001, 0.00001, 1e15, 1e16, 1e16 - 2, 1e17,
         1e21, 1e21 * (1 - 2**-52), 1e22, 9.999999e20, 0.1, 0.5, 1.5, 2.5, -2.5, 0.0625,
         0.125, 0.375, 999999.5, 9.9999995, 9.9996, 99999.95, 123456.0, 1234567.0, 5e-324,
         -5e-324, 2.2250738585072014e-308, 2.225073858507201e-308, 1.7976931348623157e308,
         -1.7976931348623157e308, math.inf, -math.inf, math.nan, 3.4169699, -0.0000005,
         0.0000005, -0.0004999, 1 / 3, 2 / 3, math.pi, math.e, 4.35, 0.045, 1.0005, 2.675]


def _ties(rng):
    """Exact binary ties for every fixed precision of SPECS: j / 2**(N + 1), j odd."""
    out = []
    for n in range(0, 11):
        for _ in range(12):
            j = 2 * int(rng.integers(0, 5000)) + 1
            for sign in (1, -1):
                out.append(sign * j / 2 ** (n + 1))
    # ties at a significant digit: small odd multiples of 5 * 10**e that are exact binaries
    out += [m * 2.0 ** e for m in (5, 15, 25, 35, 125, 625, 1875, 3125) for e in range(-8, 9)]
    return out


def _values():
    rng = np.random.default_rng(20261221)
    magnitude = 10.0 ** rng.uniform(-320, 308, 800) * rng.choice([-1.0, 1.0], 800)
    moderate = rng.uniform(-1e3, 1e3, 400)
    bits = rng.integers(0, 2**63, 400, dtype=np.uint64).view(np.float64)
    bits = bits[np.isfinite(bits)] * rng.choice([-1.0, 1.0], bits[np.isfinite(bits)].size)
    rounded = [round(float(v), int(d)) for v, d in
               zip(rng.uniform(-100, 100, 300), rng.integers(0, 8, 300))]
    values = [float(v) for v in (*magnitude, *moderate, *bits, *rounded)]
    return EDGES + _ties(rng) + values


@pytest.fixture(scope="module")
def batch():
    values = _values()
    cases, expected = [], []
    for x in values:
        for spec in SPECS:
            cases.append({"op": "format", "x": x, "spec": spec})
            expected.append(format(x, spec))
        cases.append({"op": "floatRepr", "x": x})
        expected.append(repr(x))
    for x in values + [None]:
        for digits in (6, 3, 2, 4, 1, 0):
            cases.append({"op": "fmt", "x": x, "digits": digits})
            expected.append(fj.fmt(x, digits))
    results, _ = run_js(cases)
    return cases, expected, results


def _mismatches(cases, expected, results, op):
    bad = []
    for case, want, got in zip(cases, expected, results):
        if case["op"] == op and got.get("ok") != want:
            bad.append((case, want, got))
    return bad


def test_format_matches_python(batch):
    cases, expected, results = batch
    n = sum(c["op"] == "format" for c in cases)
    assert n >= 50_000
    bad = _mismatches(cases, expected, results, "format")
    assert not bad, f"{len(bad)} of {n} differ, e.g. {bad[:5]}"


def test_repr_matches_python(batch):
    cases, expected, results = batch
    bad = _mismatches(cases, expected, results, "floatRepr")
    assert not bad, f"{len(bad)} differ, e.g. {bad[:5]}"


def test_fmt_matches_python(batch):
    cases, expected, results = batch
    bad = _mismatches(cases, expected, results, "fmt")
    assert not bad, f"{len(bad)} differ, e.g. {bad[:5]}"
    # the cases include what fmt exists for: no "-0.000000", an em dash for None and NaN
    shown = {got["ok"] for case, got in zip(cases, results) if case["op"] == "fmt"}
    assert "0.000000" in shown and NO_VALUE in shown
    assert not any(s.startswith("-") and not s.strip("-0.") for s in shown)


def test_ties_are_in_the_batch(batch):
    """The batch holds ties where rounding half up (toFixed's rule) would print another string."""
    cases, expected, _ = batch
    differ = 0
    for case, want in zip(cases, expected):
        spec = case["spec"] if case["op"] == "format" else None
        if spec and spec.endswith("f") and spec != "f" and math.isfinite(case["x"]):
            n = int(spec[1:-1])
            up = Decimal(case["x"]).quantize(Decimal(1).scaleb(-n), rounding=ROUND_HALF_UP,
                                             context=Context(prec=2000))
            differ += f"{up:f}" != want and case["x"] != 0
    assert differ >= 100


def test_reprs_of_other_values():
    """Messages show Python's repr and type name of what JSON brings: str, None, bool, list, dict."""
    values = ["8", "it's", 'say "hi"', "both ' and \"", "tab\there", "new\nline", "back\\slash",
              "\x00\x1f\x7f", "caf\u00e9 \u03b8 \u2014", "\u200b zero-width", "\U0001f600",
              None, True, False, [], [1.0, "a", None], {"a": 1.0, "b": [True]}, {}, -0.0]
    results, _ = run_js([{"op": "repr", "value": v} for v in values])
    got = [tuple(r["ok"]) for r in results]
    assert got == [(repr(v), type(v).__name__) for v in values]


def test_thousands():
    numbers = [0, 7, 999, 1000, 50_000_000, 500_000_001, 111_803_398, -1234567, 10**15 + 3]
    results, _ = run_js([{"op": "thousands", "n": n} for n in numbers])
    assert [r["ok"] for r in results] == [f"{n:,}" for n in numbers]
