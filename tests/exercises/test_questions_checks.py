"""The question bank and the in-notebook check, without a kernel.

Reference numbers are the seed lesson's printed figures (its exercises and
worked examples), with the tolerance of their printed decimals.
"""

from __future__ import annotations

import dataclasses
import math
import signal
import threading
import time
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest

from flexjoint.exercises.calls import time_limit
from flexjoint.exercises.checks import MISSING, Checker, Raised, evaluate
from flexjoint.exercises.questions import KINDS, SHEETS, seed_for, sheet
from flexjoint.exercises.questions.base import inertia_scale
from flexjoint.exercises.questions.damping import CRITICAL_K

# (sheet, question) -> the seed lesson's figure and its printed precision.
SEED_FIGURES = {
    ("01_coupling", "tau_spring"): (0.4, 1e-12),
    ("01_coupling", "tau_total"): (0.2, 1e-12),
    ("02_twist_under_load", "hold_u"): (0.5, 1e-12),
    ("02_twist_under_load", "hold_twist"): (0.0625, 1e-12),
    ("02_twist_under_load", "hold_energy"): (0.015625, 1e-12),
    ("02_twist_under_load", "stiff_twist"): (0.03125, 1e-12),
    ("02_twist_under_load", "stiff_energy"): (0.0078125, 1e-12),
    ("03_modal", "release_theta_ddot"): (-40.0, 1e-9),
    ("03_modal", "release_q_ddot"): (10.0, 1e-9),
    ("03_modal", "release_energy"): (0.04, 1e-12),
    ("03_modal", "omega_n"): (22.360680, 5e-7),
    ("03_modal", "period"): (0.281, 5e-4),
    ("03_modal", "half_theta"): (-0.06, 1e-9),
    ("03_modal", "half_q"): (0.04, 1e-9),
    ("03_modal", "twist_eq"): (0.05, 1e-12),
    ("03_modal", "common_acc"): (5.0, 1e-12),
    ("04_damping", "zeta"): (0.279508, 5e-7),
    ("04_damping", "c_critical"): (0.715542, 5e-7),
    ("05_energy", "initial_energy"): (0.04, 1e-12),
    ("05_energy", "stored_at_t"): (0.009778, 5e-7),
    ("05_energy", "loss_at_t"): (0.030222, 5e-7),
    ("05_energy", "accel_motor_work"): (0.5 * 2.540056, 5e-7),
}


@pytest.mark.parametrize("key", sorted(SEED_FIGURES))
def test_default_variant_reproduces_the_seed_figures(key):
    sid, qid = key
    want, atol = SEED_FIGURES[key]
    s = sheet(sid)
    assert s.question(qid).expected(s.params(0)) == pytest.approx(want, abs=atol)


def test_seed_choices_and_functions_default_variant():
    assert sheet("04_damping").question("regime").expected(sheet("04_damping").params()) == "underdamped"
    s = sheet("01_coupling")
    f = s.question("coupling_torque").expected(s.params())
    assert f(8, 0.2, 0.05, -1.0) == pytest.approx(0.2)  # the seed's worked example


def test_every_sheet_has_three_questions_and_the_mix():
    kinds = set()
    assert len(SHEETS) >= 6
    for s in SHEETS.values():
        assert len(s.questions) >= 3
        kinds |= {q.kind for q in s.questions}
        assert all(q.points > 0 for q in s.questions)
    assert kinds == set(KINDS)


@pytest.mark.parametrize("sid", list(SHEETS))
def test_variants_are_reproducible_in_range_and_change_expected(sid):
    s = sheet(sid)
    a, b = seed_for("ada@example.org"), seed_for("grace")
    assert s.params(a) == s.params(a)
    pa, pb = s.params(a), s.params(b)
    for name, (lo, hi, step) in s.ranges.items():
        for p in (pa, pb):
            value = p[name]
            if sid == "02_twist_under_load" and name == "load":
                value = abs(value)  # a third of the class holds a load that pushes forward
            if sid == "04_damping" and name == "k" and value in CRITICAL_K:
                continue  # critically damped variants take a stiffness with c_crit on the grid
            slack = 1e-6
            if name in s.scaled:  # drawn for the course inertias, then scaled to the variant's
                scale = inertia_scale(p)
                half = 0.0005 if name.startswith("c") else 0.005  # rounded to 0.001 or 0.01
                value, slack = value / scale, 1.01 * half / scale / step
            assert lo - 1e-12 - slack * step <= value <= hi + 1e-12 + slack * step
            assert abs((value - lo) / step - round((value - lo) / step)) < slack
    changed = [q.id for q in s.questions if q.kind == "number"
               and not math.isclose(q.expected(pa), q.expected(s.params(0)), rel_tol=1e-9)]
    assert changed, f"variant {a} of {sid} changes no expected number"


