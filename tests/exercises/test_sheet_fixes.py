"""No sheet marks a right answer wrong, nor a textbook or a neighbouring quantity right.

Each test computes the quantity a question is about independently of flexjoint
(numpy and scipy; the reference students of ``test_variants.py``) and checks, on
41 variants of the sheet (variant 0 and 40 students), that the question asks for
what its key holds, and that the value a student who mixes two quantities up
gives is not accepted:

* sheet 08: |θ/u| has poles and zeros where the damper is left out; with the
  damper its peak (and its dip) move -- at c = 0.2 the peak is at 21.52 rad/s,
  3.8 % below √(k/μ) -- so the question names the undamped poles and zeros,
  and the damped peak and dip get a hint, not "give more digits";
* sheet 09: the damped frequency ωd of the trace given for ωn, and μωd² given
  for k, are not accepted (the variants' damping keeps ωd and ωn apart);
* sheet 06 (RK4's order) and sheet 05 (Simpson's error ratio): the textbook 4
  and 16 are accepted only where they are what is measured, so the "measure
  it" hint fires everywhere else.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_variants import answers_05, answers_06, answers_09, shown

from flexjoint.exercises.checks import Checker
from flexjoint.exercises.questions import SHEETS, seed_for

SEEDS = [0] + [seed_for(f"student{i:03d}") for i in range(40)]


def _variants(sid):
    """(seed, checker, shown numbers) of each distinct variant among SEEDS."""
    seen = {}
    for seed in SEEDS:
        numbers = repr(sorted(SHEETS[sid].params(seed).items()))
        if numbers not in seen:
            seen[numbers] = (seed, Checker(sid, variant=seed), shown(sid, seed))
    return list(seen.values())


def _motor_gain(s, w, c):
    """|θ/u| of the joint at angular frequencies w, rad per N m (numpy, from the equations)."""
    z = 1j * np.asarray(w)
    J = s.Jm + s.Jl
    return np.abs((s.Jl * z * z + c * z + s.k)
                  / (z * z * (s.Jm * s.Jl * z * z + c * J * z + s.k * J)))


def _extrema(w, g):
    """Angular frequencies of the interior local maxima and minima of g(w)."""
    inner = g[1:-1]
    top = np.flatnonzero((inner > g[:-2]) & (inner > g[2:])) + 1
    low = np.flatnonzero((inner < g[:-2]) & (inner < g[2:])) + 1
    return w[top], w[low]


# -- sheet 08 --------------------------------------------------------------------------
def test_08_resonance_and_antiresonance_ask_for_the_undamped_poles_and_zeros():
    moved = 0
    for seed, check, s in _variants("08_encoder"):
        J = s.Jm + s.Jl
        # θ/u = (Jl s² + c s + k) / (s² (Jm Jl s² + c J s + k J)); without the damper:
        poles = np.roots([s.Jm * s.Jl, 0.0, s.k * J])
        zeros = np.roots([s.Jl, 0.0, s.k])
        wr, wa = float(np.max(poles.imag)), float(np.max(zeros.imag))
        assert check.key("resonance").expected == pytest.approx(wr, rel=1e-12)
        assert check.key("antiresonance").expected == pytest.approx(wa, rel=1e-12)
        for qid in ("resonance", "antiresonance"):
            body = check.sheet.question(qid).body(check.params)
            assert "without the damper" in body.lower(), (qid, body)
        # the damped |θ/u| by dense search: its peak and dip are not what is asked
        w = np.linspace(0.2 * wa, 3.0 * wr, 600001)
        tops, lows = _extrema(w, _motor_gain(s, w, s.c))
        for qid, found, right in (("resonance", tops, wr), ("antiresonance", lows, wa)):
            if found.size == 0:
                continue
            value = float(found[np.argmin(np.abs(found - right))])
            v = check.verdict(qid, value)
            if abs(value - right) > 1e-3 * right:
                moved += 1
                assert v.state == "wrong", (seed, qid, value, right)
                assert "damper" in v.message and "more digits" not in v.message, v.message
    assert moved >= 40, moved  # the damper moves both in nearly every variant


# -- sheet 09 --------------------------------------------------------------------------
def test_09_the_damped_frequency_is_not_taken_for_the_natural_one():
    for seed, check, s in _variants("09_ringdown"):
        p = SHEETS["09_ringdown"].params(seed)  # the hidden joint too (the checker shows only the public numbers)
        mu = p["Jm"] * p["Jl"] / (p["Jm"] + p["Jl"])
        zeta = p["c_true"] / (2.0 * math.sqrt(p["k_true"] * mu))
        wn = math.sqrt(p["k_true"] / mu)
        wd = wn * math.sqrt(1.0 - zeta * zeta)  # what the spacing of the peaks measures
        estimate = 2.0 * math.pi / answers_09(s, None)["damped_period"]
        assert estimate == pytest.approx(wd, rel=0.01), seed
        for value in (wd, estimate):
            for qid, wrong in (("omega_n_id", value), ("k_id", mu * value * value)):
                v = check.verdict(qid, wrong)
                assert v.state == "wrong", (seed, qid, wrong, check.key(qid).expected)
                assert "ωd" in v.message, v.message


# -- sheets 06 and 05: the textbook value only where it is what is measured -------------
@pytest.mark.parametrize("sid, qid, textbook, reference", [
    ("06_numerical_check", "order", 4.0, answers_06),
    ("05_energy", "simpson_ratio", 16.0, answers_05),
])
def test_the_textbook_value_gets_the_measure_it_hint(expm_reference, sid, qid, textbook,
                                                     reference):
    hinted = 0
    for seed, check, s in _variants(sid):
        measured = reference(s, expm_reference)[qid]
        assert check.verdict(qid, measured).state == "correct", (seed, measured)
        v = check.verdict(qid, textbook)
        if abs(measured - textbook) > 1e-4 * textbook:  # not what is measured, to 5 figures
            hinted += 1
            assert v.state == "wrong", (seed, measured)
            assert "theory predicts" in v.message, (seed, v.message)
    assert hinted >= 35, hinted