def test_seed_for_is_stable_and_ignores_case_and_spaces():
    assert seed_for(" Ada ") == seed_for("ada") != seed_for("bob")
    assert seed_for("ada") > 0


def test_bad_seed_is_a_clear_error():
    with pytest.raises(ValueError, match="seed must be an integer"):
        sheet("01_coupling").params(-3)
    with pytest.raises(ValueError, match="unknown sheet 'zz'"):
        sheet("zz")


# -- evaluate: every answer gets a sentence, never a traceback ------------------------
TWIST = sheet("02_twist_under_load")
P2 = TWIST.params()


def verdict(qid, value, s=TWIST, seed=0):
    return evaluate(s.question(qid), s.params(seed), value)


@pytest.mark.parametrize("value", [None, ..., MISSING])
def test_unanswered(value):
    v = verdict("hold_twist", value)
    assert (v.state, v.points) == ("unanswered", 0)


@pytest.mark.parametrize("value, words", [
    ("0.0625", "text"), (True, "boolean"), (np.array([0.0625, 1.0]), "one number"),
    (float("nan"), "finite"), (lambda: 1, "expected a number"), (object(), "expected a number"),
    (1 + 2j, "expected a real number, got the complex number 1+2j"), ([], "one number"),
    ({"twist": 0.0625}, "expected a number, got a dict"), ([[0.0625, 1.0]], "one number"),
])
def test_wrong_types_get_a_sentence(value, words):
    v = verdict("hold_twist", value)
    assert v.state == "wrong" and v.points == 0 and words in v.message


@pytest.mark.parametrize("value", [
    0.0625, np.float32(0.0625), np.array(0.0625), [0.0625], 0.06251, np.longdouble(0.0625),
    Fraction(1, 16), Decimal("0.0625"), complex(0.0625, 0.0), np.complex128(0.0625),
    [[[0.0625]]], np.array([[[0.0625]]]), (0.0625,), np.int64(0) + 0.0625,
])
def test_correct_numbers_in_several_types(value):
    assert verdict("hold_twist", value).state == "correct"


@pytest.mark.parametrize("sid, qid, wrong, words", [
    ("02_twist_under_load", "hold_u", -0.5, "sign of τl is flipped"),
    ("02_twist_under_load", "hold_twist", -0.0625, "sign of τl is flipped"),
    ("02_twist_under_load", "hold_energy", 0.03125, "factor ½"),
    ("02_twist_under_load", "hold_twist", math.degrees(0.0625), "degrees"),
    ("03_modal", "half_theta", 0.0, "weights are swapped"),
    ("03_modal", "half_q", 0.1, "weights are swapped"),
    ("03_modal", "omega_n", 3.558813, "Hz"),
    ("03_modal", "release_theta_ddot", -10.0, "divided by Jl"),
    ("03_modal", "release_energy", 0.08, "factor ½"),
    ("04_damping", "spin_speed", 0.0, "nothing brakes it"),
    ("04_damping", "zeta", 2 * 0.2795084971874737, "factor 2"),
    ("01_coupling", "tau_total", 0.6, "damper's sign is flipped"),
    ("06_numerical_check", "order", "2**order", "base-2 logarithm"),
])
def test_classic_mistakes_get_their_hint(sid, qid, wrong, words):
    s = sheet(sid)
    if wrong == "2**order":  # the error ratio itself, which the student measured
        wrong = 2 ** s.question(qid).expected(s.params())
    v = evaluate(s.question(qid), s.params(), wrong)
    assert v.state == "wrong" and words in v.message, v.message


def test_plain_wrong_number_does_not_reveal_the_answer():
    v = verdict("hold_twist", 0.3)
    assert v.state == "wrong" and "0.0625" not in v.message and "0.3" in v.message


def test_choice_answers():
    d = sheet("04_damping")
    assert evaluate(d.question("regime"), d.params(), " Under-damped ").state == "correct"
    v = evaluate(d.question("regime"), d.params(), "overdamped")
    assert v.state == "wrong" and "Compare ζ" in v.message
    v = evaluate(d.question("regime"), d.params(), "wobbly")
    assert "not one of the options" in v.message
    n = sheet("06_numerical_check")
    assert evaluate(n.question("fine_enough"), n.params(), 0.0025).state == "correct"


C1 = sheet("01_coupling")
FQ = C1.question("coupling_torque")


# coupling_torque scores in parts (the spring alone, with the damper): a function right on
# one part is partly right, and the message still quotes the first wrong call's hint
@pytest.mark.parametrize("func, state, words", [
    (lambda k, c, d, r: k * d + c * r, "correct", ""),
    (lambda k, c, d, r: k * d - c * r, "partial", "damper's sign is flipped"),
    (lambda k, c, d, r: k * d, "partial", "damper term"),
    (lambda k, c, d, r: 1 / 0, "wrong", "raised ZeroDivisionError"),
    (lambda k, c, d, r: "0.2", "wrong", "text"),
    (lambda k, c, d, r: None, "unanswered", "returns nothing"),
    (lambda k, c: 0.0, "wrong", "raised TypeError"),
    (lambda k, c, d, r: np.array([k * d + c * r]), "correct", ""),
    (lambda k, c, d, r: k * d + c * r if k != 12.0 else 0.0, "partial", "coupling_torque(12, 0, -0.03, 2)"),
    (lambda k, c, d, r: -(k * d + c * r), "wrong", "torque on the motor"),
])
def test_function_questions_are_checked_on_several_inputs(func, state, words):
    v = evaluate(FQ, C1.params(), func)
    assert v.state == state and words in v.message, v.message
    assert len(FQ.call_inputs(C1.params())) >= 4


def test_function_question_given_a_number():
    v = evaluate(FQ, C1.params(), 0.2)
    assert v.state == "wrong" and "should be a function" in v.message


def test_grader_outputs_are_scored_like_a_live_function():
    outputs = [k * d + c * r for k, c, d, r in FQ.call_inputs(C1.params())]
    assert evaluate(FQ, C1.params(), object(), outputs).state == "correct"
    outputs[2] = Raised("ValueError: no")
    assert "raised ValueError" in evaluate(FQ, C1.params(), object(), outputs).message


def test_checker_prints_one_line_and_reads_the_variable_by_name(capsys):
    check = Checker("02_twist_under_load")
    global hold_u
    hold_u = 0.5
    check("hold_u")
    check("hold_twist", ...)
    check("nope")
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "✓ hold_u: correct (0.5 N m)"
    assert lines[1].startswith("… hold_twist: not answered yet")
    assert lines[2].startswith("? nope: sheet 02_twist_under_load has no question 'nope'")


def test_checker_uses_the_variant_numbers():
    seed = seed_for("ada")
    p = TWIST.params(seed)
    check = Checker("02_twist_under_load", seed=seed)
    assert check.verdict("hold_twist", p["load"] / p["k"]).state == "correct"
    if p["load"] / p["k"] != 0.0625:
        assert check.verdict("hold_twist", 0.0625).state == "wrong"


# -- a student's function that never returns ---------------------------------------
def _endless(*args):
    while True:
        try:
            pass
        except Exception:  # a student's own catch-all must not swallow the time limit
            pass


def test_a_check_of_an_endless_function_stops_and_is_not_waited_for_twice(capsys):
    check = Checker("01_coupling", call_limit=0.2)
    start = time.monotonic()
    v = check.verdict("coupling_torque", _endless)
    assert time.monotonic() - start < 2.0
    assert v.state == "wrong" and "did not return within 0.2 s" in v.message
    assert v.message.count("TimeoutError") == 1
    start = time.monotonic()
    again = check.verdict("coupling_torque", _endless)  # e.g. check.summary() later
    assert time.monotonic() - start < 0.1 and again.message == v.message


def test_time_limit_restores_the_handler_and_an_outer_timer():
    def outer_handler(signum, frame):
        raise AssertionError("the outer timer fired during the test")

    previous = signal.signal(signal.SIGALRM, outer_handler)
    try:
        signal.setitimer(signal.ITIMER_REAL, 30.0)
        with pytest.raises(TimeoutError, match="within 0.05 s"):
            with time_limit(0.05):
                time.sleep(5)
        assert signal.getsignal(signal.SIGALRM) is outer_handler
        left = signal.getitimer(signal.ITIMER_REAL)[0]
        assert 25.0 < left < 30.0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_time_limit_off_the_main_thread_runs_without_a_limit():
    seen = []
    t = threading.Thread(target=lambda: seen.append(time_limit(0.01).__enter__()))
    t.start()
    t.join()
    assert seen == [False]


def test_print_in_a_student_function_does_not_show_the_check_inputs(capsys):
    def coupling_torque(k, c, twist, twist_rate):
        print("called with", k, c, twist, twist_rate)
        return k * twist + c * twist_rate

    Checker("01_coupling")("coupling_torque", coupling_torque)
    assert capsys.readouterr().out == "✓ coupling_torque: correct (a function coupling_torque)\n"


def test_unanswered_values_are_shown_as_not_answered():
    assert verdict("hold_twist", ...).shown == "not answered"
    assert evaluate(FQ, C1.params(), lambda k, c, d, r: None).shown == "not answered"
    assert verdict("hold_twist", MISSING).shown == "not defined"


def test_grader_outputs_show_one_timeout_not_one_per_input():
    n = len(FQ.call_inputs(C1.params()))
    outputs = [Raised("TimeoutError: did not return within 2 s (an endless loop?)")] * n
    v = evaluate(FQ, C1.params(), object(), outputs)
    assert v.shown == "raised TimeoutError: did not return within 2 s (an endless loop?)"
    outputs = [0.2, Raised("ValueError: no")] + [0.0] * (n - 2)
    assert evaluate(FQ, C1.params(), object(), outputs).shown == "returned 0.2; then raised ValueError: no"


# -- precision: stated, and near misses told apart from mistakes ----------------------
def _round_sig(x, n):
    return float(f"{x:.{n - 1}e}")


@pytest.mark.parametrize("sid", list(SHEETS))
def test_every_number_question_states_a_precision_that_the_check_honours(sid):
    s = sheet(sid)
    for seed in (0, seed_for("ada")):
        p = s.params(seed)
        for q in s.questions:
            if q.kind != "number":
                continue
            assert q.precision and q.precision in q.render(p), q.id
            if "significant figures" in q.precision:
                n = int(q.precision.split()[1])
                assert evaluate(q, p, _round_sig(q.expected(p), n)).state == "correct", (q.id, seed)


def test_precision_wording_follows_the_tolerance():
    assert sheet("02_twist_under_load").question("hold_twist").precision == \
        "to 4 significant figures (within 0.1 %)"
    assert sheet("05_energy").question("simpson_ratio").precision == \
        "to 4 significant figures (within 0.05 %)"
    assert sheet("09_ringdown").question("log_decrement").precision == \
        "to 2 significant figures (within 5 %)"
    assert sheet("06_numerical_check").question("steps_needed").precision == "exactly"
    loose = dataclasses.replace(sheet("06_numerical_check").question("order"), rtol=0.0, atol=0.05)
    assert loose.precision == "to within ±0.05"


@pytest.mark.parametrize("sid, qid, near", [
    ("04_damping", "zeta", 0.28),
    ("02_twist_under_load", "hold_twist", 0.063),
    ("03_modal", "period", 0.28),
])
def test_a_near_miss_is_told_to_give_more_digits(sid, qid, near):
    s = sheet(sid)
    q = s.question(qid)
    expected = q.expected(s.params())
    assert 1e-3 < abs(near - expected) / abs(expected) < 0.02  # outside tolerance, within 2 %
    v = evaluate(q, s.params(), near)
    # a close answer is wrong, or partly right where the bank declares partial points for it
    assert v.state == ("partial" if q.partial else "wrong") and "close — give more digits" in v.message
    assert v.points == (q.partial or 0)
    assert "4 significant figures" in v.message
    far = evaluate(q, s.params(), expected * 1.05)
    assert "close" not in far.message and "is not right" in far.message


@pytest.mark.parametrize("sid, qid, value, words", [
    ("06_numerical_check", "order", 4, "theory predicts"),
    ("05_energy", "simpson_ratio", 16, "theory predicts"),
    ("04_damping", "zeta", 0.2 / (2 * math.sqrt(8.0 * 0.1)), "total inertia J = Jm + Jl"),
    ("04_damping", "c_critical", 2 * math.sqrt(8.0 * 0.1), "total inertia J = Jm + Jl"),
])
def test_theory_values_and_the_total_inertia_get_their_hint(sid, qid, value, words):
    s = sheet(sid)
    v = evaluate(s.question(qid), s.params(), value)
    assert v.state == "wrong" and words in v.message, v.message


def test_damping_ratio_with_the_total_inertia_gets_its_hint():
    s = sheet("04_damping")
    v = evaluate(s.question("damping_ratio"), s.params(),
                 lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * (Jm + Jl))))
    # right only on the undamped call (ζ = 0 whatever the inertia): partly right, per call
    assert v.state == "partial" and "total inertia J = Jm + Jl" in v.message
    assert "1 of 5 calls right" in v.message


def test_units_are_written_as_in_the_conventions():
    for s in SHEETS.values():
        p = s.params()
        texts = [q.unit for q in s.questions] + [u for u, _ in s.info.values()]
        texts += [q.render(p) for q in s.questions]
        assert not any("^" in t for t in texts), s.id
    assert sheet("01_coupling").question("Jm_reflected").unit == "kg m²"


# -- the classic mistakes of issue 9, and the lessons' synonyms ------------------------------
@pytest.mark.parametrize("value, words", [
    (math.sqrt(8.0 / 0.08), "You used Jl"),
    (math.sqrt(8.0 / 0.02), "You used Jm"),
    (math.sqrt(8.0 / 0.1), "total inertia J = Jm + Jl"),
    (math.sqrt(8.0 / 0.016) / (2 * math.pi), "looks like Hz"),
])
def test_omega_n_with_the_wrong_inertia_or_in_hz_gets_its_hint(value, words):
    s = sheet("03_modal")
    v = evaluate(s.question("omega_n"), s.params(), value)
    assert v.state == "wrong" and words in v.message, v.message


def test_the_period_as_one_over_omega_and_twice_the_stored_energy_get_their_hints():
    s = sheet("03_modal")
    omega = s.question("omega_n").expected(s.params())
    v = evaluate(s.question("period"), s.params(), 1 / omega)
    assert "That is 1/ωn" in v.message
    e = sheet("05_energy")
    stored = e.question("stored_at_t").expected(e.params())
    v = evaluate(e.question("stored_at_t"), e.params(), 2 * stored)
    assert "twice the answer" in v.message


def test_a_speed_that_is_not_a_frequency_gets_no_hz_hint():
    d = sheet("04_damping")
    spin = d.params()["spin"]
    v = evaluate(d.question("spin_speed"), d.params(), spin / (2 * math.pi))
    assert v.state == "wrong" and "Hz" not in v.message


@pytest.mark.parametrize("sid, qid", [("02_twist_under_load", "hold_energy"),
                                      ("04_damping", "zeta"), ("05_energy", "loss_at_t")])
def test_an_answer_rounded_to_two_or_three_figures_is_told_to_give_more_digits(sid, qid):
    s = sheet(sid)
    q = s.question(qid)
    expected = q.expected(s.params())
    for n in (2, 3):
        rounded = float(f"{expected:.{n - 1}e}")
        if abs(rounded - expected) <= q.rtol * abs(expected):
            continue  # that rounding is already right
        v = evaluate(q, s.params(), rounded)
        assert v.state == "wrong" and "give more digits" in v.message, (n, rounded, v.message)
    # 0.016 J is 2.4 % from 0.015625 J: outside the 2 % near miss, still a rounding
    assert "give more digits" in evaluate(sheet("02_twist_under_load").question("hold_energy"),
                                          sheet("02_twist_under_load").params(), 0.016).message


def test_the_lessons_words_for_a_regime_count():
    d = sheet("04_damping")
    seed = next(s for s in range(1, 500) if d.question("regime").expected(d.params(s)) == "critical")
    for words in ("critical", "critically damped", " Critically-Damped ", "critical damping"):
        assert evaluate(d.question("regime"), d.params(seed), words).state == "correct", words
    assert evaluate(d.question("regime"), d.params(seed), "overdamped").message.startswith("Compare ζ")


def test_questions_that_stay_keep_their_ids():
    """Gradebooks refer to question ids: the lesson's two exercises and every earlier question stay."""
    earlier = {
        "01_coupling": ["Jm_reflected", "tau_spring", "tau_total", "theta_ddot", "q_ddot",
                        "coupling_torque"],
        "02_twist_under_load": ["hold_u", "hold_twist", "hold_energy", "stiff_twist",
                                "stiff_energy", "stiff_effect", "balanced_peak"],
        "03_modal": ["release_theta_ddot", "release_q_ddot", "release_energy", "omega_n", "period",
                     "half_theta", "half_q", "fixed_quantity", "twist_eq", "common_acc"],
        "04_damping": ["zeta", "c_critical", "regime", "regime_c2", "damping_ratio", "spin_speed"],
        "05_energy": ["initial_energy", "stored_at_t", "loss_at_t", "simpson_ratio",
                      "stored_energy", "accel_motor_work"],
        "06_numerical_check": ["steps_needed", "rk4_step", "rk4_error", "order", "fine_enough"],
    }
    for sid, ids in earlier.items():
        have = [q.id for q in sheet(sid).questions]
        assert set(ids) <= set(have), (sid, set(ids) - set(have))


def test_every_sheet_has_a_prediction_and_a_function_question():
    for s in SHEETS.values():
        assert any(q.kind == "function" for q in s.questions), s.id
        assert any("Predict" in q.body(s.params()) for q in s.questions), s.id
